#include "image/uastc.hpp"

#include <array>
#include <cstring>

namespace texel::image {
namespace {

constexpr int kModes = 19;
constexpr int kSolidMode = 8;

// Each mode's prefix code in the block's first bits (code, length); code 19 is reserved.
constexpr std::array<std::array<std::uint8_t, 2>, kModes + 1> kModeCodes = {{
    {0x01, 4}, {0x35, 6}, {0x1D, 5}, {0x03, 5}, {0x13, 5}, {0x0B, 5}, {0x1B, 5},
    {0x07, 5}, {0x17, 5}, {0x0F, 5}, {0x02, 3}, {0x00, 2}, {0x06, 3}, {0x1F, 5},
    {0x0D, 5}, {0x05, 7}, {0x15, 6}, {0x25, 6}, {0x09, 4}, {0x45, 7},
}};

// Per mode: weight bits, endpoint BISE range, subsets, planes, endpoint components, and
// the transcoding hint bits that follow the mode code (skipped: they only speed up
// transcoding to ETC and BC1).
constexpr std::uint8_t kWeightBits[kModes] = {4, 2, 3, 2, 2, 3, 2, 2, 0, 2,
                                              4, 2, 3, 1, 2, 4, 2, 2, 5};
constexpr std::uint8_t kEndpointRange[kModes] = {19, 20, 8,  7,  12, 20, 18, 12, 0, 8,
                                                 13, 13, 19, 20, 20, 20, 20, 20, 11};
constexpr std::uint8_t kSubsets[kModes] = {1, 1, 2, 3, 2, 1, 1, 2, 0, 2, 1, 1, 1, 1, 1, 1, 2, 1, 1};
constexpr std::uint8_t kPlanes[kModes] = {1, 1, 1, 1, 1, 1, 2, 1, 0, 1, 1, 2, 1, 2, 1, 1, 1, 2, 1};
constexpr std::uint8_t kComponents[kModes] = {3, 3, 3, 3, 3, 3, 3, 3, 4, 4,
                                              4, 4, 4, 4, 4, 2, 2, 2, 3};
constexpr std::uint8_t kHintBits[kModes] = {15, 15, 15, 15, 15, 15, 15, 15, 0, 23,
                                            17, 17, 17, 23, 23, 23, 23, 23, 15};

// ASTC's BISE ranges 0-20: (bits, trits, quints) per value.
constexpr std::uint8_t kRange[21][3] = {
    {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {0, 0, 1}, {1, 1, 0}, {3, 0, 0}, {1, 0, 1},
    {2, 1, 0}, {4, 0, 0}, {2, 0, 1}, {3, 1, 0}, {5, 0, 0}, {3, 0, 1}, {4, 1, 0},
    {6, 0, 0}, {4, 0, 1}, {5, 1, 0}, {7, 0, 0}, {5, 0, 1}, {6, 1, 0}, {8, 0, 0},
};

// ASTC's endpoint unquantization of trit and quint ranges: the bit pattern of B (nine
// positions, most significant first; '0' or the value's bit 'a'..'f') and C.
struct Unquant {
    const char* b;
    std::uint32_t c;
};
constexpr Unquant kUnquant[21] = {
    {"", 0},
    {"", 0},
    {"", 0},
    {"", 0},
    {"000000000", 204},
    {"", 0},
    {"000000000", 113},
    {"b000b0bb0", 93},
    {"", 0},
    {"b0000bb00", 54},
    {"cb000cbcb", 44},
    {"", 0},
    {"cb0000cbc", 26},
    {"dcb000dcb", 22},
    {"", 0},
    {"dcb0000dc", 13},
    {"edcb000ed", 11},
    {"", 0},
    {"edcb0000e", 6},
    {"fedcb000f", 5},
    {"", 0},
};

// ASTC weight values (0..64) of 1- to 5-bit weights.
constexpr std::uint8_t kWeights1[2] = {0, 64};
constexpr std::uint8_t kWeights2[4] = {0, 21, 43, 64};
constexpr std::uint8_t kWeights3[8] = {0, 9, 18, 27, 37, 46, 55, 64};
constexpr std::uint8_t kWeights4[16] = {0,  4,  8,  12, 17, 21, 25, 29,
                                        35, 39, 43, 47, 52, 56, 60, 64};
constexpr std::uint8_t kWeights5[32] = {0,  2,  4,  6,  8,  10, 12, 14, 16, 18, 20,
                                        22, 24, 26, 28, 30, 34, 36, 38, 40, 42, 44,
                                        46, 48, 50, 52, 54, 56, 58, 60, 62, 64};
constexpr const std::uint8_t* kWeightTables[6] = {nullptr,   kWeights1, kWeights2,
                                                  kWeights3, kWeights4, kWeights5};

// The ASTC partition seeds of UASTC's patterns: 2 subsets (modes 2, 4, 9, 16), 3 subsets
// (mode 3), and mode 7's 2-subset patterns.
constexpr std::uint16_t kSeeds2[30] = {28,  20,  16,  29,  91,  9,   107, 72,  149, 204,
                                       50,  114, 496, 17,  78,  39,  252, 828, 43,  156,
                                       116, 210, 476, 273, 684, 359, 246, 195, 694, 524};
constexpr std::uint16_t kSeeds3[11] = {260, 74, 32, 156, 183, 15, 745, 0, 335, 902, 254};
constexpr std::uint16_t kSeeds7[19] = {36,  48,  61,  137, 161, 183, 226, 281, 302, 307,
                                       479, 495, 593, 594, 605, 799, 812, 988, 993};

// ASTC's partition selection (Data Format Specification, "Partition pattern generation")
// for a small block (fewer than 31 texels: coordinates doubled), z = 0.
int astc_partition(std::uint32_t seed, int x, int y, int count) {
    x <<= 1;
    y <<= 1;
    seed += static_cast<std::uint32_t>(count - 1) * 1024u;
    std::uint32_t r = seed;
    r ^= r >> 15;
    r -= r << 17;
    r += r << 7;
    r += r << 4;
    r ^= r >> 5;
    r += r << 16;
    r ^= r >> 7;
    r ^= r >> 3;
    r ^= r << 6;
    r ^= r >> 17;
    std::uint32_t s[9];
    for (int i = 0; i < 8; ++i) {
        s[i] = (r >> (4 * i)) & 0xF;
    }
    s[8] = 0;
    for (std::uint32_t& v : s) {
        v *= v;
    }
    int sh1 = 0, sh2 = 0;
    if (seed & 1) {
        sh1 = (seed & 2) ? 4 : 5;
        sh2 = count == 3 ? 6 : 5;
    } else {
        sh1 = count == 3 ? 6 : 5;
        sh2 = (seed & 2) ? 4 : 5;
    }
    for (int i = 0; i < 8; ++i) {
        s[i] >>= (i % 2 == 0) ? sh1 : sh2;
    }
    const int a = static_cast<int>((s[0] * x + s[1] * y + (r >> 14)) & 0x3F);
    const int b = static_cast<int>((s[2] * x + s[3] * y + (r >> 10)) & 0x3F);
    const int c = count < 3 ? 0 : static_cast<int>((s[4] * x + s[5] * y + (r >> 6)) & 0x3F);
    if (a >= b && a >= c) {
        return 0;
    }
    return b >= c ? 1 : 2;
}

struct Tables {
    std::array<std::int8_t, 128> mode_of{};  // the low 7 bits -> mode (19: reserved)
    std::array<std::array<std::uint8_t, 16>, 30> patterns2{};
    std::array<std::array<std::uint8_t, 16>, 11> patterns3{};
    std::array<std::array<std::uint8_t, 16>, 19> patterns7{};
    std::array<std::array<std::uint8_t, 256>, 21> unquant{};  // BISE value -> 0..255

    Tables() {
        for (int m = 0; m <= kModes; ++m) {
            const int code = kModeCodes[m][0], length = kModeCodes[m][1];
            for (int rest = 0; rest < (1 << (7 - length)); ++rest) {
                mode_of[static_cast<std::size_t>(code | (rest << length))] =
                    static_cast<std::int8_t>(m);
            }
        }
        auto fill = [](auto& patterns, const std::uint16_t* seeds, int count) {
            for (std::size_t p = 0; p < patterns.size(); ++p) {
                for (int i = 0; i < 16; ++i) {
                    patterns[p][static_cast<std::size_t>(i)] =
                        static_cast<std::uint8_t>(astc_partition(seeds[p], i & 3, i >> 2, count));
                }
            }
        };
        fill(patterns2, kSeeds2, 2);
        fill(patterns3, kSeeds3, 3);
        fill(patterns7, kSeeds7, 2);
        for (int range = 0; range < 21; ++range) {
            const int bits = kRange[range][0], trits = kRange[range][1];
            if ((trits || kRange[range][2]) && kUnquant[range].c == 0) {
                continue;  // ranges 1 and 3 (3 and 5 levels): never endpoint ranges in ASTC
            }
            const int levels = (1 + 2 * trits + 4 * kRange[range][2]) << bits;
            for (int v = 0; v < levels && v < 256; ++v) {
                unquant[static_cast<std::size_t>(range)][static_cast<std::size_t>(v)] =
                    unquantize(v, range);
            }
        }
    }

    static std::uint8_t unquantize(int value, int range) {
        const int bits = kRange[range][0];
        const int low = value & ((1 << bits) - 1);
        if (kRange[range][1] == 0 && kRange[range][2] == 0) {
            // Bit replication to 8 bits.
            int out = 0;
            for (int filled = 0; filled < 8; filled += bits) {
                out = (out << bits) | low;
            }
            return static_cast<std::uint8_t>(out >> ((bits - 8 % bits) % bits));
        }
        const std::uint32_t a = (low & 1) ? 0x1FFu : 0u;
        std::uint32_t b = 0;
        for (int i = 0; i < 9; ++i) {
            const char ch = kUnquant[range].b[i];
            b = (b << 1) | (ch == '0' ? 0u : static_cast<std::uint32_t>((low >> (ch - 'a')) & 1));
        }
        const std::uint32_t d = static_cast<std::uint32_t>(value >> bits);
        std::uint32_t t = d * kUnquant[range].c + b;
        t ^= a;
        return static_cast<std::uint8_t>((a & 0x80u) | (t >> 2));
    }
};

const Tables& tables() {
    static const Tables t;
    return t;
}

// Bits of the block from `at` on, least significant first; zeros past bit 127.
struct BitReader {
    const unsigned char* block;
    int at = 0;
    std::uint32_t read(int n) {
        std::uint32_t v = 0;
        for (int i = 0; i < n; ++i, ++at) {
            if (at < 128) {
                v |= static_cast<std::uint32_t>((block[at >> 3] >> (at & 7)) & 1) << i;
            }
        }
        return v;
    }
};

}  // namespace

int uastc_block_mode(std::span<const unsigned char, 16> block) {
    const int mode = tables().mode_of[block[0] & 0x7F];
    return mode < kModes ? mode : -1;
}

namespace {

// The block's mode, subsets, pattern and second-plane component, read up to the end
// points; false for a mode or pattern that does not exist.
bool read_layout(std::span<const unsigned char, 16> block, BitReader& bits, UastcLayout& out,
                 const std::uint8_t*& pattern) {
    const Tables& t = tables();
    const int mode = uastc_block_mode(block);
    if (mode < 0) {
        return false;
    }
    out.mode = mode;
    bits.at = kModeCodes[static_cast<std::size_t>(mode)][1];
    if (mode == kSolidMode) {
        out.subsets = 1;
        out.subset.fill(0);
        out.second_plane = -1;
        return true;
    }
    bits.at += kHintBits[mode];
    const int subsets = kSubsets[mode];
    pattern = nullptr;
    if (subsets > 1) {
        const int index = static_cast<int>(bits.read(mode == 3 ? 4 : 5));
        if (mode == 3) {
            if (index >= 11) {
                return false;
            }
            pattern = t.patterns3[static_cast<std::size_t>(index)].data();
        } else if (mode == 7) {
            if (index >= 19) {
                return false;
            }
            pattern = t.patterns7[static_cast<std::size_t>(index)].data();
        } else {
            if (index >= 30) {
                return false;
            }
            pattern = t.patterns2[static_cast<std::size_t>(index)].data();
        }
    }
    out.second_plane = -1;  // the component read by the second plane
    if (mode == 6 || mode == 11 || mode == 13) {
        out.second_plane = static_cast<int>(bits.read(2));
    } else if (mode == 17) {
        out.second_plane = 3;
    }
    out.subsets = subsets;
    for (int i = 0; i < 16; ++i) {
        out.subset[static_cast<std::size_t>(i)] = pattern ? pattern[i] : 0;
    }
    return true;
}

}  // namespace

bool uastc_block_layout(std::span<const unsigned char, 16> block, UastcLayout& layout) {
    BitReader bits{block.data()};
    const std::uint8_t* pattern = nullptr;
    return read_layout(block, bits, layout, pattern);
}

namespace {

// Endpoints: the trit or quint groups first (a group's digits as one base-3 or base-5
// number, 8 or 7 bits, fewer for a short last group), then each value's low bits; each
// unquantized into `endpoints` (comps * 2 per subset).
void read_endpoints(BitReader& bits, int mode, int subsets, std::uint8_t* endpoints) {
    const Tables& t = tables();
    const int comps = kComponents[mode];
    const int values = comps * 2 * subsets;
    const int range = kEndpointRange[mode];
    const int low_bits = kRange[range][0];
    const bool trits = kRange[range][1] != 0, quints = kRange[range][2] != 0;
    const int group = trits ? 5 : 3, base = trits ? 3 : 5;
    std::uint32_t groups[8] = {};
    const int group_count = trits || quints ? (values + group - 1) / group : 0;
    for (int g = 0; g < group_count; ++g) {
        int n = trits ? 8 : 7;
        if (g == group_count - 1) {
            const int left = values - g * group;
            static constexpr int kTritBits[6] = {0, 2, 4, 5, 7, 8};
            static constexpr int kQuintBits[4] = {0, 3, 5, 7};
            n = trits ? kTritBits[left] : kQuintBits[left];
        }
        groups[g] = bits.read(n);
    }
    for (int i = 0; i < values; ++i) {
        std::uint32_t v = bits.read(low_bits);
        if (group_count) {
            std::uint32_t g = groups[i / group];
            for (int k = 0; k < i % group; ++k) {
                g /= static_cast<std::uint32_t>(base);
            }
            v |= (g % static_cast<std::uint32_t>(base)) << low_bits;
        }
        endpoints[i] = t.unquant[static_cast<std::size_t>(range)][v & 0xFF];
    }
}

// Weights: per texel (per plane), the anchor texel of each subset one bit shorter (the
// first texel of the subset in the pattern; subset 0's need not be texel 0).
void read_weights(BitReader& bits, int mode, int subsets, const std::uint8_t* pattern,
                  std::uint8_t* weights) {
    const int planes = kPlanes[mode];
    const int wbits = kWeightBits[mode];
    int anchors[3] = {0, -1, -1};
    for (int s = 0; pattern && s < subsets; ++s) {
        for (int i = 0; i < 16; ++i) {
            if (pattern[i] == s) {
                anchors[s] = i;
                break;
            }
        }
    }
    for (int i = 0; i < 16; ++i) {
        const bool anchor = i == anchors[0] || i == anchors[1] || i == anchors[2];
        for (int p = 0; p < planes; ++p) {
            weights[i * planes + p] =
                static_cast<std::uint8_t>(bits.read(anchor ? wbits - 1 : wbits));
        }
    }
}

}  // namespace

bool decode_uastc_block(std::span<const unsigned char, 16> block, std::uint8_t* rgba) {
    auto fail = [rgba] {
        for (int i = 0; i < 16; ++i) {
            const std::uint8_t magenta[4] = {255, 0, 255, 255};
            std::memcpy(rgba + 4 * i, magenta, 4);
        }
        return false;
    };
    BitReader bits{block.data()};
    UastcLayout layout;
    const std::uint8_t* pattern = nullptr;
    if (!read_layout(block, bits, layout, pattern)) {
        return fail();
    }
    const int mode = layout.mode;
    if (mode == kSolidMode) {
        std::uint8_t c[4];
        for (std::uint8_t& v : c) {
            v = static_cast<std::uint8_t>(bits.read(8));
        }
        for (int i = 0; i < 16; ++i) {
            std::memcpy(rgba + 4 * i, c, 4);
        }
        return true;
    }
    const int subsets = layout.subsets;
    const int planes = kPlanes[mode];
    const int ccs = layout.second_plane;

    std::uint8_t endpoints[24];
    read_endpoints(bits, mode, subsets, endpoints);
    const int comps = kComponents[mode];
    std::uint8_t weights[32];
    read_weights(bits, mode, subsets, pattern, weights);
    const int wbits = kWeightBits[mode];
    // Colours: endpoints per subset as RGBA (luminance replicated, alpha 255 for RGB),
    // interpolated in 16 bits (e * 257) by the weight's 0..64 value.
    const std::uint8_t* wtable = kWeightTables[wbits];
    for (int i = 0; i < 16; ++i) {
        const int s = pattern ? pattern[i] : 0;
        const std::uint8_t* e = endpoints + s * comps * 2;
        for (int c = 0; c < 4; ++c) {
            int lo = 255, hi = 255;
            if (comps == 2) {
                const int k = c < 3 ? 0 : 1;
                lo = e[k * 2];
                hi = e[k * 2 + 1];
            } else if (c < comps) {
                lo = e[c * 2];
                hi = e[c * 2 + 1];
            }
            const int w = wtable[weights[i * planes + (planes == 2 && c == ccs ? 1 : 0)]];
            const int v = ((lo * 257) * (64 - w) + (hi * 257) * w + 32) >> 6;
            rgba[4 * i + c] = static_cast<std::uint8_t>(v >> 8);
        }
    }
    return true;
}

}  // namespace texel::image
