// Loading textures from files: formats, bit depths, channel layouts, colour spaces, and
// every kind of bad input.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "image/image_io.hpp"
#include "image/pyramid.hpp"
#include "image/texture_load.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;

fs::path dir() {
    fs::path d = fs::path(TEXEL_TEST_OUTPUT_DIR) / "texture_load";
    fs::create_directories(d);
    return d;
}

// Writes a w x h image with `channels` channels of `type` through OpenImageIO directly,
// value (x + y) / (w + h) in every channel.
fs::path write_file(const std::string& name, int w, int h, int channels, OIIO::TypeDesc type) {
    const fs::path p = dir() / name;
    std::vector<float> px(static_cast<std::size_t>(w) * h * channels);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            for (int c = 0; c < channels; ++c) {
                px[(static_cast<std::size_t>(y) * w + x) * channels + c] =
                    static_cast<float>(x + y) / static_cast<float>(w + h) * (c == 3 ? 0.5f : 1.0f);
            }
        }
    }
    auto out = OIIO::ImageOutput::create(p.string());
    EXPECT_TRUE(out) << p;
    OIIO::ImageSpec spec(w, h, channels, type);
    EXPECT_TRUE(out->open(p.string(), spec)) << out->geterror();
    EXPECT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data())) << out->geterror();
    out->close();
    return p;
}

constexpr std::uint32_t kMax = 16384;

TEST(TextureLoad, EveryFileFormat) {
    struct Case {
        const char* name;
        OIIO::TypeDesc type;
        int channels;
        TextureUsage usage;
        TexelFormat expect;
    };
    const Case cases[] = {
        {"rgba8.png", OIIO::TypeDesc::UINT8, 4, TextureUsage::Color, TexelFormat::Rgba8Srgb},
        {"rgb16.png", OIIO::TypeDesc::UINT16, 3, TextureUsage::Data, TexelFormat::Rgba16Unorm},
        {"rgb16c.png", OIIO::TypeDesc::UINT16, 3, TextureUsage::Color, TexelFormat::Rgba16Float},
        {"grey.jpg", OIIO::TypeDesc::UINT8, 1, TextureUsage::Color, TexelFormat::Rgba8Srgb},
        {"rgb.jpg", OIIO::TypeDesc::UINT8, 3, TextureUsage::Data, TexelFormat::Rgba8Unorm},
        {"rgba.tga", OIIO::TypeDesc::UINT8, 4, TextureUsage::Color, TexelFormat::Rgba8Srgb},
        {"rgb.bmp", OIIO::TypeDesc::UINT8, 3, TextureUsage::Color, TexelFormat::Rgba8Srgb},
        {"sky.hdr", OIIO::TypeDesc::FLOAT, 3, TextureUsage::Hdr, TexelFormat::Rgba16Float},
        {"half.exr", OIIO::TypeDesc::HALF, 4, TextureUsage::Hdr, TexelFormat::Rgba16Float},
        {"float.exr", OIIO::TypeDesc::FLOAT, 2, TextureUsage::Data, TexelFormat::Rgba32Float},
    };
    for (const Case& c : cases) {
        // Non-power-of-two and non-square.
        const fs::path p = write_file(c.name, 13, 7, c.channels, c.type);
        auto t = load_texture(p, c.usage, kMax);
        ASSERT_TRUE(t.ok()) << c.name << ": " << t.error().message;
        EXPECT_EQ(t->format, c.expect) << c.name << ": " << texel_format_name(t->format);
        EXPECT_EQ(t->pixels.channels(), 4u);
        EXPECT_EQ(t->pixels.width(), 13u);
        EXPECT_EQ(t->pixels.height(), 7u);
        EXPECT_EQ(t->pixels.type(), texel_pixel_type(t->format));
        EXPECT_EQ(t->source_channels, static_cast<std::uint32_t>(c.channels));
    }
}

TEST(TextureLoad, ChannelExpansionFollowsUse) {
    Image grey(2, 1, 1, PixelType::U8);
    grey.set(1, 0, 0, 0.6f);
    auto colour = prepare_texture(grey, TextureUsage::Color, kMax, "grey");
    ASSERT_TRUE(colour.ok());
    EXPECT_EQ(colour->pixels.get(1, 0, 1), colour->pixels.get(1, 0, 0));  // grey -> (g, g, g, 1)
    EXPECT_EQ(colour->pixels.get(1, 0, 3), 1.0f);
    auto data = prepare_texture(grey, TextureUsage::Data, kMax, "mask");
    ASSERT_TRUE(data.ok());
    EXPECT_EQ(data->pixels.get(1, 0, 1), 0.0f);  // data -> (v, 0, 0, 1)
    Image ga(1, 1, 2, PixelType::U8);
    ga.set(0, 0, 0, 0.2f);
    ga.set(0, 0, 1, 0.8f);
    EXPECT_NEAR(prepare_texture(ga, TextureUsage::Color, kMax, "ga")->pixels.get(0, 0, 3), 0.8f,
                1.0f / 255.0f);
    EXPECT_NEAR(prepare_texture(ga, TextureUsage::Data, kMax, "rg")->pixels.get(0, 0, 1), 0.8f,
                1.0f / 255.0f);
}

TEST(TextureLoad, SixteenBitColourIsDecodedToLinear) {
    Image c(1, 1, 3, PixelType::U16);
    c.set(0, 0, 0, 0.5f);
    auto t = prepare_texture(c, TextureUsage::Color, kMax, "c16");
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->format, TexelFormat::Rgba16Float);
    EXPECT_NEAR(t->pixels.get(0, 0, 0), srgb_to_linear(0.5f), 1e-3f);
}

TEST(TextureLoad, ValuesBeyondHalfRangeUseFloat32) {
    Image hdr(2, 1, 3, PixelType::F32);
    hdr.set(0, 0, 0, 1.0e6f);
    auto t = prepare_texture(hdr, TextureUsage::Hdr, kMax, "sun");
    ASSERT_TRUE(t.ok());
    EXPECT_EQ(t->format, TexelFormat::Rgba32Float);
    EXPECT_EQ(t->pixels.get(0, 0, 0), 1.0e6f);
    hdr.set(0, 0, 0, 60000.0f);
    EXPECT_EQ(prepare_texture(hdr, TextureUsage::Hdr, kMax, "sky")->format,
              TexelFormat::Rgba16Float);
}

TEST(TextureLoad, BadInputNamesTheFileAndTheReason) {
    auto missing = load_texture(dir() / "nope.png", TextureUsage::Color, kMax);
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("nope.png: file not found"), std::string::npos);

    const fs::path good = write_file("truncate_me.png", 64, 64, 4, OIIO::TypeDesc::UINT8);
    const fs::path truncated = dir() / "truncated.png";
    fs::copy_file(good, truncated, fs::copy_options::overwrite_existing);
    fs::resize_file(truncated, fs::file_size(good) / 2);
    auto cut = load_texture(truncated, TextureUsage::Color, kMax);
    ASSERT_FALSE(cut.ok());
    EXPECT_NE(cut.error().message.find("truncated.png"), std::string::npos) << cut.error().message;

    const fs::path garbage = dir() / "garbage.png";
    std::ofstream(garbage) << "not an image at all";
    auto bad = load_texture(garbage, TextureUsage::Color, kMax);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("garbage.png"), std::string::npos);

    const fs::path big = write_file("big.png", 40, 20, 3, OIIO::TypeDesc::UINT8);
    auto too_big = load_texture(big, TextureUsage::Color, 32);
    ASSERT_FALSE(too_big.ok());
    EXPECT_NE(too_big.error().message.find("40x20"), std::string::npos) << too_big.error().message;

    const fs::path five = write_file("five.exr", 4, 4, 5, OIIO::TypeDesc::HALF);
    auto channels = load_texture(five, TextureUsage::Data, kMax);
    ASSERT_FALSE(channels.ok());
    EXPECT_EQ(channels.error().code, ErrorCode::Unsupported);
    EXPECT_NE(channels.error().message.find("5 channels"), std::string::npos);

    auto empty = prepare_texture(Image(), TextureUsage::Color, kMax, "empty.png");
    ASSERT_FALSE(empty.ok());
    EXPECT_NE(empty.error().message.find("no pixels"), std::string::npos);

    Image nan(1, 1, 3, PixelType::F32);
    nan.set(0, 0, 1, std::nanf(""));
    auto not_finite = prepare_texture(nan, TextureUsage::Hdr, kMax, "nan.exr");
    ASSERT_FALSE(not_finite.ok());
    EXPECT_NE(not_finite.error().message.find("not finite"), std::string::npos);
}

TEST(TextureLoad, OnePixelAndExtremeAspect) {
    EXPECT_TRUE(load_texture(write_file("one.png", 1, 1, 3, OIIO::TypeDesc::UINT8),
                             TextureUsage::Color, kMax)
                    .ok());
    auto tall = load_texture(write_file("tall.png", 1, 4096, 1, OIIO::TypeDesc::UINT8),
                             TextureUsage::Data, kMax);
    ASSERT_TRUE(tall.ok());
    EXPECT_EQ(tall->pixels.height(), 4096u);
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// A PNG that stores (200, 40, 40) with alpha 64 straight, written byte for byte.
fs::path write_straight_png(const std::string& name) {
    Image px(4, 4, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < 4; ++y) {
        for (std::uint32_t x = 0; x < 4; ++x) {
            const float v[4] = {200.0f, 40.0f, 40.0f, 64.0f};
            for (std::uint32_t c = 0; c < 4; ++c) {
                px.set(x, y, c, v[c] / 255.0f);
            }
        }
    }
    const fs::path p = dir() / name;
    EXPECT_TRUE(save_image(p, px).ok());
    return p;
}

TEST(TextureLoad, StraightAlphaIsReadAsStored) {
    // Before: OpenImageIO premultiplied on read, giving (50, 10, 10, 64).
    const fs::path png = write_straight_png("straight.png");
    auto raw = load_image(png);
    ASSERT_TRUE(raw.ok()) << raw.error().message;
    EXPECT_NEAR(raw->get(1, 1, 0) * 255.0f, 200.0f, 0.01f);
    EXPECT_NEAR(raw->get(1, 1, 3) * 255.0f, 64.0f, 0.01f);
    auto tex = load_texture(png, TextureUsage::Color, 1024);
    ASSERT_TRUE(tex.ok()) << tex.error().message;
    EXPECT_NEAR(tex->pixels.get(2, 2, 0) * 255.0f, 200.0f, 0.01f);
    EXPECT_NEAR(tex->pixels.get(2, 2, 1) * 255.0f, 40.0f, 0.01f);
    EXPECT_NEAR(tex->pixels.get(2, 2, 3) * 255.0f, 64.0f, 0.01f);
}

TEST(TextureLoad, AssociatedExrIsUnpremultipliedForColour) {
    // EXR stores premultiplied colour by convention: 0.25 * (0.8, 0.4, 0.2) with alpha 0.25.
    const fs::path p = dir() / "associated.exr";
    Image px(2, 2, 4, PixelType::F16);
    for (std::uint32_t y = 0; y < 2; ++y) {
        for (std::uint32_t x = 0; x < 2; ++x) {
            px.set(x, y, 0, 0.2f);
            px.set(x, y, 1, 0.1f);
            px.set(x, y, 2, 0.05f);
            px.set(x, y, 3, 0.25f);
        }
    }
    ASSERT_TRUE(save_image(p, px).ok());
    bool associated = false;
    auto raw = load_image(p, 65536, &associated);
    ASSERT_TRUE(raw.ok());
    EXPECT_TRUE(associated);
    EXPECT_NEAR(raw->get(0, 0, 0), 0.2f, 1e-3f) << "load_image keeps what the file stores";
    auto colour = load_texture(p, TextureUsage::Color, 1024);
    ASSERT_TRUE(colour.ok());
    EXPECT_NEAR(colour->pixels.get(0, 0, 0), 0.8f, 2e-3f);
    EXPECT_NEAR(colour->pixels.get(0, 0, 2), 0.2f, 2e-3f);
    EXPECT_NEAR(colour->pixels.get(0, 0, 3), 0.25f, 1e-3f);
    auto data = load_texture(p, TextureUsage::Data, 1024);
    ASSERT_TRUE(data.ok());
    EXPECT_NEAR(data->pixels.get(0, 0, 0), 0.2f, 1e-3f) << "data is never changed";
    bool png_associated = true;
    ASSERT_TRUE(load_image(write_straight_png("straight2.png"), 65536, &png_associated).ok());
    EXPECT_FALSE(png_associated);
}

}  // namespace
}  // namespace texel::image
