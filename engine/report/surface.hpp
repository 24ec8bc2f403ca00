#pragma once
// `texel report surface -o DIR`: every surface mode and knob against true geometry, on a
// 2x2 quad with the tile height map (4 x 4 tiles, 64^2 texels) seen from 45 degrees
// unless the sweep says otherwise:
//   image   RMSE (linear HDR) against a dense mesh displaced by the same field on the CPU
//           (257^2 vertices, normals from the field), rendered by the same engine;
//   hit uv  for the parallax modes, the coordinates each pixel settled on (the SurfaceUv
//           debug view) against the exact ray-height-field intersection
//           (math::parallax_hit on the bilinear field): mean and p95 in texels;
//   normal  for every mode, the shading normal (the ShadingNormal view) against the
//           field's analytic normal at the same coordinates: mean, p95 and max degrees;
//   time    the median GPU time of the scene pass;
//   cracks  for displacement, the background pixels inside a displaced builtin:cube's
//           outline against magenta at the same pixels per segment (the cube's 12 edges
//           are UV seams and hard edges; the quad's only seams are its border).
// Sweeps: steps 4..128 (steep, occlusion, relief), relief refinement 0..8, displacement's
// pixels per tessellated segment 32..2, height scale, view angle 0..85 degrees.
// DIR/surface.csv and DIR/surface.png (RMSE against GPU time).

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/progress.hpp"
#include "scene/scene.hpp"

namespace texel::report {

struct SurfaceReportOptions {
    std::uint32_t image = 256;
    std::uint32_t frames = 5;
    bool quick = false;  // fewer settings, 96^2 images
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};

int report_surface(const std::filesystem::path& dir, const SurfaceReportOptions& options);

// The report's scene: the 2x2 quad (uv 0..1) with `height` as its height map at `scale`,
// seen from `view_deg` off its normal, one directional light (also texel report temporal's).
scene::Scene surface_report_quad(const image::Image& height, float scale, float view_deg);

}  // namespace texel::report
