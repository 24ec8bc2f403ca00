// texel: offscreen renderer CLI. See `texel --help`.
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "texel/cli_options.hpp"
#include "texel/commands.hpp"

namespace {

// Large allocations (decoded textures, staging buffers, the CPU driver's device memory)
// backed by transparent huge pages: the first touch of each 4 KiB page is what a
// single-shot render spends much of its time on (DamagedHelmet, 512^2, warm caches:
// 0.98 s -> 0.5-0.7 s on the development machine). glibc reads its tunables only at
// start-up, so the process starts itself once more with glibc.malloc.hugetlb=1 (a few
// milliseconds: texel links few libraries). TEXEL_HUGE_PAGES=0, a GLIBC_TUNABLES that
// already names the tunable, or a failed exec leaves the process as it is.
void start_with_huge_pages(char** argv) {
    const char* off = std::getenv("TEXEL_HUGE_PAGES");
    if (off && std::strcmp(off, "0") == 0) {
        return;
    }
    const char* tunables = std::getenv("GLIBC_TUNABLES");
    std::string value = tunables ? tunables : "";
    if (value.find("glibc.malloc.hugetlb") != std::string::npos) {
        return;
    }
    if (!value.empty()) {
        value += ':';
    }
    value += "glibc.malloc.hugetlb=1";
    if (::setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) {
        return;
    }
    ::execv("/proc/self/exe", argv);
    // Still here: the exec failed; go on without. The environment keeps the tunable, so a
    // child texel starts no second attempt.
}

}  // namespace

int main(int argc, char** argv) {
    start_with_huge_pages(argv);
    return texel::cli::run(texel::cli::parse_command_line(argc, argv));
}
