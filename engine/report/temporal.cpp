#include "report/temporal.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>
#include <vector>

#include "core/exit_codes.hpp"
#include "core/stats.hpp"
#include "render/renderer.hpp"
#include "report/output.hpp"
#include "report/surface.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/displacement.hpp"
#include "scene/filter_presets.hpp"
#include "scene/procedural.hpp"

namespace texel::report {
namespace {

// The camera of frame t.
using Move = std::function<math::CameraPose(const math::CameraPose&, std::uint32_t)>;

struct Measured {
    std::string part, setting;
    double flicker = 0.0, rmse = 0.0;
    Spread gpu;
};

// Display frames of `s` along the move (each frame a render of the prepared scene); with
// `gpu`, each frame's time, after one untimed frame (pipelines, caches).
Result<std::vector<image::Image>> frames_of(render::Renderer& renderer, const scene::Scene& s,
                                            const Move& move, std::uint32_t frames,
                                            render::RenderSettings settings, std::uint32_t factor,
                                            std::vector<double>* gpu) {
    scene::Scene moving = s;
    auto prepared = renderer.prepare(moving);
    TEXEL_TRY(prepared);
    std::vector<image::Image> out;
    settings.tonemap = render::Tonemap::None;
    if (gpu) {
        TEXEL_TRY(renderer.render(**prepared, settings));
    }
    for (std::uint32_t t = 0; t < frames; ++t) {
        moving.camera.pose = move(s.camera.pose, t);
        auto r = renderer.render(**prepared, settings);
        TEXEL_TRY(r);
        if (gpu) {
            gpu->push_back(r->stats.scene_gpu_ms.value_or(r->stats.draw_submit_ms));
        }
        out.push_back(encode_display(r->hdr, factor));
    }
    return out;
}

using Mask = std::vector<bool>;  // per pixel, row-major; empty: every pixel

// The pixels whose ray meets the tile quad's plane (y = 0) at texture coordinates inside
// [0.08, 0.92]^2: away from its border, where true geometry stands above the plane that
// the parallax methods start from and the silhouettes differ whatever the method.
Mask quad_interior(const scene::Camera& camera, std::uint32_t w, std::uint32_t h) {
    const float aspect = static_cast<float>(w) / static_cast<float>(h);
    const glm::dmat4 inv = glm::inverse(glm::dmat4(camera.projection_matrix(aspect)) *
                                        glm::dmat4(math::view_matrix(camera.pose)));
    Mask mask(static_cast<std::size_t>(w) * h, false);
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            const glm::dvec2 ndc((x + 0.5) / w * 2.0 - 1.0, (y + 0.5) / h * 2.0 - 1.0);
            const glm::dvec4 a = inv * glm::dvec4(ndc, 0.0, 1.0);
            const glm::dvec4 b = inv * glm::dvec4(ndc, 1.0, 1.0);
            const glm::dvec3 eye = glm::dvec3(a) / a.w;
            const glm::dvec3 ray = glm::dvec3(b) / b.w - eye;
            if (!(ray.y < 0.0)) {
                continue;
            }
            const glm::dvec3 hit = eye + ray * (-eye.y / ray.y);
            const double u = (hit.x + 1.0) / 2.0, v = (hit.z + 1.0) / 2.0;
            mask[static_cast<std::size_t>(y) * w + x] =
                u > 0.08 && u < 0.92 && v > 0.08 && v < 0.92;
        }
    }
    return mask;
}

// Flicker and the mean still-frame RMSE of `frames` against `reference` (both display),
// over the pixels each frame's mask keeps (a pair: both frames').
void score(const std::vector<image::Image>& frames, const std::vector<image::Image>& reference,
           const std::vector<Mask>& masks, Measured& m) {
    double sum = 0.0, count = 0.0, rmse = 0.0;
    auto kept = [&](std::size_t t, std::uint32_t x, std::uint32_t y) {
        return masks.empty() || masks[t][static_cast<std::size_t>(y) * frames[t].width() + x];
    };
    for (std::size_t t = 0; t < frames.size(); ++t) {
        double still = 0.0, n = 0.0;
        for (std::uint32_t y = 0; y < frames[t].height(); ++y) {
            for (std::uint32_t x = 0; x < frames[t].width(); ++x) {
                for (std::uint32_t c = 0; c < 3 && kept(t, x, y); ++c) {
                    const double d = frames[t].get(x, y, c) - reference[t].get(x, y, c);
                    still += d * d;
                    n += 1.0;
                }
            }
        }
        rmse += n > 0.0 ? std::sqrt(still / n) : 0.0;
        if (t == 0) {
            continue;
        }
        const image::Image &a = frames[t - 1], &b = frames[t];
        const image::Image &ra = reference[t - 1], &rb = reference[t];
        for (std::uint32_t y = 0; y < a.height(); ++y) {
            for (std::uint32_t x = 0; x < a.width(); ++x) {
                if (!kept(t - 1, x, y) || !kept(t, x, y)) {
                    continue;
                }
                for (std::uint32_t c = 0; c < 3; ++c) {
                    const double d =
                        (b.get(x, y, c) - a.get(x, y, c)) - (rb.get(x, y, c) - ra.get(x, y, c));
                    sum += d * d;
                    count += 1.0;
                }
            }
        }
    }
    m.flicker = count > 0.0 ? std::sqrt(sum / count) : 0.0;
    m.rmse = frames.empty() ? 0.0 : rmse / static_cast<double>(frames.size());
}

}  // namespace

TemporalReportOptions quick_temporal_report() {
    TemporalReportOptions o;
    o.width = 96;
    o.height = 64;
    o.supersample = 4;
    o.frames = 6;
    return o;
}

namespace {

// Filters: a dolly along the view of the grazing plane.
math::CameraPose dolly(const math::CameraPose& p, std::uint32_t t) {
    const glm::vec3 step = 0.02f * glm::normalize(p.target - p.eye) * static_cast<float>(t);
    return math::CameraPose{p.eye + step, p.target + step, p.up};
}

// Parallax: the tile quad turning about its normal (the camera orbits the y axis).
math::CameraPose turn(const math::CameraPose& p, std::uint32_t t) {
    const float a = glm::radians(0.5f * static_cast<float>(t));
    const float c = std::cos(a), s = std::sin(a);
    auto rotate = [&](glm::vec3 v) {
        return glm::vec3(c * v.x + s * v.z, v.y, -s * v.x + c * v.z);
    };
    return math::CameraPose{rotate(p.eye), rotate(p.target), p.up};
}

struct Setting {
    std::string part, name;
    scene::Scene scene;
};

// Every filter preset on the plane, then every surface-detail mode on the tile quad.
std::vector<Setting> temporal_settings(const scene::Scene& plane, const scene::Scene& quad) {
    std::vector<Setting> settings;
    for (const scene::FilterPreset& f : scene::render_filter_presets()) {
        scene::Scene s = plane;
        s.textures[0].sampler = f.sampler;
        settings.push_back({"filters", f.name, std::move(s)});
    }
    struct Mode {
        scene::Surface surface;
        const char* name;
        std::uint32_t steps;
    };
    const Mode modes[] = {{scene::Surface::Flat, "flat", 0},
                          {scene::Surface::Bump, "bump", 0},
                          {scene::Surface::ParallaxOffset, "parallax-offset", 0},
                          {scene::Surface::ParallaxLimited, "parallax-limited", 0},
                          {scene::Surface::Steep, "steep 8", 8},
                          {scene::Surface::Steep, "steep 32", 32},
                          {scene::Surface::Occlusion, "occlusion 8", 8},
                          {scene::Surface::Occlusion, "occlusion 32", 32},
                          {scene::Surface::Relief, "relief 16", 16},
                          {scene::Surface::Displacement, "displacement", 0}};
    for (const Mode& m : modes) {
        scene::Scene s = quad;
        scene::Material& mat = s.materials[0];
        mat.surface = m.surface;
        if (m.steps) {
            mat.parallax_max_steps = m.steps;
            mat.parallax_min_steps = std::max(1u, m.steps / 4);
        }
        if (m.surface == scene::Surface::Displacement) {
            mat.tess_pixels = 4.0f;
            mat.tess_max_level = 64;
        }
        settings.push_back({"parallax", m.name, std::move(s)});
    }
    return settings;
}

// The supersampled references along each move: the plane bilinear from level 0, and the
// displaced mesh for the quad.
struct References {
    std::vector<image::Image> filters, parallax;
};
Result<References> temporal_references(render::Renderer& renderer, const TemporalReportOptions& o,
                                       const scene::Scene& plane, const scene::Scene& quad,
                                       const image::Image& tiles, Progress& progress) {
    render::RenderSettings ref_settings;
    ref_settings.width = o.width * o.supersample;
    ref_settings.height = o.height * o.supersample;
    progress.next("filters reference (" + std::to_string(o.supersample) + "x" +
                  std::to_string(o.supersample) + " supersampled, " + std::to_string(o.frames) +
                  " frames)");
    scene::Scene plane_ref = plane;
    plane_ref.textures[0].sampler = scene::minification_presets()[1].sampler;  // bilinear
    auto filters =
        frames_of(renderer, plane_ref, dolly, o.frames, ref_settings, o.supersample, nullptr);
    TEXEL_TRY(filters);
    progress.next("parallax reference (the displaced mesh, supersampled)");
    scene::Scene truth = quad;
    truth.meshes[0] = scene::displaced_quad(tiles, 0.04f, 257);
    truth.materials[0].height_texture = -1;
    auto parallax =
        frames_of(renderer, truth, turn, o.frames, ref_settings, o.supersample, nullptr);
    TEXEL_TRY(parallax);
    return References{std::move(*filters), std::move(*parallax)};
}

// temporal.csv (printed as a table too) and its plot: flicker against GPU time.
std::string temporal_csv(const std::vector<Measured>& rows, const TemporalReportOptions& o,
                         image::PlotSpec& plot) {
    std::ostringstream csv;
    csv << "part,setting,frames,flicker,rmse_mean,gpu_ms_median,gpu_ms_iqr,noisy\n";
    std::printf("%-9s %-24s %9s %9s %9s %s\n", "part", "setting", "flicker", "RMSE", "GPU ms", "");
    plot.title = "temporal flicker against GPU time (" + std::to_string(o.width) + "x" +
                 std::to_string(o.height) + ", " + std::to_string(o.frames) + " frames)";
    plot.x_label = "scene pass GPU time, ms (median over the frames, log scale)";
    plot.y_label = "flicker: RMS frame change the reference lacks";
    plot.log_x = true;
    for (const char* part : {"filters", "parallax"}) {
        plot.series.emplace_back();
        plot.series.back().name = part;
        set_series_color(plot.series.back(), plot.series.size() - 1);
    }
    for (const Measured& m : rows) {
        char line[256];
        std::snprintf(line, sizeof line, "%s,%s,%u,%.6f,%.6f,%.4f,%.4f,%s\n", m.part.c_str(),
                      m.setting.c_str(), o.frames, m.flicker, m.rmse, m.gpu.median, m.gpu.iqr,
                      m.gpu.noisy() ? "yes" : "no");
        csv << line;
        std::printf("%-9s %-24s %9.5f %9.5f %9.3f%s\n", m.part.c_str(), m.setting.c_str(),
                    m.flicker, m.rmse, m.gpu.median, m.gpu.noisy() ? " (noisy)" : "");
        plot.series[m.part == "filters" ? 0 : 1].points.push_back(
            {m.gpu.median, m.flicker, m.setting, false, m.gpu.noisy()});
    }
    return csv.str();
}

}  // namespace

int report_temporal(const std::filesystem::path& dir, const TemporalReportOptions& o) {
    auto session = open_report(dir, o.validate, o.device);
    if (!session) {
        return report_fail(session.error());
    }
    render::Renderer& renderer = *(*session)->renderer;
    render::RenderSettings settings;
    settings.width = o.width;
    settings.height = o.height;
    auto plane = scene::make_builtin_scene("plane");
    if (!plane) {
        return report_fail(plane.error());
    }
    const image::Image tiles = scene::tile_height_texture(64, 4);
    const scene::Scene quad = surface_report_quad(tiles, 0.04f, 70.0f);
    const std::vector<Setting> settings_list = temporal_settings(*plane, quad);
    Progress progress(settings_list.size() + 2, o.progress);
    auto refs = temporal_references(renderer, o, *plane, quad, tiles, progress);
    if (!refs) {
        return report_fail(refs.error());
    }
    std::vector<Mask> interior;
    for (std::uint32_t t = 0; t < o.frames; ++t) {
        scene::Camera camera = quad.camera;
        camera.pose = turn(quad.camera.pose, t);
        interior.push_back(quad_interior(camera, o.width, o.height));
    }
    std::vector<Measured> rows;
    for (const Setting& st : settings_list) {
        progress.next(st.part + " " + st.name);
        const bool filters = st.part == "filters";
        std::vector<double> gpu;
        auto frames = frames_of(renderer, st.scene, filters ? Move(dolly) : Move(turn), o.frames,
                                settings, 1, &gpu);
        if (!frames) {
            return report_fail(frames.error());
        }
        Measured m{st.part, st.name};
        score(*frames, filters ? refs->filters : refs->parallax,
              filters ? std::vector<Mask>{} : interior, m);
        m.gpu = spread(gpu);
        rows.push_back(m);
    }
    progress.end();
    if (auto v = (*session)->check_validation(); !v) {
        return report_fail(v.error());
    }
    image::PlotSpec plot;
    const std::string csv = temporal_csv(rows, o, plot);
    if (auto w = write_report(dir, {{"temporal.csv", csv}}, {{"temporal.png", &plot}}); !w) {
        return report_fail(w.error());
    }
    std::printf("wrote %s\n", (dir / "temporal.csv").c_str());
    return kExitOk;
}

}  // namespace texel::report
