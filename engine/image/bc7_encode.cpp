// The BC7 encoder (declared in image/bc7.hpp): each block fitted in the modes that suit it,
// the least error kept; blocks shared among the cores.
#include "image/bc7.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "image/bc7_tables.hpp"
#include "image/block_bits.hpp"
#include "image/block_grid.hpp"

namespace texel::image {
using namespace bc7_detail;  // the shared tables (bc7_tables.hpp)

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

using Texels = std::array<std::array<float, 4>, 16>;

// The subset's end points along its principal axis: its mean, and the extremes of its
// texels' projections on the axis (clamped to the channel range).
void principal_endpoints(const Texels& px, std::uint32_t mask, int channels,
                         std::array<float, 4>& fa, std::array<float, 4>& fb) {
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
    for (int c = 0; c < channels; ++c) {
        fa[c] = std::clamp(mean[c] + lo * axis[c], 0.0f, 255.0f);
        fb[c] = std::clamp(mean[c] + hi * axis[c], 0.0f, 255.0f);
    }
}

// Each texel of the subset given the nearest of the `levels` colours between `e`: its
// index, and the summed squared error.
float assign_indices(const Texels& px, std::uint32_t mask, int channels,
                     const std::uint8_t* weights, int levels, const std::array<Endpoint, 2>& e,
                     std::array<std::uint8_t, 16>& index) {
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
}

LineFit fit_line(const Texels& px, std::uint32_t mask, int channels, const std::uint8_t* weights,
                 int levels, const Storage& s) {
    std::array<float, 4> fa{255, 255, 255, 255}, fb{255, 255, 255, 255};
    principal_endpoints(px, mask, channels, fa, fb);
    LineFit fit;
    fit.e = quantize(fa, fb, s);
    fit.err = assign_indices(px, mask, channels, weights, levels, fit.e, fit.index);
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
        next.err = assign_indices(px, mask, channels, weights, levels, next.e, next.index);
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
    std::vector<unsigned char> out(std::size_t{(width + 3) / 4} * ((height + 3) / 4) * 16);
    for_each_block(width, height, [&](std::size_t b, const BlockTexels& at) {
        std::array<std::uint8_t, 64> texels{};
        for (std::uint32_t i = 0; i < 16; ++i) {
            std::memcpy(&texels[i * 4],
                        rgba + (std::size_t{at[i].second} * width + at[i].first) * 4, 4);
        }
        encode_bc7_block(texels.data(), out.data() + b * 16, hints.empty() ? nullptr : &hints[b]);
    });
    return out;
}

}  // namespace texel::image
