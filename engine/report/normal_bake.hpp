#pragma once
// Baked normal maps measured (texel report bake-normals, the normal-baking sample and the
// tests): a geodesic sphere (HIGH, 20 x 4^k triangles, radial normals) baked onto a coarse
// one, an icosahedron subdivided `low` times and drawn flat (LOW: each face its own normal
// and its own island in one atlas; 320 triangles at the default 2), then HIGH, LOW and LOW
// with the map rendered alike (Blinn-Phong grey, one directional light, MSAA 4) and
// compared over the pixels both cover: the RMSE of their 8-bit sRGB colour. What is left
// is the silhouette, which no normal map changes. The report sweeps the map's side (error
// against bake time) and HIGH's triangles (bake time against HIGH's size: the
// bounding-volume hierarchy's cost) into DIR/bake_normals.csv, DIR/bake_normals.png and
// DIR/bake_normals_time.png.

#include <cstdint>
#include <filesystem>

#include "core/result.hpp"
#include "image/image.hpp"
#include "render/renderer.hpp"
#include "report/registry.hpp"
#include "scene/normal_bake.hpp"
#include "scene/scene.hpp"

namespace texel::report {

struct BakeDemo {
    scene::Mesh high;  // the geodesic sphere
    scene::Mesh low;   // the coarse atlas, with the tangents the renderer uses
};
inline constexpr std::uint32_t kBakeDemoLow = 2;
BakeDemo bake_demo(std::uint32_t high_subdivisions, std::uint32_t low_subdivisions = kBakeDemoLow);

// `mesh` as the demo renders it; `normal_map` (encoded, any pixel type, 3 or 4 channels)
// becomes its tangent-space normal map.
scene::Scene bake_demo_scene(const scene::Mesh& mesh, const image::Image* normal_map);

struct BakeComparison {
    image::Image map;               // the baked map (encoded F32, 3 channels)
    image::Image high, low, baked;  // the renders (U8 sRGB RGBA; alpha is coverage)
    double rmse_low = 0.0;          // LOW alone against HIGH
    double rmse_baked = 0.0;        // LOW with the map against HIGH
    std::uint64_t pixels = 0;       // covered by both
    scene::BakeStats stats;
    double bake_ms = 0.0;  // bake_normals' wall time
};

// Bakes a `map_size` map from `demo` and renders the three views `image` pixels square.
Result<BakeComparison> compare_bake(render::Renderer& renderer, const BakeDemo& demo,
                                    std::uint32_t map_size, std::uint32_t image);

// |a - b| x gain per channel where both are covered, black elsewhere (opaque U8).
image::Image bake_error_image(const image::Image& a, const image::Image& b, float gain);

int report_bake_normals(const std::filesystem::path& dir, const Request& request);

}  // namespace texel::report
