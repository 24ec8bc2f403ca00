#pragma once
// `texel report environment -o DIR`: error against time of every environment-mapping
// method, measured against the CPU ray-traced reference (scene::trace_reference) in linear
// HDR before tonemapping, over the mirror's pixels only (a mask traced from the same
// camera, eroded by one pixel so that silhouettes, whose error is the pixel filter's, are
// left out). RMSE is over RGB; PSNR takes 1.0 (display white) as the peak. The reference
// averages trace_samples^2 stratified rays per pixel (the pixel's box filter, which the
// rasteriser's mip-filtered lookups approximate).
//   DIR/environment_methods.csv  method x map size (the environment cube's face; sphere and
//     paraboloid maps twice that), on builtin:sphere as a mirror under builtin:overcast: RMSE,
//     PSNR, the first render's wall time (it builds the maps), the steady frame's median
//     wall and GPU time (maps reused), and for traced its trace time;
//   DIR/environment_parallax.csv  a small mirror sphere (radius 0.15) in builtin:room moved
//     away from the capture point by d (d/D from 0 to 0.5, D the room's half width): static
//     cube, box proxy, dynamic cube;
//   DIR/environment_seams.csv  the radiance jump across face edges per mip level, seamless
//     and face by face (render::GpuLab::seam_jumps);
//   DIR/environment.png and DIR/environment_parallax.png: the two plots.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/progress.hpp"

namespace texel::report {

struct EnvironmentReportOptions {
    std::uint32_t image = 256;  // renders are image x image
    std::vector<std::uint32_t> sizes = {64, 128, 256, 512, 1024};
    std::vector<double> offsets = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};  // d/D
    std::uint32_t trace_samples = 4;                               // reference rays per pixel side
    std::uint32_t frames = 5;                                      // steady renders timed per cell
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};

// The reduced sweep of --quick (and of `texel report all --quick`).
EnvironmentReportOptions quick_environment_report();

int report_environment(const std::filesystem::path& dir, const EnvironmentReportOptions& options);

}  // namespace texel::report
