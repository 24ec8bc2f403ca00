#include "report/highlights.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/exit_codes.hpp"
#include "image/plot.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/highlight_cube.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

namespace fs = std::filesystem;

// `count` directional lights spread over the upper hemisphere (a Fibonacci spiral), white,
// their total radiance 3.
std::vector<scene::Light> spread_lights(std::uint32_t count) {
    std::vector<scene::Light> lights;
    const double golden = 3.14159265358979323846 * (3.0 - std::sqrt(5.0));
    for (std::uint32_t i = 0; i < count; ++i) {
        const double y = 1.0 - (i + 0.5) / count;  // 1 .. 0: the upper hemisphere
        const double r = std::sqrt(1.0 - y * y);
        scene::Light l;
        l.direction = glm::normalize(glm::vec3(static_cast<float>(r * std::cos(golden * i)),
                                               static_cast<float>(0.15 + y),
                                               static_cast<float>(r * std::sin(golden * i))));
        l.intensity = 3.0f / static_cast<float>(count);
        lights.push_back(l);
    }
    return lights;
}

// The four coloured lights of the error sweep, highlights spread over the sphere's front.
std::vector<scene::Light> error_lights() {
    const glm::vec3 dirs[4] = {
        {0.4f, 0.8f, 0.45f}, {-0.7f, 0.3f, 0.6f}, {0.2f, -0.3f, 0.9f}, {0.9f, 0.1f, 0.1f}};
    const glm::vec3 colours[4] = {
        {1.0f, 0.95f, 0.9f}, {0.4f, 0.5f, 0.9f}, {0.9f, 0.5f, 0.3f}, {0.3f, 0.8f, 0.4f}};
    std::vector<scene::Light> lights;
    for (int i = 0; i < 4; ++i) {
        scene::Light l;
        l.direction = glm::normalize(dirs[i]);
        l.color = colours[i];
        lights.push_back(l);
    }
    return lights;
}

struct Errors {
    double rmse = 0.0, max_abs = 0.0, relative = 0.0;
};

// Over the pixels where the direct render shows the object (the background is black).
Errors errors_over_object(const image::Image& a, const image::Image& direct) {
    double sum = 0.0, mean = 0.0, worst = 0.0;
    std::size_t n = 0;
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            if (direct.get(x, y, 0) + direct.get(x, y, 1) + direct.get(x, y, 2) <= 0.0f) {
                continue;
            }
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = static_cast<double>(a.get(x, y, c)) - direct.get(x, y, c);
                sum += d * d;
                mean += direct.get(x, y, c);
                worst = std::max(worst, std::fabs(d));
            }
            n += 3;
        }
    }
    Errors e;
    if (n) {
        e.rmse = std::sqrt(sum / n);
        e.max_abs = worst;
        e.relative = mean > 0.0 ? e.rmse / (mean / n) : 0.0;
    }
    return e;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

}  // namespace

HighlightsReportOptions quick_highlights_report() {
    HighlightsReportOptions o;
    o.image = 64;
    o.sizes = {16, 64};
    o.exponents = {32};
    o.roughness = {0.3f};
    o.light_counts = {1, 16};
    o.frames = 1;
    o.projector = {96, 64, 16, 1};
    return o;
}

namespace {

// What every part of the highlights report reads: the sphere on black and the settings
// of its renders (the lights alone, and the constant ambient term).
struct HighlightsRun {
    render::Renderer& renderer;
    const HighlightsReportOptions& o;
    Progress& progress;
    const scene::Scene& base;
    render::RenderSettings settings;
};

struct Lobe {
    scene::LobeKind kind;
    float parameter;
};

std::vector<Lobe> report_lobes(const HighlightsReportOptions& o) {
    std::vector<Lobe> lobes;
    for (float e : o.exponents) {
        lobes.push_back({scene::LobeKind::BlinnPhong, e});
    }
    for (float r : o.roughness) {
        lobes.push_back({scene::LobeKind::Ggx, r});
    }
    return lobes;
}

// One lobe under the four error lights: its direct render against the light cube at every
// size, as CSV rows and one plot series.
Status lobe_rows(HighlightsRun& run, const Lobe& lobe, std::size_t li, std::ostringstream& csv,
                 image::PlotSpec& plot) {
    scene::Scene s = run.base;
    s.lights = error_lights();
    scene::Material& m = s.materials[0];
    const bool ggx = lobe.kind == scene::LobeKind::Ggx;
    const std::string label =
        std::string(ggx ? "GGX r " : "Blinn-Phong s ") + number(lobe.parameter);
    run.progress.next(label);
    if (ggx) {
        m.shading = scene::Shading::MetallicRoughness;
        m.metallic = 1.0f;
        m.roughness = lobe.parameter;
    } else {
        m.specular = 0.5f;
        m.shininess = lobe.parameter;
    }
    const char* name = ggx ? "ggx_roughness" : "blinn_phong_exponent";
    auto direct = run.renderer.render(s, run.settings);
    TEXEL_TRY(direct);
    image::PlotSeries series;
    series.name = label;
    set_series_color(series, li);
    for (std::uint32_t size : run.o.sizes) {
        render::RenderSettings cube_settings = run.settings;
        cube_settings.highlights = render::Highlights::Cube;
        cube_settings.highlight_size = size;
        auto cube = run.renderer.render(s, cube_settings);
        TEXEL_TRY(cube);
        const Errors e = errors_over_object(cube->hdr, direct->hdr);
        csv << name << ',' << number(lobe.parameter) << ',' << size << ',' << number(e.rmse) << ','
            << number(e.max_abs) << ',' << number(e.relative) << ','
            << number(cube->stats.light_bake_ms) << ',' << cube->stats.lights_splatted << '\n';
        std::printf("%s %g, cube %u^2: RMSE %.5f (%.2f%% of the mean), max %.4f, bake %.1f ms\n",
                    name, static_cast<double>(lobe.parameter), size, e.rmse, 100.0 * e.relative,
                    e.max_abs, cube->stats.light_bake_ms);
        series.points.push_back({static_cast<double>(size), e.relative, std::to_string(size)});
    }
    plot.series.push_back(std::move(series));
    return ok_status();
}

struct Mode {
    const char* name;
    render::Highlights highlights;
    std::uint32_t size;
};
constexpr Mode kModes[] = {{"direct", render::Highlights::Direct, 0},
                           {"cube:128", render::Highlights::Cube, 128},
                           {"cube:512", render::Highlights::Cube, 512}};

// `count` spread lights, each mode timed; the cube modes' error against the direct one.
Status light_count_rows(HighlightsRun& run, std::uint32_t count, std::ostringstream& csv,
                        std::vector<image::PlotSeries>& series) {
    run.progress.next(std::to_string(count) + (count == 1 ? " light" : " lights"));
    scene::Scene s = run.base;
    s.lights = spread_lights(count);
    s.materials[0].specular = 0.5f;
    s.materials[0].shininess = 32.0f;
    image::Image direct_hdr;
    for (std::size_t k = 0; k < std::size(kModes); ++k) {
        render::RenderSettings ms = run.settings;
        ms.highlights = kModes[k].highlights;
        ms.highlight_size = std::max(kModes[k].size, 1u);
        auto prepared = run.renderer.prepare(s);
        TEXEL_TRY(prepared);
        auto t = timed_render(run.renderer, **prepared, ms, run.o.frames);
        TEXEL_TRY(t);
        const double bake = t->light_bake_ms;
        double rmse = 0.0;
        if (k == 0) {
            direct_hdr = t->hdr;
        } else {
            rmse = errors_over_object(t->hdr, direct_hdr).rmse;
        }
        csv << count << ',' << kModes[k].name << ',' << number(bake) << ',' << number(t->first_ms)
            << ',' << number(t->frame_ms) << ','
            << (t->scene_gpu_ms ? number(*t->scene_gpu_ms) : "") << ',' << number(rmse) << ','
            << (t->noisy ? "yes" : "no") << '\n';
        std::printf("%u lights, %s: bake %.1f ms, first %.1f ms, frame %.2f ms (GPU %s)%s\n", count,
                    kModes[k].name, bake, t->first_ms, t->frame_ms,
                    csv_number(t->scene_gpu_ms).c_str(), t->noisy ? " (noisy)" : "");
        if (t->scene_gpu_ms) {
            series[k].points.push_back({static_cast<double>(count), *t->scene_gpu_ms,
                                        std::to_string(count), false, t->noisy});
        }
    }
    return ok_status();
}

// 1. Error per lobe and cube size.
Result<std::string> lobe_csv(HighlightsRun& run, image::PlotSpec& plot) {
    std::ostringstream csv;
    csv << "lobe,parameter,size,rmse,max_abs,relative_rmse,bake_ms,splatted\n";
    plot.title = "highlights from a light cube map: error against direct evaluation";
    plot.x_label = "cube face size (log scale)";
    plot.y_label = "RMSE relative to the direct render's mean, linear HDR";
    plot.log_x = true;
    const std::vector<Lobe> lobes = report_lobes(run.o);
    for (std::size_t li = 0; li < lobes.size(); ++li) {
        TEXEL_TRY(lobe_rows(run, lobes[li], li, csv, plot));
    }
    return csv.str();
}

// 2. Time against the number of lights.
Result<std::string> light_count_csv(HighlightsRun& run, image::PlotSpec& plot) {
    std::ostringstream csv;
    // frame_gpu_ms: the scene pass (empty without timestamps); time_noisy: Spread::noisy of
    // the steady wall times.
    csv << "lights,mode,bake_ms,first_ms,frame_ms,frame_gpu_ms,rmse_vs_direct,time_noisy\n";
    plot.title = "highlights: steady scene-pass GPU time against the number of lights";
    plot.x_label = "lights (log scale)";
    plot.y_label = "scene pass, median GPU ms";
    plot.log_x = true;
    std::vector<image::PlotSeries> series(std::size(kModes));
    for (std::size_t k = 0; k < series.size(); ++k) {
        series[k].name = kModes[k].name;
        set_series_color(series[k], k);
    }
    for (std::uint32_t count : run.o.light_counts) {
        TEXEL_TRY(light_count_rows(run, count, csv, series));
    }
    plot.series = std::move(series);
    return csv.str();
}

}  // namespace

int report_highlights(const fs::path& dir, const HighlightsReportOptions& o) {
    auto session = open_report(dir, o.validate, o.device);
    if (!session) {
        return report_fail(session.error());
    }
    render::Renderer& renderer = *(*session)->renderer;
    auto base = scene::make_builtin_scene("sphere");
    if (!base) {
        return report_fail(base.error());
    }
    base->background = {0.0f, 0.0f, 0.0f, 1.0f};
    render::RenderSettings settings;
    settings.width = settings.height = o.image;
    settings.ibl.enabled = false;  // the lights alone (and the constant ambient term)
    // Each lobe (its direct render and its cube sizes), then each light count.
    Progress progress(report_lobes(o).size() + o.light_counts.size() + projector_items(),
                      o.progress);
    HighlightsRun run{renderer, o, progress, *base, settings};
    image::PlotSpec plot, tplot;
    auto csv = lobe_csv(run, plot);
    auto tcsv = csv ? light_count_csv(run, tplot) : Result<std::string>(csv.error());
    if (!tcsv) {
        return report_fail(tcsv.error());
    }
    // 3. The projection lights against the ray-traced projection.
    if (auto pr = report_projector(renderer, dir, o.projector, progress); !pr) {
        return report_fail(pr.error());
    }
    progress.end();
    if (auto v = (*session)->check_validation(); !v) {
        return report_fail(v.error());
    }
    if (auto w = write_report(dir, {{"highlights_error.csv", *csv}, {"highlights_time.csv", *tcsv}},
                              {{"highlights.png", &plot}, {"highlights_time.png", &tplot}});
        !w) {
        return report_fail(w.error());
    }
    std::printf("wrote %s\n", (dir / "highlights_error.csv").c_str());
    return kExitOk;
}

}  // namespace texel::report
