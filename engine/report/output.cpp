#include "report/output.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/stats.hpp"
#include "core/timer.hpp"
#include "image/image_io.hpp"
#include "image/pyramid.hpp"

namespace texel::report {

Result<std::unique_ptr<session::Device>> open_report(const std::filesystem::path& dir,
                                                     bool validate, const std::string& device) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    return session::Device::create({validate, device, false});
}

int report_fail(const Error& e) {
    log::error(e.message);
    return kExitFailure;
}

image::Image encode_display(const image::Image& linear, std::uint32_t factor) {
    const std::uint32_t w = linear.width() / factor, h = linear.height() / factor;
    image::Image out(w, h, 3, image::PixelType::F32);
    const double n = static_cast<double>(factor) * factor;
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                double sum = 0.0;
                for (std::uint32_t j = 0; j < factor; ++j) {
                    for (std::uint32_t i = 0; i < factor; ++i) {
                        sum += linear.get(x * factor + i, y * factor + j, c);
                    }
                }
                const float v = static_cast<float>(std::clamp(sum / n, 0.0, 1.0));
                out.set(x, y, c, image::linear_to_srgb(v));
            }
        }
    }
    return out;
}

Status save_strip(const std::filesystem::path& dir, const std::string& name,
                  const image::Image& linear) {
    std::error_code ec;
    std::filesystem::create_directories(dir / "strips", ec);
    std::string file = name;
    for (char& c : file) {
        c = std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
    }
    return image::save_image(dir / "strips" / (file + ".png"),
                             encode_display(linear, 1).converted(image::PixelType::U8, 3));
}

void set_series_color(image::PlotSeries& series, std::size_t i) {
    constexpr float kColors[6][3] = {{0.15f, 0.35f, 0.8f}, {0.85f, 0.4f, 0.1f}, {0.2f, 0.6f, 0.2f},
                                     {0.6f, 0.2f, 0.6f},   {0.4f, 0.4f, 0.4f},  {0.8f, 0.2f, 0.3f}};
    for (int c = 0; c < 3; ++c) {
        series.color[c] = kColors[i % 6][c];
    }
}

namespace {

// Every pass a frame ran on the device: the probe captures it made, then scene and tonemap.
std::optional<double> frame_gpu(const render::RenderStats& s) {
    if (!s.draw_gpu_ms || (s.probe_renders > 0 && !s.probe_gpu_ms)) {
        return std::nullopt;
    }
    return *s.draw_gpu_ms + s.probe_gpu_ms.value_or(0.0);
}

}  // namespace

Result<TimedRender> timed_render(render::Renderer& renderer, render::PreparedScene& prepared,
                                 const render::RenderSettings& settings, std::uint32_t frames) {
    TimedRender t;
    Timer first;
    auto r = renderer.render(prepared, settings);
    TEXEL_TRY(r);
    t.first_ms = first.elapsed_ms();
    t.hdr = std::move(r->hdr);
    t.frame_ms = t.first_ms;
    t.frame_gpu_ms = frame_gpu(r->stats);
    t.scene_gpu_ms = r->stats.scene_gpu_ms;
    t.light_bake_ms = r->stats.light_bake_ms;
    std::vector<double> wall, gpu, scene_gpu;
    for (std::uint32_t i = 0; i < frames; ++i) {
        Timer timer;
        auto again = renderer.render(prepared, settings);
        TEXEL_TRY(again);
        wall.push_back(timer.elapsed_ms());
        if (const auto frame = frame_gpu(again->stats); frame && again->stats.scene_gpu_ms) {
            gpu.push_back(*frame);
            scene_gpu.push_back(*again->stats.scene_gpu_ms);
        }
    }
    if (frames) {
        const Spread steady = spread(wall);
        t.frame_ms = steady.median;
        t.noisy = steady.noisy();
        t.frame_gpu_ms.reset();
        t.scene_gpu_ms.reset();
        if (gpu.size() == frames) {
            t.frame_gpu_ms = percentile(gpu, 0.5);
            t.scene_gpu_ms = percentile(scene_gpu, 0.5);
        }
    }
    return t;
}

std::string csv_number(std::optional<double> v, int digits) {
    if (!v || !std::isfinite(*v)) {
        return {};
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, *v);
    return buf;
}

Status write_report(const std::filesystem::path& dir,
                    const std::vector<std::pair<std::string, std::string>>& csvs,
                    const std::vector<std::pair<std::string, const image::PlotSpec*>>& plots) {
    std::vector<image::Image> images;
    for (const auto& plot : plots) {
        auto png = image::scatter_plot(*plot.second);
        TEXEL_TRY(png);
        images.push_back(std::move(*png));
    }
    for (const auto& csv : csvs) {
        TEXEL_TRY(write_file_atomic(dir / csv.first, csv.second));
    }
    for (std::size_t i = 0; i < plots.size(); ++i) {
        TEXEL_TRY(image::save_image(dir / plots[i].first, images[i]));
    }
    return ok_status();
}

}  // namespace texel::report
