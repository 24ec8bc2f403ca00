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
    for (; i + 8 <= size; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, p + i, 8);
        m_state ^= w;
        m_state *= 0x100000001b3ull;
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
