#include "image/bc7.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "image/bc7_tables.hpp"
#include "image/block_bits.hpp"

namespace texel::image {
using namespace bc7_detail;  // the shared tables (bc7_tables.hpp)

std::uint32_t bc7_partition2(std::uint32_t index) {
    return kPartitions2[index & 63];
}
std::uint32_t bc7_anchor2(std::uint32_t index) {
    return kAnchor2[index & 63];
}
std::uint32_t bc7_partition3(std::uint32_t index) {
    return kPartitions3[index & 63];
}

namespace {

using Endpoints = std::array<std::array<int, 4>, 6>;

// The mode's endpoints (colour, alpha, p-bits) read and expanded to 8 bits.
Endpoints read_endpoints(BlockBitReader& in, const Mode& m) {
    const std::uint32_t n = 2u * m.subsets;
    Endpoints e{};
    for (int c = 0; c < 3; ++c) {
        for (std::uint32_t i = 0; i < n; ++i) {
            e[i][c] = static_cast<int>(in.get(m.colour_bits));
        }
    }
    for (std::uint32_t i = 0; i < n; ++i) {
        e[i][3] = m.alpha_bits ? static_cast<int>(in.get(m.alpha_bits)) : 255;
    }
    std::array<std::uint32_t, 6> p{};
    const bool has_p = m.endpoint_pbits || m.shared_pbits;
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
    return e;
}

std::uint32_t subset_of(const Mode& m, std::uint32_t partition, std::uint32_t t) {
    if (m.subsets == 1) {
        return 0;
    }
    const std::uint32_t pattern =
        m.subsets == 2 ? kPartitions2[partition] : kPartitions3[partition];
    return (pattern >> (2 * t)) & 3u;
}

// Whether texel t is an anchor of its subset (its index has one bit less).
bool is_anchor(const Mode& m, std::uint32_t partition, std::uint32_t t) {
    if (t == 0) {
        return true;
    }
    if (m.subsets == 2) {
        return t == kAnchor2[partition];
    }
    return m.subsets == 3 && (t == kAnchor3a[partition] || t == kAnchor3b[partition]);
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
    BlockBitReader in(block);
    in.get(mode + 1);
    const std::uint32_t partition = in.get(m.partition_bits);
    const std::uint32_t rotation = in.get(m.rotation_bits);
    const std::uint32_t selection = in.get(m.selection_bits);
    const Endpoints e = read_endpoints(in, m);
    std::array<std::uint32_t, 16> index{}, index2{};
    for (std::uint32_t t = 0; t < 16; ++t) {
        index[t] = in.get(m.index_bits - (is_anchor(m, partition, t) ? 1 : 0));
    }
    if (m.index2_bits) {
        for (std::uint32_t t = 0; t < 16; ++t) {
            index2[t] = in.get(m.index2_bits - (t == 0 ? 1 : 0));
        }
    }
    for (std::uint32_t t = 0; t < 16; ++t) {
        const std::uint32_t s = subset_of(m, partition, t);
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

}  // namespace texel::image
