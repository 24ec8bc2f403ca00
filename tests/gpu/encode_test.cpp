// `texel encode`: every texel of the uncompressed formats read back exactly by texel's
// reader (levels too, Zstandard too), BC7 and BC6H within their encoders' bounds, the
// texture drawn as its source is, and bad input refused with nothing written.

#include <gtest/gtest.h>
#include <glm/gtc/packing.hpp>

#include <cmath>

#include "core/file_io.hpp"
#include "gpu/cli_fixture.hpp"
#include "image/bc6h.hpp"
#include "image/bc7.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"
#include "image/pyramid.hpp"
#include "scenes/ktx2_writer.hpp"

namespace texel::test {
namespace {

// A 37 x 21 image (partial blocks, odd levels) of smooth ramps and a hard edge.
image::Image source_image(image::PixelType type, float scale) {
    image::Image img(37, 21, 4, type);
    for (std::uint32_t y = 0; y < 21; ++y) {
        for (std::uint32_t x = 0; x < 37; ++x) {
            img.set(x, y, 0, scale * x / 36.0f);
            img.set(x, y, 1, scale * y / 20.0f);
            img.set(x, y, 2, (x + y) % 9 < 4 ? scale : 0.1f * scale);
            img.set(x, y, 3, type == image::PixelType::U8 ? (x * 7 % 32) / 31.0f : 1.0f);
        }
    }
    return img;
}

class EncodeCli : public Cli {
protected:
    void SetUp() override {
        Cli::SetUp();
        m_inputs = m_dir.parent_path() / ("inputs_" + m_dir.filename().string());
        fs::create_directories(m_inputs);
        m_png = (m_inputs / "ramp.png").string();
        m_exr = (m_inputs / "ramp.exr").string();
        ASSERT_TRUE(image::save_image(m_png, source_image(image::PixelType::U8, 1.0f)).ok());
        ASSERT_TRUE(image::save_image(m_exr, source_image(image::PixelType::F16, 300.0f)).ok());
    }

    image::Ktx2Texture read(const std::string& path) {
        const std::string bytes = slurp_binary(path);
        auto t = image::read_ktx2(
            std::span(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()), path,
            1 << 16);
        EXPECT_TRUE(t.ok()) << t.error().message;
        return t.ok() ? *t : image::Ktx2Texture{};
    }

    image::Image level(const image::Ktx2Texture& t, std::uint32_t l) {
        auto img = image::ktx2_image(t, l, 0, 0, "test");
        EXPECT_TRUE(img.ok());
        return img.ok() ? *img : image::Image{};
    }

    fs::path m_inputs;
    std::string m_png, m_exr;
};

TEST_F(EncodeCli, UncompressedFormatsReadBackExactly) {
    const image::Image png = source_image(image::PixelType::U8, 1.0f);
    auto r = texel({"encode", m_png, "-o", out("a.ktx2")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    image::Ktx2Texture t = read(out("a.ktx2"));
    EXPECT_EQ(t.info.format_name, "R8G8B8A8_SRGB");
    EXPECT_EQ(t.info.levels, 1u);
    EXPECT_EQ(level(t, 0), png);

    // The chain, sRGB-aware, Zstandard: each level the CPU pyramid's.
    r = texel({"encode", m_png, "-o", out("m.ktx2"), "--mips", "--zstd", "9"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    t = read(out("m.ktx2"));
    EXPECT_EQ(t.info.supercompression, 2u);
    const std::vector<image::Image> chain = image::build_pyramid(png, true);
    ASSERT_EQ(t.info.levels, chain.size());
    for (std::uint32_t l = 0; l < chain.size(); ++l) {
        EXPECT_EQ(level(t, l), chain[l]) << l;
    }

    r = texel({"encode", m_png, "-o", out("l.ktx2"), "--linear"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read(out("l.ktx2")).info.format_name, "R8G8B8A8_UNORM");

    // Half floats from an EXR: the same halves.
    r = texel({"encode", m_exr, "-o", out("h.ktx2")});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    t = read(out("h.ktx2"));
    EXPECT_EQ(t.info.format_name, "R16G16B16A16_SFLOAT");
    EXPECT_EQ(level(t, 0), source_image(image::PixelType::F16, 300.0f));
}

// The blocks in the file are the engine encoders' own for the source (their bounds are
// the unit tests': Bc7.SmoothNoisyAndEdgedImagesStayWithinTheirBounds,
// Bc6hEncode.SmoothNoisyAndEdgedHdrStayWithinTheirBounds), and decode near it: BC7 within
// 10/255 RMS here (measured 7.6: the noisy alpha costs most), BC6H within 6 % of the
// largest value RMS (measured 5.0 %: ramps from zero in channels that vary apart are the
// format's worst case, as a block's end points lie on one line through the halves' bits).
TEST_F(EncodeCli, BlockFormatsAreTheEncodersBlocks) {
    auto r = texel({"encode", m_png, "-o", out("b.ktx2"), "--format", "bc7", "--mips"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Written, with a warning that browsers refuse it (tests/browser/ktx2_three.py saw
    // WebGL's "not multiples of 4").
    EXPECT_NE(r.err.find("37x21 is not a multiple of 4"), std::string::npos) << r.err;
    image::Ktx2Texture t = read(out("b.ktx2"));
    EXPECT_EQ(t.info.format_name, "BC7_SRGB_BLOCK");
    EXPECT_EQ(t.info.levels, 6u);
    const image::Image png = source_image(image::PixelType::U8, 1.0f);
    EXPECT_EQ(t.levels[0], image::encode_bc7(reinterpret_cast<const std::uint8_t*>(png.data()),
                                             png.width(), png.height()));
    const image::Image bc7 = level(t, 0);
    double sum = 0.0;
    for (std::uint32_t y = 0; y < 21; ++y) {
        for (std::uint32_t x = 0; x < 37; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                const double d = 255.0 * (bc7.get(x, y, c) - png.get(x, y, c));
                sum += d * d;
            }
        }
    }
    const double bc7_rms = std::sqrt(sum / (37.0 * 21.0 * 4.0));
    EXPECT_LT(bc7_rms, 10.0);

    r = texel({"encode", m_exr, "-o", out("h.ktx2"), "--format", "bc6h"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    t = read(out("h.ktx2"));
    EXPECT_EQ(t.info.format_name, "BC6H_UFLOAT_BLOCK");
    const image::Image exr = source_image(image::PixelType::F16, 300.0f);
    EXPECT_EQ(t.levels[0], image::encode_bc6h(exr));
    const image::Image bc6h = level(t, 0);
    sum = 0.0;
    for (std::uint32_t y = 0; y < 21; ++y) {
        for (std::uint32_t x = 0; x < 37; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = (bc6h.get(x, y, c) - exr.get(x, y, c)) / 300.0;
                sum += d * d;
            }
        }
    }
    std::printf("BC7 RMS %.2f/255; BC6H RMS %.4f of the largest value\n", bc7_rms,
                std::sqrt(sum / (37.0 * 21.0 * 3.0)));
    EXPECT_LT(std::sqrt(sum / (37.0 * 21.0 * 3.0)), 0.06);
}

// The written texture on a glTF quad renders as the PNG it came from does, bit for bit.
TEST_F(EncodeCli, TheTextureRendersAsItsSourceDoes) {
    ASSERT_EQ(texel({"encode", m_png, "-o", (m_inputs / "tex.ktx2").string()}).exit_code, 0);
    test_scenes::write_unlit_quad(m_inputs / "ktx2.gltf", "tex.ktx2");
    test_scenes::write_unlit_quad(m_inputs / "png.gltf", "ramp.png");
    for (const char* name : {"ktx2", "png"}) {
        auto r = texel({"render", (m_inputs / (std::string(name) + ".gltf")).string(), "-o",
                        out(std::string(name) + ".png"), "--size", "64x64", "--msaa", "1"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    EXPECT_EQ(slurp_binary(out("ktx2.png")), slurp_binary(out("png.png")));
}

TEST_F(EncodeCli, BadInputIsRefusedNamingItAndNothingIsWritten) {
    const std::string o = out("t.ktx2");
    const std::string corrupt = (m_inputs / "corrupt.png").string();
    ASSERT_TRUE(write_file_atomic(corrupt, std::string_view("\x89PNG\r\n\x1a\nnot a png")).ok());
    expect_failure({"encode", (m_inputs / "missing.png").string(), "-o", o}, "missing.png", 1);
    expect_failure({"encode", corrupt, "-o", o}, "corrupt.png", 1);
    expect_failure({"encode", m_png, "-o", out("t.png")}, "writes .ktx2 files", 2);
    expect_failure({"encode", m_png, "-o", out("nowhere/t.ktx2")}, "does not exist", 2);
    expect_failure({"encode", m_exr, "-o", o, "--format", "bc6h", "--srgb"}, "no sRGB form", 2);
    expect_failure({"encode", m_png, "-o", o, "--format", "astc"}, "--format", 2);
    expect_failure({"encode", m_png, "-o", o, "--zstd", "23"}, "--zstd", 2);
    expect_failure({"encode", m_png, "-o", o, "--srgb", "--linear"}, "--linear", 2);
    expect_failure({"encode", m_png, "-o", o, "--max-memory", "1K"}, "memory budget", 1);
    expect_no_outputs();
    // An existing file at -o stays as it was when the input is bad.
    ASSERT_TRUE(write_file_atomic(o, std::string_view("mine")).ok());
    expect_failure({"encode", corrupt, "-o", o}, "corrupt.png", 1);
    EXPECT_EQ(slurp(o), "mine");
    // The input given as the output.
    const std::string ktx2 = (m_inputs / "in.ktx2").string();
    ASSERT_EQ(texel({"encode", m_png, "-o", ktx2}).exit_code, 0);
    expect_failure({"encode", ktx2, "-o", ktx2}, "refusing to write over it", 2);
}

}  // namespace
}  // namespace texel::test
