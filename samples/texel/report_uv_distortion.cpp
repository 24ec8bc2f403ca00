#include "texel/report_uv_distortion.hpp"

#include <cstdio>
#include <sstream>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/uv_distortion.hpp"
#include "scene/uv_generation.hpp"
#include "texel/cli_options.hpp"

namespace texel::cli {

int report_uv_distortion(const std::filesystem::path& dir) {
    using math::Intermediate;
    using math::ProjectionMethod;
    const char* objects[] = {"sphere", "cube", "torus", "blob"};
    const Intermediate intermediates[] = {Intermediate::Cylinder, Intermediate::Sphere, Intermediate::Box};
    const ProjectionMethod methods[] = {ProjectionMethod::IntermediateNormal, ProjectionMethod::ObjectNormal,
                                        ProjectionMethod::Centroid};
    std::ostringstream csv;
    csv << "object,intermediate,method,triangles,degenerate,flipped,area_mean,area_max,angle_mean,angle_max,"
           "seam_triangles,pole_triangles,face_triangles,added_vertices,fallback_vertices\n";
    std::printf("%-7s %-9s %-20s %8s %5s %5s %9s %9s %9s %9s\n", "object", "interm.", "method", "tris", "degen",
                "flip", "area_mean", "area_max", "angle_mean", "angle_max");
    const int total = 4 * 3 * 3;
    int done = 0;
    for (const char* object : objects) {
        auto scene = scene::make_builtin_scene(object);
        if (!scene) {
            log::error(scene.error().message);
            return kExitFailure;
        }
        const scene::Mesh& mesh = scene->meshes.front();
        for (Intermediate im : intermediates) {
            for (ProjectionMethod pm : methods) {
                std::fprintf(stderr, "\r[%2d/%d] %s %s %s          ", ++done, total, object,
                             math::intermediate_name(im), math::projection_method_name(pm));
                std::fflush(stderr);
                scene::UvGenerationStats gen;
                const scene::Mesh mapped = scene::generate_uvs(mesh, im, pm, &gen);
                const scene::UvDistortion d = scene::measure_uv_distortion(mapped);
                char row[512];
                std::snprintf(row, sizeof row, "%s,%s,%s,%zu,%zu,%zu,%.4f,%.4f,%.4f,%.4f,%zu,%zu,%zu,%zu,%zu\n", object,
                              math::intermediate_name(im), math::projection_method_name(pm), d.triangles, d.degenerate,
                              d.flipped, d.area_mean, d.area_max, d.angle_mean, d.angle_max, gen.seam_triangles,
                              gen.pole_triangles, gen.face_triangles, gen.added_vertices, gen.fallback_vertices);
                csv << row;
                std::printf("%-7s %-9s %-20s %8zu %5zu %5zu %9.3f %9.3f %9.3f %9.3f\n", object,
                            math::intermediate_name(im), math::projection_method_name(pm), d.triangles, d.degenerate,
                            d.flipped, d.area_mean, d.area_max, d.angle_mean, d.angle_max);
            }
        }
    }
    std::fprintf(stderr, "\n");
    const std::filesystem::path file = dir / "uv_distortion.csv";
    if (auto written = write_file_atomic(file, csv.str(), true); !written) {
        log::error(written.error().message);
        return kExitFailure;
    }
    std::printf("wrote %s\n", file.c_str());
    return kExitOk;
}

}  // namespace texel::cli
