#include "report/uv_distortion.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/stats.hpp"
#include "core/timer.hpp"
#include "image/image_io.hpp"
#include "image/plot.hpp"
#include "report/output.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/uv_distortion.hpp"
#include "scene/uv_generation.hpp"

namespace texel::report {

namespace {

using math::Intermediate;
using math::ProjectionMethod;

// Error against time: the angle distortion against the mapping's CPU time (median of
// kRepeats runs of generate_uvs on one thread).
constexpr int kRepeats = 9;

// One mapping of one object's mesh: its CSV row (printed too) and its points on the
// stretch and time series; an error when generate_uvs is not deterministic.
Result<std::string> mapping_row(const char* object, const scene::Mesh& mesh, Intermediate im,
                                ProjectionMethod pm, image::PlotSeries& series,
                                image::PlotSeries& time_series) {
    scene::UvGenerationStats gen;
    const scene::Mesh mapped = scene::generate_uvs(mesh, im, pm, &gen);
    std::vector<double> times;
    for (int k = 0; k < kRepeats; ++k) {
        Timer timer;
        const scene::Mesh again = scene::generate_uvs(mesh, im, pm, nullptr);
        times.push_back(timer.elapsed_ms());
        if (again.vertices.size() != mapped.vertices.size()) {
            return make_error(ErrorCode::InvalidArgument,
                              "uv-distortion: generate_uvs is not deterministic");
        }
    }
    const Spread cpu = spread(times);
    const scene::UvDistortion d = scene::measure_uv_distortion(mapped);
    char row[512];
    std::snprintf(row, sizeof row,
                  "%s,%s,%s,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%zu,%zu,%zu,%zu,%zu,%.4f,%."
                  "4f,%.4f,%.4f,%.4f,%.4f,%s\n",
                  object, math::intermediate_name(im), math::projection_method_name(pm),
                  d.triangles, d.degenerate, d.flipped, d.area_mean, d.area_max, d.angle_mean,
                  d.angle_max, gen.seam_triangles, gen.pole_triangles, gen.face_triangles,
                  gen.added_vertices, gen.fallback_vertices, d.area_median, d.area_p95,
                  d.angle_median, d.angle_p95, cpu.median, cpu.iqr, cpu.noisy() ? "yes" : "no");
    std::printf("%-7s %-9s %-20s %8zu %5zu %5zu %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %8.3f%s\n",
                object, math::intermediate_name(im), math::projection_method_name(pm), d.triangles,
                d.degenerate, d.flipped, d.area_mean, d.area_median, d.area_p95, d.angle_mean,
                d.angle_median, d.angle_p95, cpu.median, cpu.noisy() ? " (noisy)" : "");
    // Short labels: the intermediate's and the method's initials (cyl/in, sph/c ...).
    const std::string label = std::string(math::intermediate_name(im)).substr(0, 3) + "/" +
                              (pm == ProjectionMethod::IntermediateNormal ? "in"
                               : pm == ProjectionMethod::ObjectNormal     ? "on"
                                                                          : "c");
    series.points.push_back({d.area_median, d.angle_median, label, false});
    time_series.points.push_back({cpu.median, d.angle_median, label, false, cpu.noisy()});
    return std::string(row);
}

// Blended box mapping at `sharpness`: no coordinates are generated (the shader blends the
// projections), so its seam and time columns are empty.
std::string triplanar_row(const char* object, const scene::Mesh& mesh, float sharpness,
                          image::PlotSeries& series) {
    const scene::UvDistortion d = scene::measure_triplanar_distortion(mesh, sharpness);
    char method[32];
    std::snprintf(method, sizeof method, "triplanar:%g", static_cast<double>(sharpness));
    char row[512];
    std::snprintf(
        row, sizeof row, "%s,box,%s,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,,,,,,%.4f,%.4f,%.4f,%.4f,,,\n",
        object, method, d.triangles, d.degenerate, d.flipped, d.area_mean, d.area_max, d.angle_mean,
        d.angle_max, d.area_median, d.area_p95, d.angle_median, d.angle_p95);
    std::printf("%-7s %-9s %-20s %8zu %5zu %5zu %9.3f %9.3f %9.3f %9.3f %9.3f %9.3f %8s\n", object,
                "box", method, d.triangles, d.degenerate, d.flipped, d.area_mean, d.area_median,
                d.area_p95, d.angle_mean, d.angle_median, d.angle_p95, "-");
    series.points.push_back(
        {d.area_median, d.angle_median, std::string("box/t") + (method + 9), false});
    return row;
}

}  // namespace

int report_uv_distortion(const std::filesystem::path& dir, const Progress::Settings& settings) {
    const char* objects[] = {"sphere", "cube", "torus", "blob"};
    const Intermediate intermediates[] = {Intermediate::Cylinder, Intermediate::Sphere,
                                          Intermediate::Box};
    const ProjectionMethod methods[] = {ProjectionMethod::IntermediateNormal,
                                        ProjectionMethod::ObjectNormal, ProjectionMethod::Centroid};
    std::ostringstream csv;
    csv << "object,intermediate,method,triangles,degenerate,flipped,area_mean,area_max,angle_mean,"
           "angle_max,"
           "seam_triangles,pole_triangles,face_triangles,added_vertices,fallback_vertices,"
           "area_median,area_p95,angle_median,angle_p95,cpu_ms_median,cpu_ms_iqr,cpu_noisy\n";
    std::printf("%-7s %-9s %-20s %8s %5s %5s %9s %9s %9s %9s %9s %9s %8s\n", "object", "interm.",
                "method", "tris", "degen", "flip", "area_mean", "area_med", "area_p95",
                "angle_mean", "angle_med", "angle_p95", "CPU ms");
    image::PlotSpec time_plot;
    time_plot.title = "two-part mapping: angle distortion against CPU time (per mesh)";
    time_plot.x_label = "generate_uvs CPU time, ms (median of 9, log scale)";
    time_plot.y_label = "angle distortion, median (1 = conformal)";
    time_plot.log_x = true;
    image::PlotSpec plot;
    plot.title = "two-part mapping: texture stretch per object (area-weighted medians)";
    plot.x_label = "area distortion, median (log scale; 1 = even texel density)";
    plot.y_label = "angle distortion, median (1 = conformal)";
    plot.log_x = true;
    const float sharpnesses[] = {1.0f, 4.0f, 16.0f};
    Progress progress(std::size(objects) * std::size(intermediates) * std::size(methods), settings);
    for (const char* object : objects) {
        auto scene = scene::make_builtin_scene(object);
        if (!scene) {
            log::error(scene.error().message);
            return kExitFailure;
        }
        image::PlotSeries series;
        series.name = object;
        set_series_color(series, plot.series.size());
        image::PlotSeries time_series = series;
        for (Intermediate im : intermediates) {
            for (ProjectionMethod pm : methods) {
                progress.next(std::string(object) + " " + math::intermediate_name(im) + " " +
                              math::projection_method_name(pm));
                auto row = mapping_row(object, scene->meshes.front(), im, pm, series, time_series);
                if (!row) {
                    log::error(row.error().message);
                    return kExitFailure;
                }
                csv << *row;
            }
        }
        for (float k : sharpnesses) {
            csv << triplanar_row(object, scene->meshes.front(), k, series);
        }
        plot.series.push_back(std::move(series));
        time_plot.series.push_back(std::move(time_series));
    }
    progress.end();
    const std::filesystem::path file = dir / "uv_distortion.csv";
    const std::filesystem::path picture = dir / "uv_distortion.png";
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (auto written =
            write_report(dir, {{"uv_distortion.csv", csv.str()}},
                         {{"uv_distortion.png", &plot}, {"uv_distortion_time.png", &time_plot}});
        !written) {
        log::error(written.error().message);
        return kExitFailure;
    }
    std::printf("wrote %s, %s and uv_distortion_time.png\n", file.c_str(), picture.c_str());
    return kExitOk;
}

}  // namespace texel::report
