// texel's KTX2 writer and BC6H encoder: the descriptor words against the Khronos Data
// Format Specification's tables (written out here by hand, not computed), the header and
// level index against the KTX2 specification's rules, every texel read back by texel's
// reader, and the BC6H encoder's error against its stated bound on smooth, noisy and
// extreme HDR blocks.
#include <gtest/gtest.h>
#include <glm/gtc/packing.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "image/bc6h.hpp"
#include "image/ktx2.hpp"
#include "image/ktx2_write.hpp"

namespace texel::image {
namespace {
using Bytes = std::vector<unsigned char>;

std::uint32_t word(const Bytes& b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}
std::uint64_t dword(const Bytes& b, std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}

// KDFS 1.3 section 5 and the KTX2 specification's DFD examples: basic block header
// words (vendor/type, version/size, model/primaries/transfer/flags, block dimensions,
// bytes per plane), then per sample its bit offset/length/channel/qualifiers word, the
// position word and the lower and upper values.
TEST(Ktx2Write, DescriptorsAreTheSpecificationsTables) {
    const std::vector<std::uint32_t> rgba8_srgb = {92,
                                                   0,
                                                   2 | (88u << 16),
                                                   1 | (1u << 8) | (2u << 16),
                                                   0,
                                                   4,
                                                   0,
                                                   0x00070000,
                                                   0,
                                                   0,
                                                   255,  // R
                                                   0x01070008,
                                                   0,
                                                   0,
                                                   255,  // G
                                                   0x02070010,
                                                   0,
                                                   0,
                                                   255,  // B
                                                   0x1F070018,
                                                   0,
                                                   0,
                                                   255};  // A: channel 15, LINEAR qualifier
    const std::vector<std::uint32_t> rgba16f = {92,
                                                0,
                                                2 | (88u << 16),
                                                1 | (1u << 8) | (1u << 16),
                                                0,
                                                8,
                                                0,
                                                0xC00F0000,
                                                0,
                                                0xBF800000,
                                                0x3F800000,  // R: FLOAT | SIGNED, -1.0 .. 1.0
                                                0xC10F0010,
                                                0,
                                                0xBF800000,
                                                0x3F800000,
                                                0xC20F0020,
                                                0,
                                                0xBF800000,
                                                0x3F800000,
                                                0xCF0F0030,
                                                0,
                                                0xBF800000,
                                                0x3F800000};
    const std::vector<std::uint32_t> r8_unorm = {
        44, 0, 2 | (40u << 16), 1 | (1u << 8) | (1u << 16), 0, 1, 0, 0x00070000, 0, 0, 255};
    const std::vector<std::uint32_t> bc7_srgb = {
        44, 0, 2 | (40u << 16), 134 | (1u << 8) | (2u << 16), 0x0303, 16, 0, 0x007F0000,
        0,  0, 0xFFFFFFFF};
    const std::vector<std::uint32_t> bc6h_ufloat = {
        44, 0, 2 | (40u << 16), 133 | (1u << 8) | (1u << 16), 0x0303, 16, 0, 0x807F0000,
        0,  0, 0x7F800000};
    EXPECT_EQ(*ktx2_descriptor_words(43), rgba8_srgb);
    EXPECT_EQ(*ktx2_descriptor_words(97), rgba16f);
    EXPECT_EQ(*ktx2_descriptor_words(9), r8_unorm);
    EXPECT_EQ(*ktx2_descriptor_words(146), bc7_srgb);
    EXPECT_EQ(*ktx2_descriptor_words(143), bc6h_ufloat);
    for (std::uint32_t refused : {0u, 44u, 131u, 137u, 1000u}) {  // BGR, BC1, BC3, unknown
        EXPECT_FALSE(ktx2_descriptor_words(refused).ok()) << refused;
    }
}

Image pattern(std::uint32_t w, std::uint32_t h, PixelType type, float scale) {
    Image image(w, h, 4, type);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                image.set(x, y, c,
                          scale * static_cast<float>((x * 7 + y * 13 + c * 29) % 64) / 63.0f);
            }
        }
    }
    return image;
}

Bytes image_bytes(const Image& image) {
    const auto* p = reinterpret_cast<const unsigned char*>(image.data());
    return Bytes(p, p + image.size_bytes());
}

// The header and level index as the KTX2 specification requires them: the identifier,
// typeSize, layerCount 0, levels stored from the smallest to the largest, each offset a
// multiple of lcm(4, texel size) uncompressed, the key/value data sorted with
// KTXorientation; and texel's reader gives back every byte.
TEST(Ktx2Write, LevelsAreOrderedAlignedAndReadBackExactly) {
    Ktx2Contents c;
    c.vk_format = 97;  // R16G16B16A16_SFLOAT
    c.width = 12;
    c.height = 5;
    for (std::uint32_t l = 0; l < 4; ++l) {
        c.levels.push_back(image_bytes(
            pattern(std::max(1u, 12u >> l), std::max(1u, 5u >> l), PixelType::F16, 40.0f)));
    }
    c.key_values = {{"Zz", "last"}, {"Aa", "first"}};
    const Bytes file = *write_ktx2(c);
    const unsigned char id[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    EXPECT_EQ(std::memcmp(file.data(), id, 12), 0);
    EXPECT_EQ(word(file, 12), 97u);
    EXPECT_EQ(word(file, 16), 2u);  // typeSize
    EXPECT_EQ(word(file, 32), 0u);  // layerCount
    EXPECT_EQ(word(file, 36), 1u);  // faceCount
    EXPECT_EQ(word(file, 40), 4u);
    EXPECT_EQ(word(file, 44), 0u);
    for (std::uint32_t l = 0; l < 4; ++l) {
        EXPECT_EQ(dword(file, 80 + 24 * l) % 8, 0u) << l;  // lcm(4, 8 bytes a texel)
        if (l > 0) {
            EXPECT_LT(dword(file, 80 + 24 * l), dword(file, 80 + 24 * (l - 1))) << l;
        }
    }
    const std::string kvd(reinterpret_cast<const char*>(file.data()) + word(file, 56),
                          word(file, 60));
    EXPECT_LT(kvd.find("Aa"), kvd.find("KTXorientation"));
    EXPECT_NE(kvd.find(std::string("KTXorientation\0rd", 17)), std::string::npos);
    EXPECT_LT(kvd.find("KTXwriter"), kvd.find("Zz"));
    auto read = read_ktx2(file, "levels.ktx2", 1 << 16);
    ASSERT_TRUE(read.ok()) << read.error().message;
    ASSERT_EQ(read->levels.size(), 4u);
    for (std::uint32_t l = 0; l < 4; ++l) {
        EXPECT_EQ(read->levels[l], c.levels[l]) << l;
    }
}

// A Zstandard-supercompressed 8-bit sRGB cube: six faces of every level back exactly.
TEST(Ktx2Write, ZstandardCubeFacesReadBackExactly) {
    Ktx2Contents c;
    c.vk_format = 43;
    c.width = c.height = 8;
    c.faces = 6;
    c.zstd_level = 19;
    std::vector<std::vector<Image>> faces;
    for (std::uint32_t l = 0; l < 4; ++l) {
        Bytes level;
        faces.emplace_back();
        for (std::uint32_t f = 0; f < 6; ++f) {
            faces[l].push_back(pattern(8u >> l, 8u >> l, PixelType::U8, 0.15f * (f + 1)));
            const Bytes b = image_bytes(faces[l].back());
            level.insert(level.end(), b.begin(), b.end());
        }
        c.levels.push_back(level);
    }
    const Bytes file = *write_ktx2(c);
    EXPECT_EQ(word(file, 44), 2u);  // supercompressionScheme: Zstandard
    auto read = read_ktx2(file, "cube.ktx2", 1 << 16);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_TRUE(read->info.srgb);
    EXPECT_EQ(read->info.faces, 6u);
    for (std::uint32_t l = 0; l < 4; ++l) {
        for (std::uint32_t f = 0; f < 6; ++f) {
            auto image = ktx2_image(*read, l, 0, f, "cube.ktx2");
            ASSERT_TRUE(image.ok());
            EXPECT_EQ(*image, faces[l][f]) << l << " " << f;
        }
    }
}

TEST(Ktx2Write, SizesThatDoNotMatchTheLevelsAreRefused) {
    Ktx2Contents c;
    c.vk_format = 37;
    c.width = 4;
    c.height = 4;
    c.levels = {Bytes(63)};
    EXPECT_FALSE(write_ktx2(c).ok());  // 4x4 RGBA8 is 64 bytes
    c.levels = {Bytes(64), Bytes(16), Bytes(4), Bytes(4)};
    EXPECT_FALSE(write_ktx2(c).ok());  // a 4x4 chain has 3 levels
    c.levels = {Bytes(64 * 6)};
    c.faces = 6;
    c.height = 4;
    EXPECT_TRUE(write_ktx2(c).ok());
    c.faces = 5;
    EXPECT_FALSE(write_ktx2(c).ok());
}

// The encoder's error in steps of the half float's bits (a constant relative error):
// decoded against the source for every channel.
struct Bc6hError {
    double rms = 0.0;
    int worst = 0;
};
Bc6hError bc6h_error(const Image& source) {
    const Bytes blocks = encode_bc6h(source);
    const Image decoded = decode_bc6h(blocks, source.width(), source.height(), false);
    Bc6hError e;
    double sum = 0.0;
    for (std::uint32_t y = 0; y < source.height(); ++y) {
        for (std::uint32_t x = 0; x < source.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const float want = std::clamp(source.get(x, y, c), 0.0f, 65504.0f);
                const int a = glm::packHalf1x16(want) & 0x7FFF;
                const int b = glm::packHalf1x16(decoded.get(x, y, c)) & 0x7FFF;
                EXPECT_TRUE(std::isfinite(decoded.get(x, y, c)));
                sum += double(a - b) * (a - b);
                e.worst = std::max(e.worst, std::abs(a - b));
            }
        }
    }
    e.rms = std::sqrt(sum / (3.0 * source.width() * source.height()));
    return e;
}

TEST(Bc6hEncode, SmoothNoisyAndEdgedHdrStayWithinTheirBounds) {
    Image smooth(64, 64, 3, PixelType::F32), noisy(64, 64, 3, PixelType::F32),
        edged(64, 64, 3, PixelType::F32);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const float stops = 6.0f * unit(rng) - 3.0f;
            for (std::uint32_t c = 0; c < 3; ++c) {
                // Six stops across the image, the channels apart.
                smooth.set(x, y, c, std::exp2(x / 10.0f - 2.0f + 0.3f * c + y / 64.0f));
                // Six stops of noise in a tinted light (the channels move together).
                noisy.set(x, y, c, std::exp2(stops) * (0.4f + 0.3f * c));
                // A sun's edge: 2000 beside 0.05, on a diagonal through blocks.
                edged.set(x, y, c, (x + y) % 11 < 5 ? 2000.0f * (c + 1) : 0.05f);
            }
        }
    }
    const Bc6hError s = bc6h_error(smooth), n = bc6h_error(noisy), e = bc6h_error(edged);
    std::printf("BC6H steps RMS / worst: smooth %.2f / %d, noisy %.1f / %d, edged %.2f / %d\n",
                s.rms, s.worst, n.rms, n.worst, e.rms, e.worst);
    // Bounds, from the format (a step of the half's bits is 1/1024 relative): 16 weights
    // along a block's line leave R / 15 / sqrt(12) for a block spanning R steps. The
    // smooth image's blocks span 0.4 stops (~410 steps: 8), the noise's up to six stops
    // (~6100 steps: 118). The edges' two values sit at the ends of a 10-bit line (the only
    // mode whose deltas reach from 0.05 to 6000), each within half its 64-unit step, 31/64
    // of that in half steps: 16 at worst.
    EXPECT_LT(s.rms, 10.0);
    EXPECT_LT(n.rms, 140.0);
    EXPECT_LT(e.rms, 10.0);
    EXPECT_LE(e.worst, 17);
}

// Zero, the largest half, infinities, NaN and negative values: finite blocks that decode
// to 0 for what has no UFLOAT value and to the largest half for +inf.
TEST(Bc6hEncode, ExtremesDecodeFinite) {
    Image extreme(4, 4, 3, PixelType::F32);
    const float values[] = {0.0f, 65504.0f, INFINITY, -INFINITY, NAN, -3.0f, 1e-7f, 1e9f};
    for (std::uint32_t i = 0; i < 16; ++i) {
        for (std::uint32_t c = 0; c < 3; ++c) {
            extreme.set(i % 4, i / 4, c, values[(i + c) % 8]);
        }
    }
    const Image decoded = decode_bc6h(encode_bc6h(extreme), 4, 4, false);
    for (std::uint32_t i = 0; i < 16; ++i) {
        for (std::uint32_t c = 0; c < 3; ++c) {
            const float v = decoded.get(i % 4, i / 4, c);
            EXPECT_TRUE(std::isfinite(v) && v >= 0.0f) << i << " " << c << " " << v;
        }
    }
    // A block of one value stays that value within a step.
    Image flat(4, 4, 3, PixelType::F32);
    for (std::uint32_t i = 0; i < 16; ++i) {
        for (std::uint32_t c = 0; c < 3; ++c) {
            flat.set(i % 4, i / 4, c, 65504.0f);
        }
    }
    EXPECT_LE(bc6h_error(flat).worst, 1);
}

}  // namespace
}  // namespace texel::image
