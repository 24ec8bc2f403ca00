#include "core/hash.hpp"

#include <cstdio>
#include <cstring>

namespace texel {

void Hasher::bytes(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) {
        m_state ^= p[i];
        m_state *= 0x100000001b3ull;
    }
}

void Hasher::words(const void* data, std::size_t size) {
    const std::uint64_t n = size;
    bytes(&n, sizeof n);
    const auto* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    constexpr std::uint64_t kPrime = 0x100000001b3ull;
    if (size >= 32) {
        // Four lanes, each its own chain of the step below, so that one step's multiply
        // need not wait for the last one's (about four times the throughput of one chain on
        // a large file); each lane starts from its own seed and they are folded in order.
        std::uint64_t lane[4];
        for (std::uint64_t k = 0; k < 4; ++k) {
            lane[k] = m_state ^ (0x9e3779b97f4a7c15ull * (k + 1));
        }
        for (; i + 32 <= size; i += 32) {
            for (std::size_t k = 0; k < 4; ++k) {
                std::uint64_t w;
                std::memcpy(&w, p + i + 8 * k, 8);
                lane[k] ^= w;
                lane[k] *= kPrime;
                lane[k] ^= lane[k] >> 29;
            }
        }
        bytes(lane, sizeof lane);
    }
    for (; i + 8 <= size; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, p + i, 8);
        m_state ^= w;
        m_state *= kPrime;
        m_state ^= m_state >> 29;  // fold the high bits down, which the multiply never reaches
    }
    bytes(p + i, size - i);
}

void Hasher::string(std::string_view s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof n);
    bytes(s.data(), s.size());
}

std::string Hasher::hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(m_state));
    return buf;
}

std::uint64_t hash_bytes(const void* data, std::size_t size) {
    Hasher h;
    h.bytes(data, size);
    return h.digest();
}

}  // namespace texel
