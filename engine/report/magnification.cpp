#include "report/magnification.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <vector>

#include "core/stats.hpp"
#include "render/renderer.hpp"
#include "report/output.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"

namespace texel::report {
namespace {

constexpr std::uint32_t kTexels = 32;  // texture side
constexpr std::array<const char*, 2> kFunctions = {"sines", "edge"};
constexpr std::array<std::uint32_t, 4> kMagnifications = {4, 8, 16, 32};
constexpr std::array<const char*, 4> kFilters = {"point", "bilinear", "bicubic-bspline",
                                                 "catmull-rom"};
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// The square wave's odd harmonics to the 11th with Lanczos sigma factors (no ringing
// overshoot to speak of), scaled so that its peak over a period is 1.
double soft_square(double u) {
    auto raw = [](double x) {
        double s = 0.0;
        for (int k = 1; k <= 11; k += 2) {
            const double t = std::numbers::pi * k / 13.0;
            s += std::sin(t) / t * std::sin(kTwoPi * k * x) / k;
        }
        return s;
    };
    static const double peak = [&] {
        double m = 0.0;
        for (int i = 0; i < 4096; ++i) {
            m = std::max(m, std::fabs(raw(i / 4096.0)));
        }
        return m;
    }();
    return raw(u) / peak;
}

struct Setting {
    std::string function;
    std::uint32_t magnification = 0;
    std::string filter;
    std::shared_ptr<const scene::Scene> scene;  // the prepared scene refers to it
    std::shared_ptr<render::PreparedScene> prepared;
    double rmse = 0.0, max_abs = 0.0;
    std::vector<double> gpu;
    Spread gpu_spread;
};

scene::Scene magnified_quad(const std::string& function, std::uint32_t magnification,
                            const scene::Sampler& sampler, std::uint32_t side) {
    scene::Scene s;
    s.name = "magnification " + function;
    // The window is centred on the edge's falling side (u = 0.5, between two texel
    // centres), so every magnification shows it.
    const float span = static_cast<float>(side) / static_cast<float>(magnification * kTexels);
    const glm::vec2 uv0 = glm::vec2(0.5f, 0.6f) - 0.5f * span;
    s.meshes.push_back(scene::make_quad(2.0f, uv0, uv0 + glm::vec2(span)));
    scene::Texture t{function, image::Image(kTexels, kTexels, 4, image::PixelType::F32),
                     image::TexelFormat::Rgba32Float};
    for (std::uint32_t y = 0; y < kTexels; ++y) {
        for (std::uint32_t x = 0; x < kTexels; ++x) {
            const double f =
                magnification_function(function, (x + 0.5) / kTexels, (y + 0.5) / kTexels);
            for (std::uint32_t c = 0; c < 3; ++c) {
                t.pixels.set(x, y, c, static_cast<float>(f));
            }
            t.pixels.set(x, y, 3, 1.0f);
        }
    }
    t.sampler = sampler;
    s.textures.push_back(std::move(t));
    scene::Material m;
    m.unlit = true;
    m.base_color_texture = 0;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 3.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_ymag = 1.0f;  // the quad, 2 wide, fills the view
    return s;
}

// The texture coordinate at pixel centres: the quad's (x, z) -> uv map is affine (fitted
// from three of its vertices); the orthographic view puts pixel (px, py) at
// x = -1 + 2 (px + 0.5) / side, z = -1 + 2 (py + 0.5) / side (image up is -z).
struct UvMap {
    glm::dvec2 origin, du_dx, du_dz;
};

Result<UvMap> uv_map(const scene::Mesh& quad) {
    const auto& v = quad.vertices;
    for (std::size_t i = 0; i + 2 < v.size(); ++i) {
        const glm::dvec2 p0(v[i].position.x, v[i].position.z);
        const glm::dvec2 e1 = glm::dvec2(v[i + 1].position.x, v[i + 1].position.z) - p0;
        const glm::dvec2 e2 = glm::dvec2(v[i + 2].position.x, v[i + 2].position.z) - p0;
        const double det = e1.x * e2.y - e1.y * e2.x;
        if (std::fabs(det) < 1e-12) {
            continue;
        }
        const glm::dvec2 t1 = glm::dvec2(v[i + 1].uv) - glm::dvec2(v[i].uv);
        const glm::dvec2 t2 = glm::dvec2(v[i + 2].uv) - glm::dvec2(v[i].uv);
        // uv = uv_i + J (p - p_i), J e1 = t1, J e2 = t2.
        UvMap m;
        m.du_dx = (t1 * e2.y - t2 * e1.y) / det;
        m.du_dz = (t2 * e1.x - t1 * e2.x) / det;
        m.origin = glm::dvec2(v[i].uv) - m.du_dx * p0.x - m.du_dz * p0.y;
        return m;
    }
    return make_error(ErrorCode::InvalidArgument, "magnification: the quad has no area");
}

}  // namespace

double magnification_function(const std::string& name, double u, double v) {
    if (name == "edge") {
        return 0.5 + 0.4 * soft_square(u);
    }
    return 0.5 + 0.2 * std::sin(kTwoPi * 3.0 * u + 0.7) +
           0.15 * std::sin(kTwoPi * (2.0 * u + 5.0 * v) + 1.3) + 0.1 * std::cos(kTwoPi * 7.0 * v);
}

std::size_t magnification_items(const MagnificationOptions& o) {
    return kFunctions.size() * kMagnifications.size() * kFilters.size() + std::max(1u, o.frames);
}

namespace {

// One function magnified m times through one filter: rendered once untimed (pipelines,
// caches), its error against the exact function over every pixel.
Result<Setting> measure_magnification(render::Renderer& renderer, const MagnificationOptions& o,
                                      const render::RenderSettings& settings, const char* function,
                                      std::uint32_t m, const char* filter) {
    const auto sampler = scene::find_render_filter(filter);
    if (!sampler) {
        return make_error(ErrorCode::InvalidArgument,
                          std::string("magnification: no filter ") + filter);
    }
    auto s = std::make_shared<const scene::Scene>(magnified_quad(function, m, *sampler, o.side));
    auto map = uv_map(s->meshes[0]);
    TEXEL_TRY(map);
    auto p = renderer.prepare(*s);
    TEXEL_TRY(p);
    auto frame = renderer.render(**p, settings);
    TEXEL_TRY(frame);
    Setting row{function, m, filter, s, *p};
    double sum = 0.0;
    for (std::uint32_t py = 0; py < o.side; ++py) {
        for (std::uint32_t px = 0; px < o.side; ++px) {
            const double x = -1.0 + 2.0 * (px + 0.5) / o.side;
            const double z = -1.0 + 2.0 * (py + 0.5) / o.side;
            const glm::dvec2 uv = map->origin + map->du_dx * x + map->du_dz * z;
            const double d =
                frame->hdr.get(px, py, 0) - magnification_function(function, uv.x, uv.y);
            sum += d * d;
            row.max_abs = std::max(row.max_abs, std::fabs(d));
        }
    }
    row.rmse = std::sqrt(sum / (static_cast<double>(o.side) * o.side));
    return row;
}

// filtering_magnification.csv (printed as a table too) and its plot.
std::string magnification_csv(std::vector<Setting>& rows, const MagnificationOptions& o,
                              image::PlotSpec& plot) {
    std::ostringstream csv;
    csv << "function,magnification,filter,rmse,max_abs,gpu_ms_median,gpu_ms_iqr,noisy\n";
    std::printf("\n%-6s %5s %-16s %10s %10s %9s %s\n", "magnification", "", "filter", "RMSE", "max",
                "GPU ms", "");
    plot.title = "magnification against the exact function (" + std::to_string(o.side) +
                 "^2; label: function, pixels per texel)";
    plot.x_label = "scene pass GPU time, ms (median, log scale)";
    plot.y_label = "RMSE, linear (log scale)";
    plot.log_x = true;
    plot.log_y = true;
    for (std::size_t k = 0; k < kFilters.size(); ++k) {
        plot.series.emplace_back();
        plot.series.back().name = kFilters[k];
        set_series_color(plot.series.back(), k);
    }
    for (Setting& r : rows) {
        r.gpu_spread = spread(r.gpu);
        const std::optional<double> gpu =
            r.gpu.empty() ? std::nullopt : std::optional<double>(r.gpu_spread.median);
        const std::optional<double> iqr =
            r.gpu.empty() ? std::nullopt : std::optional<double>(r.gpu_spread.iqr);
        const bool noisy = r.gpu.empty() || r.gpu_spread.noisy();
        char line[256];
        std::snprintf(line, sizeof line, "%s,%u,%s,%.7f,%.7f,%s,%s,%s\n", r.function.c_str(),
                      r.magnification, r.filter.c_str(), r.rmse, r.max_abs,
                      csv_number(gpu, 4).c_str(), csv_number(iqr, 4).c_str(), noisy ? "yes" : "no");
        csv << line;
        std::printf("%-6s %4ux %-16s %10.6f %10.6f %9s%s\n", r.function.c_str(), r.magnification,
                    r.filter.c_str(), r.rmse, r.max_abs, csv_number(gpu, 3).c_str(),
                    noisy ? " (noisy)" : "");
        for (std::size_t k = 0; k < kFilters.size(); ++k) {
            if (r.filter == kFilters[k] && gpu) {
                plot.series[k].points.push_back(
                    {*gpu, r.rmse, r.function + " " + std::to_string(r.magnification) + "x", false,
                     noisy});
            }
        }
    }
    return csv.str();
}

}  // namespace

Status report_magnification(render::Renderer& renderer, const std::filesystem::path& dir,
                            const MagnificationOptions& o, Progress& progress) {
    render::RenderSettings settings;
    settings.width = settings.height = o.side;
    settings.tonemap = render::Tonemap::None;
    std::vector<Setting> rows;
    for (const char* function : kFunctions) {
        for (std::uint32_t m : kMagnifications) {
            for (const char* filter : kFilters) {
                progress.next(std::string("magnification ") + function + " " + std::to_string(m) +
                              "x " + filter);
                auto row = measure_magnification(renderer, o, settings, function, m, filter);
                TEXEL_TRY(row);
                rows.push_back(std::move(*row));
            }
        }
    }
    // Timed frames interleaved across the settings, as the minification rows are.
    for (std::uint32_t f = 0; f < std::max(1u, o.frames); ++f) {
        progress.next("magnification timing round " + std::to_string(f + 1) + "/" +
                      std::to_string(o.frames));
        for (Setting& r : rows) {
            auto frame = renderer.render(*r.prepared, settings);
            TEXEL_TRY(frame);
            // Without timestamps, the frame's submit-to-done wall time (as the minification
            // rows do).
            r.gpu.push_back(frame->stats.scene_gpu_ms.value_or(frame->stats.draw_submit_ms));
        }
    }
    image::PlotSpec plot;
    const std::string csv = magnification_csv(rows, o, plot);
    return write_report(dir, {{"filtering_magnification.csv", csv}},
                        {{"filtering_magnification.png", &plot}});
}

}  // namespace texel::report
