#pragma once
// `texel report ibl -o DIR`: image-based lighting against the brute-force integral, on
// builtin:sky (64^2 faces: a sun disc of radiance 40 over a sky and a checkered ground):
//   ibl_roughness.csv  per roughness 0, 0.1 .. 1 and n.v: the specular radiance of a white
//       metal (f0 = 1) over 24 normals, as the shaders compute it (GPU prefiltered cube at
//       the reflection vector and level roughness (levels - 1), times the BRDF table),
//       and as the ideal split sum (the exact prefiltered lobe times the exact BRDF
//       integral), each against the exact integral of the BRDF times the environment
//       over every source texel: relative RMS errors. The ideal split sum's error is the
//       approximation's own (its lobe is the one for n = v = r); the difference between the
//       two is the sampling and the map's.
//   ibl_samples.csv    the prefiltered map against the exact lobe at every level's roughness
//       for sample counts 16 .. 4096 and map sizes 32 .. 256, with the prefilter's time.
//   ibl_clamp.csv      a single-texel sun of 60000 on black: the firefly clamp's removed
//       light per level and the error it leaves, against no clamp.
//   ibl_diffuse.csv    irradiance: 9 SH coefficients windowed and not, and exactly convolved
//       cubes of 8^2 and 16^2 (bilinear between texel centres), against the exact
//       cosine-weighted integral over 256 normals, for sky, studio and the single sun;
//       relative RMS, the most negative value (ringing) and the CPU time to make each.
//   ibl.png            error against prefilter time (samples and sizes).

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/progress.hpp"
#include "image/environment_image.hpp"

namespace texel::report {

struct IblReportOptions {
    bool quick = false;  // fewer sample counts, sizes and normals
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};

int report_ibl(const std::filesystem::path& dir, const IblReportOptions& options);

// A black equirectangular image width x width/2 with one texel of `radiance` at
// (3 width / 8, width / 8) (all black for 0): the report's and the stability cases' sun.
image::EnvironmentImage single_texel_sun(std::uint32_t width, float radiance);

}  // namespace texel::report
