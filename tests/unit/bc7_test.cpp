// The BC7 encoder (image/bc7.hpp, modes 6, 5 and 1) through texel's BC7 decoder, whose own check is
// llvmpipe's decoder (GpuTest.Ktx2BcBlocksAreSampledAsStored): error bounds on solid,
// smooth and noisy blocks, the anchor rule, the reserved mode, and the same bytes however
// many threads encode an image.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "image/bc6h.hpp"
#include "image/bc7.hpp"

namespace texel::image {
namespace {

// Largest per-channel error and PSNR (dB) of an image's BC7 round trip.
struct RoundTrip {
    int worst = 0;
    double psnr = 0.0;
    std::array<int, 8> modes{};  // blocks per mode
};

RoundTrip round_trip(const std::vector<std::uint8_t>& rgba, std::uint32_t w, std::uint32_t h) {
    const std::vector<unsigned char> blocks = encode_bc7(rgba.data(), w, h);
    EXPECT_EQ(blocks.size(), std::size_t{(w + 3) / 4} * ((h + 3) / 4) * 16);
    RoundTrip r;
    double sq = 0.0;
    std::array<std::uint8_t, 64> texels{};
    for (std::uint32_t by = 0; by < (h + 3) / 4; ++by) {
        for (std::uint32_t bx = 0; bx < (w + 3) / 4; ++bx) {
            const unsigned char* b = blocks.data() + (std::size_t{by} * ((w + 3) / 4) + bx) * 16;
            int mode = 0;
            while (mode < 8 && ((b[0] >> mode) & 1) == 0) {
                ++mode;
            }
            EXPECT_LT(mode, 8);
            ++r.modes[static_cast<std::size_t>(mode & 7)];
            decode_bc7_block(b, texels.data());
            for (std::uint32_t y = 0; y < 4 && by * 4 + y < h; ++y) {
                for (std::uint32_t x = 0; x < 4 && bx * 4 + x < w; ++x) {
                    for (int c = 0; c < 4; ++c) {
                        const int d = int{texels[(y * 4 + x) * 4 + c]} -
                                      rgba[((std::size_t{by} * 4 + y) * w + bx * 4 + x) * 4 + c];
                        r.worst = std::max(r.worst, std::abs(d));
                        sq += double(d) * d;
                    }
                }
            }
        }
    }
    const double mse = sq / (double(w) * h * 4);
    r.psnr = mse == 0.0 ? 99.0 : 10.0 * std::log10(255.0 * 255.0 / mse);
    return r;
}

std::uint32_t hash(std::uint32_t x, std::uint32_t y) {
    std::uint32_t v = x * 73856093u ^ y * 19349663u;
    v ^= v >> 13;
    v *= 0x5bd1e995u;
    return v ^ (v >> 15);
}

TEST(Bc7, SolidSmoothAndNoisyImagesStayWithinTheirBounds) {
    // Solid blocks: each channel within 1 (the p-bit all four channels share).
    for (const std::array<int, 4> c : {std::array<int, 4>{0, 0, 0, 255},
                                       {255, 255, 255, 255},
                                       {1, 2, 3, 4},
                                       {200, 17, 90, 128}}) {
        std::vector<std::uint8_t> solid(16 * 4);
        for (int i = 0; i < 16; ++i) {
            for (int k = 0; k < 4; ++k) {
                solid[i * 4 + k] = static_cast<std::uint8_t>(c[k]);
            }
        }
        EXPECT_LE(round_trip(solid, 4, 4).worst, 1);
    }
    // 37x21 (partial blocks): a ramp between two colours (a line in RGBA, which one subset
    // holds), a ramp over the plane (R with x, G with y: a line per block only
    // approximates it), and noise.
    constexpr std::uint32_t kW = 37, kH = 21;
    std::vector<std::uint8_t> line(kW * kH * 4), ramp(kW * kH * 4), noisy(kW * kH * 4),
        edges(kW * kH * 4);
    for (std::uint32_t y = 0; y < kH; ++y) {
        for (std::uint32_t x = 0; x < kW; ++x) {
            const std::size_t i = (std::size_t{y} * kW + x) * 4;
            ramp[i] = static_cast<std::uint8_t>(x * 255 / (kW - 1));
            ramp[i + 1] = static_cast<std::uint8_t>(y * 255 / (kH - 1));
            ramp[i + 2] = static_cast<std::uint8_t>((x + y) * 255 / (kW + kH - 2));
            ramp[i + 3] = static_cast<std::uint8_t>(255 - x * 3);
            const float t = (x + 0.5f * y) / (kW - 1 + 0.5f * (kH - 1));
            const int from[4] = {20, 200, 90, 255}, to[4] = {230, 40, 160, 60};
            for (int c = 0; c < 4; ++c) {
                noisy[i + c] = static_cast<std::uint8_t>(hash(x * 4 + c, y) >> 24);
                line[i + c] =
                    static_cast<std::uint8_t>(std::lround(from[c] + t * (to[c] - from[c])));
            }
            // Opaque, two regions split by a diagonal edge, each a ramp of its own colour.
            const bool left = 2 * x + y < 40;
            edges[i] = static_cast<std::uint8_t>(left ? 40 + 5 * (x % 8) : 200);
            edges[i + 1] = static_cast<std::uint8_t>(left ? 30 : 60 + 20 * (y % 8));
            edges[i + 2] = static_cast<std::uint8_t>(left ? 90 : 10);
            edges[i + 3] = 255;
        }
    }
    const RoundTrip straight = round_trip(line, kW, kH);
    const RoundTrip plane = round_trip(ramp, kW, kH);
    const RoundTrip noise = round_trip(noisy, kW, kH);
    const RoundTrip edge = round_trip(edges, kW, kH);
    std::printf(
        "BC7: two-colour ramp max %d, PSNR %.1f dB; planar ramp max %d, PSNR %.1f dB; "
        "white noise max %d, PSNR %.1f dB; opaque edges max %d, PSNR %.1f dB\n",
        straight.worst, straight.psnr, plane.worst, plane.psnr, noise.worst, noise.psnr, edge.worst,
        edge.psnr);
    for (const RoundTrip* r : {&straight, &plane, &noise, &edge}) {
        std::printf("  blocks by mode 1/5/6: %d %d %d\n", r->modes[1], r->modes[5], r->modes[6]);
    }
    EXPECT_LE(straight.worst, 3);
    EXPECT_GT(straight.psnr, 45.0);
    EXPECT_LE(plane.worst, 10);
    EXPECT_GT(plane.psnr, 38.0);
    EXPECT_GT(plane.modes[5], 0) << "a channel of its own";
    EXPECT_GT(edge.psnr, 45.0);
    EXPECT_GT(edge.modes[1], 0) << "two subsets";
    // Independent noise in four channels is BC7's worst case (one line through 16 random
    // points in RGBA); still above a flat block's 11 dB.
    EXPECT_GT(noise.psnr, 14.5);
}

TEST(Bc7, ThreadsDoNotChangeTheBytesAndReservedBlocksAreBlack) {
    constexpr std::uint32_t kSide = 256;  // 64 rows of blocks: split among the cores
    std::vector<std::uint8_t> img(kSide * kSide * 4);
    for (std::uint32_t i = 0; i < kSide * kSide * 4; ++i) {
        img[i] = static_cast<std::uint8_t>((hash(i % (kSide * 4), i / (kSide * 4)) >> 28) * 16 +
                                           (i % 4) * 40);
    }
    const std::vector<unsigned char> all = encode_bc7(img.data(), kSide, kSide);
    std::array<std::uint8_t, 64> texels{};
    for (std::uint32_t by = 0; by < kSide / 4; by += 9) {  // rows encoded alone
        for (std::uint32_t bx = 0; bx < kSide / 4; ++bx) {
            for (std::uint32_t y = 0; y < 4; ++y) {
                std::memcpy(&texels[y * 16], &img[((by * 4 + y) * kSide + bx * 4) * 4], 16);
            }
            unsigned char one[16];
            encode_bc7_block(texels.data(), one);
            ASSERT_EQ(std::memcmp(one, &all[(by * (kSide / 4) + bx) * 16], 16), 0);
        }
    }
    EXPECT_EQ(encode_bc7(img.data(), kSide, kSide), all);
    unsigned char reserved[16] = {};
    reserved[5] = 0xFF;
    std::fill(texels.begin(), texels.end(), std::uint8_t{7});
    decode_bc7_block(reserved, texels.data());
    for (std::uint8_t v : texels) {
        EXPECT_EQ(v, 0);
    }
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// BC6H's own cases (the decoder's check against llvmpipe is
// GpuTest.Ktx2Bc6hBlocksAreSampledAsStored): a mode-10 block of whole 10-bit endpoints,
// every index 0, gives the first endpoint unquantized (1023 to 65504, 0 to 0, 512 to
// 32800 * 31 / 64 = half 0x3E0F) and as signed values; reserved codes give zeros.
TEST(Bc6h, WholeEndpointsAndReservedModes) {
    unsigned char block[16] = {};
    std::uint64_t lo = 0x03;  // mode 10
    lo |= std::uint64_t{1023} << 5;
    lo |= std::uint64_t{512} << 25;
    std::memcpy(block, &lo, 8);
    std::array<std::uint16_t, 48> rgb{};
    decode_bc6h_block(block, false, rgb.data());
    for (int t = 0; t < 16; ++t) {
        EXPECT_EQ(rgb[t * 3 + 0], 0x7BFF);
        EXPECT_EQ(rgb[t * 3 + 1], 0);
        EXPECT_EQ(rgb[t * 3 + 2], 0x3E0F);
    }
    // Signed, the same bits: 1023 is -1, unquantized to -((1 << 15) + 0x4000 >> 9) = -96 and
    // scaled by 31/32 to -93; 512 is -512, the most negative, to -0x7FFF and -65504.
    decode_bc6h_block(block, true, rgb.data());
    EXPECT_EQ(rgb[0], 0x8000 | 93);
    EXPECT_EQ(rgb[1], 0);
    EXPECT_EQ(rgb[2], 0xFBFF);
    for (const unsigned char code : {0x13, 0x17, 0x1B, 0x1F}) {
        block[0] = static_cast<unsigned char>((block[0] & ~0x1F) | code);
        rgb.fill(7);
        decode_bc6h_block(block, false, rgb.data());
        for (std::uint16_t v : rgb) {
            EXPECT_EQ(v, 0);
        }
    }
}

}  // namespace
}  // namespace texel::image

namespace texel::image {
namespace {

// A hint (a UASTC block's structure) is taken as given: texels in groups laid out as
// BC7's pattern 5 of two or three subsets, each group two colours apart along its own
// channel (no line through two groups fits), with the groups' labels permuted in the
// hint, encode to a block of that many subsets (modes 1, 3, 7; 0, 2) that fits within the
// end points' quantization, and no worse than without the hint.
TEST(Bc7, HintsGiveTheSourcesSubsets) {
    for (const std::uint32_t subsets : {2u, 3u}) {
        SCOPED_TRACE(subsets);
        const std::uint32_t pattern = subsets == 2 ? bc7_partition2(5) : bc7_partition3(5);
        const int colours[3][3] = {{160, 70, 70}, {70, 160, 90}, {80, 90, 160}};
        std::array<std::uint8_t, 64> rgba{};
        Bc7Hint hint;
        hint.subsets = static_cast<std::uint8_t>(subsets);
        for (int t = 0; t < 16; ++t) {
            const int s = static_cast<int>((pattern >> (2 * t)) & 3u);
            for (int c = 0; c < 3; ++c) {
                rgba[t * 4 + c] =
                    static_cast<std::uint8_t>(colours[s][c] + (c == s ? (t % 2 ? 60 : -60) : 0));
            }
            rgba[t * 4 + 3] = 255;
            hint.pattern |= static_cast<std::uint32_t>((s + 1) % subsets) << (2 * t);  // relabelled
        }
        unsigned char plain[16], hinted[16];
        encode_bc7_block(rgba.data(), plain, nullptr);
        encode_bc7_block(rgba.data(), hinted, &hint);
        auto error = [&](const unsigned char* b) {
            std::array<std::uint8_t, 64> out{};
            decode_bc7_block(b, out.data());
            int worst = 0;
            for (int i = 0; i < 64; ++i) {
                worst = std::max(worst, std::abs(int{out[i]} - rgba[i]));
            }
            return worst;
        };
        int mode = 0;
        while (((hinted[0] >> mode) & 1) == 0) {
            ++mode;
        }
        std::printf("%u subsets: largest error %d without the hint, %d with it (mode %d)\n",
                    subsets, error(plain), error(hinted), mode);
        EXPECT_TRUE(subsets == 2 ? (mode == 1 || mode == 3 || mode == 7) : (mode == 0 || mode == 2))
            << mode;
        EXPECT_LE(error(hinted), 6);
        EXPECT_LE(error(hinted), error(plain));
    }
}

}  // namespace
}  // namespace texel::image
