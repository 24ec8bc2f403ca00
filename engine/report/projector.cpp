#include "report/projector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <vector>

#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "render/renderer.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/procedural.hpp"
#include "scene/ray_trace.hpp"

namespace texel::report {
namespace {

struct Case {
    const char* name;
    scene::ProjectorKind kind;
    glm::vec3 position, target;
};

constexpr Case kCases[] = {
    {"spot head-on", scene::ProjectorKind::Spot, {0.0f, 0.2f, 1.5f}, {0.0f, 0.2f, -2.0f}},
    {"spot raking", scene::ProjectorKind::Spot, {0.0f, 0.9f, 1.6f}, {0.0f, -1.0f, -1.6f}},
    {"omni", scene::ProjectorKind::Omni, {0.0f, 0.25f, 0.0f}, {0.0f, 0.0f, 0.0f}},
};

bool is_spot(const Case& c) {
    return c.kind == scene::ProjectorKind::Spot;
}

Result<scene::Scene> stage_with(const Case& c, const image::Image& slide,
                                const std::shared_ptr<const image::EnvironmentImage>& faces) {
    auto s = scene::make_builtin_scene("stage");
    TEXEL_TRY(s);
    scene::Projector p;
    p.kind = c.kind;
    p.position = c.position;
    if (is_spot(c)) {
        p.file = "text-like slide";
        p.image = slide;
        p.format = image::TexelFormat::Rgba8Srgb;
        p.target = c.target;
        p.fov_deg = 40.0f;
    } else {
        p.file = "builtin:faces";
        p.cube = faces;
    }
    s->projectors.push_back(std::move(p));
    return s;
}

}  // namespace

std::size_t projector_items() {
    std::size_t n = 0;
    for (const Case& c : kCases) {
        n += 1 + (is_spot(c) ? 4 : 2);  // the reference, then each setting
    }
    return n;
}

namespace {

// One case at one MSAA and anisotropy: the stage with the projector and without it, timed,
// against the traced reference; its CSV row (printed too) and its point on `series`.
Status projector_row(render::Renderer& renderer, const ProjectorReportOptions& o, const Case& c,
                     const scene::Scene& s, const scene::Scene& plain,
                     const image::Image& reference, std::uint32_t msaa, float aniso,
                     const std::string& label, std::ostringstream& csv, image::PlotSeries& series) {
    render::RenderSettings settings;
    settings.width = o.width;
    settings.height = o.height;
    settings.msaa = msaa;
    settings.tonemap = render::Tonemap::None;
    settings.default_anisotropy = aniso;
    auto prepared = renderer.prepare(s, aniso);
    TEXEL_TRY(prepared);
    auto t = timed_render(renderer, **prepared, settings, o.frames);
    TEXEL_TRY(t);
    auto without_prepared = renderer.prepare(plain, aniso);
    TEXEL_TRY(without_prepared);
    auto without = timed_render(renderer, **without_prepared, settings, o.frames);
    TEXEL_TRY(without);
    auto d = image::compare_images(t->hdr, reference, {1.0f, 1.0});
    TEXEL_TRY(d);
    // Over the colour channels (alpha is 1 in both).
    d->rmse = image::rmse_rgb(t->hdr, reference);
    d->psnr = d->rmse > 0.0 ? -20.0 * std::log10(d->rmse) : 999.0;
    const bool noisy = t->noisy || without->noisy;
    csv << c.name << ',' << msaa << ',' << aniso << ',' << d->rmse << ',' << d->max_abs << ','
        << d->psnr << ',' << csv_number(t->frame_gpu_ms, 3) << ','
        << csv_number(without->frame_gpu_ms, 3) << ',' << (noisy ? "yes" : "no") << '\n';
    std::printf("%-13s %4u %5g %9.5f %9.5f %7.2f %9s %9s%s\n", c.name, msaa, aniso, d->rmse,
                d->max_abs, d->psnr, csv_number(t->frame_gpu_ms, 3).c_str(),
                csv_number(without->frame_gpu_ms, 3).c_str(), noisy ? " (noisy)" : "");
    if (t->frame_gpu_ms) {
        series.points.push_back({*t->frame_gpu_ms, d->rmse, label, false, noisy});
    }
    return ok_status();
}

}  // namespace

Status report_projector(render::Renderer& renderer, const std::filesystem::path& dir,
                        const ProjectorReportOptions& o, Progress& progress) {
    const image::Image slide = scene::text_like_texture(256);
    auto faces = image::builtin_environment("faces");
    TEXEL_TRY(faces);
    const auto cube = std::make_shared<const image::EnvironmentImage>(std::move(*faces));
    auto plain = scene::make_builtin_scene("stage");
    TEXEL_TRY(plain);
    std::ostringstream csv;
    csv << "case,msaa,anisotropy,rmse,max_abs,psnr_db,frame_gpu_ms,without_projector_gpu_ms,"
           "noisy\n";
    std::printf("\n%-13s %4s %5s %9s %9s %7s %9s %9s\n", "projector", "msaa", "aniso", "RMSE",
                "max", "PSNR", "GPU ms", "without");
    image::PlotSpec plot;
    plot.title = "projectors against the ray-traced projection (builtin:stage, " +
                 std::to_string(o.width) + "x" + std::to_string(o.height) + ")";
    plot.x_label = "frame GPU time, ms (median)";
    plot.y_label = "RMSE, linear HDR";
    for (const Case& c : kCases) {
        auto s = stage_with(c, slide, cube);
        TEXEL_TRY(s);
        progress.next(std::string(c.name) + " reference (" + std::to_string(o.samples) + "x" +
                      std::to_string(o.samples) + " rays per pixel)");
        scene::TraceOptions trace;
        trace.width = o.width;
        trace.height = o.height;
        trace.samples = o.samples;
        auto reference = scene::trace_reference(*s, s->camera, trace);
        TEXEL_TRY(reference);
        image::PlotSeries series;
        series.name = c.name;
        set_series_color(series, plot.series.size());
        for (std::uint32_t msaa : {1u, 4u}) {
            for (float aniso : {1.0f, 16.0f}) {
                if (!is_spot(c) && aniso > 1.0f) {
                    continue;  // the omni cube's sampler has no anisotropy
                }
                char label[64];
                std::snprintf(label, sizeof label, "MSAA %u, aniso %g", msaa, aniso);
                progress.next(std::string(c.name) + " " + label);
                TEXEL_TRY(projector_row(renderer, o, c, *s, *plain, *reference, msaa, aniso, label,
                                        csv, series));
            }
        }
        plot.series.push_back(std::move(series));
    }
    std::vector<std::pair<std::string, const image::PlotSpec*>> plots;
    if (std::any_of(plot.series.begin(), plot.series.end(),
                    [](const image::PlotSeries& s) { return !s.points.empty(); })) {
        plots.push_back({"projector.png", &plot});  // none without GPU timestamps
    }
    return write_report(dir, {{"projector.csv", csv.str()}}, plots);
}

}  // namespace texel::report
