#pragma once
// `texel report highlights -o DIR`: highlights from a light cube map (--highlights cube:SIZE,
// scene/highlight_cube.hpp) against the per-light evaluation they replace (--highlights
// direct), in linear HDR before tonemapping, over the lit object's pixels.
//   DIR/highlights_error.csv  lobe (Blinn-Phong exponent, GGX roughness) x cube size
//     16..512 on builtin:sphere (base colour texture) with four directional lights: RMSE
//     and the largest error against direct, and the RMSE relative to direct's mean; the
//     bake's time;
//   DIR/highlights_time.csv  lights 1, 4, 16, 64 x direct, cube:128, cube:512: the first
//     render (it bakes the maps) and the steady frame's median wall and GPU time;
//   DIR/highlights.png  error against cube size, one series per lobe;
//   DIR/highlights_time.png  steady GPU time against the number of lights;
//   DIR/projector.csv, DIR/projector.png  the projection lights against the ray-traced
//     projection, and their time (report_projector.hpp).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "report/projector.hpp"

namespace texel::report {

struct HighlightsReportOptions {
    std::uint32_t image = 192;  // renders are image x image
    std::vector<std::uint32_t> sizes = {16, 32, 64, 128, 256, 512};
    std::vector<float> exponents = {8, 32, 128, 512, 2048};
    std::vector<float> roughness = {0.05f, 0.1f, 0.2f, 0.4f, 0.7f};
    std::vector<std::uint32_t> light_counts = {1, 4, 16, 64};
    std::uint32_t frames = 5;          // steady renders timed per cell
    ProjectorReportOptions projector;  // the projector section (report_projector.hpp)
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};

// The reduced sweep of --quick (and of `texel report all --quick`).
HighlightsReportOptions quick_highlights_report();

int report_highlights(const std::filesystem::path& dir, const HighlightsReportOptions& options);

}  // namespace texel::report
