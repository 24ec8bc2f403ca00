#pragma once
// Image-based lighting for metallic-roughness materials (engine/math/ibl_math.hpp has the
// mathematics; shaders/include/ibl.glsl the lookups):
//   - specular: a prefiltered cube, RGBA16F, IblSettings::size at level 0, one level per
//     prefilter_levels (down to 4^2); level 0 is the mirror (roughness 0), the last
//     roughness 1, and each level between the narrowest GGX lobe its face resolves
//     (RoughnessLevels::Resolved: at 128^2, 6 levels of 0, 0.306, 0.433, 0.612, 0.866, 1);
//     Made on the GPU by shaders/compute/prefilter.comp from the environment cube;
//   - diffuse: an irradiance cube of kIrradianceSize^2 faces, the exact cosine-weighted
//     sum over the source's texels (image::irradiance_cube) at each texel's direction, as
//     the Khronos glTF Sample Renderer's Lambertian-filtered cube holds it. The 9
//     spherical-harmonic coefficients projected from every source texel (windowed only as
//     strongly as the environment needs for its irradiance not to ring below zero:
//     math::sh_window_strength) are kept for --stats and the reports: SH9 rings under a
//     studio's key light (22% too bright facing away from it, 29% too dark below);
//   - the split sum's BRDF table (n.v, roughness): math::make_brdf_table, computed when
//     texel is built.
// Fireflies: every prefilter sample reads the environment at the level of its own solid
// angle (filtered importance sampling), and samples brighter than IblSettings::clamp
// times the environment's mean luminance are scaled down to that; the luminance removed
// is measured per level (IblData::lost_fraction) and printed by --stats.
// The prefiltered maps, the coefficients and the table are cached on disk, keyed by a hash
// of the environment's pixels and every parameter (ibl_key).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"
#include "math/ibl_math.hpp"
#include "scene/scene.hpp"

namespace texel::render {

struct IblData;

struct IblSettings {
    // Lit metallic-roughness materials are lit by the environment (or builtin:studio when
    // the scene has none) instead of the constant ambient term.
    bool enabled = true;
    std::uint32_t samples = 256;  // GGX samples per prefiltered texel (levels above 0)
    std::uint32_t size = 128;     // the prefiltered cube's face side at level 0
    // Sample luminance clamp as a multiple of the environment's mean luminance; 0: none
    // (the default: filtered importance sampling alone handles fireflies, and a clamp takes
    // most of a small sun's light away; texel report ibl measures it).
    float clamp = 0.0f;
    std::filesystem::path cache_dir;  // <dir>/ibl/<key>.ibl; empty: no disk cache
    // Maps read from files (--ibl-maps, read_ibl_maps): used as they are, in place of the
    // environment's; the other settings above do not apply to them.
    std::shared_ptr<const IblData> given;
};

inline constexpr std::uint32_t kBrdfTableSize = 64;
// The irradiance cube's face side: irradiance is a cosine convolution, smooth at any
// source, and bilinear between 32^2 texels (2.8 degrees) is within 0.1% of it.
inline constexpr std::uint32_t kIrradianceSize = 32;
inline constexpr std::uint32_t kBrdfTableSamples = 1024;
// The face side of builtin:studio when it stands in for a missing environment.
inline constexpr std::uint32_t kStudioFaceSize = 128;

std::uint32_t prefilter_levels(std::uint32_t size);

// How the prefiltered cube's levels spread over roughness (level k of L has side
// size >> k; level 0 is always the mirror, the last level roughness 1).
enum class RoughnessLevels {
    // texel's: each level between holds the narrowest lobe its own face resolves, GGX
    // alpha = kLobeTexels face-centre texels (2 / side each): at 128^2 (6 levels) 0, 0.306,
    // 0.433, 0.612, 0.866, 1. A narrower lobe on a small face is blurred by the face's
    // bilinear reconstruction (texel report ibl, "levels" rows).
    Resolved,
    // Filament's: 1 - sqrt(1 - k / (L - 1)), read at (L - 1) r (2 - r); dense at low
    // roughness, where lobes then sit on faces too coarse for them.
    Quadratic,
    // The Khronos glTF Sample Renderer's: k / (L - 1).
    Linear,
};
inline constexpr double kLobeTexels = 3.0;
float prefilter_level_roughness(std::uint32_t level, std::uint32_t levels,
                                RoughnessLevels spacing = RoughnessLevels::Resolved);
// The (fractional) level the shaders read for `roughness`: the inverse of the above
// (shaders/include/math.glsl, prefilter_lod, for the default spacing).
float prefilter_lod(float roughness, std::uint32_t levels,
                    RoughnessLevels spacing = RoughnessLevels::Resolved);

// What one prefilter made, as the cache stores it.
struct IblData {
    std::uint32_t size = 0;
    std::uint32_t levels = 0;
    // Level-major, six faces per level, RGBA F16; alpha: the luminance the clamp removed.
    std::vector<image::Image> prefiltered;
    // The irradiance cube's six faces (kIrradianceSize^2, RGBA F16, Vulkan's order).
    std::vector<image::Image> irradiance;
    math::ShCoefficients sh{};
    double window_strength = 0.0;  // math::sh_window_strength of sh
    double mean_luminance = 0.0;
    double clamp_luminance = 0.0;       // 0: no clamp
    std::vector<double> lost_fraction;  // per level: removed / (kept + removed), over the sphere
};
// The per-level lost fractions from the prefiltered levels' alpha (solid-angle weighted).
std::vector<double> clamp_losses(const IblData& data);

// Hash of the environment's pixels, rotation, intensity and face size, and every IBL
// parameter (and the format version).
std::uint64_t ibl_key(const scene::Environment& env, const IblSettings& settings);
std::filesystem::path ibl_cache_file(const std::filesystem::path& cache_dir, std::uint64_t key);
// Writes atomically. Reading fails (with the reason) on a missing, truncated or corrupt
// file, or one made for another key: the caller prefilters again.
Status write_ibl_cache(const std::filesystem::path& file, std::uint64_t key, const IblData& data);
Result<IblData> read_ibl_cache(const std::filesystem::path& file, std::uint64_t key);

// The environment's part of image-based lighting, computed on the CPU from its image: the
// 9 SH coefficients of its radiance and their window, its mean and clamp luminance, and the
// irradiance cube (exact cosine sums, clamped to the half range, RGBA F16). The size,
// levels and prefiltered cube are the GPU's part (render/ibl_module.cpp).
IblData ibl_environment_terms(const scene::Environment& env, const IblSettings& settings);

// The maps as files other renderers read (texel cube --prefiltered), and texel too
// (--ibl-maps): `ktx2` holds the prefiltered specular cube (R16G16B16A16_SFLOAT, six faces,
// every level; alpha the luminance the clamp removed), ibl_maps_companions names the
// irradiance cube (KTX2, 32^2) and a JSON file of the SH coefficients (radiance L_lm, bands
// 0..2, in sh_basis's order), the levels' roughness and how they were made. All three are
// encoded before any is written; each is written atomically.
struct IblMapFiles {
    std::filesystem::path prefiltered, irradiance, sh;
};
IblMapFiles ibl_maps_companions(const std::filesystem::path& ktx2);
Status write_ibl_maps(const std::filesystem::path& ktx2, const IblData& data,
                      const IblSettings& settings, const std::string& source);
// The three files read back (errors name the file and what is wrong), as the renderer
// made them: a render lit by them is the render lit by the environment they came from.
Result<IblData> read_ibl_maps(const std::filesystem::path& ktx2);

// The BRDF table, computed when texel was built (texel-brdf-table, the same
// math::make_brdf_table) and compiled in.
struct BrdfTableLoad {
    math::BrdfTable table;
    double ms = 0.0;
};
BrdfTableLoad load_brdf_table();

}  // namespace texel::render
