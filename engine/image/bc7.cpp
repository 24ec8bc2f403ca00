#include "image/bc7.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <thread>

namespace texel::image {
namespace {

// Generated from the BC7 format definition tables (texel i of a pattern in bits 2i, 2i+1).
constexpr std::uint32_t kPartitions2[64] = {
    0x50505050, 0x40404040, 0x54545454, 0x54505040, 0x50404000, 0x55545450, 0x55545040, 0x54504000,
    0x50400000, 0x55555450, 0x55544000, 0x54400000, 0x55555440, 0x55550000, 0x55555500, 0x55000000,
    0x55150100, 0x00004054, 0x15010000, 0x00405054, 0x00004050, 0x15050100, 0x05010000, 0x40505054,
    0x00404050, 0x05010100, 0x14141414, 0x05141450, 0x01155440, 0x00555500, 0x15014054, 0x05414150,
    0x44444444, 0x55005500, 0x11441144, 0x05055050, 0x05500550, 0x11114444, 0x41144114, 0x44111144,
    0x15055054, 0x01055040, 0x05041050, 0x05455150, 0x14414114, 0x50050550, 0x41411414, 0x00141400,
    0x00041504, 0x00105410, 0x10541000, 0x04150400, 0x50410514, 0x41051450, 0x05415014, 0x14054150,
    0x41050514, 0x41505014, 0x40011554, 0x54150140, 0x50505500, 0x00555050, 0x15151010, 0x54540404,
};
constexpr std::uint32_t kPartitions3[64] = {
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
constexpr std::uint8_t kAnchor2[64] = {
    15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 2,  8, 2,  2, 8,
    8,  15, 2,  8,  2,  2,  8,  8,  2,  2,  15, 15, 6,  8,  2,  8,  15, 15, 2, 8,  2, 2,
    2,  15, 15, 6,  6,  2,  6,  8,  15, 15, 2,  2,  15, 15, 15, 15, 15, 2,  2, 15,
};
constexpr std::uint8_t kAnchor3a[64] = {
    3,  3,  15, 15, 8, 3,  15, 15, 8,  8,  6, 6,  6, 5,  3, 3,  3,  3,  8,  15, 3,  3,
    6,  10, 5,  8,  8, 6,  8,  5,  15, 15, 8, 15, 3, 5,  6, 10, 8,  15, 15, 3,  15, 5,
    15, 15, 15, 15, 3, 15, 5,  5,  5,  8,  5, 10, 5, 10, 8, 13, 15, 12, 3,  3,
};
constexpr std::uint8_t kAnchor3b[64] = {
    15, 8, 8, 3,  15, 15, 3,  8,  15, 15, 15, 15, 15, 15, 15, 8,  15, 8,  15, 3,  15, 8,
    15, 8, 3, 15, 6,  10, 15, 15, 10, 8,  15, 3,  15, 10, 10, 8,  9,  10, 6,  15, 8,  15,
    3,  6, 6, 8,  15, 3,  15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 3,  15, 15, 8,
};

constexpr std::uint8_t kWeights2[4] = {0, 21, 43, 64};
constexpr std::uint8_t kWeights3[8] = {0, 9, 18, 27, 37, 46, 55, 64};
constexpr std::uint8_t kWeights4[16] = {0,  4,  9,  13, 17, 21, 26, 30,
                                        34, 38, 43, 47, 51, 55, 60, 64};

const std::uint8_t* weights(std::uint32_t bits) {
    return bits == 2 ? kWeights2 : bits == 3 ? kWeights3 : kWeights4;
}

// Per mode: subsets, partition bits, rotation bits, index-selection bits, colour bits,
// alpha bits, per-endpoint p-bits, per-subset p-bits, index bits, second index bits.
struct Mode {
    std::uint8_t subsets, partition_bits, rotation_bits, selection_bits, colour_bits, alpha_bits,
        endpoint_pbits, shared_pbits, index_bits, index2_bits;
};
constexpr Mode kModes[8] = {
    {3, 4, 0, 0, 4, 0, 1, 0, 3, 0}, {2, 6, 0, 0, 6, 0, 0, 1, 3, 0}, {3, 6, 0, 0, 5, 0, 0, 0, 2, 0},
    {2, 6, 0, 0, 7, 0, 1, 0, 2, 0}, {1, 0, 2, 1, 5, 6, 0, 0, 2, 3}, {1, 0, 2, 0, 7, 8, 0, 0, 2, 2},
    {1, 0, 0, 0, 7, 7, 1, 0, 4, 0}, {2, 6, 0, 0, 5, 5, 1, 0, 2, 0},
};

// The block's bits, least significant first.
class Bits {
public:
    explicit Bits(const unsigned char* b) { std::memcpy(m_b, b, 16); }
    std::uint32_t get(std::uint32_t n) {
        std::uint32_t v = 0;
        for (std::uint32_t i = 0; i < n; ++i, ++m_at) {
            v |= ((m_b[m_at / 8] >> (m_at % 8)) & 1u) << i;
        }
        return v;
    }

private:
    unsigned char m_b[16];
    std::uint32_t m_at = 0;
};

class BitWriter {
public:
    explicit BitWriter(unsigned char* b) : m_b(b) { std::memset(b, 0, 16); }
    void put(std::uint32_t v, std::uint32_t n) {
        for (std::uint32_t i = 0; i < n; ++i, ++m_at) {
            m_b[m_at / 8] =
                static_cast<unsigned char>(m_b[m_at / 8] | (((v >> i) & 1u) << (m_at % 8)));
        }
    }

private:
    unsigned char* m_b;
    std::uint32_t m_at = 0;
};

int interpolate(int e0, int e1, std::uint32_t w) {
    return ((64 - static_cast<int>(w)) * e0 + static_cast<int>(w) * e1 + 32) >> 6;
}

}  // namespace

void decode_bc7_block(const unsigned char* block, std::uint8_t* rgba) {
    std::uint32_t mode = 0;
    while (mode < 8 && ((block[0] >> mode) & 1u) == 0) {
        ++mode;
    }
    if (mode == 8) {
        std::memset(rgba, 0, 64);
        return;
    }
    const Mode& m = kModes[mode];
    Bits in(block);
    in.get(mode + 1);
    const std::uint32_t partition = in.get(m.partition_bits);
    const std::uint32_t rotation = in.get(m.rotation_bits);
    const std::uint32_t selection = in.get(m.selection_bits);
    const std::uint32_t n = 2u * m.subsets;  // endpoints
    std::array<std::array<int, 4>, 6> e{};
    for (int c = 0; c < 3; ++c) {
        for (std::uint32_t i = 0; i < n; ++i) {
            e[i][c] = static_cast<int>(in.get(m.colour_bits));
        }
    }
    for (std::uint32_t i = 0; i < n; ++i) {
        e[i][3] = m.alpha_bits ? static_cast<int>(in.get(m.alpha_bits)) : 255;
    }
    std::array<std::uint32_t, 6> p{};
    bool has_p = m.endpoint_pbits || m.shared_pbits;
    if (m.endpoint_pbits) {
        for (std::uint32_t i = 0; i < n; ++i) {
            p[i] = in.get(1);
        }
    } else if (m.shared_pbits) {
        for (std::uint32_t s = 0; s < m.subsets; ++s) {
            p[2 * s] = p[2 * s + 1] = in.get(1);
        }
    }
    // Endpoints to 8 bits: the p-bit below the stored bits, then the top bits repeated.
    for (std::uint32_t i = 0; i < n; ++i) {
        for (int c = 0; c < 4; ++c) {
            if (c == 3 && m.alpha_bits == 0) {
                continue;
            }
            std::uint32_t bits = c == 3 ? m.alpha_bits : m.colour_bits;
            std::uint32_t v = static_cast<std::uint32_t>(e[i][c]);
            if (has_p) {
                v = (v << 1) | p[i];
                ++bits;
            }
            v <<= 8 - bits;
            e[i][c] = static_cast<int>(v | (v >> bits));
        }
    }
    auto subset_of = [&](std::uint32_t t) -> std::uint32_t {
        if (m.subsets == 1) {
            return 0;
        }
        const std::uint32_t pattern =
            m.subsets == 2 ? kPartitions2[partition] : kPartitions3[partition];
        return (pattern >> (2 * t)) & 3u;
    };
    auto anchor = [&](std::uint32_t t) {
        if (t == 0) {
            return true;
        }
        if (m.subsets == 2) {
            return t == kAnchor2[partition];
        }
        return m.subsets == 3 && (t == kAnchor3a[partition] || t == kAnchor3b[partition]);
    };
    std::array<std::uint32_t, 16> index{}, index2{};
    for (std::uint32_t t = 0; t < 16; ++t) {
        index[t] = in.get(m.index_bits - (anchor(t) ? 1 : 0));
    }
    if (m.index2_bits) {
        for (std::uint32_t t = 0; t < 16; ++t) {
            index2[t] = in.get(m.index2_bits - (t == 0 ? 1 : 0));
        }
    }
    for (std::uint32_t t = 0; t < 16; ++t) {
        const std::uint32_t s = subset_of(t);
        const auto& a = e[2 * s];
        const auto& b = e[2 * s + 1];
        std::uint32_t ci = index[t], cb = m.index_bits, ai = index[t], ab = m.index_bits;
        if (m.index2_bits) {
            if (selection) {
                ci = index2[t];
                cb = m.index2_bits;
            } else {
                ai = index2[t];
                ab = m.index2_bits;
            }
        }
        int out[4];
        for (int c = 0; c < 3; ++c) {
            out[c] = interpolate(a[c], b[c], weights(cb)[ci]);
        }
        out[3] = interpolate(a[3], b[3], weights(ab)[ai]);
        if (rotation != 0) {
            std::swap(out[3], out[rotation - 1]);
        }
        for (int c = 0; c < 4; ++c) {
            rgba[t * 4 + c] = static_cast<std::uint8_t>(out[c]);
        }
    }
}

namespace {

// Mode 6 endpoints: 8-bit values whose lowest bit (the p-bit) all four channels share.
using Endpoint = std::array<int, 4>;

Endpoint quantize(const std::array<float, 4>& v) {
    Endpoint best{};
    float best_err = 1e30f;
    for (int p = 0; p < 2; ++p) {
        Endpoint q{};
        float err = 0.0f;
        for (int c = 0; c < 4; ++c) {
            const int k = std::clamp(static_cast<int>(std::lround((v[c] - p) / 2.0f)), 0, 127);
            q[c] = 2 * k + p;
            err += (q[c] - v[c]) * (q[c] - v[c]);
        }
        if (err < best_err) {
            best_err = err;
            best = q;
        }
    }
    return best;
}

// Each texel's nearest of the 16 colours between a and b; the total squared error.
std::uint32_t assign(const std::uint8_t* rgba, const Endpoint& a, const Endpoint& b,
                     std::array<std::uint8_t, 16>& index) {
    std::array<std::array<int, 4>, 16> palette{};
    for (int k = 0; k < 16; ++k) {
        for (int c = 0; c < 4; ++c) {
            palette[k][c] = interpolate(a[c], b[c], kWeights4[k]);
        }
    }
    std::uint32_t total = 0;
    for (int t = 0; t < 16; ++t) {
        std::uint32_t best = ~0u;
        for (int k = 0; k < 16; ++k) {
            std::uint32_t d = 0;
            for (int c = 0; c < 4; ++c) {
                const int x = palette[k][c] - rgba[t * 4 + c];
                d += static_cast<std::uint32_t>(x * x);
            }
            if (d < best) {
                best = d;
                index[t] = static_cast<std::uint8_t>(k);
            }
        }
        total += best;
    }
    return total;
}

}  // namespace

void encode_bc7_block(const std::uint8_t* rgba, unsigned char* block) {
    // The principal axis through the mean (power iteration on the covariance).
    std::array<float, 4> mean{};
    for (int t = 0; t < 16; ++t) {
        for (int c = 0; c < 4; ++c) {
            mean[c] += rgba[t * 4 + c] / 16.0f;
        }
    }
    float cov[4][4] = {};
    for (int t = 0; t < 16; ++t) {
        float d[4];
        for (int c = 0; c < 4; ++c) {
            d[c] = rgba[t * 4 + c] - mean[c];
        }
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                cov[i][j] += d[i] * d[j];
            }
        }
    }
    std::array<float, 4> axis{1.0f, 1.0f, 1.0f, 1.0f};
    for (int it = 0; it < 8; ++it) {
        std::array<float, 4> next{};
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 4; ++j) {
                next[i] += cov[i][j] * axis[j];
            }
        }
        const float len = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2] +
                                    next[3] * next[3]);
        if (len < 1e-6f) {
            break;
        }
        for (int i = 0; i < 4; ++i) {
            axis[i] = next[i] / len;
        }
    }
    float lo = 0.0f, hi = 0.0f;
    for (int t = 0; t < 16; ++t) {
        float s = 0.0f;
        for (int c = 0; c < 4; ++c) {
            s += (rgba[t * 4 + c] - mean[c]) * axis[c];
        }
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    std::array<float, 4> fa{}, fb{};
    for (int c = 0; c < 4; ++c) {
        fa[c] = std::clamp(mean[c] + lo * axis[c], 0.0f, 255.0f);
        fb[c] = std::clamp(mean[c] + hi * axis[c], 0.0f, 255.0f);
    }
    Endpoint a = quantize(fa), b = quantize(fb);
    std::array<std::uint8_t, 16> index{};
    std::uint32_t err = assign(rgba, a, b, index);
    // Least squares for the end points given the indices, kept while it helps.
    for (int it = 0; it < 2 && err != 0; ++it) {
        float aa = 0, ab = 0, bb = 0;
        std::array<float, 4> ax{}, bx{};
        for (int t = 0; t < 16; ++t) {
            const float w = kWeights4[index[t]] / 64.0f;
            aa += (1 - w) * (1 - w);
            ab += (1 - w) * w;
            bb += w * w;
            for (int c = 0; c < 4; ++c) {
                ax[c] += (1 - w) * rgba[t * 4 + c];
                bx[c] += w * rgba[t * 4 + c];
            }
        }
        const float det = aa * bb - ab * ab;
        if (std::fabs(det) < 1e-6f) {
            break;
        }
        for (int c = 0; c < 4; ++c) {
            fa[c] = std::clamp((bb * ax[c] - ab * bx[c]) / det, 0.0f, 255.0f);
            fb[c] = std::clamp((aa * bx[c] - ab * ax[c]) / det, 0.0f, 255.0f);
        }
        const Endpoint na = quantize(fa), nb = quantize(fb);
        std::array<std::uint8_t, 16> ni{};
        const std::uint32_t ne = assign(rgba, na, nb, ni);
        if (ne >= err) {
            break;
        }
        a = na;
        b = nb;
        index = ni;
        err = ne;
    }
    // The anchor texel's index has no top bit: swap the end points when it would need one.
    if (index[0] >= 8) {
        std::swap(a, b);
        for (auto& i : index) {
            i = static_cast<std::uint8_t>(15 - i);
        }
    }
    BitWriter out(block);
    out.put(1u << 6, 7);
    for (int c = 0; c < 4; ++c) {
        out.put(static_cast<std::uint32_t>(a[c] >> 1), 7);
        out.put(static_cast<std::uint32_t>(b[c] >> 1), 7);
    }
    out.put(static_cast<std::uint32_t>(a[0] & 1), 1);
    out.put(static_cast<std::uint32_t>(b[0] & 1), 1);
    for (int t = 0; t < 16; ++t) {
        out.put(index[t], t == 0 ? 3 : 4);
    }
}

std::vector<unsigned char> encode_bc7(const std::uint8_t* rgba, std::uint32_t width,
                                      std::uint32_t height) {
    const std::uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    std::vector<unsigned char> out(std::size_t{bw} * bh * 16);
    // Rows of blocks, shared among the cores (each block alone: the same bytes however split).
    auto rows = [&](std::uint32_t from, std::uint32_t to) {
        std::array<std::uint8_t, 64> texels{};
        for (std::uint32_t by = from; by < to; ++by) {
            for (std::uint32_t bx = 0; bx < bw; ++bx) {
                for (std::uint32_t y = 0; y < 4; ++y) {
                    for (std::uint32_t x = 0; x < 4; ++x) {
                        const std::uint32_t sx = std::min(bx * 4 + x, width - 1);
                        const std::uint32_t sy = std::min(by * 4 + y, height - 1);
                        std::memcpy(&texels[(y * 4 + x) * 4],
                                    rgba + (std::size_t{sy} * width + sx) * 4, 4);
                    }
                }
                encode_bc7_block(texels.data(), out.data() + (std::size_t{by} * bw + bx) * 16);
            }
        }
    };
    const std::uint32_t threads =
        std::clamp(std::thread::hardware_concurrency(), 1u, std::max(1u, bh / 16));
    std::vector<std::thread> pool;
    for (std::uint32_t i = 1; i < threads; ++i) {
        pool.emplace_back(rows, bh * i / threads, bh * (i + 1) / threads);
    }
    rows(0, bh / threads);
    for (std::thread& t : pool) {
        t.join();
    }
    return out;
}

}  // namespace texel::image
