#pragma once
// Order statistics of repeated measurements (frame times): what the reports and
// `texel bench` print.

#include <cstddef>
#include <vector>

namespace texel {

// The q-quantile (0..1) with linear interpolation between order statistics; 0 when empty.
double percentile(std::vector<double> values, double q);

struct Spread {
    double median = 0.0;
    double min = 0.0;
    double iqr = 0.0;  // inter-quartile range: percentile 0.75 - percentile 0.25
    std::size_t samples = 0;
    // A figure not to trust: fewer than three samples (no spread to judge by), or an IQR
    // above a quarter of the median. Reports mark it in their CSV and grey it in plots.
    bool noisy() const { return samples < 3 || iqr > 0.25 * median; }
};
Spread spread(const std::vector<double>& values);

}  // namespace texel
