#pragma once
// What the ETC1S (BasisLZ) reader's parts share (image/etc1s.cpp reads the codebooks and
// tables, image/etc1s_slice.cpp decodes the slices): the bit reader, the Huffman tables,
// the codebooks. Not part of the interface: image/etc1s.hpp is.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace texel::image::etc1s_detail {

// Bits are read from each byte's least significant bit up; a field's first bit is its
// least significant. Reading past the end gives zeros and marks the reader.
class BitReader {
public:
    explicit BitReader(std::span<const unsigned char> bytes) : m_bytes(bytes) {}

    std::uint32_t bits(std::uint32_t n) {
        std::uint32_t v = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
            v |= bit() << i;
        }
        return v;
    }
    std::uint32_t bit() {
        if (m_at >= m_bytes.size() * 8) {
            m_past_end = true;
            return 0;
        }
        const std::uint32_t b = (m_bytes[m_at / 8] >> (m_at % 8)) & 1u;
        ++m_at;
        return b;
    }
    bool past_end() const { return m_past_end; }

private:
    std::span<const unsigned char> m_bytes;
    std::size_t m_at = 0;
    bool m_past_end = false;
};

constexpr std::uint32_t kMaxCodeBits = 16;
constexpr std::uint32_t kMaxSymbols = 1u << 14;

// A canonical Huffman code (Deflate's assignment: shorter codes first, equal lengths in
// symbol order), decoded a bit at a time with the code's first bit most significant.
class Huffman {
public:
    // From each symbol's code length (0: unused); an error for an over-subscribed set.
    Status build(const std::vector<std::uint8_t>& lengths, const std::string& what) {
        m_count.fill(0);
        for (std::uint8_t l : lengths) {
            ++m_count[l];
        }
        m_count[0] = 0;
        std::int64_t left = 1;
        for (std::uint32_t l = 1; l <= kMaxCodeBits; ++l) {
            left = left * 2 - m_count[l];
            if (left < 0) {
                return make_error(ErrorCode::ParseError,
                                  what + ": its code lengths are over-subscribed");
            }
        }
        if (left == (std::int64_t{1} << kMaxCodeBits)) {
            return make_error(ErrorCode::ParseError, what + ": no symbol has a code");
        }
        std::array<std::uint32_t, kMaxCodeBits + 2> offset{};
        for (std::uint32_t l = 1; l <= kMaxCodeBits; ++l) {
            offset[l + 1] = offset[l] + m_count[l];
        }
        m_symbols.assign(offset[kMaxCodeBits + 1], 0);
        for (std::uint32_t s = 0; s < lengths.size(); ++s) {
            if (lengths[s] != 0) {
                m_symbols[offset[lengths[s]]++] = static_cast<std::uint16_t>(s);
            }
        }
        return ok_status();
    }

    // The next symbol, or -1 for a code that names none.
    int decode(BitReader& in) const {
        std::uint32_t code = 0, first = 0, index = 0;
        for (std::uint32_t l = 1; l <= kMaxCodeBits; ++l) {
            code |= in.bit();
            const std::uint32_t n = m_count[l];
            if (code - first < n) {
                return m_symbols[index + code - first];
            }
            index += n;
            first = (first + n) << 1;
            code <<= 1;
        }
        return -1;
    }

private:
    std::array<std::uint32_t, kMaxCodeBits + 1> m_count{};
    std::vector<std::uint16_t> m_symbols;
};

inline Error bad(const std::string& what, const std::string& why) {
    return make_error(ErrorCode::ParseError, what + ": " + why);
}

struct Endpoint {
    std::array<std::uint8_t, 3> color5{};
    std::uint8_t inten = 0;
};
using Selector = std::array<std::uint8_t, 4>;  // a byte per row, 2 bits per texel

struct Codebooks {
    std::vector<Endpoint> endpoints;
    std::vector<Selector> selectors;
    Huffman endpoint_pred, delta_endpoint, selector, selector_run;
    std::uint32_t history_size = 0;
};

// Section 10.2: a value in chunks of `chunk` bits, each followed by a continue flag.
std::uint32_t read_vlc(BitReader& in, std::uint32_t chunk);

// Section 10.3: one slice's blocks into `out` (8 bytes each, `stride` bytes apart).
Status decode_slice(std::span<const unsigned char> bytes, const Codebooks& cb, std::uint32_t bx,
                    std::uint32_t by, unsigned char* out, std::size_t stride,
                    const std::string& what);

}  // namespace texel::image::etc1s_detail
