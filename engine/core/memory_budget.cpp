#include "core/memory_budget.hpp"

#include <unistd.h>

#include <cctype>
#include <cmath>
#include <cstdio>

namespace texel {

std::uint64_t physical_memory_bytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long page = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0
               ? static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page)
               : 0;
}

std::uint64_t default_memory_budget() {
    const std::uint64_t physical = physical_memory_bytes();
    return physical ? physical / 2 : 8ull << 30;
}

Result<std::uint64_t> parse_byte_size(const std::string& text, const std::string& option) {
    const auto bad = [&] {
        return make_error(ErrorCode::InvalidArgument,
                          option + " " + text.substr(0, 40) +
                              ": expected a size such as 512M, 4G or 1.5GiB (bytes without a "
                              "suffix)");
    };
    std::size_t end = 0;
    double value = 0.0;
    try {
        value = std::stod(text, &end);
    } catch (const std::exception&) {
        return bad();
    }
    if (!std::isfinite(value) || value <= 0.0 || text.empty() ||
        !std::isdigit(static_cast<unsigned char>(text[0]))) {
        return bad();
    }
    std::string unit = text.substr(end);
    for (const char* tail : {"iB", "B"}) {
        const std::string t = tail;
        if (unit.size() >= t.size() && unit.compare(unit.size() - t.size(), t.size(), t) == 0 &&
            (unit.size() > t.size() || t == "B")) {
            unit.resize(unit.size() - t.size());
            break;
        }
    }
    double scale = 1.0;
    if (unit == "K" || unit == "k") {
        scale = 1024.0;
    } else if (unit == "M") {
        scale = 1024.0 * 1024.0;
    } else if (unit == "G") {
        scale = 1024.0 * 1024.0 * 1024.0;
    } else if (unit == "T") {
        scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
    } else if (!unit.empty()) {
        return bad();
    }
    const double bytes = value * scale;
    if (bytes < 1.0 || bytes > 9.2e18) {
        return bad();
    }
    return static_cast<std::uint64_t>(bytes);
}

Result<std::uint64_t> memory_budget(const std::string& max_memory) {
    if (max_memory.empty()) {
        return default_memory_budget();
    }
    return parse_byte_size(max_memory, "--max-memory");
}

std::string format_bytes(std::uint64_t bytes) {
    const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
    if (bytes < 1024) {
        return std::to_string(bytes) + " bytes";
    }
    double v = static_cast<double>(bytes) / 1024.0;
    int u = 0;
    while (v >= 1024.0 && u < 3) {
        v /= 1024.0;
        ++u;
    }
    char text[32];
    std::snprintf(text, sizeof text, v < 10.0 ? "%.1f %s" : "%.0f %s", v, units[u]);
    return text;
}

}  // namespace texel
