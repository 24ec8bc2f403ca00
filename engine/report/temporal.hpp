#pragma once
// `texel report temporal -o DIR [--quick]`: shimmering, which a still frame hides. Each
// setting renders a short camera move frame by frame, and so does a supersampled
// reference; a frame's change from the one before is compared with the reference's change
// at the same pixels. Flicker = RMS over pixels and frame pairs of
// (S[t+1] - S[t]) - (R[t+1] - R[t]), on display values (clamped, sRGB-encoded, 0..1): the
// change the reference does not have. Beside it, each frame's RMSE against the reference
// (the still-frame error), and the median GPU time of the scene pass over every frame.
//   filters   builtin:plane (the grazing checker), a slow dolly along the view (0.02 units
//             a frame), every --filter preset; the reference is bilinear at level 0,
//             supersampled and box-filtered, as the filtering report's;
//   parallax  the surface report's tile quad (surface_report_quad, height scale 0.04) seen
//             from 70 degrees, turning 0.5 degrees a frame about its normal: flat, bump,
//             each parallax method and displacement; the reference is the dense displaced
//             mesh (257^2 vertices), supersampled; measured inside the quad's border (its
//             texture coordinates in [0.08, 0.92]^2), where true geometry's silhouette
//             differs from the plane's whatever the method.
// DIR/temporal.csv and DIR/temporal.png (flicker against GPU time).

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/progress.hpp"

namespace texel::report {

struct TemporalReportOptions {
    std::uint32_t width = 256, height = 160;
    std::uint32_t supersample = 8;  // reference samples per pixel along each axis
    std::uint32_t frames = 16;      // the move's frames (frames - 1 pairs)
    bool validate = false;
    std::string device;
    Progress::Settings progress;
};

// The reduced sweep of --quick (and of `texel report all --quick`).
TemporalReportOptions quick_temporal_report();

int report_temporal(const std::filesystem::path& dir, const TemporalReportOptions& options);

}  // namespace texel::report
