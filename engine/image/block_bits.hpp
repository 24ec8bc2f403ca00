#pragma once
// The bits of a 128-bit texture block (BC6H, BC7), least significant first: fields are
// read and written in stream order, each field's first bit its least significant.

#include <cstdint>
#include <cstring>

namespace texel::image {

class BlockBitReader {
public:
    explicit BlockBitReader(const unsigned char* block) { std::memcpy(m_b, block, 16); }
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

class BlockBitWriter {
public:
    explicit BlockBitWriter(unsigned char* block) : m_b(block) { std::memset(block, 0, 16); }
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

}  // namespace texel::image
