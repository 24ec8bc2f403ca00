#include "report/environment.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/exit_codes.hpp"
#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "image/plot.hpp"
#include "render/gpu_lab.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/ray_trace.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

namespace fs = std::filesystem;

struct Error2 {
    double rmse = 0.0;
    double psnr = 0.0;
};

// The pixels where the camera sees a mirror: traced with every mirror made unlit magenta.
std::vector<bool> mirror_mask(const scene::Scene& scene, const scene::Camera& camera,
                              std::uint32_t size) {
    scene::Scene flat = scene;
    for (scene::Material& m : flat.materials) {
        if (m.chrome > 0.0f) {
            m.chrome = 0.0f;
            m.unlit = true;
            m.base_color = {1.0f, 0.0f, 1.0f, 1.0f};
            m.base_color_texture = -1;
        }
    }
    flat.environment.image.reset();
    flat.background = {0.0f, 0.0f, 0.0f, 1.0f};
    scene::TraceOptions t;
    t.width = t.height = size;
    auto img = scene::trace_reference(flat, camera, t);
    std::vector<bool> mask(static_cast<std::size_t>(size) * size, false);
    if (!img.ok()) {
        return mask;
    }
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            mask[static_cast<std::size_t>(y) * size + x] =
                img->get(x, y, 0) > 0.99f && img->get(x, y, 1) < 0.01f && img->get(x, y, 2) > 0.99f;
        }
    }
    // Eroded by a pixel: silhouette pixels are part mirror, part background, and their
    // error is the pixel filter's (one sample against the reference's average), not the
    // environment map's.
    mask = image::erode_mask(mask, size, size);
    return mask;
}

Error2 masked_error(const image::Image& a, const image::Image& ref, const std::vector<bool>& mask) {
    Error2 e;
    e.rmse = image::rmse_rgb(a, ref, mask);
    const double mse = e.rmse * e.rmse;
    e.psnr = mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : 99.0;
    return e;
}

}  // namespace

EnvironmentReportOptions quick_environment_report() {
    EnvironmentReportOptions o;
    o.image = 64;
    o.sizes = {16, 32};
    o.offsets = {0.0, 0.5};
    o.trace_samples = 2;
    o.frames = 1;
    return o;
}

namespace {

// What every part of the environment report reads.
struct EnvironmentRun {
    render::Renderer& renderer;
    render::GpuLab& lab;
    const EnvironmentReportOptions& o;
    const fs::path& dir;
    Progress& progress;
};

// The mirror sphere under the overcast sky's own faces at the largest size measured, so
// every cube resamples one source; without the sun, whose 40:1 edge would make every
// method's error that of sampling one disc (the sun is a case of the stability report).
Result<scene::Scene> mirror_sphere(std::uint32_t largest) {
    auto sphere = scene::make_builtin_scene("sphere");
    TEXEL_TRY(sphere);
    sphere->materials[0].chrome = 1.0f;
    auto sky = image::builtin_environment("overcast", std::max(256u, largest));
    TEXEL_TRY(sky);
    sphere->environment.image = std::make_shared<const image::EnvironmentImage>(std::move(*sky));
    return std::move(*sphere);
}

// The traced reference of the mirror sphere, and which of its pixels show the mirror.
struct Traced {
    image::Image image;
    std::vector<bool> mask;
    scene::TraceStats stats;
};
Result<Traced> traced_sphere(EnvironmentRun& run, const scene::Scene& sphere) {
    run.progress.begin(0, "traced reference");
    scene::TraceOptions trace;
    trace.width = trace.height = run.o.image;
    trace.samples = run.o.trace_samples;
    trace.background_environment = true;
    Traced out;
    auto reference = scene::trace_reference(sphere, sphere.camera, trace, &out.stats);
    TEXEL_TRY(reference);
    TEXEL_TRY(save_strip(run.dir, "0_reference_traced", *reference));
    out.image = std::move(*reference);
    out.mask = mirror_mask(sphere, sphere.camera, run.o.image);
    return out;
}

// One method at one map size: its CSV row (printed too) and its point on `series`.
Result<std::string> method_row(EnvironmentRun& run, scene::Scene& sphere, render::EnvMethod method,
                               std::uint32_t size, const Traced& reference,
                               image::PlotSeries& series) {
    const std::uint32_t n = run.o.image;
    run.progress.next(series.name + " " + std::to_string(size));
    sphere.environment.face_size = size;
    auto prepared = run.renderer.prepare(sphere);
    TEXEL_TRY(prepared);
    render::RenderSettings settings;
    settings.width = settings.height = n;
    settings.background_environment = true;
    settings.env_method = method;
    settings.probe_size = size;
    auto t = timed_render(run.renderer, **prepared, settings, run.o.frames);
    TEXEL_TRY(t);
    const Error2 e = masked_error(t->hdr, reference.image, reference.mask);
    if (size == run.o.sizes.back()) {  // each method's largest map, for the page
        TEXEL_TRY(save_strip(run.dir, series.name + "_" + std::to_string(size), t->hdr));
    }
    char row[256];
    std::snprintf(row, sizeof row, "%s,%u,%.5f,%.2f,%.2f,%.2f,%s,%s\n", series.name.c_str(), size,
                  e.rmse, e.psnr, t->first_ms, t->frame_ms, csv_number(t->frame_gpu_ms).c_str(),
                  t->noisy ? "yes" : "no");
    std::printf("%-10s %5u %8.5f %8.2f %9.2f %9.2f %9s%s\n", series.name.c_str(), size, e.rmse,
                e.psnr, t->first_ms, t->frame_ms, csv_number(t->frame_gpu_ms).c_str(),
                t->noisy ? " (noisy)" : "");
    series.points.push_back({t->frame_ms, e.rmse, std::to_string(size), false, t->noisy});
    return std::string(row);
}

// 1. Methods x sizes: the mirror sphere under the sky, against the traced reference.
Result<std::string> methods_csv(EnvironmentRun& run, scene::Scene& sphere,
                                const std::vector<render::EnvMethod>& methods,
                                image::PlotSpec& plot) {
    auto reference = traced_sphere(run, sphere);
    TEXEL_TRY(reference);
    std::ostringstream csv;
    // time_noisy: the steady frames' wall times spread too much to trust (or were too few);
    // an empty frame_gpu_ms was not measured (no timestamps, or the traced row's CPU).
    csv << "method,size,rmse,psnr_db,first_ms,frame_ms,frame_gpu_ms,time_noisy\n";
    plot.title = "environment mapping: error against the traced reference vs frame time";
    plot.x_label = "steady frame, median wall ms (log scale)";
    plot.y_label = "RMSE, linear HDR, mirror pixels";
    plot.log_x = true;
    std::printf("%-10s %5s %8s %8s %9s %9s %9s\n", "method", "size", "rmse", "psnr", "first_ms",
                "frame_ms", "gpu_ms");
    for (std::size_t mi = 0; mi < methods.size(); ++mi) {
        image::PlotSeries series;
        series.name = render::env_method_name(methods[mi]);
        set_series_color(series, mi);
        for (std::uint32_t size : run.o.sizes) {
            auto row = method_row(run, sphere, methods[mi], size, *reference, series);
            TEXEL_TRY(row);
            csv << *row;
        }
        plot.series.push_back(std::move(series));
    }
    const scene::TraceStats& ts = reference->stats;
    char row[256];
    // One trace, on the CPU: no GPU time, and no spread to judge its time by.
    std::snprintf(row, sizeof row, "traced,%u,0,99,%.2f,%.2f,,yes\n", run.o.image, ts.trace_ms,
                  ts.trace_ms);
    csv << row;
    std::printf("%-10s %5s %8s %8s %9.2f (%llu rays, %llu triangles)\n", "traced", "-", "0", "-",
                ts.trace_ms, static_cast<unsigned long long>(ts.rays),
                static_cast<unsigned long long>(ts.triangles));
    return csv.str();
}

constexpr const char* kParallaxMethods[] = {"cube", "cube+proxy", "dynamic"};

// The room's mirror moved by `f` half widths from the capture point, seen by `cam`: each
// parallax method's row against the traced picture.
Status parallax_rows(EnvironmentRun& run, const scene::Scene& room, const scene::Camera& cam,
                     double f, std::vector<image::PlotSeries>& series, std::ostringstream& csv) {
    const std::uint32_t n = run.o.image;
    const glm::vec3 capture = room.capture_point();
    const float half_width = (scene::kRoomMax.x - scene::kRoomMin.x) * 0.5f;
    scene::Scene s = room;
    s.capture = capture;
    // A small mirror (radius 0.15 m against walls 1.25-2 m away): its own size adds little
    // parallax, so the error measures how far it is from the capture point.
    s.instances.back().transform = glm::scale(
        glm::translate(glm::mat4(1.0f),
                       capture + glm::vec3(static_cast<float>(f) * half_width, 0.0f, 0.0f)),
        glm::vec3(0.3f));
    scene::TraceOptions rt;
    rt.width = rt.height = n;
    rt.samples = run.o.trace_samples;
    auto ref = scene::trace_reference(s, cam, rt);
    TEXEL_TRY(ref);
    const std::vector<bool> m = mirror_mask(s, cam, n);
    for (int k = 0; k < 3; ++k) {
        scene::Scene variant = s;
        if (k == 1) {
            variant.environment_proxy = scene::Bounds{scene::kRoomMin, scene::kRoomMax};
        }
        render::RenderSettings settings;
        settings.width = settings.height = n;
        settings.camera = cam;
        settings.probe_size = 256;
        settings.env_method = k == 2 ? render::EnvMethod::Dynamic : render::EnvMethod::Cube;
        auto r = run.renderer.render(variant, settings);
        TEXEL_TRY(r);
        const Error2 e = masked_error(r->hdr, *ref, m);
        char row[128];
        std::snprintf(row, sizeof row, "%s,%.2f,%.5f,%.2f\n", kParallaxMethods[k], f, e.rmse,
                      e.psnr);
        csv << row;
        std::printf("parallax %-11s d/D %.2f: RMSE %.5f, PSNR %.2f dB\n", kParallaxMethods[k], f,
                    e.rmse, e.psnr);
        series[k].points.push_back({f, e.rmse, "", false});
    }
    return ok_status();
}

// 2. Parallax: the mirror sphere in the room, away from the capture point.
Result<std::string> parallax_csv(EnvironmentRun& run, image::PlotSpec& plot) {
    auto room = scene::make_builtin_scene("room");
    TEXEL_TRY(room);
    room->instances.pop_back();  // the torus
    scene::Camera cam = room->camera;
    cam.pose = {{0.5f, 0.55f, 1.6f}, {0.5f, 0.25f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    cam.fov_y_deg = 40.0f;
    std::ostringstream csv;
    csv << "method,d_over_D,rmse,psnr_db\n";
    plot.title = "parallax: mirror moved away from the capture point";
    plot.x_label = "d / D (D = the room's half width)";
    plot.y_label = "RMSE, linear HDR, mirror pixels";
    std::vector<image::PlotSeries> series(std::size(kParallaxMethods));
    for (std::size_t k = 0; k < series.size(); ++k) {
        series[k].name = kParallaxMethods[k];
        set_series_color(series[k], k);
    }
    for (double f : run.o.offsets) {
        char item[48];
        std::snprintf(item, sizeof item, "parallax d/D %.2f", f);
        run.progress.next(item);
        TEXEL_TRY(parallax_rows(run, *room, cam, f, series, csv));
    }
    plot.series = std::move(series);
    return csv.str();
}

// 3. Seams per mip level: the jump across face edges, seamless and face by face.
Result<std::string> seams_csv(EnvironmentRun& run, scene::Environment e) {
    std::ostringstream csv;
    csv << "level,texel_deg,seamless_jump,face_by_face_jump\n";
    run.progress.next("seams");
    auto cube = run.lab.environment_cube(e);
    TEXEL_TRY(cube);
    auto a = run.lab.seam_jumps(*cube, render::CubeSampling::Seamless);
    TEXEL_TRY(a);
    auto b = run.lab.seam_jumps(*cube, render::CubeSampling::FaceByFace);
    TEXEL_TRY(b);
    for (std::size_t level = 0; level < a->size(); ++level) {
        const double texel_deg = 90.0 / std::max(1u, e.face_size >> level);
        char row[128];
        std::snprintf(row, sizeof row, "%zu,%.3f,%.5f,%.5f\n", level, texel_deg, (*a)[level],
                      (*b)[level]);
        csv << row;
        std::printf("seams level %zu (%.2f deg texels): jump %.5f seamless, %.5f face by face\n",
                    level, texel_deg, (*a)[level], (*b)[level]);
    }
    return csv.str();
}

}  // namespace

int report_environment(const fs::path& dir, const EnvironmentReportOptions& o) {
    auto session = open_report(dir, o.validate, o.device);
    if (!session) {
        return report_fail(session.error());
    }
    std::uint32_t largest = 1;
    for (std::uint32_t s : o.sizes) {
        largest = std::max(largest, s);
    }
    auto sphere = mirror_sphere(largest);
    if (!sphere) {
        return report_fail(sphere.error());
    }
    // Every method the environment module names.
    const std::vector<render::EnvMethod> methods = values_of(render::kEnvMethodNames);
    // The traced reference, each method at each size, each parallax offset, the seams.
    Progress progress(1 + methods.size() * o.sizes.size() + o.offsets.size() + 1, o.progress);
    EnvironmentRun run{*(*session)->renderer, (*session)->lab(), o, dir, progress};
    image::PlotSpec plot, pplot;
    auto methods_table = methods_csv(run, *sphere, methods, plot);
    auto parallax =
        methods_table ? parallax_csv(run, pplot) : Result<std::string>(methods_table.error());
    scene::Environment seams_env = sphere->environment;
    seams_env.face_size = std::min(256u, largest);
    auto seams = parallax ? seams_csv(run, seams_env) : Result<std::string>(parallax.error());
    if (!seams) {
        return report_fail(seams.error());
    }
    progress.end();
    if (auto w = write_report(dir,
                              {{"environment_methods.csv", *methods_table},
                               {"environment_parallax.csv", *parallax},
                               {"environment_seams.csv", *seams}},
                              {{"environment.png", &plot}, {"environment_parallax.png", &pplot}});
        !w) {
        return report_fail(w.error());
    }
    std::printf("wrote %s\n", (dir / "environment_methods.csv").c_str());
    return kExitOk;
}

}  // namespace texel::report
