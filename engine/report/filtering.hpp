#pragma once
// `texel report filtering -o DIR`: error against GPU time for every --filter setting
// on the built-in plane (checkerboard and text-like textures), written as
// DIR/filtering.csv (one row per texture and setting) and DIR/filtering.png (RMSE against
// median scene-pass GPU time, Pareto-optimal settings filled).
//
// Reference: the same view rendered at `supersample` x `supersample` times the size with
// bilinear sampling of level 0 only, averaged over each output pixel's block in linear
// colour (a box filter over the pixel footprint with supersample^2 regular samples). Every
// setting's linear output and the reference go through the same clamp + sRGB encoding,
// and the error is measured on those values (0..1).

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/progress.hpp"

namespace texel::report {

struct FilteringReportOptions {
    // 512x320: big enough that lavapipe's per-frame overhead does not drown the filtering
    // cost (at 256x160 the medians jitter by 2x), small enough for a 20 s run.
    std::uint32_t width = 512;
    std::uint32_t height = 320;
    std::uint32_t supersample = 16;
    std::uint32_t frames = 15;  // timed renders per setting; the median is reported
    std::uint32_t msaa =
        1;  // samples per pixel of the measured renders (the reference is supersampled)
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};

int report_filtering(const std::filesystem::path& dir, const FilteringReportOptions& options);

// DIR/strips/<this>: the band below the horizon of one setting's image ("reference" for the
// reference), for the HTML page of `texel report all`.
std::string strip_file_name(const std::string& texture, const std::string& setting);

}  // namespace texel::report
