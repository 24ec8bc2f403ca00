#pragma once
// Order statistics of repeated measurements (frame times): what the reports and
// `texel bench` print.

#include <vector>

namespace texel {

// The q-quantile (0..1) with linear interpolation between order statistics; 0 when empty.
double percentile(std::vector<double> values, double q);

struct Spread {
    double median = 0.0;
    double min = 0.0;
    double iqr = 0.0;  // inter-quartile range: percentile 0.75 - percentile 0.25
};
Spread spread(const std::vector<double>& values);

}  // namespace texel
