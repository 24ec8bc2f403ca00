#pragma once
// `texel report materials -o DIR`: the material modules' image-based lobes against the
// brute-force integral under builtin:sky, and what each module costs the scene pass:
//   materials_lobes.csv  per lobe, roughness and n.v: the shader's approximation (the GPU
//       prefiltered cube read at the lobe's mirror direction and level, times its weight)
//       against the exact integral of that lobe's BRDF times the environment over every
//       source texel (importance-sampled where the texels cannot resolve a near-mirror
//       lobe), relative RMS of luminance over the report's normals. Lobes: the clear coat
//       as the Khronos renderer weighs it (prefiltered x F(n.v)) and as texel does (the
//       split sum, prefiltered x (F0 A + B)); the dielectric
//       lobe with KHR_materials_specular's strength and colour, and with an IOR of 3
//       (split sum, F0 A + F90 B); the anisotropic lobe (strength 0.8) read about the
//       Khronos renderer's bent normal, against the texel sum of the anisotropic GGX lobe
//       (roughness 0.3 and up, where the texels resolve it). Single scattering on both
//       sides: the multiple-scattering factor is the base lobe's model (texel report ibl).
//   materials_cost.csv   the scene pass's GPU time of nine spheres under image-based
//       light with each module's material (five interleaved rounds of five frames, the
//       median of the rounds' medians), and its ratio to the plain metallic-roughness
//       material's.
//   materials.png        each lobe's error against roughness.

#include <filesystem>

#include "report/registry.hpp"

namespace texel::report {

int report_materials(const std::filesystem::path& dir, const Request& request);

}  // namespace texel::report
