#pragma once
// BC7's tables (partitions, anchors, weights, modes) and the arithmetic its decoder
// (bc7.cpp) and encoder (bc7_encode.cpp) share. Private to the image layer.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace texel::image::bc7_detail {

// Generated from the BC7 format definition tables (texel i of a pattern in bits 2i, 2i+1).
inline constexpr std::uint32_t kPartitions2[64] = {
    0x50505050, 0x40404040, 0x54545454, 0x54505040, 0x50404000, 0x55545450, 0x55545040, 0x54504000,
    0x50400000, 0x55555450, 0x55544000, 0x54400000, 0x55555440, 0x55550000, 0x55555500, 0x55000000,
    0x55150100, 0x00004054, 0x15010000, 0x00405054, 0x00004050, 0x15050100, 0x05010000, 0x40505054,
    0x00404050, 0x05010100, 0x14141414, 0x05141450, 0x01155440, 0x00555500, 0x15014054, 0x05414150,
    0x44444444, 0x55005500, 0x11441144, 0x05055050, 0x05500550, 0x11114444, 0x41144114, 0x44111144,
    0x15055054, 0x01055040, 0x05041050, 0x05455150, 0x14414114, 0x50050550, 0x41411414, 0x00141400,
    0x00041504, 0x00105410, 0x10541000, 0x04150400, 0x50410514, 0x41051450, 0x05415014, 0x14054150,
    0x41050514, 0x41505014, 0x40011554, 0x54150140, 0x50505500, 0x00555050, 0x15151010, 0x54540404,
};
inline constexpr std::uint32_t kPartitions3[64] = {
    0xAA685050, 0x6A5A5040, 0x5A5A4200, 0x5450A0A8, 0xA5A50000, 0xA0A05050, 0x5555A0A0, 0x5A5A5050,
    0xAA550000, 0xAA555500, 0xAAAA5500, 0x90909090, 0x94949494, 0xA4A4A4A4, 0xA9A59450, 0x2A0A4250,
    0xA5945040, 0x0A425054, 0xA5A5A500, 0x55A0A0A0, 0xA8A85454, 0x6A6A4040, 0xA4A45000, 0x1A1A0500,
    0x0050A4A4, 0xAAA59090, 0x14696914, 0x69691400, 0xA08585A0, 0xAA821414, 0x50A4A450, 0x6A5A0200,
    0xA9A58000, 0x5090A0A8, 0xA8A09050, 0x24242424, 0x00AA5500, 0x24924924, 0x24499224, 0x50A50A50,
    0x500AA550, 0xAAAA4444, 0x66660000, 0xA5A0A5A0, 0x50A050A0, 0x69286928, 0x44AAAA44, 0x66666600,
    0xAA444444, 0x54A854A8, 0x95809580, 0x96969600, 0xA85454A8, 0x80959580, 0xAA141414, 0x96960000,
    0xAAAA1414, 0xA05050A0, 0xA0A5A5A0, 0x96000000, 0x40804080, 0xA9A8A9A8, 0xAAAAAA44, 0x2A4A5254,
};
// The second subset's anchor texel in 2-subset patterns, the second and third in 3-subset ones.
inline constexpr std::uint8_t kAnchor2[64] = {
    15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 2,  8, 2,  2, 8,
    8,  15, 2,  8,  2,  2,  8,  8,  2,  2,  15, 15, 6,  8,  2,  8,  15, 15, 2, 8,  2, 2,
    2,  15, 15, 6,  6,  2,  6,  8,  15, 15, 2,  2,  15, 15, 15, 15, 15, 2,  2, 15,
};
inline constexpr std::uint8_t kAnchor3a[64] = {
    3,  3,  15, 15, 8, 3,  15, 15, 8,  8,  6, 6,  6, 5,  3, 3,  3,  3,  8,  15, 3,  3,
    6,  10, 5,  8,  8, 6,  8,  5,  15, 15, 8, 15, 3, 5,  6, 10, 8,  15, 15, 3,  15, 5,
    15, 15, 15, 15, 3, 15, 5,  5,  5,  8,  5, 10, 5, 10, 8, 13, 15, 12, 3,  3,
};
inline constexpr std::uint8_t kAnchor3b[64] = {
    15, 8, 8, 3,  15, 15, 3,  8,  15, 15, 15, 15, 15, 15, 15, 8,  15, 8,  15, 3,  15, 8,
    15, 8, 3, 15, 6,  10, 15, 15, 10, 8,  15, 3,  15, 10, 10, 8,  9,  10, 6,  15, 8,  15,
    3,  6, 6, 8,  15, 3,  15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 3,  15, 15, 8,
};

inline constexpr std::uint8_t kWeights2[4] = {0, 21, 43, 64};
inline constexpr std::uint8_t kWeights3[8] = {0, 9, 18, 27, 37, 46, 55, 64};
inline constexpr std::uint8_t kWeights4[16] = {0,  4,  9,  13, 17, 21, 26, 30,
                                               34, 38, 43, 47, 51, 55, 60, 64};

inline const std::uint8_t* weights(std::uint32_t bits) {
    return bits == 2 ? kWeights2 : bits == 3 ? kWeights3 : kWeights4;
}

// Per mode: subsets, partition bits, rotation bits, index-selection bits, colour bits,
// alpha bits, per-endpoint p-bits, per-subset p-bits, index bits, second index bits.
struct Mode {
    std::uint8_t subsets, partition_bits, rotation_bits, selection_bits, colour_bits, alpha_bits,
        endpoint_pbits, shared_pbits, index_bits, index2_bits;
};
inline constexpr Mode kModes[8] = {
    {3, 4, 0, 0, 4, 0, 1, 0, 3, 0}, {2, 6, 0, 0, 6, 0, 0, 1, 3, 0}, {3, 6, 0, 0, 5, 0, 0, 0, 2, 0},
    {2, 6, 0, 0, 7, 0, 1, 0, 2, 0}, {1, 0, 2, 1, 5, 6, 0, 0, 2, 3}, {1, 0, 2, 0, 7, 8, 0, 0, 2, 2},
    {1, 0, 0, 0, 7, 7, 1, 0, 4, 0}, {2, 6, 0, 0, 5, 5, 1, 0, 2, 0},
};

// A stored end point value of `bits` to 8 bits: the p-bit below it (where the mode has
// one), then the top bits repeated.
inline int expand(int code, int bits, int p, bool has_p) {
    int v = code, n = bits;
    if (has_p) {
        v = (v << 1) | p;
        ++n;
    }
    v <<= 8 - n;
    return v | (v >> n);
}

// The largest eigenvector of an n x n covariance (n <= 4) by `iterations` steps of power
// iteration from `axis`, which it updates; the last step's length (the eigenvalue).
inline float principal_axis(const float (&cov)[4][4], int n, std::array<float, 4>& axis,
                            int iterations) {
    float len = 0.0f;
    for (int it = 0; it < iterations; ++it) {
        std::array<float, 4> next{};
        len = 0.0f;
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                next[i] += cov[i][j] * axis[j];
            }
            len += next[i] * next[i];
        }
        len = std::sqrt(len);
        if (len < 1e-6f) {
            break;
        }
        for (int i = 0; i < n; ++i) {
            axis[i] = next[i] / len;
        }
    }
    return len;
}

inline int interpolate(int e0, int e1, std::uint32_t w) {
    return ((64 - static_cast<int>(w)) * e0 + static_cast<int>(w) * e1 + 32) >> 6;
}

}  // namespace texel::image::bc7_detail
