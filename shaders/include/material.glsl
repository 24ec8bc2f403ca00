// Material block (std140; mirrors MaterialUniforms in engine/render/gpu_scene.hpp).
#ifndef TEXEL_MATERIAL_GLSL
#define TEXEL_MATERIAL_GLSL

const int kSlotBaseColor = 0;
const int kSlotMetallicRoughness = 1;
const int kSlotNormal = 2;
const int kSlotOcclusion = 3;
const int kSlotEmissive = 4;

layout(set = 1, binding = 0, std140) uniform Material {
    vec4 base_color;  // linear rgba
    vec4 emissive;    // linear rgb (strength included)
    float specular;   // Blinn-Phong: specular reflectance
    float shininess;  // Blinn-Phong: exponent
    float metallic;   // PBR
    float roughness;  // PBR, perceptual
    float normal_scale;
    float occlusion_strength;
    float alpha_cutoff;
    float chrome;  // environment mirror factor (HAVE_ENVIRONMENT)
    // Per texture slot, two rows of the 2x3 coordinate transform; row 0's w is the set.
    vec4 uv_transform[10];
    // Per slot (x, y, z, w of [0], then x of [1]): the footprint filter's most taps, 0 for
    // the slot's sampler alone.
    vec4 footprint_taps[2];
    // Surface detail: x = height scale (world units), y, z = parallax min and max steps,
    // w = relief refinement steps.
    vec4 surface;
} material;

#ifdef HAVE_BASE_COLOR_TEXTURE
layout(set = 1, binding = 1) uniform sampler2D base_color_texture;  // sRGB format: reads linear
#endif

#ifdef HAVE_METALLIC_ROUGHNESS_TEXTURE
layout(set = 1, binding = 3) uniform sampler2D metallic_roughness_texture;  // UNORM: G roughness, B metal
#endif

#ifdef HAVE_NORMAL_MAP
layout(set = 1, binding = 4) uniform sampler2D normal_texture;  // UNORM, tangent space, +Y green
#endif

#ifdef HAVE_OCCLUSION_TEXTURE
layout(set = 1, binding = 5) uniform sampler2D occlusion_texture;  // UNORM: R occlusion
#endif

#ifdef HAVE_HEIGHT
layout(set = 1, binding = 7) uniform sampler2D height_texture;  // UNORM: R height 0..1
#endif

#ifdef HAVE_EMISSIVE_TEXTURE
layout(set = 1, binding = 6) uniform sampler2D emissive_texture;  // sRGB
#endif

#endif
