#pragma once
// TEXEL_ASSERT checks invariants. It stays on in every build type (Release included):
// a broken invariant in a renderer produces silently wrong pictures otherwise.

namespace texel::detail {
[[noreturn]] void assert_failed(const char* expr, const char* message, const char* file, int line);
}

#define TEXEL_ASSERT(expr, message)                                             \
    do {                                                                        \
        if (!(expr)) {                                                          \
            ::texel::detail::assert_failed(#expr, message, __FILE__, __LINE__); \
        }                                                                       \
    } while (false)
