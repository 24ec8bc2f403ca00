// The BC6H UFLOAT encoder (image/bc6h.hpp): end points fitted in the half floats' bits,
// every candidate mode quantized, indexed and decoded exactly as decode_bc6h_block does,
// and the block nearest its texels kept.
#include <glm/gtc/packing.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "image/bc6h.hpp"
#include "image/bc6h_tables.hpp"
#include "image/bc7.hpp"
#include "image/block_bits.hpp"
#include "image/block_grid.hpp"

namespace texel::image {
namespace {

using namespace bc6h_detail;

using Vec3 = std::array<double, 3>;
using Texels = std::array<std::array<int, 3>, 16>;  // half bits, 0 .. 0x7BFF
// [subset][end point][channel], 16-bit interpolation values or quantized end points.
using Ends = std::array<std::array<std::array<int, 3>, 2>, 2>;

constexpr int kLargestHalf = 0x7BFF;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// What the interpolation must give for texel value `t` to finish as `t` (finish: x 31/64).
double interpolation_target(int t) {
    return (t * 64.0 + 31.0) / 31.0;
}

std::uint16_t half_bits(float v) {
    if (!(v > 0.0f)) {
        return 0;  // negative, zero and NaN
    }
    return static_cast<std::uint16_t>(
        std::min<int>(glm::packHalf1x16(std::min(v, 65504.0f)) & 0x7FFF, kLargestHalf));
}

// The end point of `bits` whose 16-bit value lies nearest `q`.
int quantize(double q, int bits) {
    const int top = (1 << bits) - 1;
    const int guess = std::clamp(static_cast<int>(std::lround(q * top / 65535.0)), 0, top);
    int best = guess;
    for (int v = std::max(0, guess - 1); v <= std::min(top, guess + 1); ++v) {
        if (std::abs(unquantize(v, bits, false) - q) <
            std::abs(unquantize(best, bits, false) - q)) {
            best = v;
        }
    }
    return best;
}

// A subset's line through its texels' interpolation targets: the two ends of their
// spread along the principal axis (15 power iterations of the covariance).
std::array<Vec3, 2> fit_line(const Texels& t, std::uint32_t pattern, std::uint32_t subset,
                             double* residual) {
    Vec3 mean{};
    int n = 0;
    for (int i = 0; i < 16; ++i) {
        if (((pattern >> (2 * i)) & 3u) == subset) {
            for (int c = 0; c < 3; ++c) {
                mean[c] += interpolation_target(t[i][c]);
            }
            ++n;
        }
    }
    for (double& m : mean) {
        m /= std::max(n, 1);
    }
    std::array<std::array<double, 3>, 3> cov{};
    for (int i = 0; i < 16; ++i) {
        if (((pattern >> (2 * i)) & 3u) == subset) {
            for (int a = 0; a < 3; ++a) {
                for (int b = 0; b < 3; ++b) {
                    cov[a][b] += (interpolation_target(t[i][a]) - mean[a]) *
                                 (interpolation_target(t[i][b]) - mean[b]);
                }
            }
        }
    }
    Vec3 axis{1.0, 1.0, 1.0};
    for (int k = 0; k < 15; ++k) {
        Vec3 next{};
        for (int a = 0; a < 3; ++a) {
            next[a] = cov[a][0] * axis[0] + cov[a][1] * axis[1] + cov[a][2] * axis[2];
        }
        const double len = std::sqrt(next[0] * next[0] + next[1] * next[1] + next[2] * next[2]);
        if (!(len > 1e-12)) {
            break;
        }
        axis = {next[0] / len, next[1] / len, next[2] / len};
    }
    const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    axis = {axis[0] / len, axis[1] / len, axis[2] / len};
    double lo = 0.0, hi = 0.0, off_line = 0.0;
    for (int i = 0; i < 16; ++i) {
        if (((pattern >> (2 * i)) & 3u) == subset) {
            double along = 0.0, square = 0.0;
            for (int c = 0; c < 3; ++c) {
                const double d = interpolation_target(t[i][c]) - mean[c];
                along += d * axis[c];
                square += d * d;
            }
            lo = std::min(lo, along);
            hi = std::max(hi, along);
            off_line += std::max(0.0, square - along * along);
        }
    }
    if (residual != nullptr) {
        *residual += off_line;
    }
    std::array<Vec3, 2> ends{};
    for (int c = 0; c < 3; ++c) {
        ends[0][c] = std::clamp(mean[c] + axis[c] * lo, 0.0, 65535.0);
        ends[1][c] = std::clamp(mean[c] + axis[c] * hi, 0.0, 65535.0);
    }
    return ends;
}

struct Candidate {
    double error = kInfinity;
    std::array<std::uint8_t, 16> indices{};
};

// Each texel's nearest weight between its subset's end points (unquantized), and the
// squared error in half bits.
Candidate choose_indices(const Texels& t, const Ends& e, std::uint32_t pattern, bool two) {
    const std::uint8_t* weights = two ? kWeights3 : kWeights4;
    const int count = two ? 8 : 16;
    Candidate out;
    out.error = 0.0;
    for (int i = 0; i < 16; ++i) {
        const std::uint32_t s = (pattern >> (2 * i)) & 1u;
        double best = kInfinity;
        for (int k = 0; k < count; ++k) {
            double err = 0.0;
            for (int c = 0; c < 3; ++c) {
                const int w = weights[k];
                const int v = finish((e[s][0][c] * (64 - w) + e[s][1][c] * w + 32) >> 6, false);
                err += static_cast<double>(v - t[i][c]) * (v - t[i][c]);
            }
            if (err < best) {
                best = err;
                out.indices[i] = static_cast<std::uint8_t>(k);
            }
        }
        out.error += best;
    }
    return out;
}

// Quantized end points `q` (mode m's bits) unquantized for choose_indices.
Ends unquantized(const Ends& q, int bits) {
    Ends e{};
    for (int s = 0; s < 2; ++s) {
        for (int k = 0; k < 2; ++k) {
            for (int c = 0; c < 3; ++c) {
                e[s][k][c] = unquantize(q[s][k][c], bits, false);
            }
        }
    }
    return e;
}

// Mode m's 5-bit (2-bit for modes 0 and 1) code.
std::uint32_t mode_code(int m) {
    if (m < 2) {
        return static_cast<std::uint32_t>(m);
    }
    for (std::uint32_t code = 2; code < 32; ++code) {
        if (kModeOfCode[code] == m) {
            return code;
        }
    }
    return 0;
}

// Mode m with `partition` (two-subset modes) and end points `ends` (interpolation values):
// the block written into `block` and its error, or infinity when the end points do not fit
// the mode's deltas.
// `chosen`: the indices as picked for `ends` in their order (before any swap), for refit.
double try_mode(const Texels& t, int m, std::uint32_t partition,
                const std::array<std::array<Vec3, 2>, 2>& ends, unsigned char* block,
                std::array<std::uint8_t, 16>& chosen) {
    const Mode& mode = kModes[m];
    const bool two = m < 10;
    const int bits = mode.endpoint_bits;
    const std::uint32_t pattern = two ? bc7_partition2(partition) : 0;
    const std::uint32_t anchor = two ? bc7_anchor2(partition) : 0;
    Ends q{};
    for (int s = 0; s < (two ? 2 : 1); ++s) {
        for (int k = 0; k < 2; ++k) {
            for (int c = 0; c < 3; ++c) {
                q[s][k][c] = quantize(ends[s][k][c], bits);
            }
        }
    }
    Candidate picked = choose_indices(t, unquantized(q, bits), pattern, two);
    chosen = picked.indices;
    // The anchor texels' indices must have their top bit clear: swap a subset's ends.
    const int top = two ? 4 : 8;
    for (std::uint32_t s = 0; s < (two ? 2u : 1u); ++s) {
        if (picked.indices[s == 0 ? 0 : anchor] >= top) {
            std::swap(q[s][0], q[s][1]);
            for (int i = 0; i < 16; ++i) {
                if (((pattern >> (2 * i)) & 1u) == s) {
                    picked.indices[i] = static_cast<std::uint8_t>(2 * top - 1 - picked.indices[i]);
                }
            }
        }
    }
    std::array<std::array<int, 4>, 3> fields{};  // [channel][end point], as stored
    const int mask = (1 << bits) - 1;
    for (int c = 0; c < 3; ++c) {
        fields[c][0] = q[0][0][c];
        for (int k = 1; k < (two ? 4 : 2); ++k) {
            const int v = q[k / 2][k % 2][c];
            if (!mode.transformed) {
                fields[c][k] = v;
                continue;
            }
            const int delta = v - q[0][0][c], limit = 1 << (mode.delta_bits[c] - 1);
            if (delta < -limit || delta >= limit) {
                return kInfinity;
            }
            fields[c][k] = delta & ((1 << mode.delta_bits[c]) - 1) & mask;
        }
    }
    BlockBitWriter out(block);
    out.put(mode_code(m), m < 2 ? 2 : 5);
    for (std::uint32_t i = 0; i < kHeaderBits[m]; ++i) {
        const std::uint32_t field = kHeaders[m][i] >> 4, bit = kHeaders[m][i] & 15u;
        const std::uint32_t v =
            field == 12 ? partition : static_cast<std::uint32_t>(fields[field / 4][field % 4]);
        out.put((v >> bit) & 1u, 1);
    }
    const std::uint32_t index_bits = two ? 3 : 4;
    for (std::uint32_t i = 0; i < 16; ++i) {
        out.put(picked.indices[i], index_bits - (i == 0 || (two && i == anchor) ? 1 : 0));
    }
    return picked.error;
}

// The end points that fit `indices` best by least squares, per subset and channel.
std::array<std::array<Vec3, 2>, 2> refit(const Texels& t, const std::array<std::uint8_t, 16>& idx,
                                         std::uint32_t pattern, bool two,
                                         std::array<std::array<Vec3, 2>, 2> ends) {
    const std::uint8_t* weights = two ? kWeights3 : kWeights4;
    for (std::uint32_t s = 0; s < (two ? 2u : 1u); ++s) {
        double aa = 0, ab = 0, bb = 0;
        Vec3 ax{}, bx{};
        for (int i = 0; i < 16; ++i) {
            if (((pattern >> (2 * i)) & 1u) != s) {
                continue;
            }
            const double w = weights[idx[i]] / 64.0;
            aa += (1 - w) * (1 - w);
            ab += (1 - w) * w;
            bb += w * w;
            for (int c = 0; c < 3; ++c) {
                ax[c] += (1 - w) * interpolation_target(t[i][c]);
                bx[c] += w * interpolation_target(t[i][c]);
            }
        }
        const double det = aa * bb - ab * ab;
        if (std::abs(det) < 1e-9) {
            continue;
        }
        for (int c = 0; c < 3; ++c) {
            ends[s][0][c] = std::clamp((ax[c] * bb - bx[c] * ab) / det, 0.0, 65535.0);
            ends[s][1][c] = std::clamp((bx[c] * aa - ax[c] * ab) / det, 0.0, 65535.0);
        }
    }
    return ends;
}

// The best of modes [first, last] for `partition` (two-subset modes) into `block`, each
// mode's end points refitted once to the indices it chose; the squared error.
double best_of_modes(const Texels& t, int first, int last, std::uint32_t partition,
                     unsigned char* block) {
    const bool two = first < 10;
    const std::uint32_t pattern = two ? bc7_partition2(partition) : 0;
    std::array<std::array<Vec3, 2>, 2> line{};
    line[0] = fit_line(t, pattern, 0, nullptr);
    if (two) {
        line[1] = fit_line(t, pattern, 1, nullptr);
    }
    double best = kInfinity;
    std::array<unsigned char, 16> trial{};
    std::array<std::uint8_t, 16> chosen{};
    for (int m = first; m <= last; ++m) {
        auto ends = line;
        for (int pass = 0; pass < 2; ++pass) {
            const double err = try_mode(t, m, partition, ends, trial.data(), chosen);
            if (err < best) {
                best = err;
                std::copy(trial.begin(), trial.end(), block);
            }
            if (err == kInfinity) {
                break;
            }
            ends = refit(t, chosen, pattern, two, ends);
        }
    }
    return best;
}

// The three partitions whose subsets lie nearest their principal lines.
constexpr std::size_t kPartitionsTried = 3;
std::array<std::uint32_t, kPartitionsTried> nearest_partitions(const Texels& t) {
    std::array<std::pair<double, std::uint32_t>, 32> ranked{};
    for (std::uint32_t p = 0; p < 32; ++p) {
        double residual = 0.0;
        (void)fit_line(t, bc7_partition2(p), 0, &residual);
        (void)fit_line(t, bc7_partition2(p), 1, &residual);
        ranked[p] = {residual, p};
    }
    std::partial_sort(ranked.begin(), ranked.begin() + kPartitionsTried, ranked.end());
    std::array<std::uint32_t, kPartitionsTried> out{};
    for (std::size_t i = 0; i < kPartitionsTried; ++i) {
        out[i] = ranked[i].second;
    }
    return out;
}

}  // namespace

void encode_bc6h_block(const std::uint16_t* rgb, unsigned char* block) {
    Texels t{};
    for (int i = 0; i < 16; ++i) {
        for (int c = 0; c < 3; ++c) {
            const int v = rgb[i * 3 + c];
            t[i][c] = (v & 0x8000) != 0 || (v & 0x7C00) == 0x7C00
                          ? ((v & 0x8000) == 0 && (v & 0x3FF) == 0 ? kLargestHalf : 0)
                          : v;
        }
    }
    // Values more than 17 stops below the block's brightest count as that floor: no mode
    // interpolates across more contrast, and without it a zero beside a sun takes the
    // end points from the sun (a block's line runs through the half floats' bits).
    int brightest = 0;
    for (const auto& texel : t) {
        brightest = std::max({brightest, texel[0], texel[1], texel[2]});
    }
    const int floor = std::max(0, brightest - 17 * 1024);
    for (auto& texel : t) {
        for (int& v : texel) {
            v = std::max(v, floor);
        }
    }
    double best = best_of_modes(t, 10, 13, 0, block);
    constexpr double kTwoSubsetsAbove = 4.0 * 4.0 * 48.0;  // 4 steps RMS over 48 values
    if (best <= kTwoSubsetsAbove) {
        return;
    }
    std::array<unsigned char, 16> trial{};
    for (std::uint32_t p : nearest_partitions(t)) {
        const double err = best_of_modes(t, 0, 9, p, trial.data());
        if (err < best) {
            best = err;
            std::copy(trial.begin(), trial.end(), block);
        }
    }
}

std::vector<unsigned char> encode_bc6h(const Image& image) {
    std::vector<unsigned char> out(std::size_t{(image.width() + 3) / 4} *
                                   ((image.height() + 3) / 4) * 16);
    const std::uint32_t channels = image.channels();
    for_each_block(image.width(), image.height(), [&](std::size_t b, const BlockTexels& at) {
        std::array<std::uint16_t, 48> texels{};
        for (std::uint32_t i = 0; i < 16; ++i) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                // Grey images repeat their one channel; two-channel ones leave B 0.
                const std::uint32_t from = channels == 1 ? 0 : c;
                const float v = from < channels ? image.get(at[i].first, at[i].second, from) : 0.0f;
                texels[i * 3 + c] = half_bits(v);
            }
        }
        encode_bc6h_block(texels.data(), out.data() + b * 16);
    });
    return out;
}

}  // namespace texel::image
