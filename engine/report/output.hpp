#pragma once
// What the measuring reports share: the failure exit, the plot series colours, a timed
// render (the first, which builds what the settings need, then steady frames), and writing
// a report's CSV tables and plots into its folder.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"
#include "image/plot.hpp"
#include "render/renderer.hpp"
#include "session/device.hpp"

namespace texel::report {

// Creates the report's folder and a session for it (validation and device as asked).
Result<std::unique_ptr<session::Device>> open_report(const std::filesystem::path& dir,
                                                     bool validate, const std::string& device);

// Prints the error and returns kExitFailure.
int report_fail(const Error& e);

// Linear RGBA (any float type) -> clamped, sRGB-encoded RGB floats, optionally averaging
// `factor` x `factor` blocks in linear space first (a supersampled reference's box filter).
image::Image encode_display(const image::Image& linear, std::uint32_t factor);

// DIR/strips/NAME.png: a linear HDR picture as the page shows it (clamped, sRGB), for the
// image strips of `texel report all`'s page (which lists each report's strips folder).
Status save_strip(const std::filesystem::path& dir, const std::string& name,
                  const image::Image& linear);

// The colour of series `i` (cycles through six).
void set_series_color(image::PlotSeries& series, std::size_t i);

struct TimedRender {
    image::Image hdr;       // of the first render
    double first_ms = 0.0;  // wall time of the first render
    double frame_ms = 0.0;  // steady frames: median wall time
    bool noisy = true;      // the steady wall times' Spread::noisy (true with under 3 frames)
    // Median GPU times of the frame (the probe captures it made, scene and tonemap) and of
    // the scene pass; empty where the device has no timestamps.
    std::optional<double> frame_gpu_ms, scene_gpu_ms;
    double light_bake_ms = 0.0;  // the first render's highlight-cube bake (RenderStats)
};

// A figure for a CSV: empty when it was not measured, never 0.
std::string csv_number(std::optional<double> v, int digits = 2);
// The first render, then `frames` steady ones (medians; with 0 frames, the first's).
Result<TimedRender> timed_render(render::Renderer& renderer, render::PreparedScene& prepared,
                                 const render::RenderSettings& settings, std::uint32_t frames);

// Writes each CSV (name, text) and each plot (name, spec) as a PNG into `dir`, atomically.
Status write_report(const std::filesystem::path& dir,
                    const std::vector<std::pair<std::string, std::string>>& csvs,
                    const std::vector<std::pair<std::string, const image::PlotSpec*>>& plots);

}  // namespace texel::report
