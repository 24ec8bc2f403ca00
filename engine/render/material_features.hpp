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
    kFeatureOcclusionTexture = 1u << 8,   // set 1, binding 5
    kFeatureEmissive = 1u << 9,           // a non-zero emissive factor
    kFeatureEmissiveTexture = 1u << 10,   // set 1, binding 6
    kFeatureVertexColor = 1u << 11,       // the mesh has COLOR_0: vertex stream 2
    kFeatureTextureTransform = 1u << 12,  // some slot has a KHR_texture_transform
    kFeatureUv1 = 1u << 13,               // some slot reads TEXCOORD_1: vertex stream 3
    kFeatureAlphaMask = 1u << 14,         // discard below the cutoff
    kFeatureAlphaBlend = 1u << 15,        // blended pipeline, no depth writes, drawn last
    kFeatureUnlit = 1u << 16,             // KHR_materials_unlit
};

// The material textures: the feature that samples each, its binding in set 1
// (shaders/include/material.glsl) and its slot.
struct MaterialTexture {
    std::uint32_t feature;
    std::uint32_t binding;
    scene::TextureSlot slot;
};
inline constexpr MaterialTexture kMaterialTextures[] = {
    {kFeatureBaseColorTexture, 1, scene::kSlotBaseColor},
    {kFeatureMetallicRoughnessTexture, 3, scene::kSlotMetallicRoughness},
    {kFeatureNormalMap, 4, scene::kSlotNormal},
    {kFeatureOcclusionTexture, 5, scene::kSlotOcclusion},
    {kFeatureEmissiveTexture, 6, scene::kSlotEmissive},
};

// The features that change the vertex shader and the vertex input (the streams read).
inline constexpr std::uint32_t kVertexFeatures = kFeatureNormalMap | kFeatureVertexColor | kFeatureUv1;

// Debug views that replace shading (RenderSettings::debug_view).
enum class DebugView : std::uint8_t { None, MipLevel };

std::uint32_t material_features(const scene::Scene& scene, const scene::Material& material,
                                DebugView view = DebugView::None);
// The material's features with those the mesh decides: vertex colour when it has COLOR_0,
// the second coordinate set only when it has TEXCOORD_1 (otherwise set 0 is read).
std::uint32_t instance_features(const scene::Scene& scene, const scene::Instance& instance,
                                DebugView view = DebugView::None);
shader::Defines feature_defines(std::uint32_t features);
// "BASE_COLOR_TEXTURE|..." or "none".
std::string feature_label(std::uint32_t features);

}  // namespace texel::render
