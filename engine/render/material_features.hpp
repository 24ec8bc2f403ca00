#pragma once
// A material's shader features as a bitmask. Each bit becomes a HAVE_* define, so a
// scene compiles exactly the fragment-shader variants its materials use.

#include <cstdint>
#include <string>

#include "scene/scene.hpp"
#include "shader/shader_compiler.hpp"

namespace texel::render {

enum MaterialFeature : std::uint32_t {
    kFeatureBaseColorTexture = 1u << 0,
    kFeatureBicubicBSpline = 1u << 1,     // base colour sampled with the B-spline filter
    kFeatureBicubicCatmullRom = 1u << 2,  // ... with the Catmull-Rom filter
    kFeatureMipLevelView = 1u << 3,       // debug: colour by the mip level sampled
    kFeatureRipmap = 1u << 4,             // base colour is a rip-map atlas (set 1, binding 2 = table)
    kFeaturePbr = 1u << 5,                // metallic-roughness shading
    kFeatureMetallicRoughnessTexture = 1u << 6,  // set 1, binding 3
    kFeatureNormalMap = 1u << 7,          // set 1, binding 4; reads the tangent vertex stream
};

// Debug views that replace shading (RenderSettings::debug_view).
enum class DebugView : std::uint8_t { None, MipLevel };

std::uint32_t material_features(const scene::Scene& scene, const scene::Material& material,
                                DebugView view = DebugView::None);
shader::Defines feature_defines(std::uint32_t features);
// "BASE_COLOR_TEXTURE|..." or "none".
std::string feature_label(std::uint32_t features);

}  // namespace texel::render
