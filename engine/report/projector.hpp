#pragma once
// The highlights report's projector section (`texel report highlights`): the projection
// lights (--projector) against the ray-traced reference, which lights the scene with them
// exactly (scene/ray_trace.hpp: the slide read bilinearly at level 0, the omni cube
// exactly, `samples` x `samples` rays per pixel: the pixel's box filter), and their time.
// On builtin:stage (no other lights, ambient 0.02): a slide projected head-on onto the back
// wall, the same slide raked across the floor (a footprint stretched about 3:1, where the
// anisotropy the projector's sampler gets matters), and the omni projector's builtin:faces
// cube from the middle of the stage; each at MSAA 1 and 4, the slides with anisotropy 1
// and 16. Linear HDR over every pixel.
//   DIR/projector.csv  case, msaa, anisotropy, rmse, max_abs, psnr_db, the frame's GPU time
//     and the same frame's without the projector (their difference is the projector's
//     cost), noisy;
//   DIR/projector.png  RMSE against GPU time.

#include <cstdint>
#include <filesystem>

#include "core/progress.hpp"
#include "core/result.hpp"

namespace texel::render {
class Renderer;
}

namespace texel::report {

struct ProjectorReportOptions {
    std::uint32_t width = 192, height = 128;
    std::uint32_t samples = 16;  // reference rays per pixel along each axis
    std::uint32_t frames = 5;    // steady renders timed per setting
};

Status report_projector(render::Renderer& renderer, const std::filesystem::path& dir,
                        const ProjectorReportOptions& options, Progress& progress);

// How many Progress items report_projector uses.
std::size_t projector_items();

}  // namespace texel::report
