#include "image/bc7.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/parallel.hpp"
#include "image/block_bits.hpp"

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

// A stored end point value of `bits` to 8 bits: the p-bit below it (where the mode has
// one), then the top bits repeated.
int expand(int code, int bits, int p, bool has_p) {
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
float principal_axis(const float (&cov)[4][4], int n, std::array<float, 4>& axis, int iterations) {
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

int interpolate(int e0, int e1, std::uint32_t w) {
    return ((64 - static_cast<int>(w)) * e0 + static_cast<int>(w) * e1 + 32) >> 6;
}

}  // namespace

std::uint32_t bc7_partition2(std::uint32_t index) {
    return kPartitions2[index & 63];
}
std::uint32_t bc7_anchor2(std::uint32_t index) {
    return kAnchor2[index & 63];
}
std::uint32_t bc7_partition3(std::uint32_t index) {
    return kPartitions3[index & 63];
}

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
    BlockBitReader in(block);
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
    for (std::uint32_t i = 0; i < n; ++i) {
        for (int c = 0; c < 4; ++c) {
            if (c == 3 && m.alpha_bits == 0) {
                continue;
            }
            e[i][c] = expand(e[i][c], c == 3 ? m.alpha_bits : m.colour_bits, static_cast<int>(p[i]),
                             has_p);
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

// An end point as stored (a code per channel and its p-bit) and as it decodes (8 bits).
struct Endpoint {
    std::array<int, 4> code{}, value{255, 255, 255, 255};
    int p = 0;
};

enum class PBits { None, Unique, Shared };  // none, one per end point, one per subset

// How a mode stores one subset's end points: bits of colour and alpha (0: opaque) and
// p-bits.
struct Storage {
    int colour_bits, alpha_bits;
    PBits pbits;
};

// The code of `bits` (with p-bit p) that decodes nearest to x.
int nearest_code(float x, int bits, int p, bool has_p) {
    const int total = bits + (has_p ? 1 : 0);
    const float scaled = x * static_cast<float>((1 << total) - 1) / 255.0f;
    const int guess = static_cast<int>(std::lround(has_p ? (scaled - p) / 2.0f : scaled));
    int best = 0;
    float best_err = 1e30f;
    for (int c = guess - 1; c <= guess + 1; ++c) {
        const int k = std::clamp(c, 0, (1 << bits) - 1);
        const float d = std::fabs(static_cast<float>(expand(k, bits, p, has_p)) - x);
        if (d < best_err) {
            best_err = d;
            best = k;
        }
    }
    return best;
}

// One end point with p-bit p: codes, values and its squared error.
float quantize_with(const std::array<float, 4>& v, const Storage& s, int p, Endpoint& e) {
    const bool has_p = s.pbits != PBits::None;
    float err = 0.0f;
    for (int c = 0; c < 4; ++c) {
        const int bits = c < 3 ? s.colour_bits : s.alpha_bits;
        if (bits == 0) {
            e.value[c] = 255;
            continue;
        }
        e.code[c] = nearest_code(v[c], bits, p, has_p);
        e.value[c] = expand(e.code[c], bits, p, has_p);
        err += (e.value[c] - v[c]) * (e.value[c] - v[c]);
    }
    e.p = p;
    return err;
}

// A subset's pair of end points, p-bits chosen as the storage allows.
std::array<Endpoint, 2> quantize(const std::array<float, 4>& a, const std::array<float, 4>& b,
                                 const Storage& s) {
    std::array<Endpoint, 2> out;
    if (s.pbits == PBits::None) {
        quantize_with(a, s, 0, out[0]);
        quantize_with(b, s, 0, out[1]);
        return out;
    }
    if (s.pbits == PBits::Unique) {  // each end point its own best p-bit
        for (int k = 0; k < 2; ++k) {
            Endpoint zero, one;
            const float e0 = quantize_with(k == 0 ? a : b, s, 0, zero);
            const float e1 = quantize_with(k == 0 ? a : b, s, 1, one);
            out[k] = e0 <= e1 ? zero : one;
        }
        return out;
    }
    float best = 1e30f;
    for (int p = 0; p < 2; ++p) {  // shared: one p-bit for both
        std::array<Endpoint, 2> e;
        const float err = quantize_with(a, s, p, e[0]) + quantize_with(b, s, p, e[1]);
        if (err < best) {
            best = err;
            out = e;
        }
    }
    return out;
}

// The texels of one subset (`channels` of them counted: 3, or 4 with alpha) fitted with a
// line between two end points and `levels` weights: each texel's index and the error.
struct LineFit {
    std::array<Endpoint, 2> e;
    std::array<std::uint8_t, 16> index{};
    float err = 0.0f;
};

LineFit fit_line(const std::array<std::array<float, 4>, 16>& px, std::uint32_t mask, int channels,
                 const std::uint8_t* weights, int levels, const Storage& s) {
    std::array<float, 4> mean{};
    int n = 0;
    for (int t = 0; t < 16; ++t) {
        if ((mask >> t) & 1u) {
            for (int c = 0; c < channels; ++c) {
                mean[c] += px[t][c];
            }
            ++n;
        }
    }
    for (int c = 0; c < channels; ++c) {
        mean[c] /= static_cast<float>(std::max(n, 1));
    }
    float cov[4][4] = {};
    for (int t = 0; t < 16; ++t) {
        if ((mask >> t) & 1u) {
            for (int i = 0; i < channels; ++i) {
                for (int j = 0; j < channels; ++j) {
                    cov[i][j] += (px[t][i] - mean[i]) * (px[t][j] - mean[j]);
                }
            }
        }
    }
    std::array<float, 4> axis{1.0f, 1.0f, 1.0f, channels == 4 ? 1.0f : 0.0f};
    principal_axis(cov, channels, axis, 8);
    float lo = 0.0f, hi = 0.0f;
    for (int t = 0; t < 16; ++t) {
        if ((mask >> t) & 1u) {
            float d = 0.0f;
            for (int c = 0; c < channels; ++c) {
                d += (px[t][c] - mean[c]) * axis[c];
            }
            lo = std::min(lo, d);
            hi = std::max(hi, d);
        }
    }
    std::array<float, 4> fa{255, 255, 255, 255}, fb{255, 255, 255, 255};
    for (int c = 0; c < channels; ++c) {
        fa[c] = std::clamp(mean[c] + lo * axis[c], 0.0f, 255.0f);
        fb[c] = std::clamp(mean[c] + hi * axis[c], 0.0f, 255.0f);
    }
    auto assign = [&](const std::array<Endpoint, 2>& e, std::array<std::uint8_t, 16>& index) {
        std::array<std::array<float, 4>, 16> palette{};
        for (int k = 0; k < levels; ++k) {
            for (int c = 0; c < channels; ++c) {
                palette[k][c] =
                    static_cast<float>(interpolate(e[0].value[c], e[1].value[c], weights[k]));
            }
        }
        float total = 0.0f;
        for (int t = 0; t < 16; ++t) {
            if (((mask >> t) & 1u) == 0) {
                continue;
            }
            float best = 1e30f;
            for (int k = 0; k < levels; ++k) {
                float d = 0.0f;
                for (int c = 0; c < channels; ++c) {
                    const float x = palette[k][c] - px[t][c];
                    d += x * x;
                }
                if (d < best) {
                    best = d;
                    index[t] = static_cast<std::uint8_t>(k);
                }
            }
            total += best;
        }
        return total;
    };
    LineFit fit;
    fit.e = quantize(fa, fb, s);
    fit.err = assign(fit.e, fit.index);
    // Least squares for the end points given the indices, kept while it helps.
    for (int it = 0; it < 2 && fit.err > 0.0f; ++it) {
        float aa = 0, ab = 0, bb = 0;
        std::array<float, 4> ax{}, bx{};
        for (int t = 0; t < 16; ++t) {
            if (((mask >> t) & 1u) == 0) {
                continue;
            }
            const float w = weights[fit.index[t]] / 64.0f;
            aa += (1 - w) * (1 - w);
            ab += (1 - w) * w;
            bb += w * w;
            for (int c = 0; c < channels; ++c) {
                ax[c] += (1 - w) * px[t][c];
                bx[c] += w * px[t][c];
            }
        }
        const float det = aa * bb - ab * ab;
        if (std::fabs(det) < 1e-6f) {
            break;
        }
        for (int c = 0; c < channels; ++c) {
            fa[c] = std::clamp((bb * ax[c] - ab * bx[c]) / det, 0.0f, 255.0f);
            fb[c] = std::clamp((aa * bx[c] - ab * ax[c]) / det, 0.0f, 255.0f);
        }
        LineFit next;
        next.e = quantize(fa, fb, s);
        next.err = assign(next.e, next.index);
        if (next.err >= fit.err) {
            break;
        }
        fit = next;
    }
    return fit;
}

// An anchor texel's index has no top bit: swap the subset's end points when it would
// need one.
void fix_anchor(LineFit& f, std::uint32_t mask, int anchor, int levels) {
    if (f.index[anchor] < levels / 2) {
        return;
    }
    std::swap(f.e[0], f.e[1]);
    for (int t = 0; t < 16; ++t) {
        if ((mask >> t) & 1u) {
            f.index[t] = static_cast<std::uint8_t>(levels - 1 - f.index[t]);
        }
    }
}

// The block's squared error against the texels, and per channel where asked.
std::uint32_t squared_error(const unsigned char* block, const std::uint8_t* rgba,
                            std::array<std::uint32_t, 4>* per_channel) {
    std::array<std::uint8_t, 64> decoded{};
    decode_bc7_block(block, decoded.data());
    std::uint32_t err = 0;
    for (int i = 0; i < 64; ++i) {
        const int d = int{decoded[i]} - rgba[i];
        err += static_cast<std::uint32_t>(d * d);
        if (per_channel != nullptr) {
            (*per_channel)[i % 4] += static_cast<std::uint32_t>(d * d);
        }
    }
    return err;
}

constexpr Storage kMode5Colour{7, 0, PBits::None};

// The texels of subset `s` of a mode's pattern `partition`, as a mask.
std::uint32_t subset_mask(std::uint32_t subsets, std::uint32_t partition, std::uint32_t s) {
    std::uint32_t mask = 0;
    for (std::uint32_t t = 0; t < 16; ++t) {
        const std::uint32_t pattern = subsets == 2   ? kPartitions2[partition]
                                      : subsets == 3 ? kPartitions3[partition]
                                                     : 0u;
        mask |= (((pattern >> (2 * t)) & 3u) == s ? 1u : 0u) << t;
    }
    return mask;
}

// Modes 0-3, 6 and 7 (one line per subset, one set of indices): each subset fitted, the
// block written as the mode lays it out.
void pack_subsets(const std::array<std::array<float, 4>, 16>& px, int mode, std::uint32_t partition,
                  unsigned char* block) {
    const Mode& m = kModes[mode];
    const Storage storage{m.colour_bits, m.alpha_bits,
                          m.endpoint_pbits ? PBits::Unique
                          : m.shared_pbits ? PBits::Shared
                                           : PBits::None};
    const int channels = m.alpha_bits ? 4 : 3;
    const int levels = 1 << m.index_bits;
    std::array<LineFit, 3> fit;
    std::array<std::uint32_t, 3> mask{};
    std::array<int, 3> anchor{0, 0, 0};
    if (m.subsets == 2) {
        anchor[1] = kAnchor2[partition];
    } else if (m.subsets == 3) {
        anchor[1] = kAnchor3a[partition];
        anchor[2] = kAnchor3b[partition];
    }
    for (std::uint32_t s = 0; s < m.subsets; ++s) {
        mask[s] = subset_mask(m.subsets, partition, s);
        fit[s] = fit_line(px, mask[s], channels, weights(m.index_bits), levels, storage);
        fix_anchor(fit[s], mask[s], anchor[s], levels);
    }
    BlockBitWriter out(block);
    out.put(1u << mode, static_cast<std::uint32_t>(mode) + 1);
    out.put(partition, m.partition_bits);
    for (int c = 0; c < channels; ++c) {
        for (std::uint32_t s = 0; s < m.subsets; ++s) {
            for (const Endpoint& e : fit[s].e) {
                out.put(static_cast<std::uint32_t>(e.code[c]),
                        c < 3 ? m.colour_bits : m.alpha_bits);
            }
        }
    }
    for (std::uint32_t s = 0; s < m.subsets; ++s) {
        if (m.endpoint_pbits) {
            out.put(static_cast<std::uint32_t>(fit[s].e[0].p), 1);
            out.put(static_cast<std::uint32_t>(fit[s].e[1].p), 1);
        } else if (m.shared_pbits) {
            out.put(static_cast<std::uint32_t>(fit[s].e[0].p), 1);
        }
    }
    for (int t = 0; t < 16; ++t) {
        std::uint32_t s = 0;
        while (((mask[s] >> t) & 1u) == 0) {
            ++s;
        }
        const bool is_anchor = t == anchor[0] || (m.subsets > 1 && t == anchor[1]) ||
                               (m.subsets > 2 && t == anchor[2]);
        out.put(fit[s].index[t], m.index_bits - (is_anchor ? 1u : 0u));
    }
}

// Mode 5: RGB with 4 levels and a separate scalar (alpha, or the channel `rotation`
// swaps into alpha's place) with 4 levels of its own.
void pack_mode5(std::array<std::array<float, 4>, 16> px, int rotation, unsigned char* block) {
    if (rotation != 0) {
        for (auto& t : px) {
            std::swap(t[3], t[rotation - 1]);
        }
    }
    LineFit colour = fit_line(px, 0xFFFF, 3, kWeights2, 4, kMode5Colour);
    fix_anchor(colour, 0xFFFF, 0, 4);
    std::array<std::array<float, 4>, 16> alone{};
    for (int t = 0; t < 16; ++t) {
        alone[t][0] = px[t][3];
    }
    LineFit alpha = fit_line(alone, 0xFFFF, 1, kWeights2, 4, Storage{8, 0, PBits::None});
    fix_anchor(alpha, 0xFFFF, 0, 4);
    BlockBitWriter out(block);
    out.put(1u << 5, 6);
    out.put(static_cast<std::uint32_t>(rotation), 2);
    for (int c = 0; c < 3; ++c) {
        out.put(static_cast<std::uint32_t>(colour.e[0].code[c]), 7);
        out.put(static_cast<std::uint32_t>(colour.e[1].code[c]), 7);
    }
    out.put(static_cast<std::uint32_t>(alpha.e[0].code[0]), 8);
    out.put(static_cast<std::uint32_t>(alpha.e[1].code[0]), 8);
    for (int t = 0; t < 16; ++t) {
        out.put(colour.index[t], t == 0 ? 1 : 2);
    }
    for (int t = 0; t < 16; ++t) {
        out.put(alpha.index[t], t == 0 ? 1 : 2);
    }
}

// A 2-subset pattern for the block: texels on either side of the mean along the colours'
// principal axis are its own split, matched against each pattern's second subset by the
// number of texels that differ (either way round).
std::uint32_t best_partition(const std::array<std::array<float, 4>, 16>& px) {
    std::array<float, 3> mean{};
    for (const auto& t : px) {
        for (int c = 0; c < 3; ++c) {
            mean[c] += t[c] / 16.0f;
        }
    }
    float cov[4][4] = {};
    for (const auto& t : px) {
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                cov[i][j] += (t[i] - mean[i]) * (t[j] - mean[j]);
            }
        }
    }
    std::array<float, 4> axis{1.0f, 1.0f, 1.0f, 0.0f};
    principal_axis(cov, 3, axis, 6);
    std::uint32_t split = 0;
    for (int t = 0; t < 16; ++t) {
        const float d = (px[t][0] - mean[0]) * axis[0] + (px[t][1] - mean[1]) * axis[1] +
                        (px[t][2] - mean[2]) * axis[2];
        split |= (d > 0.0f ? 1u : 0u) << t;
    }
    // The eight nearest patterns, then the one whose two lines leave the least residual
    // (each subset's variance off its principal axis).
    std::array<std::pair<int, std::uint32_t>, 64> near{};
    for (std::uint32_t p = 0; p < 64; ++p) {
        std::uint32_t second = 0;
        for (int t = 0; t < 16; ++t) {
            second |= ((kPartitions2[p] >> (2 * t)) & 1u) << t;
        }
        const int d = std::popcount(second ^ split);
        near[p] = {std::min(d, 16 - d), p};
    }
    std::partial_sort(near.begin(), near.begin() + 8, near.end());
    std::uint32_t best = near[0].second;
    float best_residual = 1e30f;
    for (int k = 0; k < 8; ++k) {
        const std::uint32_t p = near[static_cast<std::size_t>(k)].second;
        float residual = 0.0f;
        for (std::uint32_t sub = 0; sub < 2; ++sub) {
            float sum[3] = {}, sq[3][3] = {};
            float n = 0.0f;
            for (int t = 0; t < 16; ++t) {
                if (((kPartitions2[p] >> (2 * t)) & 3u) != sub) {
                    continue;
                }
                n += 1.0f;
                for (int a = 0; a < 3; ++a) {
                    sum[a] += px[t][a];
                    for (int b = a; b < 3; ++b) {
                        sq[a][b] += px[t][a] * px[t][b];
                    }
                }
            }
            float c3[4][4] = {};
            for (int a = 0; a < 3; ++a) {
                for (int b = a; b < 3; ++b) {
                    c3[a][b] = c3[b][a] = sq[a][b] - sum[a] * sum[b] / n;
                }
            }
            std::array<float, 4> v{1.0f, 1.0f, 1.0f, 0.0f};
            const float lambda = principal_axis(c3, 3, v, 4);
            residual += c3[0][0] + c3[1][1] + c3[2][2] - lambda;
        }
        if (residual < best_residual) {
            best_residual = residual;
            best = p;
        }
    }
    return best;
}

// The pattern of `subsets` (2 or 3) that groups the texels as `subset` does (its labels
// in any order), or -1.
int matching_partition(std::uint32_t subsets, std::uint32_t subset, std::uint32_t patterns) {
    for (std::uint32_t p = 0; p < patterns; ++p) {
        std::array<int, 4> label{-1, -1, -1, -1};  // theirs to ours
        std::array<int, 4> used{-1, -1, -1, -1};
        bool same = true;
        for (int t = 0; t < 16 && same; ++t) {
            const std::uint32_t pattern = subsets == 2 ? kPartitions2[p] : kPartitions3[p];
            const int ours = static_cast<int>((pattern >> (2 * t)) & 3u);
            const int theirs = static_cast<int>((subset >> (2 * t)) & 3u);
            if (label[theirs] < 0 && used[ours] < 0) {
                label[theirs] = ours;
                used[ours] = theirs;
            }
            same = label[theirs] == ours;
        }
        if (same) {
            return static_cast<int>(p);
        }
    }
    return -1;
}

}  // namespace

void encode_bc7_block(const std::uint8_t* rgba, unsigned char* block, const Bc7Hint* hint) {
    std::array<std::array<float, 4>, 16> px{};
    bool opaque = true;
    for (int t = 0; t < 16; ++t) {
        for (int c = 0; c < 4; ++c) {
            px[t][c] = rgba[t * 4 + c];
        }
        opaque = opaque && rgba[t * 4 + 3] == 255;
    }
    pack_subsets(px, 6, 0, block);
    std::array<std::uint32_t, 4> channel_err{};
    std::uint32_t err = squared_error(block, rgba, &channel_err);
    unsigned char candidate[16];
    auto consider = [&]() {
        const std::uint32_t e = squared_error(candidate, rgba, nullptr);
        if (e < err) {
            err = e;
            std::memcpy(block, candidate, 16);
        }
    };
    // Mode 6 shares one p-bit between an end point's colour and alpha: an opaque block whose
    // colours want even end points gets alpha 254 (opaque black does). Mode 5 stores alpha
    // in 8 bits apart from 7-bit colour: opaque stays opaque, and solid colours at the ends
    // of the range are exact (texel report stability: bc7/solid-extremes).
    if (opaque && channel_err[3] != 0) {
        pack_mode5(px, 0, candidate);
        consider();
    }
    // The source's own structure first: its subsets as a BC7 pattern (modes 1 and 7 for
    // two, 2 and 0 for three, opaque), its separate channel as mode 5's rotation.
    if (hint != nullptr && err != 0) {
        if (hint->subsets == 2) {
            if (const int p = matching_partition(2, hint->pattern, 64); p >= 0) {
                pack_subsets(px, opaque ? 1 : 7, static_cast<std::uint32_t>(p), candidate);
                consider();
            }
        } else if (hint->subsets == 3 && opaque) {
            if (const int p = matching_partition(3, hint->pattern, 64); p >= 0) {
                pack_subsets(px, 2, static_cast<std::uint32_t>(p), candidate);
                consider();
                if (p < 16) {
                    pack_subsets(px, 0, static_cast<std::uint32_t>(p), candidate);
                    consider();
                }
            }
        }
        if (hint->separate >= 0) {
            pack_mode5(px, hint->separate == 3 ? 0 : hint->separate + 1, candidate);
            consider();
        }
    }
    // Blocks fitted worse than 2 steps per channel (RMS) also try two subsets (opaque
    // blocks) and mode 5 with the channel mode 6 fitted worst indexed apart.
    if (err <= 16 * 4 * 4) {
        return;
    }
    if (opaque) {
        pack_subsets(px, 1, best_partition(px), candidate);
        consider();
    }
    const auto worst =
        std::max_element(channel_err.begin(), channel_err.end()) - channel_err.begin();
    pack_mode5(px, worst == 3 ? 0 : static_cast<int>(worst) + 1, candidate);
    consider();
}

std::vector<unsigned char> encode_bc7(const std::uint8_t* rgba, std::uint32_t width,
                                      std::uint32_t height, std::span<const Bc7Hint> hints) {
    const std::uint32_t bw = (width + 3) / 4, bh = (height + 3) / 4;
    std::vector<unsigned char> out(std::size_t{bw} * bh * 16);
    // Rows of blocks, shared among the cores (each block alone: the same bytes however split).
    auto row = [&](std::size_t by_index) {
        const auto by = static_cast<std::uint32_t>(by_index);
        std::array<std::uint8_t, 64> texels{};
        for (std::uint32_t bx = 0; bx < bw; ++bx) {
            for (std::uint32_t y = 0; y < 4; ++y) {
                for (std::uint32_t x = 0; x < 4; ++x) {
                    const std::uint32_t sx = std::min(bx * 4 + x, width - 1);
                    const std::uint32_t sy = std::min(by * 4 + y, height - 1);
                    std::memcpy(&texels[(y * 4 + x) * 4], rgba + (std::size_t{sy} * width + sx) * 4,
                                4);
                }
            }
            const std::size_t b = std::size_t{by} * bw + bx;
            encode_bc7_block(texels.data(), out.data() + b * 16,
                             hints.empty() ? nullptr : &hints[b]);
        }
    };
    // A thread per 16 rows at most: a small image is not worth the start-up.
    parallel_for(bh, row, std::clamp<std::size_t>(hardware_threads(), 1, std::max(1u, bh / 16)));
    return out;
}

}  // namespace texel::image
