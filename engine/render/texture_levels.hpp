#pragma once
// Which mip levels of each texture a view can sample, bounded on the CPU from the geometry
// before anything is uploaded. For every triangle that uses a texture (clipped to the near
// plane, skipped when wholly outside the view), the pixel-to-texel Jacobian of its
// perspective mapping is evaluated at its corners, edge midpoints and centre; the level of
// detail the sampler computes from it (log2 of the longer footprint axis in texels, or of
// the shorter where anisotropic filtering picks the level from it) bounds the finest level
// any of its pixels reads. Levels finer than floor(bound - margin) are never read, so a
// texture uploaded from there on renders the same image as the whole chain: the sampler
// then computes its level from the smaller base and lands on the same level of the chain.
//
// Textures read in ways this bound does not model keep every level, with the reason:
// samplers without mips, LOD bias or clamps, shader filters (bicubic, footprint) and
// rip-maps, and height maps (parallax and displacement step through them with their own
// derivatives).

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace texel::render {

// The bound is taken this many levels finer than computed: pixel derivatives are finite
// differences over 2x2 quads (helper pixels lie outside the triangle), not the analytic
// Jacobian at the points measured. Anisotropic filtering adds a level (the sampler's
// probe count rounds the axis ratio up).
inline constexpr float kSampledLevelMargin = 0.5f;

struct SampledLevels {
    std::uint32_t first_level = 0;  // levels above it are never sampled
    float finest_lod = 0.0f;        // the bound before the margin (+inf: not seen)
    std::string note;               // for --stats: why these levels
};

// The footprints a view samples each scene texture with: measured once from the geometry,
// then turned into levels for any texture size (the size is known before a texture is
// decoded or read from a cache, the pixels are not). Safe to query from several threads.
class SampledFootprints {
public:
    // `default_anisotropy` is what samplers with Sampler::default_filter get
    // (RenderSettings::default_anisotropy as resolved). Textures need not have pixels yet.
    static SampledFootprints measure(const scene::Scene& scene, const scene::Camera& camera,
                                     std::uint32_t width, std::uint32_t height,
                                     float default_anisotropy);

    // Texture `index` of the scene measured, `width` x `height` at level 0.
    SampledLevels levels(std::size_t index, std::uint32_t width, std::uint32_t height) const;
    // Every texture of the scene measured, each at its full size (Texture::full_width, or
    // the size of its pixels).
    std::vector<SampledLevels> levels(const scene::Scene& scene) const;

private:
    struct PerTexture {
        std::string reason;              // non-empty: every level is kept, for this reason
        bool anisotropic = false;        // the level comes from the footprint's minor axis
        std::vector<glm::mat2> samples;  // d(uv)/d(pixel) at points of visible triangles
    };
    std::vector<PerTexture> m_textures;
};

// One entry per scene texture, each at the size of its pixels.
std::vector<SampledLevels> sampled_levels(const scene::Scene& scene, const scene::Camera& camera,
                                          std::uint32_t width, std::uint32_t height,
                                          float default_anisotropy);

}  // namespace texel::render
