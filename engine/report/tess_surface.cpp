#include "report/tess_surface.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/exit_codes.hpp"
#include "image/contact_sheet.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"

namespace texel::report {
namespace {

constexpr scene::TessSurface kModes[] = {scene::TessSurface::Flat, scene::TessSurface::Phong,
                                         scene::TessSurface::Pn};

// Displacement with a flat height (white), so only the tessellated surface shows.
void displace_by_nothing(scene::Scene& s, scene::TessSurface mode, std::uint32_t level) {
    image::Image white(1, 1, 4, image::PixelType::U8);
    for (std::uint32_t c = 0; c < 4; ++c) {
        white.set(0, 0, c, 1.0f);
    }
    s.textures.push_back({"white height", std::move(white), image::TexelFormat::Rgba8Unorm});
    for (scene::Material& m : s.materials) {
        m.surface = scene::Surface::Displacement;
        m.height_texture = static_cast<int>(s.textures.size()) - 1;
        m.height_scale = 0.0f;
        m.tess_pixels = 0.25f;  // every edge at the level cap
        m.tess_max_level = level;
        m.tess_surface = mode;
    }
}

}  // namespace

Result<std::uint64_t> tess_surface_cracks(render::Renderer& renderer, const scene::Scene& s,
                                          scene::TessSurface mode, std::uint32_t side) {
    render::RenderSettings rs;
    rs.width = rs.height = side;
    rs.background = glm::vec4(1.0f, 0.0f, 1.0f, 1.0f);
    auto shape = renderer.render(s, rs);
    TEXEL_TRY(shape);
    scene::Scene curved = s;
    displace_by_nothing(curved, mode, 16);
    auto image = renderer.render(curved, rs);
    TEXEL_TRY(image);
    const float magenta[3] = {1.0f, 0.0f, 1.0f};
    return image::background_inside(shape->ldr, image->ldr, magenta);
}

scene::Scene tess_sphere_scene(scene::TessSurface mode, std::uint32_t level) {
    scene::Scene s;
    s.name = "icosahedron";
    s.meshes.push_back(scene::make_icosphere(1.0f, 0));
    scene::Material m;
    m.base_color = {0.8f, 0.8f, 0.8f, 1.0f};
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 20.0f, 15.0f, 3.0f);
    displace_by_nothing(s, mode, level);
    return s;
}

double silhouette_error_px(const image::Image& hdr, const scene::Camera& camera) {
    const std::uint32_t w = hdr.width(), h = hdr.height();
    const glm::dmat4 inv = glm::inverse(
        glm::dmat4(camera.view_projection(static_cast<float>(w) / static_cast<float>(h))));
    std::uint64_t sphere = 0, differ = 0;
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            const glm::dvec2 ndc((x + 0.5) / w * 2.0 - 1.0, (y + 0.5) / h * 2.0 - 1.0);
            const glm::dvec4 a = inv * glm::dvec4(ndc, 0.0, 1.0);
            const glm::dvec4 b = inv * glm::dvec4(ndc, 1.0, 1.0);
            const glm::dvec3 o = glm::dvec3(a) / a.w;
            const glm::dvec3 d = glm::normalize(glm::dvec3(b) / b.w - o);
            // |o + t d| = 1 has a root where the discriminant is not negative.
            const double half_b = glm::dot(o, d);
            const bool inside = half_b * half_b - (glm::dot(o, o) - 1.0) >= 0.0;
            const bool drawn = hdr.get(x, y, 3) >= 0.5f;
            sphere += inside;
            differ += inside != drawn;
        }
    }
    const double radius = std::sqrt(static_cast<double>(sphere) / 3.14159265358979);
    return radius > 0.0 ? static_cast<double>(differ) / (2.0 * 3.14159265358979 * radius) : 0.0;
}

namespace {

struct SilhouetteRow {
    double error_px = 0.0;
    std::optional<double> gpu_ms;
    bool noisy = true;
    image::Image hdr;
};

Result<SilhouetteRow> silhouette_row(render::Renderer& renderer, scene::TessSurface mode,
                                     std::uint32_t level, std::uint32_t side,
                                     std::uint32_t frames) {
    const scene::Scene s = tess_sphere_scene(mode, level);
    render::RenderSettings rs;
    rs.width = rs.height = side;
    rs.background = glm::vec4(0.0f);
    auto prepared = renderer.prepare(s);
    TEXEL_TRY(prepared);
    auto timed = timed_render(renderer, **prepared, rs, frames);
    TEXEL_TRY(timed);
    SilhouetteRow row;
    row.error_px = silhouette_error_px(timed->hdr, s.camera);
    row.gpu_ms = timed->scene_gpu_ms;
    row.noisy = timed->noisy;
    row.hdr = std::move(timed->hdr);
    return row;
}

// The cracks table: a coarse UV sphere (seam and poles) and the cube (hard edges).
Result<std::string> crack_table(render::Renderer& renderer, std::uint32_t side) {
    auto cube = scene::make_builtin_scene("cube");
    TEXEL_TRY(cube);
    scene::Scene sphere = *cube;
    sphere.name = "uv-sphere-12x6";
    sphere.meshes[0] = scene::make_uv_sphere(1.0f, 12, 6);
    std::string csv = "mesh,mode,level,cracks\n";
    for (const scene::Scene* s : {&sphere, &*cube}) {
        for (scene::TessSurface mode : kModes) {
            auto n = tess_surface_cracks(renderer, *s, mode, side);
            TEXEL_TRY(n);
            csv +=
                s->name + "," + scene::tess_surface_name(mode) + ",16," + std::to_string(*n) + "\n";
            std::printf("cracks  %-15s %-6s %llu\n", s->name.c_str(),
                        scene::tess_surface_name(mode), static_cast<unsigned long long>(*n));
        }
    }
    return csv;
}

}  // namespace

Result<image::Image> tess_surface_sheet(render::Renderer& renderer, std::uint32_t side) {
    std::vector<image::SheetCell> cells;
    for (std::uint32_t level : {4u, 64u}) {
        for (scene::TessSurface mode : kModes) {
            render::RenderSettings rs;
            rs.width = rs.height = side;
            rs.msaa = 4;
            auto frame = renderer.render(tess_sphere_scene(mode, level), rs);
            TEXEL_TRY(frame);
            cells.push_back({std::move(frame->ldr), std::string(scene::tess_surface_name(mode)) +
                                                        ", level " + std::to_string(level)});
        }
    }
    image::SheetLayout layout;
    layout.columns = 3;
    layout.label_height = 14;
    layout.title_height = 18;
    layout.title = "--tess-surface on an icosahedron";
    return image::make_contact_sheet(cells, layout);
}

int report_tess_surface(const std::filesystem::path& dir, const Request& request) {
    auto device = open_report(dir, request.validate, request.device);
    if (!device) {
        return report_fail(device.error());
    }
    render::Renderer& renderer = *(*device)->renderer;
    const std::uint32_t side = request.quick ? 128 : 256;
    const std::uint32_t frames = request.quick ? 1 : 5;
    const std::vector<std::uint32_t> levels =
        request.quick ? std::vector<std::uint32_t>{1, 4, 16}
                      : std::vector<std::uint32_t>{1, 2, 4, 8, 16, 32, 64};
    image::PlotSpec plot;
    plot.title = "tess-surface: an icosahedron's outline against the sphere's, per level";
    plot.x_label = "scene pass GPU time, ms (log scale)";
    plot.y_label = "silhouette error, pixels (mean distance between outlines; log scale)";
    plot.log_x = plot.log_y = true;
    std::ostringstream csv;
    csv << "mode,level,silhouette_px,gpu_ms,gpu_noisy\n";
    Progress progress(std::size(kModes) * levels.size() + 1, request.progress);
    for (scene::TessSurface mode : kModes) {
        image::PlotSeries series;
        series.name = scene::tess_surface_name(mode);
        set_series_color(series, plot.series.size());
        for (std::uint32_t level : levels) {
            progress.next(series.name + " level " + std::to_string(level));
            auto row = silhouette_row(renderer, mode, level, side, frames);
            if (!row) {
                return report_fail(row.error());
            }
            csv << series.name << ',' << level << ',' << csv_number(row->error_px, 4) << ','
                << csv_number(row->gpu_ms, 3) << ',' << (row->noisy ? "yes" : "no") << '\n';
            std::printf("%-6s level %2u  silhouette %8.4f px  GPU %s ms\n", series.name.c_str(),
                        level, row->error_px, csv_number(row->gpu_ms, 3).c_str());
            if (row->gpu_ms) {
                series.points.push_back({*row->gpu_ms, std::max(row->error_px, 1e-3),
                                         std::to_string(level), false, row->noisy});
            }
        }
        plot.series.push_back(std::move(series));
    }
    progress.next("cracks");
    auto crack_csv = crack_table(renderer, side);
    if (!crack_csv) {
        return report_fail(crack_csv.error());
    }
    progress.end();
    if (auto ok = (*device)->check_validation(); !ok) {
        return report_fail(ok.error());
    }
    if (auto written = write_report(
            dir, {{"tess_surface.csv", csv.str()}, {"tess_surface_cracks.csv", *crack_csv}},
            {{"tess_surface.png", &plot}});
        !written) {
        return report_fail(written.error());
    }
    auto sheet = tess_surface_sheet(renderer, 128);
    if (!sheet) {
        return report_fail(sheet.error());
    }
    if (auto saved = image::save_image(dir / "tess_surface_sheet.png", *sheet); !saved) {
        return report_fail(saved.error());
    }
    std::printf("wrote %s\n", (dir / "tess_surface.csv").c_str());
    return kExitOk;
}

}  // namespace texel::report
