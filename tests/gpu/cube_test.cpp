// `texel cube`: the environment cube the renderer makes, written as a KTX2 cube with every
// level, six faces or a cross, read back into renders bit for bit; the prefiltered maps
// (--prefiltered) read back through --ibl-maps light a model exactly as the environment
// they came from; bad input refused with nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/file_io.hpp"
#include "gpu/cli_fixture.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"

namespace texel::test {
namespace {

// A 128 x 64 equirectangular sky: a gradient from the horizon and a sun of radiance 200.
image::Image sky_image() {
    image::Image img(128, 64, 3, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 128; ++x) {
            const float up = 1.0f - (y + 0.5f) / 32.0f;
            const bool sun = std::hypot(float(x) - 40.0f, float(y) - 20.0f) < 3.0f;
            img.set(x, y, 0, sun ? 200.0f : 0.3f + 0.4f * std::max(up, 0.0f));
            img.set(x, y, 1, sun ? 180.0f : 0.4f + 0.4f * std::max(up, 0.0f));
            img.set(x, y, 2, sun ? 150.0f : up > 0.0f ? 0.9f : 0.2f);
        }
    }
    return img;
}

class CubeCli : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        m_inputs = m_dir.parent_path() / ("inputs_" + m_dir.filename().string());
        fs::create_directories(m_inputs);
        m_sky = in("sky.exr");
        ASSERT_TRUE(image::save_image(m_sky, sky_image()).ok());
    }
    std::string in(const std::string& name) const { return (m_inputs / name).string(); }

    // A mirror ball in front of the environment: reads the cube's level 0 (behind) and
    // its coarser levels (the ball's edge).
    std::string mirror(const std::string& env, const std::string& name) {
        const std::string png = in(name + ".png");
        auto r = texel({"render", "builtin:sphere", "--material", "mirror", "--background",
                        "environment", "--environment", env, "--size", "96x96", "-o", png});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return slurp_binary(png);
    }

    fs::path m_inputs;
    std::string m_sky;
};

TEST_F(CubeCli, EveryFormReadsBackAsTheCubeItCameFrom) {
    ASSERT_EQ(texel({"cube", "builtin:sky", "-o", in("sky.ktx2")}).exit_code, 0);
    ASSERT_EQ(texel({"cube", "builtin:sky", "-o", in("faces_%s.exr")}).exit_code, 0);
    ASSERT_EQ(texel({"cube", "builtin:sky", "-o", in("cross.exr")}).exit_code, 0);
    auto r = texel({"cube", "builtin:sky", "-o", in("cross.png")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("environment cube 64^2"), std::string::npos) << r.out;

    const std::string bytes = slurp_binary(in("sky.ktx2"));
    auto ktx = image::read_ktx2(
        std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()), "sky.ktx2",
        1 << 16);
    ASSERT_TRUE(ktx.ok()) << ktx.error().message;
    EXPECT_EQ(ktx->info.faces, 6u);
    EXPECT_EQ(ktx->info.levels, 7u);  // 64^2 down to 1^2
    EXPECT_EQ(ktx->info.format_name, "R16G16B16A16_SFLOAT");
    auto cross = image::load_image(in("cross.png"));
    ASSERT_TRUE(cross.ok());
    EXPECT_EQ(cross->width(), 256u);
    EXPECT_EQ(cross->height(), 192u);

    // A cube source's mips are made from its level 0, which each form holds exactly (the
    // PNG cross is 8-bit, not compared).
    const std::string reference = mirror("builtin:sky", "reference");
    EXPECT_EQ(mirror(in("sky.ktx2"), "ktx2"), reference);
    EXPECT_EQ(mirror(in("faces_%s.exr"), "faces"), reference);
    EXPECT_EQ(mirror(in("cross.exr"), "cross"), reference);
}

// An equirectangular source's cube has every level made from the source: the KTX2 cube
// carries them, and renders with it are the source's bit for bit.
TEST_F(CubeCli, AnEquirectangularSourcesCubeReadsBackBitForBit) {
    auto r = texel({"cube", m_sky, "-o", in("sky.ktx2"), "--validate"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("environment cube 64^2, 7 levels"), std::string::npos) << r.out;
    EXPECT_EQ(mirror(in("sky.ktx2"), "ktx2"), mirror(m_sky, "reference"));
    // --size picks another face side.
    r = texel({"cube", m_sky, "-o", in("small.ktx2"), "--size", "16"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("environment cube 16^2, 5 levels"), std::string::npos) << r.out;
}

// The prefiltered specular cube, the irradiance cube and the SH coefficients light a
// metallic-roughness model as the environment does, bit for bit, with the environment or
// its KTX2 cube behind.
TEST_F(CubeCli, PrefilteredMapsLightAsTheEnvironmentDoes) {
    const fs::path scene = write_scene(m_dir, "metallic_roughness");
    auto r = texel({"cube", m_sky, "--prefiltered", "--ibl-size", "32", "--ibl-samples", "64", "-o",
                    in("maps.ktx2")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_EQ(texel({"cube", m_sky, "-o", in("sky.ktx2")}).exit_code, 0);
    const std::string json = slurp(in("maps.sh.json"));
    EXPECT_NE(json.find("\"sh\""), std::string::npos);
    EXPECT_TRUE(fs::exists(in("maps.irradiance.ktx2")));

    auto render = [&](std::vector<std::string> extra, const std::string& name) {
        std::vector<std::string> args = {
            "render",      scene.string(), "--size", "96x96",          "--background",
            "environment", "--ibl-size",   "32",     "--ibl-samples",  "64",
            "--no-cache",  "--stats",      "-o",     in(name + ".png")};
        args.insert(args.end(), extra.begin(), extra.end());
        auto done = texel(args);
        EXPECT_EQ(done.exit_code, 0) << done.err;
        return std::make_pair(slurp_binary(in(name + ".png")), done.out);
    };
    const auto reference = render({"--environment", m_sky}, "reference");
    EXPECT_NE(reference.second.find("HAVE_IBL"), std::string::npos) << reference.second;
    const auto given = render({"--environment", m_sky, "--ibl-maps", in("maps.ktx2")}, "given");
    EXPECT_NE(given.second.find("prefilter: given"), std::string::npos) << given.second;
    EXPECT_EQ(given.first, reference.first);
    const auto files =
        render({"--environment", in("sky.ktx2"), "--ibl-maps", in("maps.ktx2")}, "files");
    EXPECT_EQ(files.first, reference.first);
    // Another environment's maps light it otherwise: the comparison sees the maps.
    ASSERT_EQ(texel({"cube", "builtin:studio", "--prefiltered", "--ibl-size", "32", "--ibl-samples",
                     "64", "-o", in("studio.ktx2")})
                  .exit_code,
              0);
    const auto studio = render({"--environment", m_sky, "--ibl-maps", in("studio.ktx2")}, "studio");
    EXPECT_NE(studio.first, reference.first);

    // A batch whose jobs share the scene and differ in their maps (a view-only option):
    // each job is lit by its own, as alone.
    std::string jobs = "[";
    for (const char* maps : {"maps", "studio", "maps"}) {
        jobs += std::string(jobs.size() > 1 ? ", " : "") + R"({"scene": ")" + scene.string() +
                R"(", "size": "96x96", "background": "environment", "environment": ")" + m_sky +
                R"(", "ibl-maps": ")" + in(std::string(maps) + ".ktx2") + R"(", "output": ")" +
                in(std::string("batch_") + maps + std::to_string(jobs.size()) + ".png") + R"("})";
    }
    ASSERT_TRUE(write_file_atomic(in("jobs.json"), jobs + "]").ok());
    auto batch = texel({"batch", in("jobs.json")});
    ASSERT_EQ(batch.exit_code, 0) << batch.err;
    std::vector<std::string> pictures;
    for (const auto& e : fs::directory_iterator(m_inputs)) {
        if (e.path().filename().string().rfind("batch_", 0) == 0) {
            pictures.push_back(e.path().filename().string());
        }
    }
    std::sort(pictures.begin(), pictures.end());
    ASSERT_EQ(pictures.size(), 3u);
    for (const std::string& name : pictures) {
        const bool studio_maps = name.find("studio") != std::string::npos;
        EXPECT_EQ(slurp_binary(in(name)), studio_maps ? studio.first : given.first) << name;
    }
}

TEST_F(CubeCli, BadInputIsRefusedNamingItAndNothingIsWritten) {
    const std::string corrupt = in("corrupt.hdr");
    ASSERT_TRUE(write_file_atomic(corrupt, std::string_view("#?RADIANCE\nnot an image")).ok());
    const std::string o = out("c.ktx2");
    expect_failure({"cube", in("missing.hdr"), "-o", o}, "missing.hdr", 1);
    expect_failure({"cube", corrupt, "-o", o}, "corrupt.hdr", 1);
    expect_failure({"cube", m_sky, "-o", out("c.jpg")}, "texel cube writes", 2);
    expect_failure({"cube", m_sky, "-o", out("c.png"), "--prefiltered"},
                   "--prefiltered writes a .ktx2", 2);
    expect_failure({"cube", m_sky, "-o", m_sky}, "refusing to write over it", 2);
    expect_failure({"cube", m_sky, "-o", out("nowhere/c.ktx2")}, "does not exist", 2);
    expect_failure({"cube", m_sky, "-o", o, "--size", "0"}, "--size", 2);
    expect_no_outputs();

    // --ibl-maps: missing files, a broken JSON, a cube of the wrong size.
    ASSERT_EQ(texel({"cube", m_sky, "--prefiltered", "--ibl-size", "16", "--ibl-samples", "16",
                     "-o", in("maps.ktx2")})
                  .exit_code,
              0);
    const std::string png = out("r.png");
    expect_failure({"render", "builtin:sphere", "--ibl-maps", in("none.ktx2"), "-o", png},
                   "none.sh.json", 1);
    expect_failure(
        {"render", "builtin:sphere", "--ibl-maps", in("maps.ktx2"), "--ibl", "off", "-o", png},
        "--ibl-maps needs --ibl on", 2);
    expect_failure({"render", "builtin:sphere", "--ibl-maps", in("maps.ktx2"), "-o",
                    in("maps.irradiance.ktx2")},
                   "", 2);
    fs::copy_file(in("maps.ktx2"), in("broken.ktx2"), fs::copy_options::overwrite_existing);
    fs::copy_file(in("maps.irradiance.ktx2"), in("broken.irradiance.ktx2"),
                  fs::copy_options::overwrite_existing);
    ASSERT_TRUE(write_file_atomic(in("broken.sh.json"), std::string_view("{\"sh\": [")).ok());
    expect_failure({"render", "builtin:sphere", "--ibl-maps", in("broken.ktx2"), "-o", png},
                   "broken.sh.json: not JSON", 1);
    std::string json = slurp(in("maps.sh.json"));
    json.replace(json.find("\"prefiltered_size\": 16"), 22, "\"prefiltered_size\": 32");
    ASSERT_TRUE(write_file_atomic(in("broken.sh.json"), json).ok());
    expect_failure({"render", "builtin:sphere", "--ibl-maps", in("broken.ktx2"), "-o", png},
                   "not the cube its .sh.json describes", 1);
    expect_no_outputs();
}

}  // namespace
}  // namespace texel::test
