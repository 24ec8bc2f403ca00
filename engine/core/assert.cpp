#include "core/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace texel::detail {

void assert_failed(const char* expr, const char* message, const char* file, int line) {
    std::fprintf(stderr, "texel: internal error: assertion '%s' failed at %s:%d: %s\n", expr, file,
                 line, message);
    std::fflush(stderr);
    std::abort();
}

}  // namespace texel::detail
