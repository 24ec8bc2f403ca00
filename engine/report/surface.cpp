#include "report/surface.hpp"
#include "image/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/stats.hpp"
#include "image/image_io.hpp"
#include "image/plot.hpp"
#include "math/surface_detail.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/displacement.hpp"
#include "scene/primitives.hpp"
#include "scene/procedural.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

namespace fs = std::filesystem;

constexpr float kQuadHalf = 1.0f;  // the quad spans -1..1 in x and z, uv 0..1

}  // namespace

scene::Scene surface_report_quad(const image::Image& height, float scale, float view_deg) {
    scene::Scene s;
    s.name = "surface report quad";
    s.meshes.push_back(scene::make_quad(2.0f * kQuadHalf, {0, 0}, {1, 1}));
    s.textures.push_back({"tiles", height, image::TexelFormat::Rgba8Unorm});
    scene::Material m;
    m.height_texture = 0;
    m.height_scale = scale;
    m.specular = 0.3f;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    const float a = glm::radians(view_deg);
    s.camera.pose = {{0.0f, 2.2f * std::cos(a), 2.2f * std::sin(a)},
                     {0.0f, 0.0f, 0.0f},
                     {0.0f, 0.0f, view_deg < 1.0f ? -1.0f : 0.0f}};
    if (view_deg >= 1.0f) {
        s.camera.pose.up = {0.0f, 1.0f, 0.0f};
    }
    s.camera.fov_y_deg = 45.0f;
    s.camera.near_plane = 0.01f;
    s.lights[0].direction = glm::normalize(glm::vec3(-0.6f, 0.5f, 0.3f));
    return s;
}

namespace {

struct Row {
    std::string mode, knob;
    double value = 0.0;
    double rmse = 0.0;
    double uv_mean = -1.0, uv_p95 = -1.0;  // texels; -1: not a parallax mode
    double angle_mean = 0.0, angle_p95 = 0.0, angle_max = 0.0;
    std::optional<double> gpu_ms;  // empty: no timestamps
    bool gpu_noisy = true;         // Spread::noisy of the timed frames
    // Displacement: background pixels inside a displaced builtin:cube's outline (its 12
    // edges are UV seams and hard edges); -1 for the other modes.
    std::int64_t cracks = -1;
};

struct Setting {
    scene::Surface mode;
    std::string knob;
    double value;
    float scale = 0.04f;
    float view = 45.0f;
    std::uint32_t steps = 32;
    std::uint32_t refine = 5;
};

// Every mode at its defaults, then each knob swept: steps, tessellation, refinement,
// height scale and view angle.
std::vector<Setting> surface_settings(bool quick) {
    std::vector<Setting> settings;
    for (auto mode : {scene::Surface::Flat, scene::Surface::Bump, scene::Surface::ParallaxOffset,
                      scene::Surface::ParallaxLimited}) {
        settings.push_back({mode, "-", 0.0});
    }
    const std::vector<std::uint32_t> steps =
        quick ? std::vector<std::uint32_t>{4, 32}
              : std::vector<std::uint32_t>{4, 8, 16, 32, 64, 128};
    for (auto mode : {scene::Surface::Steep, scene::Surface::Occlusion, scene::Surface::Relief}) {
        for (std::uint32_t k : steps) {
            Setting st{mode, "steps", static_cast<double>(k)};
            st.steps = k;
            settings.push_back(st);
        }
    }
    for (float px :
         quick ? std::vector<float>{8.0f} : std::vector<float>{32.0f, 16.0f, 8.0f, 4.0f, 2.0f}) {
        settings.push_back({scene::Surface::Displacement, "tess pixels", px});
    }
    for (std::uint32_t r :
         quick ? std::vector<std::uint32_t>{0, 5} : std::vector<std::uint32_t>{0, 2, 5, 8}) {
        Setting st{scene::Surface::Relief, "refine (16 steps)", static_cast<double>(r)};
        st.steps = 16;
        st.refine = r;
        settings.push_back(st);
    }
    for (float sc : quick ? std::vector<float>{0.01f, 0.08f}
                          : std::vector<float>{0.01f, 0.02f, 0.04f, 0.08f}) {
        for (auto mode : {scene::Surface::Bump, scene::Surface::Occlusion}) {
            Setting st{mode, "height scale", sc};
            st.scale = sc;
            settings.push_back(st);
        }
    }
    for (float v :
         quick ? std::vector<float>{0.0f, 85.0f} : std::vector<float>{0.0f, 30.0f, 60.0f, 85.0f}) {
        for (auto mode : {scene::Surface::Bump, scene::Surface::Occlusion}) {
            Setting st{mode, "view angle", v};
            st.view = v;
            settings.push_back(st);
        }
    }
    return settings;
}

// What every setting's measurement reads: the renderer, the height field, the image side,
// the undisplaced cube of the crack counts and its picture, the true-geometry references.
struct SurfaceRun {
    render::Renderer& renderer;
    const SurfaceReportOptions& o;
    const fs::path& dir;
    std::uint32_t n;
    const image::Image& tiles;
    const scene::Scene& cube;
    render::RenderSettings crack_settings;
    const image::Image& cube_shape;  // the undisplaced cube's LDR picture
    std::map<std::pair<float, float>, image::Image> references;
};

// The field's normal at `uv` (central differences half a texel apart), in world space.
glm::dvec3 field_normal(const image::Image& tiles, glm::dvec2 uv, float scale) {
    const double texels = tiles.width();
    const double e = 0.5 / texels;
    const double hu = (scene::height_bilinear(tiles, uv + glm::dvec2(e, 0)) -
                       scene::height_bilinear(tiles, uv - glm::dvec2(e, 0))) /
                      (2 * e);
    const double hv = (scene::height_bilinear(tiles, uv + glm::dvec2(0, e)) -
                       scene::height_bilinear(tiles, uv - glm::dvec2(0, e))) /
                      (2 * e);
    const double k = scale / (2.0 * kQuadHalf);
    return glm::normalize(glm::dvec3(-k * hu, 1.0, -k * hv));
}

double mean(const std::vector<double>& v) {
    double sum = 0.0;
    for (double d : v) {
        sum += d;
    }
    return sum / v.size();
}

// Per pixel on the quad: how far the hit coordinates shown are from the exact parallax hit
// (texels) and the angle of the shown normal from the field's at the coordinates shown.
void hit_errors(const SurfaceRun& run, const Setting& st, const scene::Camera& cam,
                const image::Image& uv_image, const image::Image& normal_image, Row& row) {
    const std::uint32_t n = run.n;
    const double texels = run.tiles.width();
    const glm::dmat4 inv = glm::inverse(glm::dmat4(cam.projection_matrix(1.0f)) *
                                        glm::dmat4(math::view_matrix(cam.pose)));
    std::vector<double> uv_err, angle;
    const bool parallax = st.mode != scene::Surface::Flat && st.mode != scene::Surface::Bump &&
                          st.mode != scene::Surface::Displacement;
    for (std::uint32_t y = 0; y < n; ++y) {
        for (std::uint32_t x = 0; x < n; ++x) {
            if (uv_image.get(x, y, 3) < 0.999f) {
                continue;  // not covered by the quad
            }
            const glm::dvec2 ndc((x + 0.5) / n * 2.0 - 1.0, (y + 0.5) / n * 2.0 - 1.0);
            const glm::dvec4 a = inv * glm::dvec4(ndc, 0.0, 1.0);
            const glm::dvec4 b = inv * glm::dvec4(ndc, 1.0, 1.0);
            const glm::dvec3 eye = glm::dvec3(a) / a.w;
            const glm::dvec3 ray = glm::normalize(glm::dvec3(b) / b.w - eye);
            if (!(ray.y < -1e-6)) {
                continue;
            }
            const glm::dvec3 hit = eye + ray * (-eye.y / ray.y);  // the quad's plane y = 0
            const glm::dvec2 uv0((hit.x + kQuadHalf) / (2 * kQuadHalf),
                                 (hit.z + kQuadHalf) / (2 * kQuadHalf));
            if (uv0.x < 0.02 || uv0.x > 0.98 || uv0.y < 0.02 || uv0.y > 0.98) {
                continue;  // tile edges of the quad itself
            }
            const glm::dvec2 got(uv_image.get(x, y, 0), uv_image.get(x, y, 1));
            glm::dvec2 want = uv0;
            if (parallax) {
                const glm::dvec3 v =
                    math::view_in_texture({2 * kQuadHalf, 0, 0}, {0, 0, 2 * kQuadHalf}, -ray);
                // P_u x P_v points down for this chart: the field lies along +n = -y.
                const glm::dvec3 vt(v.x, v.y, std::fabs(v.z));
                // The depth in world units, as the shader's: view_in_texture's xy are
                // texture units per world unit along the view, its z world units.
                want = math::parallax_hit(
                    [&](glm::dvec2 q) { return scene::height_bilinear(run.tiles, q); }, uv0, vt,
                    st.scale, 2048);
                uv_err.push_back(glm::length(got - want) * texels);
            } else if (st.mode == scene::Surface::Displacement) {
                want = got;  // true geometry: the pixel shows the surface at its own uv
            }
            const glm::dvec3 truth = field_normal(run.tiles, want, st.scale);
            const glm::dvec3 shown(normal_image.get(x, y, 0), normal_image.get(x, y, 1),
                                   normal_image.get(x, y, 2));
            const double len = glm::length(shown);
            if (len > 0.0) {
                angle.push_back(
                    glm::degrees(std::acos(std::clamp(glm::dot(shown / len, truth), -1.0, 1.0))));
            }
        }
    }
    if (!uv_err.empty()) {
        row.uv_mean = mean(uv_err);
        row.uv_p95 = percentile(uv_err, 0.95);
    }
    if (!angle.empty()) {
        row.angle_mean = mean(angle);
        row.angle_p95 = percentile(angle, 0.95);
        row.angle_max = *std::max_element(angle.begin(), angle.end());
    }
}

// The true geometry for the setting's scale and view: a finely displaced mesh, rendered
// once per pair and kept.
Result<const image::Image*> reference_for(SurfaceRun& run, const Setting& st, const scene::Scene& s,
                                          const render::RenderSettings& rs) {
    auto& reference = run.references[{st.scale, st.view}];
    if (reference.empty()) {
        scene::Scene truth = s;
        truth.meshes[0] = scene::displaced_quad(run.tiles, st.scale, 257);
        truth.materials[0].height_texture = -1;
        auto r = run.renderer.render(truth, rs);
        TEXEL_TRY(r);
        reference = std::move(r->hdr);
    }
    return &reference;
}

// The median scene-pass GPU time of the report's frames into `row`.
Status time_frames(SurfaceRun& run, render::PreparedScene& prepared,
                   const render::RenderSettings& rs, Row& row) {
    std::vector<double> gpu;
    for (std::uint32_t f = 0; f < run.o.frames; ++f) {
        auto again = run.renderer.render(prepared, rs);
        TEXEL_TRY(again);
        if (again->stats.scene_gpu_ms) {
            gpu.push_back(*again->stats.scene_gpu_ms);
        }
    }
    if (!gpu.empty()) {
        const Spread timed = spread(gpu);
        row.gpu_ms = timed.median;
        row.gpu_noisy = timed.noisy();
    }
    return ok_status();
}

// Displacement: background pixels inside the displaced cube's outline.
Result<std::int64_t> cracks(SurfaceRun& run, const Setting& st) {
    scene::Scene c = run.cube;
    c.materials[0].surface = scene::Surface::Displacement;
    c.materials[0].height_scale = 0.1f;
    c.materials[0].tess_pixels = static_cast<float>(st.value);
    c.materials[0].tess_max_level = 64;
    auto displaced = run.renderer.render(c, run.crack_settings);
    TEXEL_TRY(displaced);
    const float magenta[3] = {1.0f, 0.0f, 1.0f};
    return static_cast<std::int64_t>(
        image::background_inside(run.cube_shape, displaced->ldr, magenta));
}

// One setting: its picture against the true geometry, its time, its cracks, its hits.
Result<Row> measure_setting(SurfaceRun& run, const Setting& st, bool first) {
    scene::Scene s = surface_report_quad(run.tiles, st.scale, st.view);
    render::RenderSettings rs;
    rs.width = rs.height = run.n;
    auto reference = reference_for(run, st, s, rs);
    TEXEL_TRY(reference);
    scene::Material& m = s.materials[0];
    m.surface = st.mode;
    m.parallax_max_steps = st.steps;
    m.parallax_min_steps = std::max(1u, st.steps / 4);
    m.parallax_refine = st.refine;
    if (st.mode == scene::Surface::Displacement) {
        m.tess_pixels = static_cast<float>(st.value);
        m.tess_max_level = 64;
    }
    auto prepared = run.renderer.prepare(s);
    TEXEL_TRY(prepared);
    auto image = run.renderer.render(**prepared, rs);
    TEXEL_TRY(image);
    // Strips for the page: each mode at its default knobs, beside the true geometry.
    if (st.knob == "-" || (st.knob == "steps" && st.steps == 32) ||
        (st.mode == scene::Surface::Displacement && st.value == 8.0)) {
        if (first) {
            TEXEL_TRY(save_strip(run.dir, "0_reference_displaced_mesh", **reference));
        }
        TEXEL_TRY(save_strip(run.dir, scene::surface_name(st.mode), image->hdr));
    }
    Row row{scene::surface_name(st.mode), st.knob, st.value};
    row.rmse = image::rmse_rgb(image->hdr, **reference);
    TEXEL_TRY(time_frames(run, **prepared, rs, row));
    if (st.mode == scene::Surface::Displacement) {
        auto c = cracks(run, st);
        TEXEL_TRY(c);
        row.cracks = *c;
    }
    // Hit coordinates and normals, per pixel on the quad.
    render::RenderSettings dv = rs;
    dv.background = glm::vec4(0.0f);
    dv.debug_view = render::DebugView::SurfaceUv;
    auto uv_image = run.renderer.render(**prepared, dv);
    TEXEL_TRY(uv_image);
    dv.debug_view = render::DebugView::ShadingNormal;
    auto normal_image = run.renderer.render(**prepared, dv);
    TEXEL_TRY(normal_image);
    hit_errors(run, st, s.camera, uv_image->hdr, normal_image->hdr, row);
    return row;
}

// surface.csv (printed as a table too) and surface.png: error against GPU time per mode.
Status write_surface(const fs::path& dir, const std::vector<Row>& rows) {
    std::ostringstream csv;
    csv << "mode,knob,value,rmse,hit_uv_mean_texels,hit_uv_p95_texels,normal_deg_mean,"
           "normal_deg_p95,normal_deg_max,gpu_ms,cracks,gpu_noisy\n";
    std::printf("%-17s %-18s %7s %8s %8s %8s %7s %7s %7s %7s %6s\n", "mode", "knob", "value",
                "rmse", "uv_mean", "uv_p95", "n_mean", "n_p95", "n_max", "gpu_ms", "cracks");
    image::PlotSpec plot;
    plot.title = "surface detail: error against the displaced mesh vs GPU time";
    plot.x_label = "scene pass, median GPU ms (log scale)";
    plot.y_label = "RMSE, linear HDR";
    plot.log_x = true;
    std::map<std::string, image::PlotSeries> series;
    const float colors[7][3] = {{0.4f, 0.4f, 0.4f}, {0.15f, 0.35f, 0.8f}, {0.85f, 0.4f, 0.1f},
                                {0.9f, 0.7f, 0.1f}, {0.2f, 0.6f, 0.2f},   {0.6f, 0.2f, 0.6f},
                                {0.1f, 0.6f, 0.7f}};
    for (const Row& r : rows) {
        char line[512];
        const std::string gpu = csv_number(r.gpu_ms, 3);
        std::snprintf(line, sizeof line, "%s,%s,%g,%.5f,%.4f,%.4f,%.3f,%.3f,%.3f,%s,%lld,%s\n",
                      r.mode.c_str(), r.knob.c_str(), r.value, r.rmse, r.uv_mean, r.uv_p95,
                      r.angle_mean, r.angle_p95, r.angle_max, gpu.c_str(),
                      static_cast<long long>(r.cracks), r.gpu_noisy ? "yes" : "no");
        csv << line;
        std::printf("%-17s %-18s %7g %8.5f %8.3f %8.3f %7.2f %7.2f %7.2f %7s %6lld%s\n",
                    r.mode.c_str(), r.knob.c_str(), r.value, r.rmse, r.uv_mean, r.uv_p95,
                    r.angle_mean, r.angle_p95, r.angle_max, gpu.c_str(),
                    static_cast<long long>(r.cracks), r.gpu_noisy ? " noisy" : "");
        if (r.gpu_ms && (r.knob == "-" || r.knob == "steps" || r.knob == "tess pixels")) {
            image::PlotSeries& ps = series[r.mode];
            if (ps.name.empty()) {
                ps.name = r.mode;
                const std::size_t ci = series.size() - 1;
                std::copy(colors[ci % 7], colors[ci % 7] + 3, ps.color);
            }
            ps.points.push_back({*r.gpu_ms, r.rmse,
                                 r.knob == "-" ? "" : std::to_string(static_cast<int>(r.value)),
                                 false, r.gpu_noisy});
        }
    }
    for (auto& [name, ps] : series) {
        plot.series.push_back(ps);
    }
    auto png = image::scatter_plot(plot);
    TEXEL_TRY(png);
    TEXEL_TRY(write_file_atomic(dir / "surface.csv", csv.str()));
    TEXEL_TRY(image::save_image(dir / "surface.png", *png));
    std::printf("wrote %s\n", (dir / "surface.csv").c_str());
    return ok_status();
}

}  // namespace

int report_surface(const fs::path& dir, const SurfaceReportOptions& o) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    auto session = session::Device::create({o.validate, o.device, false});
    if (!session) {
        return report_fail(session.error());
    }
    render::Renderer& renderer = *(*session)->renderer;
    const std::uint32_t n = o.quick ? 96 : o.image;
    const image::Image tiles = scene::tile_height_texture(64, 4);
    const std::vector<Setting> settings = surface_settings(o.quick);

    // The cube the crack counts use, undisplaced, against magenta.
    auto cube = scene::make_builtin_scene("cube");
    if (!cube) {
        return report_fail(cube.error());
    }
    render::RenderSettings crack_settings;
    crack_settings.width = crack_settings.height = n;
    crack_settings.background = glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);
    auto cube_shape = renderer.render(*cube, crack_settings);
    if (!cube_shape) {
        return report_fail(cube_shape.error());
    }
    SurfaceRun run{renderer, o, dir, n, tiles, *cube, crack_settings, cube_shape->ldr, {}};

    std::vector<Row> rows;
    Progress progress(settings.size(), o.progress);
    for (std::size_t si = 0; si < settings.size(); ++si) {
        const Setting& st = settings[si];
        char item[96];
        std::snprintf(item, sizeof item, "%s %s %g", scene::surface_name(st.mode), st.knob.c_str(),
                      st.value);
        progress.begin(si, item);
        auto row = measure_setting(run, st, rows.empty());
        if (!row) {
            return report_fail(row.error());
        }
        rows.push_back(*row);
        progress.end();
    }
    if (auto w = write_surface(dir, rows); !w) {
        return report_fail(w.error());
    }
    return kExitOk;
}

}  // namespace texel::report
