#pragma once
// The ray-traced reference of environment mapping: a CPU ray tracer in double precision.
// Primary rays through pixel centres; a mirror material (Material::chrome) reflects the
// ray, which is traced again against the scene (local reflections: a mirror sees the
// room, other mirrors and itself) up to max_depth times, and a ray that leaves the scene
// reads the environment exactly: bilinear on the source image, no mips
// (image::EnvironmentImage::lookup), turned and scaled as scene::Environment says.
// Surfaces are shaded as the rasteriser shades them: unlit (base colour x texture) or
// Blinn-Phong (ambient + Lambert + normalised Blinn-Phong for every punctual light and
// both projection lights, no shadows), textures and the slide read bilinearly at level 0
// (clamp to border reads the border), the omni projector's cube exactly
// (EnvironmentImage::lookup). Metallic-roughness materials are refused.
//
// The result is linear RGBA F32 (alpha 1), the same quantity the rasteriser's HDR target
// holds, so errors are measured before tonemapping.

#include <cstdint>

#include "core/result.hpp"
#include "image/image.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

struct TraceOptions {
    std::uint32_t width = 256;
    std::uint32_t height = 256;
    std::uint32_t max_depth = 8;  // reflections followed; deeper ones read the environment
    // samples x samples stratified rays per pixel, averaged (the pixel's box filter: 1 is
    // one ray through the centre, what the rasteriser does at MSAA 1).
    std::uint32_t samples = 1;
    bool background_environment = false;  // primary rays that miss show the environment
    // Primary rays that miss add nothing, and alpha is the pixel's coverage (the colour
    // premultiplied by it): the render composites the picture over an explicit background,
    // as the rasteriser's scene pass draws over nothing. Wins over background_environment.
    bool transparent_misses = false;
    std::uint32_t threads = 0;  // 0: the hardware's
};

struct TraceStats {
    std::uint64_t rays = 0;
    std::uint64_t triangles = 0;
    double build_ms = 0.0;
    double trace_ms = 0.0;
};

Result<image::Image> trace_reference(const Scene& scene, const Camera& camera,
                                     const TraceOptions& options, TraceStats* stats = nullptr);

}  // namespace texel::scene
