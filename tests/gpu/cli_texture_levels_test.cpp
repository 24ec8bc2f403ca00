// Issue 15: only the mip levels a view samples are uploaded (render::sampled_levels), and
// decoded textures come from the texture cache on later runs. Both must leave the picture
// as the whole chain, decoded afresh, renders it.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "gpu/cli_fixture.hpp"
#include "gpu/gpu_fixture.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"

namespace texel::test {
namespace {

// The largest difference between two PNGs, in 1/255 steps.
float max_difference(const std::string& a, const std::string& b) {
    auto ia = image::load_image(a);
    auto ib = image::load_image(b);
    EXPECT_TRUE(ia.ok() && ib.ok());
    if (!ia.ok() || !ib.ok() || ia->width() != ib->width() || ia->height() != ib->height()) {
        return 255.0f;
    }
    float worst = 0.0f;
    for (std::uint32_t y = 0; y < ia->height(); ++y) {
        for (std::uint32_t x = 0; x < ia->width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                worst = std::max(worst, std::fabs(ia->get(x, y, c) - ib->get(x, y, c)) * 255.0f);
            }
        }
    }
    return worst;
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
        ++n;
    }
    return n;
}

// Several views of two scenes: a receding floor under the four mipmapped min filters, and
// a quad seen head-on, far, grazing and with anisotropy. Each is rendered with the levels
// its view samples and with every level; the two pictures must match within 1/255, and
// the small views must really have left levels out (or this test would prove nothing).
TEST_F(Cli, LeavingOutLevelsNoViewSamplesKeepsThePicture) {
    struct View {
        const char* scene;
        std::vector<std::string> args;
        bool expect_left_out;
    };
    const std::vector<View> views = {
        {"min_filters", {"--camera", "0", "--size", "96x64"}, false},  // finest 1.01: keeps 0
        {"min_filters", {"--camera", "0", "--size", "48x32", "--msaa", "4"}, true},
        {"min_filters", {"--camera", "0", "--size", "48x32", "--default-anisotropy", "16"}, true},
        {"base_color", {"--camera", "lookat:0,0,9,0,0,0", "--size", "32x32"}, true},
        {"base_color", {"--camera", "lookat:0,0,1.2,0,0,0", "--size", "256x256"}, false},
        {"base_color", {"--camera", "lookat:4,0,0.3,0,0,0", "--size", "48x48"}, true},
        {"base_color", {"--camera", "lookat:0,0.2,-3,0,0,0", "--size", "32x32"}, true},  // culled
    };
    const std::string cache = "TEXEL_CACHE_DIR='" + (m_dir / "cache").string() + "'";
    int left_out = 0;
    for (std::size_t i = 0; i < views.size(); ++i) {
        const View& v = views[i];
        const std::string gltf = write_scene(m_dir / "..", v.scene).string();
        const std::string a = out("view" + std::to_string(i) + ".png");
        const std::string b = out("all" + std::to_string(i) + ".png");
        std::vector<std::string> args = {"render", gltf, "-o", a, "--stats", "--ibl", "off"};
        args.insert(args.end(), v.args.begin(), v.args.end());
        ProcessResult r = texel(args, cache);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const bool skipped = r.out.find("    levels: from ") != std::string::npos;
        EXPECT_EQ(skipped, v.expect_left_out) << v.scene << " view " << i << "\n" << r.out;
        left_out += skipped ? 1 : 0;
        args[3] = b;
        args.push_back("--texture-levels");
        args.push_back("all");
        r = texel(args, cache);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(r.out.find("    levels: from "), std::string::npos) << r.out;
        const float d = max_difference(a, b);
        std::printf("[levels] %s view %zu: %s, max difference %.1f/255\n", v.scene, i,
                    skipped ? "levels left out" : "every level", static_cast<double>(d));
        EXPECT_LE(d, 1.0f) << v.scene << " view " << i;
    }
    EXPECT_GE(left_out, 5);
}

// A chain the renderer makes on upload (--mips blit; a built-in scene's textures, which
// come with no chain) is made from level 0: one blitted from a coarser level is another
// chain, so such textures keep every level and the picture is the whole upload's, bit for
// bit. (Before, builtin:sphere at 48x48 under --mips blit differed by up to 0.014.)
TEST_F(Cli, ChainsMadeOnUploadKeepEveryLevel) {
    const std::string gltf = write_scene(m_dir / "..", "base_color").string();
    for (const std::string& scene : {std::string("builtin:sphere"), gltf}) {
        for (const char* mips : {"blit", "cpu"}) {
            std::string files[2];
            for (int all = 0; all < 2; ++all) {
                files[all] = out(std::string(all ? "all_" : "view_") + mips + ".exr");
                const ProcessResult r =
                    texel({"render", scene, "-o", files[all], "--size", "48x48", "--camera",
                           "lookat:0,0,6,0,0,0", "--mips", mips, "--texture-levels",
                           all ? "all" : "view", "--stats", "--no-cache"});
                ASSERT_EQ(r.exit_code, 0) << r.err;
                const bool builtin = scene.rfind("builtin:", 0) == 0;
                if (!all && (builtin || std::string(mips) == "blit")) {
                    EXPECT_NE(r.out.find("its chain is made on upload"), std::string::npos)
                        << scene << " " << mips << "\n"
                        << r.out;
                }
                if (!all && !builtin && std::string(mips) == "cpu") {
                    // The loader's chain: levels are left out (or this test proves nothing).
                    EXPECT_NE(r.out.find("    levels: from "), std::string::npos) << r.out;
                }
            }
            auto a = image::load_image(files[0]);
            auto b = image::load_image(files[1]);
            ASSERT_TRUE(a.ok() && b.ok());
            EXPECT_TRUE(*a == *b) << scene << " --mips " << mips << ": view and all differ";
        }
    }
}

// A batch whose first job is a far view loads and uploads only coarse levels; a nearer
// job after it samples finer ones, so the scene is loaded again with every level. Each
// image must be the one a render of its own gives, and the middle job (farther still)
// reuses the first upload.
TEST_F(Cli, BatchJobsThatNeedFinerLevelsReloadTheScene) {
    const std::string gltf = write_scene(m_dir / "..", "base_color").string();
    std::ofstream(out("jobs.json"))
        << R"([
        {"scene": ")" +
               gltf + R"(", "output": ")" + out("far.png") +
               R"(", "size": "32x32", "camera": "lookat:0,0,9,0,0,0"},
        {"scene": ")" +
               gltf + R"(", "output": ")" + out("farther.png") +
               R"(", "size": "32x32", "camera": "lookat:0,0,12,0,0,0"},
        {"scene": ")" +
               gltf + R"(", "output": ")" + out("near.png") +
               R"(", "size": "256x256", "camera": "lookat:0,0,1.2,0,0,0"}
    ])";
    const ProcessResult r = texel({"batch", out("jobs.json"), "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("scenes loaded: 2, uploads: 2"), std::string::npos) << r.out;
    const std::vector<std::pair<std::string, std::vector<std::string>>> alone = {
        {"far", {"--size", "32x32", "--camera", "lookat:0,0,9,0,0,0"}},
        {"farther", {"--size", "32x32", "--camera", "lookat:0,0,12,0,0,0"}},
        {"near", {"--size", "256x256", "--camera", "lookat:0,0,1.2,0,0,0"}},
    };
    for (const auto& [name, args] : alone) {
        std::vector<std::string> cmd = {"render",           gltf, "-o", out(name + "_alone.png"),
                                        "--texture-levels", "all"};
        cmd.insert(cmd.end(), args.begin(), args.end());
        ASSERT_EQ(texel(cmd).exit_code, 0) << name;
        EXPECT_LE(max_difference(out(name + ".png"), out(name + "_alone.png")), 1.0f) << name;
    }
}

// The public sample models (tests/assets): texture transforms, a second coordinate
// set, sampler settings, generated tangents, mirrored instances and a 211x211 texture
// (whose halvings are not exact: it keeps every level). Small views, where levels are left
// out, against every level.
TEST_F(Cli, SampleModelsKeepTheirPicturesWithLevelsLeftOut) {
    ASSERT_TRUE(fs::exists(test_assets_dir())) << test_assets_dir();
    int left_out = 0;
    for (const char* model :
         {"TextureTransformTest/TextureTransformTest.gltf", "MultiUVTest/MultiUVTest.gltf",
          "TextureSettingsTest/TextureSettingsTest.gltf",
          "NegativeScaleTest/NegativeScaleTest.gltf",
          "BoxTexturedNonPowerOfTwo/BoxTexturedNonPowerOfTwo.gltf"}) {
        const std::string gltf = (test_assets_dir() / "gltf" / model).string();
        for (const char* size : {"64x64", "128x96"}) {
            ProcessResult r = texel(
                {"render", gltf, "-o", out("view.png"), "--size", size, "--stats", "--no-cache"});
            ASSERT_EQ(r.exit_code, 0) << model << ": " << r.err;
            left_out += r.out.find("    levels: from ") != std::string::npos ? 1 : 0;
            r = texel({"render", gltf, "-o", out("all.png"), "--size", size, "--texture-levels",
                       "all", "--no-cache"});
            ASSERT_EQ(r.exit_code, 0) << model << ": " << r.err;
            const float d = max_difference(out("view.png"), out("all.png"));
            std::printf("[levels] %s %s: max difference %.1f/255\n", model, size,
                        static_cast<double>(d));
            EXPECT_LE(d, 1.0f) << model << " " << size;
        }
    }
    EXPECT_GE(left_out, 6);
}

// A back-facing quad makes no pixels: nothing but its 1x1 level is uploaded. A sampler
// without mips, or a LOD bias from a filter preset, keeps every level and says why.
TEST_F(Cli, TexturesNoPixelSamplesKeepOnlyTheirLastLevel) {
    const std::string gltf = write_scene(m_dir / "..", "base_color").string();
    ProcessResult r = texel({"render", gltf, "-o", out("back.png"), "--camera",
                             "lookat:0,0,-3,0,0,0", "--size", "32x32", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("    levels: from 1x1 (no triangle in view samples it)"),
              std::string::npos)
        << r.out;
    r = texel({"render", gltf, "-o", out("nomip.png"), "--camera", "lookat:0,0,9,0,0,0", "--size",
               "32x32", "--stats", "--filter", "bilinear"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("    levels: all (all levels: its sampler reads level 0 only)"),
              std::string::npos)
        << r.out;
}

// Decoded textures are cached with their CPU mip chain: the second run reads them, a
// damaged entry is found out and rebuilt (never used), and the picture stays the same.
TEST_F(Cli, DecodedTexturesComeFromTheCacheAndADamagedEntryIsRebuilt) {
    const std::string gltf = write_scene(m_dir / "..", "metallic_roughness").string();
    const fs::path cache = m_dir / "cache";
    fs::remove_all(cache);
    const std::string env = "TEXEL_CACHE_DIR='" + cache.string() + "'";
    const std::vector<std::string> base = {"render", gltf, "--size", "48x48", "--stats"};
    auto render = [&](const std::string& name) {
        std::vector<std::string> args = base;
        args.push_back("-o");
        args.push_back(out(name));
        return texel(args, env);
    };
    ProcessResult r = render("cold.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "    pixels: decoded"), 1u) << r.out;
    std::vector<fs::path> entries;
    for (const auto& e : fs::directory_iterator(cache / "textures")) {
        entries.push_back(e.path());
    }
    ASSERT_EQ(entries.size(), 1u);
    r = render("warm.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "    pixels: texture cache"), 1u) << r.out;
    EXPECT_EQ(max_difference(out("cold.png"), out("warm.png")), 0.0f);
    // One flipped byte in the last level (the 1x1 texel every render reads).
    {
        std::string bytes = slurp(entries[0]);
        bytes[bytes.size() - 2] = static_cast<char>(bytes[bytes.size() - 2] ^ 0x40);
        std::ofstream(entries[0], std::ios::binary) << bytes;
    }
    r = render("flipped.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "    pixels: decoded"), 1u) << "a damaged entry was used\n" << r.out;
    EXPECT_EQ(max_difference(out("cold.png"), out("flipped.png")), 0.0f);
    // Truncated: cut in the middle of its pixels.
    {
        const std::string bytes = slurp(entries[0]);
        std::ofstream(entries[0], std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    }
    r = render("truncated.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "    pixels: decoded"), 1u) << r.out;
    r = render("again.png");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(count(r.out, "    pixels: texture cache"), 1u) << "rebuilt after the damage\n"
                                                             << r.out;
    // --no-cache reads and writes none of it.
    fs::remove_all(cache);
    std::vector<std::string> args = base;
    args.insert(args.end(), {"-o", out("nocache.png"), "--no-cache"});
    r = texel(args, env);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(cache / "textures"));
}

// PNG textures and a PNG output never load OpenImageIO (it costs a process about 0.4 s to
// load): with the plugin pointed at nothing such a render still works, and an EXR output,
// which needs it, fails with a message naming the plugin and writes nothing.
TEST_F(Cli, PngAndJpegRendersDoNotLoadOpenImageIo) {
    const std::string gltf = write_scene(m_dir / "..", "base_color").string();
    const std::string env = "TEXEL_OIIO_PLUGIN=/nonexistent/libtexel_oiio.so";
    ProcessResult r = texel({"render", gltf, "-o", out("a.png"), "--size", "32x32"}, env);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(out("a.png")));
    r = texel({"render", gltf, "-o", out("a.exr"), "--size", "32x32"}, env);
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.err.find("/nonexistent/libtexel_oiio.so"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out("a.exr")));
    r = texel({"render", gltf, "-o", out("b.exr"), "--size", "32x32"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(Cli, TextureLevelAndMipOptionsRefuseUnknownValues) {
    const std::string gltf = write_scene(m_dir / "..", "base_color").string();
    for (const auto& [flag, value] :
         {std::pair{"--texture-levels", "some"}, std::pair{"--mips", "gpu"}}) {
        const ProcessResult r = texel({"render", gltf, "-o", out("x.png"), flag, value});
        EXPECT_EQ(r.exit_code, 2) << flag;
        EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out("x.png")));
    }
}

}  // namespace
}  // namespace texel::test
