// libFuzzer target: texel batch job lists (parse_jobs): the JSON, the list's bounds and
// every key's type and range, as `texel batch FILE` reads them.
#include <cstdint>
#include <string>

#include "texel/jobs.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    auto jobs = texel::cli::parse_jobs(std::string(reinterpret_cast<const char*>(data), size));
    (void)jobs;
    return 0;
}
