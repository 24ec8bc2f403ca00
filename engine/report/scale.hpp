#pragma once
// texel report scale: how a render's cost grows with its work, each as a curve with its
// log-log slope (1: cost in proportion to the work), for three costs: prepare (the
// scene's upload), the first render on a warm renderer (with what it builds) and the
// steady frame. Triangles (an icosphere, 1.3 k to 1.3 M), output pixels (64^2 to 4096^2,
// MSAA 1 and 4), textures (1 to 1000 quads, each its own 64^2 texture) and texture side
// (256^2 to 4096^2 on a quad seen 64 pixels wide and across the view); and batches of 1 to
// 64 jobs in a session of their own (the whole batch's wall time, and per job); and a quad
// whose texture is a PNG file of 256^2 to 16384^2, seen 64 pixels wide and across the view,
// as single shots in sessions of their own (cold: an empty texture cache, warm: the one the
// cold shot left) with the device memory of the levels the view made it upload.
// DIR/scale.csv, DIR/scale_slopes.csv, DIR/scale.png.

#include <filesystem>
#include <utility>
#include <vector>

#include "report/registry.hpp"

namespace texel::report {

// The least-squares slope of log(y) against log(x) (0 with fewer than two points).
double log_log_slope(const std::vector<std::pair<double, double>>& points);

int report_scale(const std::filesystem::path& dir, const Request& request);

}  // namespace texel::report
