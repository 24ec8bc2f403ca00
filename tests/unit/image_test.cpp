#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <span>
#include <vector>

#include "core/file_io.hpp"
#include "image/codecs.hpp"
#include "image/image.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/mip.hpp"
#include "image/oiio_api.hpp"
#include "image/plot.hpp"
#include "image/pyramid.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;

fs::path output_dir() {
    fs::path d = fs::path(TEXEL_TEST_OUTPUT_DIR) / "image";
    fs::create_directories(d);
    return d;
}

Image gradient(std::uint32_t w, std::uint32_t h, std::uint32_t channels, PixelType type) {
    Image img(w, h, channels, type);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < channels; ++c) {
                img.set(x, y, c, static_cast<float>((x * 7 + y * 13 + c * 50) % 256) / 255.0f);
            }
        }
    }
    return img;
}

TEST(Image, U8RoundsAndClamps) {
    Image img(1, 1, 1, PixelType::U8);
    img.set(0, 0, 0, 0.5f);
    EXPECT_EQ(std::to_integer<int>(img.data()[0]), 128);
    img.set(0, 0, 0, 2.0f);
    EXPECT_EQ(img.get(0, 0, 0), 1.0f);
    img.set(0, 0, 0, -1.0f);
    EXPECT_EQ(img.get(0, 0, 0), 0.0f);
    img.set(0, 0, 0, std::nanf(""));
    EXPECT_EQ(img.get(0, 0, 0), 0.0f);
}

TEST(Image, ConvertAddsOpaqueAlpha) {
    Image rgb = gradient(3, 2, 3, PixelType::U8);
    Image rgba = rgb.converted(PixelType::F32, 4);
    EXPECT_EQ(rgba.get(2, 1, 3), 1.0f);
    EXPECT_NEAR(rgba.get(2, 1, 1), rgb.get(2, 1, 1), 1e-7f);
}

TEST(ImageIo, PngRoundTripIsExact) {
    const Image img = gradient(17, 9, 3, PixelType::U8);
    const fs::path p = output_dir() / "roundtrip.png";
    ASSERT_TRUE(save_image(p, img).ok());
    auto back = load_image(p);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(*back, img);
}

TEST(ImageIo, ExrKeepsValuesBeyondOne) {
    Image img(2, 1, 4, PixelType::F16);
    img.set(0, 0, 0, 1000.0f);
    img.set(1, 0, 2, 0.25f);
    const fs::path p = output_dir() / "hdr.exr";
    ASSERT_TRUE(save_image(p, img).ok());
    auto back = load_image(p);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(back->get(0, 0, 0), 1000.0f);
    EXPECT_EQ(back->get(1, 0, 2), 0.25f);
}

TEST(ImageIo, FailedWriteLeavesNothingBehind) {
    const fs::path dir = output_dir() / "atomic";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Wrong pixel type for the format: rejected before anything is created.
    const Status s = save_image(dir / "x.png", Image(4, 4, 4, PixelType::F16));
    EXPECT_FALSE(s.ok());
    EXPECT_TRUE(fs::is_empty(dir));
    // Missing folder.
    const Status missing =
        save_image(dir / "no" / "such" / "x.png", gradient(2, 2, 3, PixelType::U8));
    ASSERT_FALSE(missing.ok());
    EXPECT_NE(missing.error().message.find("does not exist"), std::string::npos);
}

TEST(ImageIo, WriteReplacesExistingFileWhole) {
    const fs::path p = output_dir() / "replace.png";
    ASSERT_TRUE(save_image(p, gradient(8, 8, 3, PixelType::U8)).ok());
    const Image second = gradient(4, 4, 3, PixelType::U8);
    ASSERT_TRUE(save_image(p, second).ok());
    EXPECT_EQ(*load_image(p), second);
    for (const auto& entry : fs::directory_iterator(output_dir())) {
        EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
    }
}

TEST(ImageIo, UnknownExtensionIsRejectedWithThePath) {
    auto k = output_kind("picture.jpg");
    ASSERT_FALSE(k.ok());
    EXPECT_NE(k.error().message.find("picture.jpg"), std::string::npos);
    EXPECT_TRUE(output_kind("A.PNG").ok());
    EXPECT_TRUE(output_kind("b.Exr").ok());
}

TEST(ImageIo, MissingAndCorruptFilesNameTheFile) {
    auto missing = load_image(output_dir() / "absent.png");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error().code, ErrorCode::NotFound);
    EXPECT_NE(missing.error().message.find("absent.png"), std::string::npos);

    const fs::path corrupt = output_dir() / "corrupt.png";
    {
        std::ofstream out(corrupt, std::ios::binary);
        out << "\x89PNG\r\n\x1a\n this is not really a png";
    }
    auto bad = load_image(corrupt);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("corrupt.png"), std::string::npos);
}

TEST(ImageDiff, IdenticalImagesPassWithInfinitePsnr) {
    const Image a = gradient(16, 16, 3, PixelType::U8);
    auto r = compare_images(a, a, {0.0f, 0.0});
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r->passed);
    EXPECT_EQ(r->max_abs, 0.0);
    EXPECT_EQ(r->failing_pixels, 0u);
    EXPECT_TRUE(std::isinf(r->psnr));
}

TEST(ImageDiff, MetricsOfAKnownDifference) {
    // 10x10 single-channel: one pixel off by 0.5, all others equal.
    Image a(10, 10, 1, PixelType::F32);
    Image b = a;
    b.set(3, 4, 0, 0.5f);
    auto r = compare_images(a, b, {0.1f, 0.0});
    ASSERT_TRUE(r.ok());
    EXPECT_DOUBLE_EQ(r->max_abs, 0.5);
    EXPECT_EQ(r->max_x, 3);
    EXPECT_EQ(r->max_y, 4);
    EXPECT_NEAR(r->mean_abs, 0.5 / 100.0, 1e-9);
    EXPECT_NEAR(r->rmse, std::sqrt(0.25 / 100.0), 1e-9);
    EXPECT_NEAR(r->psnr, 20.0 * std::log10(1.0 / 0.05), 1e-6);
    EXPECT_EQ(r->failing_pixels, 1u);
    EXPECT_DOUBLE_EQ(r->fail_fraction, 0.01);
    EXPECT_FALSE(r->passed);
    // Allowing 1% of pixels to fail passes; a threshold above the error passes too.
    EXPECT_TRUE(compare_images(a, b, {0.1f, 0.01})->passed);
    EXPECT_TRUE(compare_images(a, b, {0.5f, 0.0})->passed);
}

TEST(ImageDiff, AllChannelsOfAPixelCountOnce) {
    Image a(4, 1, 3, PixelType::U8);
    Image b = a;
    for (std::uint32_t c = 0; c < 3; ++c) {
        b.set(1, 0, c, 1.0f);
    }
    auto r = compare_images(a, b, {0.01f, 0.0});
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->failing_pixels, 1u);
}

TEST(ImageDiff, NonFinitePixelsAlwaysFail) {
    // One NaN pixel against a clean image: before, NaN compared false everywhere and the
    // pair passed as identical at max-abs 0.
    Image a(8, 8, 4, PixelType::F16);
    Image b = a;
    b.set(2, 3, 1, std::numeric_limits<float>::quiet_NaN());
    for (const DiffTolerance tol : {DiffTolerance{0.0f, 0.0}, DiffTolerance{1.0f, 0.5}}) {
        auto r = compare_images(a, b, tol);
        ASSERT_TRUE(r.ok());
        EXPECT_FALSE(r->passed);
        EXPECT_EQ(r->nonfinite_pixels, 1u);
        EXPECT_EQ(r->failing_pixels, 1u);
        EXPECT_TRUE(std::isfinite(r->rmse));
    }
    // Infinity in the first image, and NaN in both at the same place, fail too.
    Image c = a;
    c.set(0, 0, 0, std::numeric_limits<float>::infinity());
    EXPECT_FALSE(compare_images(c, a, {1.0f, 1.0})->passed);
    EXPECT_FALSE(compare_images(b, b, {1.0f, 1.0})->passed);
    EXPECT_EQ(compare_images(b, b, {1.0f, 1.0})->nonfinite_pixels, 1u);
}

TEST(ImageDiff, ShapeMismatchIsAnError) {
    auto r = compare_images(Image(4, 4, 3, PixelType::U8), Image(4, 5, 3, PixelType::U8), {});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("4x4x3 vs 4x5x3"), std::string::npos);
}

TEST(Mip, LevelCountsAndExtents) {
    EXPECT_EQ(mip_level_count(1, 1), 1u);
    EXPECT_EQ(mip_level_count(256, 256), 9u);
    EXPECT_EQ(mip_level_count(1000, 600), 10u);
    EXPECT_EQ(mip_level_count(5, 10), 4u);
    EXPECT_EQ(mip_level_count(1, 4096), 13u);
    EXPECT_EQ(mip_extent(1000, 9), 1u);
    EXPECT_EQ(mip_extent(600, 9), 1u);
    EXPECT_EQ(mip_extent(5, 2), 1u);
    EXPECT_EQ(mip_extent(5, 3), 1u);
    EXPECT_EQ(mip_extent(10, 3), 1u);
    EXPECT_EQ(mip_extent(1000, 3), 125u);
}

TEST(Pyramid, SrgbCheckerAveragesInLinearSpace) {
    Image checker(2, 2, 4, PixelType::U8);
    for (std::uint32_t y = 0; y < 2; ++y) {
        for (std::uint32_t x = 0; x < 2; ++x) {
            const float v = ((x + y) & 1u) ? 1.0f : 0.0f;
            for (std::uint32_t c = 0; c < 3; ++c) {
                checker.set(x, y, c, v);
            }
            checker.set(x, y, 3, 1.0f);
        }
    }
    const Image level1 = downsample_box(checker, true);
    ASSERT_EQ(level1.width(), 1u);
    // Linear 0.5 encodes to sRGB 0.7354 = 187.5/255; naive averaging of codes gives 128.
    const int code = std::to_integer<int>(level1.data()[0]);
    EXPECT_GE(code, 187);
    EXPECT_LE(code, 188);
    EXPECT_EQ(std::to_integer<int>(downsample_box(checker, false).data()[0]), 128);
}

TEST(Pyramid, OddAndNonSquareChainsReachOneByOne) {
    for (auto [w, h] : {std::pair{5u, 10u}, std::pair{7u, 3u}, std::pair{1u, 16u}}) {
        const auto levels = build_pyramid(gradient(w, h, 4, PixelType::U8), true);
        ASSERT_EQ(levels.size(), mip_level_count(w, h));
        for (std::uint32_t i = 0; i < levels.size(); ++i) {
            EXPECT_EQ(levels[i].width(), mip_extent(w, i));
            EXPECT_EQ(levels[i].height(), mip_extent(h, i));
        }
        EXPECT_EQ(levels.back().width(), 1u);
        EXPECT_EQ(levels.back().height(), 1u);
    }
}

TEST(Pyramid, ConstantImageStaysConstantAtOddSizes) {
    Image c(7, 5, 1, PixelType::F32);
    for (std::uint32_t y = 0; y < 5; ++y) {
        for (std::uint32_t x = 0; x < 7; ++x) {
            c.set(x, y, 0, 0.3f);
        }
    }
    for (const Image& level : build_pyramid(c, false)) {
        for (std::uint32_t y = 0; y < level.height(); ++y) {
            for (std::uint32_t x = 0; x < level.width(); ++x) {
                EXPECT_NEAR(level.get(x, y, 0), 0.3f, 1e-6f);
            }
        }
    }
}

TEST(Srgb, TransferFunctionsInvertEachOther) {
    for (int i = 0; i <= 255; ++i) {
        const float v = static_cast<float>(i) / 255.0f;
        EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 1e-5f);
    }
    EXPECT_NEAR(linear_to_srgb(0.5f), 0.7354f, 1e-4f);
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// WebP (RIFF....WEBP) is read through OpenImageIO's WebP reader, from a file and from
// memory (glTF's EXT_texture_webp); other RIFF files are still refused by name.
TEST(ImageIo, WebpIsReadFromFilesAndMemory) {
    const auto dir = std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "webp";
    std::filesystem::create_directories(dir);
    // A smooth gradient: OpenImageIO's WebP writer is lossy (asked for lossless it still
    // moved values by up to 0.3 on a one-texel checker), so values are checked to 0.04.
    Image img(24, 16, 3, PixelType::U8);
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 24; ++x) {
            img.set(x, y, 0, x / 23.0f);
            img.set(x, y, 1, y / 15.0f);
            img.set(x, y, 2, 0.5f);
        }
    }
    const auto p = dir / "gradient.webp";
    auto api = oiio::api();
    ASSERT_TRUE(api.ok()) << api.error().message;
    ASSERT_TRUE((*api)->write_file(p, img).ok());
    auto read = load_image(p);
    ASSERT_TRUE(read.ok()) << read.error().message;
    ASSERT_EQ(read->width(), 24u);
    ASSERT_EQ(read->height(), 16u);
    const Image rgb = read->converted(PixelType::U8, 3);
    double worst = 0.0;
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 24; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                worst = std::max(
                    worst, static_cast<double>(std::fabs(rgb.get(x, y, c) - img.get(x, y, c))));
            }
        }
    }
    EXPECT_LT(worst, 0.04);
    auto read_back = read_input_file(p);
    ASSERT_TRUE(read_back.ok()) << read_back.error().message;
    const std::vector<unsigned char> bytes = std::move(*read_back);
    auto decoded = decode_image(bytes, ".webp", 16384, "test.gltf: images[0]", true);
    ASSERT_TRUE(decoded.ok()) << decoded.error().message;
    EXPECT_TRUE(decoded->converted(PixelType::U8, 3) == rgb);  // the same decoder
    // A RIFF file of another form (a WAVE header) is refused by name.
    const unsigned char wave[16] = {'R', 'I', 'F', 'F', 8,   0,   0,   0,
                                    'W', 'A', 'V', 'E', 'f', 'm', 't', ' '};
    auto refused =
        decode_image(std::span<const unsigned char>(wave, 16), ".webp", 16384, "sound.wav", true);
    ASSERT_FALSE(refused.ok());
    EXPECT_NE(refused.error().message.find("a RIFF file that is not WebP"), std::string::npos)
        << refused.error().message;
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// The memory budget counts a glTF's WebP images from their headers, as PNG and JPEG.
TEST(ImageIo, WebpHeadersGiveTheirSize) {
    const auto dir = std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "webp";
    std::filesystem::create_directories(dir);
    auto api = oiio::api();
    ASSERT_TRUE(api.ok());
    ASSERT_TRUE((*api)->write_file(dir / "size.webp", Image(37, 21, 3, PixelType::U8)).ok());
    auto read_back = read_input_file(dir / "size.webp");
    ASSERT_TRUE(read_back.ok()) << read_back.error().message;
    const std::vector<unsigned char> bytes = std::move(*read_back);
    const auto size = codecs::peek_size(bytes);
    ASSERT_TRUE(size.has_value());
    EXPECT_EQ(size->width, 37u);
    EXPECT_EQ(size->height, 21u);
    // A lossless (VP8L) header: signature 0x2f, then 14-bit width - 1 and height - 1.
    std::vector<unsigned char> vp8l = {'R', 'I', 'F', 'F', 0,   0, 0, 0, 'W', 'E', 'B',
                                       'P', 'V', 'P', '8', 'L', 0, 0, 0, 0,   0x2f};
    const std::uint32_t bits = (16383u - 1) | (9u - 1) << 14;
    for (int i = 0; i < 4; ++i) {
        vp8l.push_back(static_cast<unsigned char>(bits >> (8 * i)));
    }
    vp8l.resize(40, 0);
    const auto lossless = codecs::peek_size(vp8l);
    ASSERT_TRUE(lossless.has_value());
    EXPECT_EQ(lossless->width, 16383u);
    EXPECT_EQ(lossless->height, 9u);
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// BMP headers are checked before OpenImageIO's reader sees them: fuzz-image found it
// crashing on an RLE4 file of 24 bits a pixel (this input).
TEST(ImageIo, BmpHeadersOutsideWhatTheReaderHandlesAreRefused) {
    const unsigned char crash[] = {
        0x42, 0x4d, 0x46, 0x0,  0x0,  0x0,  0x0,  0x0,  0x0,  0x0, 0x36, 0x0,  0x0,  0x0,  0x28,
        0x0,  0x0,  0x0,  0x2,  0x0,  0x0,  0x0,  0x2,  0x1,  0x0, 0x0,  0x1,  0x0,  0x18, 0x0,
        0x2,  0x0,  0x0,  0x0,  0x1,  0x0,  0x18, 0x0,  0x0,  0x0, 0x0,  0x0,  0x10, 0x0,  0x0,
        0x0,  0x0,  0x0,  0x0,  0x4d, 0x65, 0x6d, 0x46, 0x0,  0x0, 0x0,  0x0,  0x10, 0x0,  0x0,
        0x0,  0x0,  0x0,  0x0,  0x0,  0x0,  0x60, 0x70, 0x0,  0x1, 0x8e, 0x12, 0x0,  0x0,  0x0,
        0x0,  0x0,  0x0,  0x0,  0x0,  0x2e, 0x70, 0x6e, 0x67, 0x0, 0xf,  0x1e, 0x4,  0x3c, 0x4b,
        0x5a, 0x69, 0x78, 0x87, 0x96, 0xa5, 0x76, 0x73, 0x6d, 0xe1};
    auto r = decode_image(std::span<const unsigned char>(crash, sizeof crash), ".png", 2048,
                          "crash.bmp", true);
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("crash.bmp: BMP header: compression 2 with 24 bits per pixel"),
              std::string::npos)
        << r.error().message;
    // A sound BMP still reads, from memory and from a file; cut short, it is refused.
    const auto dir = std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "bmp";
    std::filesystem::create_directories(dir);
    auto api = oiio::api();
    ASSERT_TRUE(api.ok());
    Image img(5, 3, 3, PixelType::U8);
    img.set(4, 2, 0, 1.0f);
    ASSERT_TRUE((*api)->write_file(dir / "sound.bmp", img).ok());
    auto read = load_image(dir / "sound.bmp");
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_TRUE(read->converted(PixelType::U8, 3) == img);
    auto read_back = read_input_file(dir / "sound.bmp");
    ASSERT_TRUE(read_back.ok()) << read_back.error().message;
    std::vector<unsigned char> bytes = std::move(*read_back);
    bytes.resize(bytes.size() - 8);
    auto cut = decode_image(bytes, ".bmp", 2048, "cut.bmp", true);
    ASSERT_FALSE(cut.ok());
    EXPECT_NE(cut.error().message.find("do not fit in the file"), std::string::npos)
        << cut.error().message;
}

}  // namespace
}  // namespace texel::image

// Plot labels never overlap one another, a marker or the legend, stay inside the plot, and
// are left out (thinned) where a cluster has no room for them.
// fuzz-image's finding: an OpenEXR header whose chunk offsets point past the end of the
// bytes. Decoded from memory, OpenImageIO 2.4's own memory reader copied from beyond its
// buffer (an ASan heap-buffer-overflow; the sanitizer build runs this test); texel's
// bounded reader returns nothing there, and the file is refused or decoded, finitely.
TEST(ImageIo, ExrChunksPastTheEndOfItsBytesAreNotReadFromOutside) {
    const std::vector<unsigned char> bytes = {
        0x76, 0x2f, 0x31, 0x01, 0x02, 0x00, 0x00, 0x00, 0x63, 0x61, 0x70, 0x44, 0x61, 0x74, 0x65,
        0x00, 0x73, 0x74, 0x72, 0x69, 0x6e, 0x67, 0x00, 0x13, 0x00, 0x00, 0x00, 0x32, 0x30, 0x32,
        0x36, 0x3a, 0x31, 0x32, 0x3a, 0x32, 0x35, 0x20, 0x30, 0x35, 0x3a, 0x35, 0x32, 0x3a, 0x35,
        0x37, 0x63, 0x68, 0x61, 0x6e, 0x6e, 0x65, 0x6c, 0x73, 0x00, 0x63, 0x68, 0x6c, 0x69, 0x73,
        0x74, 0x00, 0x49, 0x00, 0x00, 0x00, 0x41, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x42, 0x00, 0x02, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x47, 0x00, 0x02,
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00,
        0x52, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01,
        0x00, 0x00, 0x00, 0x00, 0x63, 0x6f, 0x6d, 0x70, 0x72, 0x65, 0x73, 0x73, 0x69, 0x6f, 0x6e,
        0x00, 0x63, 0x6f, 0x6d, 0x70, 0x72, 0x65, 0x73, 0x73, 0x69, 0x6f, 0x6e, 0x00, 0x01, 0x00,
        0x00, 0x00, 0x03, 0x64, 0x61, 0x74, 0x61, 0x57, 0x69, 0x6e, 0x64, 0x6f, 0x77, 0xff, 0xff,
        0x03, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x00, 0x62, 0x6f, 0x78, 0x32, 0x69, 0x00,
        0x10, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x05, 0x00, 0x00,
        0x00, 0x03, 0x00, 0x00, 0x00, 0x64, 0x69, 0x73, 0x70, 0x6c, 0x61, 0x79, 0x57, 0x69, 0xff,
        0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff,
        0xff, 0xff, 0xff, 0xff, 0x6e, 0x64, 0x6f, 0x77, 0x00, 0x62, 0x6f, 0x78, 0x32, 0x69, 0x00,
        0x10, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0x00, 0x21, 0x00, 0x00, 0x00, 0x78, 0x5e, 0x3b, 0x7e, 0xaa, 0x0d, 0x0e,
        0x85, 0x00, 0x66, 0x6c, 0x6f, 0x61, 0x74, 0x00, 0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80,
        0x3f, 0x73, 0x63, 0x72, 0x65, 0x65, 0x6e, 0x57, 0x69, 0x6e, 0x64, 0x6f, 0x77, 0x43, 0x65,
        0x6e, 0x74, 0x65, 0x72, 0x00, 0x76, 0x32, 0x66, 0x00, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x8d, 0x9c, 0x8b, 0x65, 0x65, 0x6e, 0x57, 0x69, 0x6e,
        0x64, 0x6f, 0x77, 0x57, 0x69, 0x64, 0x74, 0x68, 0x00, 0x66, 0x6c, 0x6f, 0x61, 0x74, 0x00,
        0x04, 0x00, 0x00, 0x00, 0x00, 0x00, 0x80, 0x3f, 0x00, 0x79, 0x01, 0x00, 0x00, 0x00, 0x00,
        0x00, 0x00, 0x00, 0x00, 0x00, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4, 0xd4,
        0xd4, 0xd4, 0xd4, 0xd4, 0x00, 0x21, 0x00, 0x00, 0x00, 0x78, 0x5e, 0x3b, 0x7e, 0xaa, 0x0d,
        0x0e, 0x85, 0x88, 0x60, 0x3b, 0xe1, 0x10, 0xc7, 0xc5, 0xa6, 0xb5, 0xfa, 0xe7, 0x38, 0xc4,
        0x71, 0xb1, 0x49, 0x35, 0x9f, 0xd6, 0xea, 0x01, 0xc0, 0xcc, 0xf0, 0x2b};
    ASSERT_EQ(bytes.size(), 597u);
    auto img = texel::image::decode_image(bytes, ".exr", 16384, "fuzzed.exr");
    if (img.ok()) {
        for (std::uint32_t y = 0; y < img->height(); ++y) {
            for (std::uint32_t x = 0; x < img->width(); ++x) {
                for (std::uint32_t c = 0; c < img->channels(); ++c) {
                    ASSERT_FALSE(std::isnan(img->get(x, y, c)));
                }
            }
        }
    } else {
        EXPECT_NE(img.error().message.find("fuzzed.exr"), std::string::npos) << img.error().message;
    }
}

TEST(PlotLabels, NeverOverlapAndThinWhereCrowded) {
    using texel::image::LabelAnchor;
    using texel::image::PlotRect;
    const PlotRect area{80, 64, 870, 540};
    const PlotRect legend{700, 64, 870, 140};
    std::vector<LabelAnchor> anchors;
    std::vector<PlotRect> blocked = {legend};
    // 150 points in a 60 x 60 pixel cluster, then one alone in a free corner.
    for (int i = 0; i < 150; ++i) {
        anchors.push_back({300 + (i * 37) % 60, 300 + (i * 53) % 60, 70, 12});
    }
    anchors.push_back({150, 480, 70, 12});
    for (const LabelAnchor& a : anchors) {
        blocked.push_back({a.x - 5, a.y - 5, a.x + 6, a.y + 6});
    }
    const auto placed = texel::image::place_labels(anchors, area, blocked);
    ASSERT_EQ(placed.size(), anchors.size());
    std::size_t shown = 0;
    for (std::size_t i = 0; i < placed.size(); ++i) {
        if (!placed[i]) {
            continue;
        }
        ++shown;
        EXPECT_TRUE(placed[i]->inside(area));
        EXPECT_EQ(placed[i]->x1 - placed[i]->x0, anchors[i].width);
        for (const PlotRect& b : blocked) {
            EXPECT_FALSE(placed[i]->overlaps(b)) << "label " << i;
        }
        for (std::size_t j = 0; j < i; ++j) {
            EXPECT_FALSE(placed[j] && placed[i]->overlaps(*placed[j])) << i << " and " << j;
        }
    }
    EXPECT_GT(shown, 10u);
    EXPECT_LT(shown, anchors.size());  // the cluster is thinned
    // The lone point keeps the first place: right of its marker, centred on it.
    ASSERT_TRUE(placed.back());
    EXPECT_EQ(placed.back()->x0, 157);
    EXPECT_EQ(placed.back()->y0, 474);
}
