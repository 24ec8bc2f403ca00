// The texel program's promises about files and values, run as a child process: nothing
// the user has is lost (usage errors and failures before rendering change nothing, -o may
// not name an input), non-finite values never pass, --background, the default
// anisotropy, and --filter on every texture of a glTF scene.
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "gpu/cli_fixture.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/pyramid.hpp"
#include "scenes/hostile_inputs.hpp"
#include "scenes/ktx2_writer.hpp"

namespace texel::test {
namespace {

TEST_F(Cli, FailedRenderRemovesAStaleOutput) {
    // An output from an earlier run must not survive a render that fails while rendering
    // and pass for its result (the size exceeds the device limit, found by the renderer).
    ASSERT_EQ(texel({"render", "-o", out("x.png"), "--size", "16x16"}).exit_code, 0);
    ASSERT_TRUE(fs::exists(out("x.png")));
    const ProcessResult r = texel({"render", "-o", out("x.png"), "--size", "100000x16"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("removed the earlier"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out("x.png")));
}

// Defect 7: usage errors - texel's own and CLI11's alike - and failures before rendering
// starts leave every file as it was, the stale output included; nothing that texel would
// not have written is ever removed.
TEST_F(Cli, FailuresBeforeRenderingChangeNothingOnDisk) {
    ASSERT_EQ(texel({"render", "-o", out("x.png"), "--size", "16x16"}).exit_code, 0);
    expect_render_failure({"--size", "0x16"}, "--size 0x16", 2);
    expect_render_failure({"--msaa", "3"}, "--msaa", 2);
    expect_render_failure({"--frobnicate"}, "--frobnicate", 2);
    expect_render_failure({"builtin:teapot"}, "unknown scene");
    expect_render_failure({"--texture", out("missing.png")}, "missing.png: file not found");
    EXPECT_TRUE(fs::exists(out("x.png")))
        << "the earlier output survives failures before rendering";
    // -o naming a file that is not an image texel writes: refused, the file untouched.
    std::ofstream(out("notes.txt")) << "my notes\n";
    expect_failure({"render", "-o", out("notes.txt")}, "unsupported output extension", 2);
    expect_failure({"render", "-o", out("notes.txt"), "--size", "banana"}, "--size banana", 2);
    expect_failure({"render", "-o", out("notes.txt"), "--msaa", "3"}, "--msaa", 2);
}

TEST_F(Cli, OutputThatIsAnInputIsRefused) {
    // The scene file, one of its images, its buffer, --texture, and diff's inputs.
    const fs::path gltf = write_scene(m_dir, "base_color");
    const fs::path image = gltf.parent_path() / "quadrants.png";
    ASSERT_TRUE(fs::exists(image));
    fs::path buffer;
    for (const auto& e : fs::directory_iterator(gltf.parent_path())) {
        if (e.path().extension() == ".bin") {
            buffer = e.path();
        }
    }
    const fs::path png_named_like_scene = gltf.parent_path() / "scene.png";
    fs::copy_file(image, png_named_like_scene, fs::copy_options::overwrite_existing);
    expect_failure({"render", gltf.string(), "-o", image.string(), "--size", "8x8"},
                   "is a file of the scene", 2);
    expect_failure({"render", gltf.string(), "-o",
                    (gltf.parent_path() / "." / "quadrants.png").string(), "--size", "8x8"},
                   "is a file of the scene", 2);
    // A typo in another option must not cost the scene itself.
    expect_failure({"render", gltf.string(), "-o", gltf.string(), "--msaa", "5"}, "--msaa", 2);
    expect_failure({"render", gltf.string(), "-o", gltf.string()}, "unsupported output extension",
                   2);
    if (!buffer.empty()) {
        expect_failure({"render", gltf.string(), "-o", buffer.string()},
                       "unsupported output extension", 2);
    }
    expect_failure({"render", "builtin:plane", "-o", png_named_like_scene.string(), "--texture",
                    png_named_like_scene.string()},
                   "is the --texture file", 2);
    ASSERT_EQ(texel({"render", "-o", out("a.png"), "--size", "8x8"}).exit_code, 0);
    ASSERT_EQ(texel({"render", "-o", out("b.png"), "--size", "8x8", "--exposure", "1"}).exit_code,
              0);
    expect_failure({"diff", out("a.png"), out("b.png"), "-o", out("b.png")}, "is the second image",
                   2);
    expect_failure({"diff", out("a.png"), out("b.png"), "-o", out("a.png")}, "is the first image",
                   2);
}

TEST_F(Cli, NanOptionValuesAreUsageErrors) {
    ASSERT_EQ(texel({"render", "-o", out("a.png"), "--size", "8x8"}).exit_code, 0);
    expect_failure({"diff", out("a.png"), out("a.png"), "--max-abs", "nan"}, "--max-abs", 2);
    expect_failure({"diff", out("a.png"), out("a.png"), "--max-fail-fraction", "nan"},
                   "--max-fail-fraction", 2);
    expect_render_failure({"--default-anisotropy", "nan"}, "--default-anisotropy", 2);
    expect_render_failure({"--default-anisotropy", "0.5"}, "--default-anisotropy", 2);
    expect_render_failure({"--background", "1,nan,0"}, "--background", 2);
    expect_render_failure({"--background", "2,0,0"}, "--background", 2);
    expect_render_failure({"--background", "#12345"}, "--background", 2);
}

// KTX2 textures from the command line: a 3-level sRGB RGBA8 file and the same base level
// as a PNG render the same picture (the PNG's chain is generated, the KTX2's read, and
// its levels are those of a box filter, so both agree); the file's other formats too.
TEST_F(Cli, Ktx2TexturesRenderLikeTheirPng) {
    image::Image base(64, 64, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const bool on = ((x / 8) + (y / 8)) % 2 == 0;
            base.set(x, y, 0, on ? 0.9f : 0.1f);
            base.set(x, y, 1, static_cast<float>(x) / 63.0f);
            base.set(x, y, 2, static_cast<float>(y) / 63.0f);
            base.set(x, y, 3, 1.0f);
        }
    }
    ASSERT_TRUE(image::save_image(out("tex.png"), base).ok());
    const std::vector<image::Image> mips = image::build_mips(base, true);
    for (const std::uint32_t sc : {0u, 2u}) {
        test_scenes::Spec spec = test_scenes::rgbsda(43, 4, 8, true);
        spec.width = spec.height = 64;
        spec.level_count = static_cast<std::uint32_t>(mips.size() + 1);
        spec.supercompression = sc;
        std::vector<test_scenes::Bytes> levels;
        auto add = [&levels](const image::Image& level) {
            const auto* p = reinterpret_cast<const unsigned char*>(level.data());
            levels.emplace_back(p, p + level.size_bytes());
        };
        add(base);
        for (const image::Image& m : mips) {
            add(m);
        }
        const test_scenes::Bytes file = test_scenes::write_ktx2(spec, levels);
        const std::string name = "tex" + std::to_string(sc) + ".ktx2";
        std::ofstream(out(name), std::ios::binary)
            .write(reinterpret_cast<const char*>(file.data()),
                   static_cast<std::streamsize>(file.size()));
        for (const char* scene : {"builtin:plane", "builtin:sphere"}) {
            ProcessResult a = texel({"render", scene, "--texture", out("tex.png"), "--size",
                                     "96x96", "-o", out("png.png")});
            ASSERT_EQ(a.exit_code, 0) << a.err;
            ProcessResult b = texel({"render", scene, "--texture", out(name), "--size", "96x96",
                                     "-o", out("ktx2.png")});
            ASSERT_EQ(b.exit_code, 0) << b.err;
            ProcessResult d =
                texel({"diff", out("png.png"), out("ktx2.png"), "--max-abs", "0.004"});
            EXPECT_EQ(d.exit_code, 0) << scene << " " << name << ": " << d.out;
        }
    }
}

// --basis-target: a Basis Universal (ETC1S) texture goes to the GPU as BC7 by default and
// as RGBA8 on request, each named by --stats, the pictures within the encoder's error; an
// unknown target is a usage error that writes nothing.
TEST_F(Cli, BasisTargetPicksTheGpuFormat) {
    fs::copy_file(fs::path(TEXEL_SOURCE_DIR) / "tests/data/basis/etc1s_detail.ktx2",
                  out("etc1s.ktx2"));
    test_scenes::write_unlit_quad(out("quad.gltf"), "etc1s.ktx2");
    ProcessResult bc7 =
        texel({"render", out("quad.gltf"), "--size", "96x96", "--stats", "-o", out("bc7.png")});
    ASSERT_EQ(bc7.exit_code, 0) << bc7.err;
    EXPECT_NE(bc7.out.find("BC7_SRGB_BLOCK (transcoded from Basis Universal"), std::string::npos)
        << bc7.out;
    EXPECT_NE(bc7.out.find("KTX2 ETC1S (BasisLZ), 7 levels"), std::string::npos) << bc7.out;
    ProcessResult rgba8 = texel({"render", out("quad.gltf"), "--size", "96x96", "--stats",
                                 "--basis-target", "rgba8", "-o", out("rgba8.png")});
    ASSERT_EQ(rgba8.exit_code, 0) << rgba8.err;
    EXPECT_NE(rgba8.out.find("R8G8B8A8_SRGB"), std::string::npos) << rgba8.out;
    EXPECT_EQ(rgba8.out.find("BC7"), std::string::npos) << rgba8.out;
    ProcessResult d = texel({"diff", out("bc7.png"), out("rgba8.png"), "--max-abs", "0.1"});
    EXPECT_EQ(d.exit_code, 0) << d.out;
    ProcessResult bad =
        texel({"render", out("quad.gltf"), "--basis-target", "astc", "-o", out("bad.png")});
    EXPECT_EQ(bad.exit_code, 2) << bad.err;
    EXPECT_NE(bad.err.find("--basis-target"), std::string::npos) << bad.err;
    EXPECT_FALSE(fs::exists(out("bad.png")));
}

// Defect 8: an EXR with one NaN pixel against a clean one passed as identical.
TEST_F(Cli, DiffFailsOnNonFinitePixels) {
    image::Image clean(8, 8, 4, image::PixelType::F16);
    image::Image dirty = clean;
    dirty.set(3, 5, 0, std::numeric_limits<float>::quiet_NaN());
    ASSERT_TRUE(image::save_image(out("clean.exr"), clean).ok());
    ASSERT_TRUE(image::save_image(out("dirty.exr"), dirty).ok());
    ProcessResult r = texel({"diff", out("clean.exr"), out("dirty.exr"), "--max-abs", "0"});
    EXPECT_EQ(r.exit_code, 1) << r.out;
    EXPECT_NE(r.out.find("non-finite pixels: 1"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("identical"), std::string::npos) << r.out;
    r = texel(
        {"diff", out("dirty.exr"), out("dirty.exr"), "--max-abs", "1", "--max-fail-fraction", "1"});
    EXPECT_EQ(r.exit_code, 1) << "NaN never matches, not even itself";
    EXPECT_EQ(texel({"diff", out("clean.exr"), out("clean.exr")}).exit_code, 0);
}

TEST_F(Cli, TransparentAndColouredBackgrounds) {
    // The sphere fills the centre; the corners show the background.
    ProcessResult r =
        texel({"render", "-o", out("t.png"), "--background", "transparent", "--msaa", "4"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto t = image::load_image(out("t.png"));
    ASSERT_TRUE(t.ok());
    ASSERT_EQ(t->channels(), 4u) << "a transparent PNG has an alpha channel";
    for (auto [x, y] : {std::pair{0u, 0u}, {255u, 0u}, {0u, 255u}, {255u, 255u}}) {
        EXPECT_EQ(t->get(x, y, 3), 0.0f) << x << "," << y;
    }
    EXPECT_EQ(t->get(128, 128, 3), 1.0f);
    // Anti-aliased edges: some pixels are partly covered, and their colour is the surface's
    // (straight alpha), not darkened towards black.
    int partial = 0;
    for (std::uint32_t y = 0; y < 256; ++y) {
        for (std::uint32_t x = 0; x < 256; ++x) {
            const float a = t->get(x, y, 3);
            if (a > 0.1f && a < 0.9f) {
                ++partial;
            }
        }
    }
    EXPECT_GT(partial, 50);
    // Opaque pixels equal the same render over the default background's... over any colour.
    r = texel({"render", "-o", out("c.png"), "--background", "#ff8000", "--msaa", "4"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto c = image::load_image(out("c.png"));
    ASSERT_TRUE(c.ok());
    EXPECT_EQ(c->channels(), 3u);
    EXPECT_EQ(c->get(0, 0, 0) * 255.0f, 255.0f);
    EXPECT_EQ(c->get(0, 0, 1) * 255.0f, 128.0f);
    EXPECT_EQ(c->get(0, 0, 2) * 255.0f, 0.0f);
    EXPECT_NEAR(c->get(128, 128, 0), t->get(128, 128, 0), 1.0f / 255.0f);
    r = texel({"render", "-o", out("l.png"), "--background", "0.5,0.25,0,1", "--size", "16x16"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto l = image::load_image(out("l.png"));
    EXPECT_NEAR(l->get(0, 0, 0), image::linear_to_srgb(0.5f), 1.0f / 255.0f)
        << "linear 0.5 -> sRGB 187.5";
    EXPECT_NEAR(l->get(0, 0, 1), image::linear_to_srgb(0.25f), 1.0f / 255.0f)
        << "linear 0.25 -> sRGB 136.9";
    EXPECT_EQ(l->get(0, 0, 2), 0.0f);
    // EXR keeps alpha, associated: the background is 0 with alpha 0, the centre alpha 1.
    r = texel({"render", "-o", out("t.exr"), "--background", "transparent", "--size", "32x32"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    auto e = image::load_image(out("t.exr"));
    ASSERT_TRUE(e.ok());
    ASSERT_EQ(e->channels(), 4u);
    EXPECT_EQ(e->get(0, 0, 3), 0.0f);
    EXPECT_EQ(e->get(0, 0, 0), 0.0f);
    EXPECT_EQ(e->get(16, 16, 3), 1.0f);
    // The default is unchanged: no alpha channel, the scene's own background.
    ASSERT_EQ(texel({"render", "-o", out("d.png"), "--size", "16x16"}).exit_code, 0);
    EXPECT_EQ(image::load_image(out("d.png"))->channels(), 3u);
}

// Defect 3 through the CLI: --filter applies to every texture of a glTF scene. On the
// mirrored normal-map scene the rip-map preset once tiled the whole atlas over the quad;
// on an unlit base colour it rendered black. Each preset must now render close to
// trilinear (PSNR against it).
TEST_F(Cli, FilterPresetsOnGltfScenesStayCloseToTrilinear) {
    const fs::path normal = write_scene(m_dir, "normal_mirrored");
    std::string unlit_text = slurp(write_scene(m_dir, "base_color"));
    const std::string from = R"("name": "base colour",)";
    ASSERT_NE(unlit_text.find(from), std::string::npos);
    unlit_text.replace(unlit_text.find(from), from.size(),
                       R"("name": "base colour", "extensions": {"KHR_materials_unlit": {}},)");
    const fs::path unlit = write_scene(m_dir, "base_color").parent_path() / "unlit.gltf";
    std::ofstream(unlit) << unlit_text;
    for (const fs::path& scene : {normal, unlit}) {
        auto render = [&](const std::string& filter) {
            const std::string file = out(scene.stem().string() + "_" + filter + ".png");
            const ProcessResult r = texel({"render", scene.string(), "-o", file, "--camera", "0",
                                           "--size", "128x128", "--filter", filter});
            EXPECT_EQ(r.exit_code, 0) << filter << ": " << r.err;
            auto img = image::load_image(file);
            fs::remove(file);
            return img.ok() ? *img : image::Image();
        };
        const image::Image reference = render("linear-mipmap-linear");
        for (const char* filter : {"point", "bilinear", "nearest-mipmap-linear", "aniso-4",
                                   "ripmap", "ripmap-2:1", "bicubic-bspline", "catmull-rom"}) {
            auto d = image::compare_images(render(filter), reference, {1.0f, 1.0});
            ASSERT_TRUE(d.ok()) << d.error().message;
            // Nearest filters differ at every texel edge where magnified, bicubic by its own
            // kernel; a wrong path (black, or the atlas tiled) is below 15 dB.
            const std::string f = filter;
            const double floor_db = f == "point" || f == "nearest-mipmap-linear" ? 24.0 : 30.0;
            EXPECT_GT(d->psnr, floor_db) << scene.filename() << " " << filter;
        }
    }
}

// A combination that cannot work is refused before anything runs: a 9000-texel-wide
// texture needs an 18023-wide rip-map atlas (the 2:1-limited one fits).
// Defect 6: glTF samplers that name no filter got anisotropy 16, a ~14x cliff under MSAA on
// lavapipe. The default is per device (1 on CPU devices), and --stats says what each
// sampler got.
TEST_F(Cli, DefaultAnisotropyIsPerDeviceAndShownPerSampler) {
    const std::string gltf = write_scene(m_dir, "base_color").string();
    ProcessResult r = texel({"render", gltf, "-o", out("a.png"), "--size", "32x32", "--stats"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("default anisotropy: 1 (the default on CPU devices)"), std::string::npos)
        << r.out;
    EXPECT_NE(
        r.out.find(
            "  sampler: \"quadrants.png\": mag linear, min linear, mip linear, repeat/repeat, "
            "anisotropy 1 (default)"),
        std::string::npos)
        << r.out;
    r = texel({"render", gltf, "-o", out("b.png"), "--size", "32x32", "--stats",
               "--default-anisotropy", "8"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("default anisotropy: 8 (--default-anisotropy)"), std::string::npos)
        << r.out;
    EXPECT_NE(r.out.find("anisotropy 8 (default)"), std::string::npos) << r.out;
    // A sampler that names its filters keeps them: no anisotropy added.
    const std::string min_filters = write_scene(m_dir, "min_filters").string();
    r = texel({"render", min_filters, "-o", out("c.png"), "--size", "32x32", "--stats",
               "--default-anisotropy", "8"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out.find("(default)"), std::string::npos) << r.out;
}

// --texture swaps base-colour textures only: the mirrored scene's normal map (its only
// texture) once became the colour image.
TEST_F(Cli, TextureOptionReplacesBaseColourOnly) {
    const std::string gltf = write_scene(m_dir, "normal_mirrored").string();
    ASSERT_EQ(texel({"render", "builtin:cube", "-o", out("tex.png"), "--size", "32x32"}).exit_code,
              0);
    ASSERT_EQ(
        texel({"render", gltf, "-o", out("a.png"), "--size", "64x64", "--camera", "0"}).exit_code,
        0);
    const ProcessResult r = texel({"render", gltf, "-o", out("b.png"), "--size", "64x64",
                                   "--camera", "0", "--texture", out("tex.png")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(*image::load_image(out("a.png")), *image::load_image(out("b.png")));
}

TEST_F(Cli, RipmapThatCannotFitIsAUsageError) {
    const fs::path wide = m_dir.parent_path() / "wide_9000x8.png";
    ASSERT_TRUE(image::save_image(wide, image::Image(9000, 8, 3, image::PixelType::U8)).ok());
    expect_render_failure({"builtin:plane", "--texture", wide.string(), "--filter", "ripmap"},
                          "needs a 18023x23 rip-map atlas, above 16384", 2);
    const ProcessResult r = texel({"render", "builtin:plane", "-o", out("w.png"), "--size", "32x32",
                                   "--texture", wide.string(), "--filter", "ripmap-2:1"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace texel::test

namespace texel::test {
namespace {

// Special files and untrusted depth (issue 16's first classes): a directory, a FIFO or a
// device named as an input is refused by name, without reading (a FIFO hung the loader, a
// directory made it throw, /dev/zero kept an image reader going for ever), and JSON nested
// deeper than the parser's recursion takes is refused before parsing (it overflowed the
// stack).
TEST_F(Cli, SpecialFilesAreRefusedWithoutReadingThem) {
    fs::create_directories(out("folder"));
    ASSERT_EQ(::mkfifo(out("pipe").c_str(), 0600), 0);
    const auto gltf_with_buffer = [&](const std::string& name, const std::string& uri) {
        std::ofstream(out(name)) << R"({"asset":{"version":"2.0"},"buffers":[{"uri":")" << uri
                                 << R"(","byteLength":4}],"bufferViews":[{"buffer":0,)"
                                 << R"("byteLength":4}],"accessors":[{"bufferView":0,)"
                                 << R"("componentType":5126,"count":1,"type":"SCALAR"}],)"
                                 << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                                 << R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}]})";
        return out(name);
    };
    expect_failure({"render", gltf_with_buffer("dir.gltf", "folder"), "-o", out("x.png")},
                   "folder: a directory, not a regular file", 1);
    expect_failure({"render", gltf_with_buffer("fifo.gltf", "pipe"), "-o", out("x.png")},
                   "pipe: a FIFO, not a regular file", 1);
    // An absolute URI is resolved under the file's folder by tinygltf: not found, not read.
    expect_failure({"render", gltf_with_buffer("zero.gltf", "/dev/zero"), "-o", out("x.png")},
                   "/dev/zero", 1);
    expect_failure({"render", "builtin:plane", "--texture", "/dev/zero", "-o", out("x.png")},
                   "/dev/zero: a character device, not a regular file", 1);
    expect_failure({"render", "builtin:plane", "--texture", out("folder"), "-o", out("x.png")},
                   "folder: a directory", 1);
    expect_failure({"render", "builtin:plane", "--texture", out("pipe"), "-o", out("x.png")},
                   "pipe: a FIFO", 1);
    expect_failure({"render", out("pipe.gltf"), "-o", out("x.png")}, "file not found", 1);
    expect_failure({"diff", out("pipe"), out("pipe")}, "pipe: a FIFO", 1);
    expect_failure({"batch", out("pipe")}, "pipe: a FIFO", 1);
    expect_failure({"render", "builtin:sphere", "--environment", out("pipe"), "-o", out("x.png")},
                   "pipe: a FIFO, not a regular file", 1);
    expect_failure({"render", "builtin:sphere", "--environment", "/dev/zero", "-o", out("x.png")},
                   "/dev/zero: a character device, not a regular file", 1);
}

// OpenImageIO reads only the formats texel documents, each by its own reader: a file
// with the GIF magic and garbage after it made OpenImageIO throw std::length_error out
// of texel, and fuzz-image found a 90-byte GIF whose claimed canvas (24390x19778) its
// GIF reader allocated, 1.9 GB. Other formats are refused by name before any reader runs
// (what a reader of the accepted ones throws is still caught at the loader boundary).
TEST_F(Cli, FormatsTexelDoesNotReadAreRefusedByName) {
    std::string gif = "GIF89a";
    gif.append(200, '\x7f');
    std::ofstream(out("garbage.gif"), std::ios::binary) << gif;
    std::string canvas = std::string("GIF89IF_BMF") + '\0' + std::string(78, '\x80');
    std::ofstream(out("huge_canvas.png"), std::ios::binary) << canvas;  // named as a PNG
    std::ofstream(out("tiff.tif"), std::ios::binary) << std::string("II*\0", 4) << "garbage";
    std::ofstream(out("texture.ktx2"), std::ios::binary) << "\xabKTX 20\xbb\r\n\x1a\n";
    std::ofstream(out("unknown.xyz"), std::ios::binary) << "no image here";
    for (const char* name : {"garbage.gif", "huge_canvas.png"}) {
        expect_failure({"render", "builtin:plane", "--texture", out(name), "-o", out("x.png")},
                       std::string(name) +
                           ": a GIF image: not a format texel reads (PNG, JPEG, TGA, "
                           "BMP, Radiance HDR, OpenEXR, WebP, KTX2)",
                       1);
    }
    expect_failure({"render", "builtin:plane", "--texture", out("tiff.tif"), "-o", out("x.png")},
                   "tiff.tif: a TIFF image: not a format texel reads", 1);
    expect_failure(
        {"render", "builtin:plane", "--texture", out("texture.ktx2"), "-o", out("x.png")},
        "texture.ktx2: KTX2 header: the file is 12 bytes long, shorter than the 80-byte header", 1);
    expect_failure({"render", "builtin:plane", "--texture", out("unknown.xyz"), "-o", out("x.png")},
                   "unknown.xyz: not an image texel reads", 1);
    expect_failure({"diff", out("garbage.gif"), out("garbage.gif")},
                   "garbage.gif: a GIF image: not a format texel reads", 1);
    expect_failure(
        {"render", "builtin:sphere", "--environment", out("garbage.gif"), "-o", out("x.png")},
        "garbage.gif: a GIF image: not a format texel reads", 1);
}

// Every hostile glTF case (tests/scenes/hostile_inputs.cpp) through the program: exit code
// 1, exactly one error line, naming the file and the fault, and nothing written.
TEST_F(Cli, HostileGltfFilesFailCleanly) {
    const auto cases = test_scenes::write_hostile_gltf_cases(m_dir.parent_path() / "hostile");
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        if (c.warning_only) {
            continue;  // loads: the unit test checks its warning
        }
        const auto r = expect_failure(
            {"render", c.file.string(), "-o", out("x.png"), "--size", "16x16"}, c.message, 1);
        std::size_t lines = 0;
        for (std::size_t at = r.err.find("texel: error:"); at != std::string::npos;
             at = r.err.find("texel: error:", at + 1)) {
            ++lines;
        }
        EXPECT_EQ(lines, 1u) << r.err;
        EXPECT_NE(r.err.find(c.file.filename().string()), std::string::npos) << r.err;
        expect_no_outputs();
    }
    // Indices on the command line: said in words, not as a 310-digit range.
    for (const char* bad : {"-1", "1e308", "99999999999"}) {
        const auto r =
            expect_failure({"render", "builtin:sphere", "--scene", bad, "-o", out("x.png")},
                           "--scene: '" + std::string(bad) + "' is not an index (0, 1, 2, ...)", 2);
        EXPECT_LT(r.err.size(), 200u) << r.err;
    }
}

TEST_F(Cli, JsonNestedDeeperThanTheParserTakesIsRefused) {
    const std::string deep(100000, '[');
    std::ofstream(out("deep.gltf"))
        << R"({"asset":{"version":"2.0","extras":)" << deep << std::string(100000, ']') << "}}";
    expect_failure({"render", out("deep.gltf"), "-o", out("x.png")},
                   "deep.gltf: JSON nested 100002 levels deep; texel reads at most 256", 1);
    // Nesting a real file uses is read as before.
    std::ofstream(out("ok.gltf")) << R"({"asset":{"version":"2.0","extras":)"
                                  << std::string(50, '[') << std::string(50, ']') << "}}";
    const auto r = texel({"render", out("ok.gltf"), "-o", out("ok.png")});
    EXPECT_EQ(r.err.find("nested"), std::string::npos) << r.err;
}

// Issue 35: every image a side option reads is counted against --max-memory from its
// header before anything is allocated (an 8 KB Radiance HDR claiming 16384x8192 took
// 1.7 GiB under 512M), and a KTX2 file's layers count (each is decompressed when the file
// is read): refused with exit 1, the option, the file and the budget named, nothing written.
TEST_F(Cli, SideImagesAndKtx2LayersAreBudgetedFromTheirHeaders) {
    {
        std::ofstream hdr(out("huge.hdr"), std::ios::binary);
        hdr << "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\n";
        hdr << std::string(8000, '\x7f');
    }
    const std::string huge = out("huge.hdr");
    const std::vector<std::vector<std::string>> uses = {
        {"--texture", huge},
        {"--environment", huge},
        {"--projector", "spot:" + huge + ",0,0,1,0,0,0,40"},
        {"--projector", "omni:" + huge + ",0,0,0"}};
    for (const auto& use : uses) {
        std::vector<std::string> args = {"render", "builtin:stage", "--max-memory",
                                         "512M",   "--size",        "32x32",
                                         "-o",     out("side.png")};
        args.insert(args.end(), use.begin(), use.end());
        const ProcessResult r = texel(args);
        EXPECT_EQ(r.exit_code, 1) << use[0] << ": " << r.err;
        EXPECT_NE(r.err.find(use[0] + " " + huge + ": its 16384x8192 texels"), std::string::npos)
            << r.err;
        EXPECT_NE(r.err.find("512 MiB (--max-memory)"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out("side.png")));
    }
    // BMP and TGA (found by its extension) headers are peeked too: 16384^2 claimed by a
    // 54-byte RLE8 BMP and an 18-byte RLE TGA.
    {
        std::string bmp(54, '\0');
        bmp[0] = 'B';
        bmp[1] = 'M';
        const unsigned char dib[] = {40, 0, 0, 0, 0, 0x40, 0, 0, 0, 0x40, 0, 0, 1, 0, 8, 0, 1};
        std::copy(std::begin(dib), std::end(dib), bmp.begin() + 14);
        std::ofstream(out("huge.bmp"), std::ios::binary) << bmp;
        std::string tga(18, '\0');
        tga[2] = 10;
        tga[13] = 0x40;
        tga[15] = 0x40;
        tga[16] = 32;
        std::ofstream(out("huge.tga"), std::ios::binary) << tga;
    }
    for (const std::string& file : {out("huge.bmp"), out("huge.tga")}) {
        const ProcessResult r = texel({"render", "builtin:plane", "--texture", file, "--max-memory",
                                       "512M", "--size", "32x32", "-o", out("side.png")});
        EXPECT_EQ(r.exit_code, 1) << file << ": " << r.err;
        EXPECT_NE(r.err.find("--texture " + file + ": its 16384x16384 texels"), std::string::npos)
            << r.err;
        EXPECT_FALSE(fs::exists(out("side.png")));
    }
    // 64 layers of a 1024^2 UASTC-sized block format (Zstandard: a few KB of file) in a
    // glTF file: 64 MiB once decompressed, against a 32 MiB budget.
    test_scenes::Spec spec = test_scenes::bc(145, 134, 16);  // BC7_UNORM, colour model BC7
    spec.width = spec.height = 1024;
    spec.layers = 64;
    spec.supercompression = 2;
    const test_scenes::Bytes level(std::size_t{64} * 1024 * 1024, 0);
    const test_scenes::Bytes file = test_scenes::write_ktx2(spec, {level});
    ASSERT_LT(file.size(), 200000u);
    std::ofstream(out("layers.ktx2"), std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()),
               static_cast<std::streamsize>(file.size()));
    test_scenes::write_unlit_quad(out("layers.gltf"), "layers.ktx2");
    const ProcessResult g = texel({"render", out("layers.gltf"), "--max-memory", "32M", "--size",
                                   "32x32", "-o", out("layers.png")});
    EXPECT_EQ(g.exit_code, 1) << g.err;
    EXPECT_NE(g.err.find("(64 layers and faces)"), std::string::npos) << g.err;
    EXPECT_FALSE(fs::exists(out("layers.png")));
    // The same file as --texture.
    const ProcessResult t =
        texel({"render", "builtin:plane", "--texture", out("layers.ktx2"), "--max-memory", "32M",
               "--size", "32x32", "-o", out("layers2.png")});
    EXPECT_EQ(t.exit_code, 1) << t.err;
    EXPECT_NE(t.err.find("--texture"), std::string::npos) << t.err;
    EXPECT_NE(t.err.find("(64 layers and faces)"), std::string::npos) << t.err;
    EXPECT_FALSE(fs::exists(out("layers2.png")));
    // texel diff and height-to-normal read images too: the same budget from the header.
    const ProcessResult d =
        texel({"diff", out("layers.ktx2"), out("layers.ktx2"), "--max-memory", "32M"});
    EXPECT_EQ(d.exit_code, 1) << d.err;
    EXPECT_NE(d.err.find("texel diff " + out("layers.ktx2") + ": its 1024x1024 texels"),
              std::string::npos)
        << d.err;
    const ProcessResult n =
        texel({"height-to-normal", huge, out("normals.png"), "--max-memory", "512M"});
    EXPECT_EQ(n.exit_code, 1) << n.err;
    EXPECT_NE(n.err.find("512 MiB (--max-memory)"), std::string::npos) << n.err;
    EXPECT_FALSE(fs::exists(out("normals.png")));
}

// Issue 35 class 5: a 16384x8192 UASTC file of one block repeated is 23 KB with Zstandard
// and took seconds to transcode (16384^2: 5.7 s, and 33.8 s more to encode as BC7). The
// work is bounded per byte of the file: through a glTF file, --texture and texel diff it is
// refused before decoding, with exit 1 naming the file, the field and the bound, and
// nothing written; the same file at 4096x4096 renders.
TEST_F(Cli, CompressedTexturesStatingMoreTexelsThanTheirBytesAllowAreRefused) {
    test_scenes::Spec spec = test_scenes::bc(0, 166, 16);  // UASTC
    spec.transfer = 2;
    spec.supercompression = 2;
    // One solid block (mode 8: code 0x17 in 5 bits, then RGBA 200, 10, 20, 255).
    test_scenes::Bytes block(16, 0);
    std::uint64_t bits = 0x17;
    const std::uint32_t rgba[4] = {200, 10, 20, 255};
    for (int c = 0; c < 4; ++c) {
        bits |= std::uint64_t{rgba[c]} << (5 + 8 * c);
    }
    for (int i = 0; i < 8; ++i) {
        block[static_cast<std::size_t>(i)] = static_cast<unsigned char>(bits >> (8 * i));
    }
    auto write = [&](const std::string& name, std::uint32_t w, std::uint32_t h) {
        spec.width = w;
        spec.height = h;
        test_scenes::Bytes level(std::size_t{w / 4} * (h / 4) * 16);
        for (std::size_t b = 0; b < level.size(); b += 16) {
            std::copy(block.begin(), block.end(), level.begin() + static_cast<std::ptrdiff_t>(b));
        }
        const test_scenes::Bytes file = test_scenes::write_ktx2(spec, {level});
        std::ofstream(out(name + ".ktx2"), std::ios::binary)
            .write(reinterpret_cast<const char*>(file.data()),
                   static_cast<std::streamsize>(file.size()));
        test_scenes::write_unlit_quad(out(name + ".gltf"), name + ".ktx2");
        return file.size();
    };
    ASSERT_LT(write("bomb", 16384, 8192), 65536u);
    const std::vector<std::vector<std::string>> uses = {
        {"render", out("bomb.gltf"), "-o", out("bomb.png")},
        {"render", "builtin:plane", "--texture", out("bomb.ktx2"), "-o", out("bomb.png")},
        {"diff", out("bomb.ktx2"), out("bomb.ktx2")}};
    for (std::vector<std::string> args : uses) {
        args.insert(args.end(), {"--max-memory", "4G"});
        if (args[0] == "render") {
            args.insert(args.end(), {"--size", "32x32"});
        }
        const ProcessResult r = texel(args);
        EXPECT_EQ(r.exit_code, 1) << args[1] << ": " << r.err;
        EXPECT_NE(r.err.find("bomb.ktx2"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("KTX2 pixelWidth/pixelHeight/layerCount: 16384x8192"),
                  std::string::npos)
            << r.err;
        EXPECT_NE(r.err.find("1024 per byte of it"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out("bomb.png")));
    }
    write("fine", 4096, 4096);
    const ProcessResult f =
        texel({"render", out("fine.gltf"), "--size", "32x32", "-o", out("fine.png")});
    EXPECT_EQ(f.exit_code, 0) << f.err;
    EXPECT_TRUE(fs::exists(out("fine.png")));
}

}  // namespace
}  // namespace texel::test
