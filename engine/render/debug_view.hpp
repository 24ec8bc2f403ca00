#pragma once
// The renderer's debug views (part of the public render API, which holds no Vulkan type).

#include <cstdint>

namespace texel::render {

// Debug views that replace shading (RenderSettings::debug_view). SurfaceUv and
// ShadingNormal write the values themselves into the HDR image (texel report surface
// measures parallax hits and bump normals with them). MipLevel colours the base
// colour's level of detail; the slot views output one texture slot's filtered value as it
// is read (colour slots linear, data slots as stored; black where the material has no
// texture in the slot), before any shading, alpha test or normal decoding.
enum class DebugView : std::uint8_t {
    None,
    MipLevel,
    BaseColor,
    MetallicRoughness,
    Normal,
    Occlusion,
    Emissive,
    SurfaceUv,      // the coordinates after the surface mode (parallax), r = s, g = t
    ShadingNormal,  // the world-space shading normal, signed (read the HDR image)
    // The floor of a frame's cost (texel bench --floor): every draw's geometry, blending and
    // culling as the material has them, shaded by a constant (no texture, light or map).
    Floor,
};

}  // namespace texel::render
