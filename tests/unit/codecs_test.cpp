// PNG and JPEG read by texel itself (image/codecs.hpp): every PNG layout libpng writes,
// JPEG pixels equal to what OpenImageIO decodes, truncated files refused with the file's
// name, and OpenImageIO loaded only for the other formats.
#include <gtest/gtest.h>
#include <png.h>

#include <OpenImageIO/imageio.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "image/codecs.hpp"
#include "image/image_io.hpp"

namespace texel::image {
namespace {
namespace fs = std::filesystem;

fs::path dir() {
    fs::path d = fs::path(TEXEL_TEST_OUTPUT_DIR) / "codecs";
    fs::create_directories(d);
    return d;
}

std::vector<unsigned char> slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A PNG of any layout, written by libpng: rows of `depth`-bit samples as given.
fs::path write_png(const std::string& name, int w, int h, int depth, int colour,
                   const std::vector<std::vector<unsigned char>>& rows,
                   const std::vector<png_color>& palette = {},
                   const std::vector<png_byte>& trns = {}, bool interlaced = false) {
    const fs::path p = dir() / name;
    std::FILE* f = std::fopen(p.c_str(), "wb");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png_create_info_struct(png);
    png_init_io(png, f);
    png_set_IHDR(png, info, w, h, depth, colour,
                 interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (!palette.empty()) {
        png_set_PLTE(png, info, palette.data(), static_cast<int>(palette.size()));
    }
    if (!trns.empty()) {
        png_set_tRNS(png, info, trns.data(), static_cast<int>(trns.size()), nullptr);
    }
    png_write_info(png, info);
    std::vector<png_bytep> ptrs;
    for (const auto& r : rows) {
        ptrs.push_back(const_cast<png_bytep>(r.data()));
    }
    png_write_image(png, ptrs.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return p;
}

TEST(Codecs, PaletteWithTransparencyBecomesRgba) {
    const std::vector<png_color> palette = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
    const fs::path p = write_png("palette.png", 3, 1, 8, PNG_COLOR_TYPE_PALETTE, {{0, 1, 2}},
                                 palette, {255, 128, 0});
    auto img = load_image(p);
    ASSERT_TRUE(img.ok()) << img.error().message;
    ASSERT_EQ(img->channels(), 4u);
    EXPECT_EQ(std::to_integer<int>(img->data()[0]), 255);  // red, opaque
    EXPECT_EQ(std::to_integer<int>(img->data()[3]), 255);
    EXPECT_EQ(std::to_integer<int>(img->data()[5]), 255);  // green, alpha 128
    EXPECT_EQ(std::to_integer<int>(img->data()[7]), 128);
    EXPECT_EQ(std::to_integer<int>(img->data()[10]), 255);  // blue, transparent
    EXPECT_EQ(std::to_integer<int>(img->data()[11]), 0);
    // Without tRNS: RGB.
    auto rgb = load_image(
        write_png("palette_rgb.png", 3, 1, 8, PNG_COLOR_TYPE_PALETTE, {{2, 1, 0}}, palette));
    ASSERT_TRUE(rgb.ok());
    EXPECT_EQ(rgb->channels(), 3u);
    EXPECT_EQ(std::to_integer<int>(rgb->data()[2]), 255);
}

TEST(Codecs, LowBitGreySixteenBitsAndInterlacingAreExpandedAsStored) {
    // 1-bit grey 1,0,1,1,0,0,0,1 in one byte.
    auto grey = load_image(write_png("grey1.png", 8, 1, 1, PNG_COLOR_TYPE_GRAY, {{0xb1}}));
    ASSERT_TRUE(grey.ok()) << grey.error().message;
    ASSERT_EQ(grey->channels(), 1u);
    const int expect[8] = {255, 0, 255, 255, 0, 0, 0, 255};
    for (int x = 0; x < 8; ++x) {
        EXPECT_EQ(std::to_integer<int>(grey->data()[x]), expect[x]) << x;
    }
    // 16-bit grey + alpha, big-endian in the file: native order in memory.
    auto ga = load_image(
        write_png("ga16.png", 1, 1, 16, PNG_COLOR_TYPE_GRAY_ALPHA, {{0x12, 0x34, 0xff, 0xfe}}));
    ASSERT_TRUE(ga.ok());
    ASSERT_EQ(ga->type(), PixelType::U16);
    EXPECT_FLOAT_EQ(ga->get(0, 0, 0), 0x1234 / 65535.0f);
    EXPECT_FLOAT_EQ(ga->get(0, 0, 1), 0xfffe / 65535.0f);
    // Adam7: the same pixels as the plain file.
    std::vector<std::vector<unsigned char>> rows(9, std::vector<unsigned char>(27));
    for (int y = 0; y < 9; ++y) {
        for (int i = 0; i < 27; ++i) {
            rows[y][i] = static_cast<unsigned char>(y * 31 + i * 7);
        }
    }
    auto plain = load_image(write_png("plain.png", 9, 9, 8, PNG_COLOR_TYPE_RGB, rows));
    auto adam7 =
        load_image(write_png("adam7.png", 9, 9, 8, PNG_COLOR_TYPE_RGB, rows, {}, {}, true));
    ASSERT_TRUE(plain.ok() && adam7.ok());
    EXPECT_TRUE(*plain == *adam7);
}

TEST(Codecs, TruncatedPngAndJpegAreErrorsNamingTheFile) {
    Image img(64, 48, 3, PixelType::U8);
    for (std::size_t i = 0; i < img.size_bytes(); ++i) {
        img.data()[i] = static_cast<std::byte>(i * 7);
    }
    const fs::path png = dir() / "whole.png";
    ASSERT_TRUE(save_image(png, img).ok());
    const fs::path jpg = dir() / "whole.jpg";
    {
        auto out = OIIO::ImageOutput::create(jpg.string());
        ASSERT_TRUE(out);
        ASSERT_TRUE(out->open(jpg.string(), OIIO::ImageSpec(64, 48, 3, OIIO::TypeDesc::UINT8)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, img.data()));
        out->close();
    }
    for (const fs::path& whole : {png, jpg}) {
        const std::vector<unsigned char> bytes = slurp(whole);
        const fs::path cut = dir() / ("cut_" + whole.filename().string());
        std::ofstream(cut, std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()),
                   static_cast<std::streamsize>(bytes.size() * 2 / 3));
        auto r = load_image(cut);
        ASSERT_FALSE(r.ok()) << cut;
        EXPECT_NE(r.error().message.find(cut.string()), std::string::npos) << r.error().message;
    }
    auto jpeg = load_image(dir() / "cut_whole.jpg");
    EXPECT_NE(jpeg.error().message.find("truncated"), std::string::npos) << jpeg.error().message;
}

TEST(Codecs, JpegPixelsAreWhatOpenImageIoDecodes) {
    // Colour and grey, odd sizes (partial MCUs): texel's decoder against OIIO's.
    for (int channels : {3, 1}) {
        Image img(37, 21, static_cast<std::uint32_t>(channels), PixelType::U8);
        for (std::size_t i = 0; i < img.size_bytes(); ++i) {
            img.data()[i] = static_cast<std::byte>((i * 13) ^ (i >> 3));
        }
        const fs::path p = dir() / std::string("c").append(std::to_string(channels)).append(".jpg");
        auto out = OIIO::ImageOutput::create(p.string());
        ASSERT_TRUE(out);
        ASSERT_TRUE(
            out->open(p.string(), OIIO::ImageSpec(37, 21, channels, OIIO::TypeDesc::UINT8)));
        ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, img.data()));
        out->close();
        auto ours = load_image(p);
        ASSERT_TRUE(ours.ok()) << ours.error().message;
        auto in = OIIO::ImageInput::open(p.string());
        ASSERT_TRUE(in);
        Image theirs(37, 21, static_cast<std::uint32_t>(in->spec().nchannels), PixelType::U8);
        ASSERT_TRUE(
            in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::UINT8, theirs.data()));
        EXPECT_TRUE(*ours == theirs) << channels << " channels";
        // The RGBA form texture loads use: the same colour, alpha 1.
        const std::vector<unsigned char> bytes = slurp(p);
        auto rgba = decode_image(bytes, ".jpg", 65536, p.string(), true);
        ASSERT_TRUE(rgba.ok());
        if (channels == 3) {
            ASSERT_EQ(rgba->channels(), 4u);
            EXPECT_TRUE(rgba->converted(PixelType::U8, 3) == theirs);
            EXPECT_EQ(std::to_integer<int>(rgba->data()[3]), 255);
        } else {
            EXPECT_EQ(rgba->channels(), 1u);  // grey stays grey (colour vs data expansion)
        }
    }
}

// The header peeks behind the memory budget (issue 35): Radiance HDR's resolution line in
// either axis order, OpenEXR's dataWindow, and the claim they make; a 30-byte WebP "VP8 "
// header (fuzz-header's find: it read one byte past the end) is no size, not an overread.
TEST(Codecs, HeaderPeeksGiveTheDecodedSize) {
    auto bytes_of = [](const std::string& s) {
        return std::vector<unsigned char>(s.begin(), s.end());
    };
    const auto hdr =
        codecs::peek_size(bytes_of("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 8192 +X 16384\nxxxx"));
    ASSERT_TRUE(hdr);
    EXPECT_EQ(hdr->width, 16384u);
    EXPECT_EQ(hdr->height, 8192u);
    EXPECT_EQ(codecs::decoded_claim(*hdr, false), std::uint64_t{16384} * 8192 * 16);
    const auto columns = codecs::peek_size(bytes_of("#?RGBE\n\n+X 30 -Y 20\n"));
    ASSERT_TRUE(columns);
    EXPECT_EQ(columns->width, 30u);
    EXPECT_EQ(columns->height, 20u);
    EXPECT_FALSE(codecs::peek_size(bytes_of("#?RADIANCE\nno blank line")));

    // An EXR written by OpenImageIO: its dataWindow.
    image::Image img(6, 4, 4, image::PixelType::F32);
    const fs::path exr = fs::path(TEXEL_TEST_OUTPUT_DIR) / "peek.exr";
    ASSERT_TRUE(image::save_image(exr, img).ok());
    std::ifstream in(exr, std::ios::binary);
    const std::vector<unsigned char> file((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    const auto e = codecs::peek_size(file);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->width, 6u);
    EXPECT_EQ(e->height, 4u);

    const std::vector<unsigned char> webp = {
        0x52, 0x49, 0x46, 0x46, 0x1a, 0x00, 0x00, 0x00, 0x57, 0x45, 0x42, 0x50, 0x56, 0x50, 0x38,
        0x20, 0x0d, 0xfb, 0xff, 0x37, 0x50, 0x2f, 0x00, 0x9d, 0x01, 0x2a, 0x00, 0x10, 0x00, 0x07};
    ASSERT_EQ(webp.size(), 30u);
    EXPECT_FALSE(codecs::peek_size(std::vector<unsigned char>(webp.begin(), webp.end())));

    // BMP's DIB header (40 bytes: 32-bit sides, a negative height for top-down; 12 bytes:
    // 16-bit sides) and TGA's header, which the side options peek by the file's extension.
    std::vector<unsigned char> bmp(54, 0);
    bmp[0] = 'B';
    bmp[1] = 'M';
    auto put32 = [](std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
        for (int i = 0; i < 4; ++i) {
            b[at + static_cast<std::size_t>(i)] = static_cast<unsigned char>(v >> (8 * i));
        }
    };
    put32(bmp, 14, 40);
    put32(bmp, 18, 16384);
    put32(bmp, 22, static_cast<std::uint32_t>(-12000));
    const auto b = codecs::peek_size(bmp);
    ASSERT_TRUE(b);
    EXPECT_EQ(b->width, 16384u);
    EXPECT_EQ(b->height, 12000u);
    put32(bmp, 14, 12);
    put32(bmp, 18, 300 | 200u << 16);
    const auto core = codecs::peek_size(bmp);
    ASSERT_TRUE(core);
    EXPECT_EQ(core->width, 300u);
    EXPECT_EQ(core->height, 200u);
    std::vector<unsigned char> tga(18, 0);
    tga[2] = 10;  // RLE true colour
    tga[12] = 0x00;
    tga[13] = 0x40;  // 16384
    tga[14] = 0x10;
    tga[15] = 0x00;  // 16
    const auto t = codecs::peek_tga(tga);
    ASSERT_TRUE(t);
    EXPECT_EQ(t->width, 16384u);
    EXPECT_EQ(t->height, 16u);
    EXPECT_FALSE(codecs::peek_tga(std::vector<unsigned char>(17, 0)));
}

// Issue 35 class 5: lossless WebP's one-symbol codes cost no bits, so a few dozen bytes can
// state 16383^2 texels. Its decoding work is bounded per byte like KTX2's: the canvas is
// refused from the header, from memory and from a file; 1000x1000 from the same bytes is
// within the free amount and goes on to the decoder (which fails on the missing data).
TEST(Codecs, LosslessWebPStatingMoreTexelsThanItsBytesAllowIsRefused) {
    auto vp8l = [](std::uint32_t w, std::uint32_t h) {
        std::vector<unsigned char> b = {'R', 'I', 'F', 'F', 32,  0,  0, 0, 'W', 'E', 'B',
                                        'P', 'V', 'P', '8', 'L', 20, 0, 0, 0,   0x2f};
        const std::uint32_t bits = (w - 1) | (h - 1) << 14;
        for (int i = 0; i < 4; ++i) {
            b.push_back(static_cast<unsigned char>(bits >> (8 * i)));
        }
        b.resize(40, 0);
        return b;
    };
    const auto huge = vp8l(16383, 16383);
    ASSERT_TRUE(codecs::peek_size(huge));
    EXPECT_FALSE(codecs::within_texels_per_byte(std::uint64_t{16383} * 16383, huge.size()));
    auto from_memory = decode_image(huge, ".webp", 16384, "huge.webp");
    ASSERT_FALSE(from_memory);
    EXPECT_EQ(from_memory.error().code, ErrorCode::Unsupported);
    EXPECT_NE(from_memory.error().message.find("huge.webp: WebP 16383x16383 is 268402689 texels "
                                               "from 40 bytes"),
              std::string::npos)
        << from_memory.error().message;
    const fs::path file = fs::path(TEXEL_TEST_OUTPUT_DIR) / "huge.webp";
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(huge.data()),
               static_cast<std::streamsize>(huge.size()));
    auto from_file = load_image(file, 16384);
    ASSERT_FALSE(from_file);
    EXPECT_NE(from_file.error().message.find("per byte of it"), std::string::npos)
        << from_file.error().message;
    auto small = decode_image(vp8l(1000, 1000), ".webp", 16384, "small.webp");
    ASSERT_FALSE(small);
    EXPECT_EQ(small.error().message.find("per byte"), std::string::npos) << small.error().message;
}

}  // namespace
}  // namespace texel::image
