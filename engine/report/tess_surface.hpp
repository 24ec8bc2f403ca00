#pragma once
// `texel report tess-surface -o DIR`: displacement's curved surfaces (--tess-surface flat,
// phong, pn) against the analytic sphere. An icosahedron inscribed in the unit sphere (20
// triangles, normals radial), its height flat (nothing displaced), tessellated at every
// level 1..64 in each mode, is rendered at MSAA 1 and its outline compared with the
// sphere's, traced per pixel centre: the silhouette error is the area where the two
// disagree over the sphere's circumference, in pixels (the mean distance between the
// outlines), against the scene pass's median GPU time. Then the cracks: background pixels
// inside the flat outline of a coarse UV sphere (a UV seam and two poles, 12 x 6) and of
// the cube (hard edges only) with each mode at level 16: every count 0.
// DIR/tess_surface.csv, DIR/tess_surface_cracks.csv, DIR/tess_surface.png and
// DIR/tess_surface_sheet.png (each mode at levels 4 and 64).

#include <cstdint>
#include <filesystem>

#include "core/result.hpp"
#include "image/image.hpp"
#include "render/renderer.hpp"
#include "report/registry.hpp"
#include "scene/scene.hpp"

namespace texel::report {

// The report's icosahedron, displaced by nothing, `mode` at tessellation level `level`.
scene::Scene tess_sphere_scene(scene::TessSurface mode, std::uint32_t level);

// The mean distance in pixels between the outline in `hdr` (alpha: coverage, MSAA 1) and
// the unit sphere's seen by `camera` at the same size.
double silhouette_error_px(const image::Image& hdr, const scene::Camera& camera);

// Background pixels inside the flat outline of `s` (against magenta, `side` square) once
// its materials are displaced by nothing with `mode` at level 16: cracks.
Result<std::uint64_t> tess_surface_cracks(render::Renderer& renderer, const scene::Scene& s,
                                          scene::TessSurface mode, std::uint32_t side);

// Flat, Phong and PN at levels 4 and 64, `side` pixels square each, MSAA 4: the report's
// DIR/tess_surface_sheet.png and a test's golden.
Result<image::Image> tess_surface_sheet(render::Renderer& renderer, std::uint32_t side);

int report_tess_surface(const std::filesystem::path& dir, const Request& request);

}  // namespace texel::report
