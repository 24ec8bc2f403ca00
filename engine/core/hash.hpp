#pragma once
// 64-bit FNV-1a hashing for cache keys. Keys hashed as bytes must be plain structs with
// no padding (static_assert std::has_unique_object_representations at the key).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace texel {

class Hasher {
public:
    void bytes(const void* data, std::size_t size);
    void string(std::string_view s);  // length-prefixed, so ("ab","c") != ("a","bc")
    // Bulk data (pixels, files): eight bytes per step in four interleaved lanes, far faster
    // than bytes() and a different digest for the same bytes (length-prefixed; what is left
    // after the lanes' 32-byte blocks goes eight bytes, then a byte, at a time).
    void words(const void* data, std::size_t size);
    template <typename T>
    void value(const T& v) {
        static_assert(std::has_unique_object_representations_v<T>,
                      "hashed as bytes: the type must have no padding");
        bytes(&v, sizeof(T));
    }
    std::uint64_t digest() const { return m_state; }
    std::string hex() const;  // 16 lower-case hex digits

private:
    std::uint64_t m_state = 0xcbf29ce484222325ull;
};

std::uint64_t hash_bytes(const void* data, std::size_t size);

template <typename T>
std::uint64_t hash_value(const T& v) {
    Hasher h;
    h.value(v);
    return h.digest();
}

}  // namespace texel
