#include "core/stats.hpp"

#include <algorithm>

namespace texel {

double percentile(std::vector<double> v, double q) {
    if (v.empty()) {
        return 0.0;
    }
    std::sort(v.begin(), v.end());
    const double pos = q * static_cast<double>(v.size() - 1);
    const auto lo = static_cast<std::size_t>(pos);
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (v[hi] - v[lo]) * (pos - static_cast<double>(lo));
}

Spread spread(const std::vector<double>& values) {
    Spread s;
    if (values.empty()) {
        return s;
    }
    s.median = percentile(values, 0.5);
    s.min = *std::min_element(values.begin(), values.end());
    s.iqr = percentile(values, 0.75) - percentile(values, 0.25);
    s.samples = values.size();
    return s;
}

}  // namespace texel
