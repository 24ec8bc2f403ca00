#include "image/bc6h.hpp"

#include <algorithm>
#include <array>
#include <cstring>

#include "image/bc6h_tables.hpp"
#include "image/bc7.hpp"
#include "image/block_bits.hpp"

namespace texel::image {

using namespace bc6h_detail;

void decode_bc6h_block(const unsigned char* block, bool is_signed, std::uint16_t* rgb) {
    const int mode = kModeOfCode[block[0] & 31];
    if (mode < 0) {
        std::memset(rgb, 0, 48 * sizeof(std::uint16_t));
        return;
    }
    const Mode& m = kModes[mode];
    BlockBitReader in(block);
    in.get(mode < 2 ? 2 : 5);
    std::array<std::array<int, 4>, 3> e{};  // [channel][endpoint]
    std::uint32_t partition = 0;
    for (std::uint32_t i = 0; i < kHeaderBits[mode]; ++i) {
        const std::uint32_t field = kHeaders[mode][i] >> 4, bit = kHeaders[mode][i] & 15u;
        const std::uint32_t v = in.get(1) << bit;
        if (field == 12) {
            partition |= v;
        } else {
            e[field / 4][field % 4] |= static_cast<int>(v);
        }
    }
    const bool two = mode < 10;
    const int endpoints = two ? 4 : 2;
    for (int c = 0; c < 3; ++c) {
        if (is_signed) {
            e[c][0] = sign_extend(e[c][0], m.endpoint_bits);
        }
        for (int k = 1; k < endpoints; ++k) {
            if (m.transformed) {
                const int delta = sign_extend(e[c][k], m.delta_bits[c]);
                const int v = (e[c][0] + delta) & ((1 << m.endpoint_bits) - 1);
                e[c][k] = is_signed ? sign_extend(v, m.endpoint_bits) : v;
            } else if (is_signed) {
                e[c][k] = sign_extend(e[c][k], m.endpoint_bits);
            }
        }
        for (int k = 0; k < endpoints; ++k) {
            e[c][k] = unquantize(e[c][k], m.endpoint_bits, is_signed);
        }
    }
    const std::uint32_t pattern = two ? bc7_partition2(partition) : 0;
    const std::uint32_t anchor = two ? bc7_anchor2(partition) : 0;
    const std::uint32_t index_bits = two ? 3 : 4;
    const std::uint8_t* weights = two ? kWeights3 : kWeights4;
    for (std::uint32_t t = 0; t < 16; ++t) {
        const std::uint32_t s = (pattern >> (2 * t)) & 1u;
        const std::uint32_t w =
            weights[in.get(index_bits - (t == 0 || (two && t == anchor) ? 1 : 0))];
        for (int c = 0; c < 3; ++c) {
            const int a = e[c][2 * s], b = e[c][2 * s + 1];
            rgb[t * 3 + c] = finish(
                (a * (64 - static_cast<int>(w)) + b * static_cast<int>(w) + 32) >> 6, is_signed);
        }
    }
}

}  // namespace texel::image
