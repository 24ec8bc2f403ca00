#include "report/normal_bake.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/log.hpp"
#include "core/stats.hpp"
#include "core/timer.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "report/output.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"

namespace texel::report {
namespace {

bool covered(const image::Image& a, std::uint32_t x, std::uint32_t y) {
    return a.get(x, y, 3) >= 1.0f;
}

// The RMSE of the colour over the pixels both renders cover fully, and their count.
std::pair<double, std::uint64_t> masked_rmse(const image::Image& a, const image::Image& b) {
    double sum = 0.0;
    std::uint64_t n = 0;
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            if (!covered(a, x, y) || !covered(b, x, y)) {
                continue;
            }
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = static_cast<double>(a.get(x, y, c)) - b.get(x, y, c);
                sum += d * d;
            }
            ++n;
        }
    }
    return {n ? std::sqrt(sum / (3.0 * static_cast<double>(n))) : 0.0, n};
}

Result<image::Image> render_demo(render::Renderer& renderer, const scene::Mesh& mesh,
                                 const image::Image* map, std::uint32_t image) {
    const scene::Scene s = bake_demo_scene(mesh, map);
    render::RenderSettings settings;
    settings.width = settings.height = image;
    settings.msaa = 4;
    settings.background = glm::vec4(0.0f);
    auto frame = renderer.render(s, settings);
    TEXEL_TRY(frame);
    return std::move(frame->ldr);
}

}  // namespace

BakeDemo bake_demo(std::uint32_t high_subdivisions, std::uint32_t low_subdivisions) {
    BakeDemo demo;
    demo.high = scene::make_icosphere(1.0f, high_subdivisions);
    // The coarse model as it is: flat faces, each vertex with its face's normal.
    scene::Mesh low =
        scene::make_triangle_atlas(scene::make_icosphere(1.0f, low_subdivisions), 0.04f);
    scene::set_face_normals(low);
    demo.low = scene::generate_tangents(low);
    return demo;
}

scene::Scene bake_demo_scene(const scene::Mesh& mesh, const image::Image* normal_map) {
    scene::Scene s;
    s.name = "bake demo";
    s.meshes.push_back(mesh);
    scene::Material m;
    m.base_color = {0.75f, 0.75f, 0.75f, 1.0f};
    m.specular = 0.3f;
    m.shininess = 24.0f;
    if (normal_map) {
        s.textures.push_back({"baked normals", normal_map->converted(image::PixelType::U8, 4),
                              image::TexelFormat::Rgba8Unorm});
        m.normal_texture = 0;
    }
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 20.0f, 20.0f, 3.0f);
    s.lights[0].direction = glm::normalize(glm::vec3(0.6f, 0.7f, 0.4f));
    return s;
}

Result<BakeComparison> compare_bake(render::Renderer& renderer, const BakeDemo& demo,
                                    std::uint32_t map_size, std::uint32_t image) {
    BakeComparison c;
    scene::BakeOptions options;
    options.size = map_size;
    options.cage = 0.3;  // an icosahedron's faces lie at most 0.205 inside the sphere
    Timer timer;
    auto map = scene::bake_normals(demo.high, demo.low, options, &c.stats);
    TEXEL_TRY(map);
    c.bake_ms = timer.elapsed_ms();
    c.map = std::move(*map);
    for (auto [mesh, normals, out] :
         {std::tuple{&demo.high, (const image::Image*)nullptr, &c.high},
          std::tuple{&demo.low, (const image::Image*)nullptr, &c.low},
          std::tuple{&demo.low, (const image::Image*)&c.map, &c.baked}}) {
        auto rendered = render_demo(renderer, *mesh, normals, image);
        TEXEL_TRY(rendered);
        *out = std::move(*rendered);
    }
    c.rmse_low = masked_rmse(c.low, c.high).first;
    std::tie(c.rmse_baked, c.pixels) = masked_rmse(c.baked, c.high);
    return c;
}

image::Image bake_error_image(const image::Image& a, const image::Image& b, float gain) {
    image::Image out(a.width(), a.height(), 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            const bool both = covered(a, x, y) && covered(b, x, y);
            for (std::uint32_t c = 0; c < 3; ++c) {
                out.set(x, y, c, both ? std::fabs(a.get(x, y, c) - b.get(x, y, c)) * gain : 0.0f);
            }
            out.set(x, y, 3, 1.0f);
        }
    }
    return out;
}

namespace {

struct BakeRow {
    std::uint32_t subdivisions = 5;
    std::uint32_t map_size = 256;
};

// The bake's wall time over `runs` bakes (the first is compare_bake's).
Spread bake_time(const BakeDemo& demo, std::uint32_t map_size, double first_ms, int runs) {
    std::vector<double> times{first_ms};
    for (int k = 1; k < runs; ++k) {
        scene::BakeOptions options;
        options.size = map_size;
        options.cage = 0.3;
        Timer timer;
        (void)scene::bake_normals(demo.high, demo.low, options);
        times.push_back(timer.elapsed_ms());
    }
    return spread(times);
}

// One row: its CSV line (printed too) and its plot points.
Result<std::string> bake_row(render::Renderer& renderer, const BakeRow& row, std::uint32_t image,
                             int runs, image::PlotSeries& error, image::PlotSeries& time) {
    const BakeDemo demo = bake_demo(row.subdivisions);
    auto c = compare_bake(renderer, demo, row.map_size, image);
    TEXEL_TRY(c);
    const Spread ms = bake_time(demo, row.map_size, c->bake_ms, runs);
    char line[512];
    std::snprintf(line, sizeof line,
                  "%zu,%zu,%u,%llu,%llu,%.2f,%.2f,%.2f,%.2f,%.2f,%s,%.5f,%.5f,%llu\n",
                  c->stats.high_triangles, c->stats.low_triangles, row.map_size,
                  static_cast<unsigned long long>(c->stats.covered),
                  static_cast<unsigned long long>(c->stats.missed), ms.median, ms.iqr,
                  c->stats.build_ms, c->stats.rays_ms, c->stats.pad_ms, ms.noisy() ? "yes" : "no",
                  c->rmse_baked, c->rmse_low, static_cast<unsigned long long>(c->pixels));
    std::printf("HIGH %7zu tris  map %4u^2  bake %9.2f ms%s  RMSE %.5f (LOW alone %.5f)\n",
                c->stats.high_triangles, row.map_size, ms.median, ms.noisy() ? " (noisy)" : "",
                c->rmse_baked, c->rmse_low);
    const std::string label = std::to_string(row.map_size);
    error.points.push_back({ms.median, c->rmse_baked, label, false, ms.noisy()});
    time.points.push_back({static_cast<double>(c->stats.high_triangles), ms.median,
                           std::to_string(row.subdivisions), false, ms.noisy()});
    return std::string(line);
}

}  // namespace

int report_bake_normals(const std::filesystem::path& dir, const Request& request) {
    auto device = open_report(dir, request.validate, request.device);
    if (!device) {
        return report_fail(device.error());
    }
    const std::uint32_t image = request.quick ? 128 : 256;
    const int runs = request.quick ? 1 : 3;
    const std::uint32_t time_map = request.quick ? 128u : 1024u;
    std::vector<BakeRow> rows;
    for (std::uint32_t size : {16u, 32u, 64u, 128u, 256u, 512u, 1024u}) {
        if (!request.quick || size <= 128) {
            rows.push_back({5, size});
        }
    }
    for (std::uint32_t subdivisions : {3u, 4u, 6u, 7u}) {
        if (!request.quick || subdivisions <= 4) {
            rows.push_back({subdivisions, time_map});
        }
    }
    image::PlotSpec error_plot;
    error_plot.title = "bake-normals: LOW + baked map against HIGH, per map side";
    error_plot.x_label = "bake wall time, ms (log scale)";
    error_plot.y_label = "RMSE of the render against HIGH's (8-bit sRGB, 0..1)";
    error_plot.log_x = true;
    image::PlotSpec time_plot;
    time_plot.title = "bake-normals: bake time against HIGH's triangles";
    time_plot.x_label = "HIGH's triangles (log scale)";
    time_plot.y_label = "bake wall time, ms (log scale)";
    time_plot.log_x = time_plot.log_y = true;
    image::PlotSeries error{"map side"};
    image::PlotSeries time{"HIGH level, map " + std::to_string(time_map)};
    set_series_color(error, 0);
    set_series_color(time, 1);
    std::ostringstream csv;
    csv << "high_triangles,low_triangles,map_size,covered,missed,bake_ms_median,bake_ms_iqr,"
           "build_ms,rays_ms,pad_ms,bake_noisy,rmse_baked,rmse_low,pixels\n";
    Progress progress(rows.size(), request.progress);
    for (const BakeRow& row : rows) {
        progress.next("HIGH level " + std::to_string(row.subdivisions) + ", map " +
                      std::to_string(row.map_size));
        image::PlotSeries scratch;
        const bool sweep_size = row.subdivisions == 5;
        auto line = bake_row(*(*device)->renderer, row, image, runs, sweep_size ? error : scratch,
                             sweep_size ? scratch : time);
        if (!line) {
            return report_fail(line.error());
        }
        csv << *line;
        if (sweep_size && row.map_size == time_map) {
            time.points.push_back(scratch.points.back());
        }
    }
    progress.end();
    if (auto ok = (*device)->check_validation(); !ok) {
        return report_fail(ok.error());
    }
    error_plot.series.push_back(std::move(error));
    std::sort(time.points.begin(), time.points.end(),
              [](const image::PlotPoint& a, const image::PlotPoint& b) { return a.x < b.x; });
    time_plot.series.push_back(std::move(time));
    if (auto written = write_report(
            dir, {{"bake_normals.csv", csv.str()}},
            {{"bake_normals.png", &error_plot}, {"bake_normals_time.png", &time_plot}});
        !written) {
        return report_fail(written.error());
    }
    std::printf("wrote %s\n", (dir / "bake_normals.csv").c_str());
    return kExitOk;
}

}  // namespace texel::report
