// Material block (std140; mirrors MaterialUniforms in engine/render/gpu_scene.hpp).
#ifndef TEXEL_MATERIAL_GLSL
#define TEXEL_MATERIAL_GLSL

// The slots' numbers, filter defines and samplers (generated from scene::kSlots).
#include <material_slots.glsl>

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
    vec4 uv_transform[2 * TEXEL_SLOT_COUNT];
    // Per slot (x, y, z, w of [0], then x of [1]): the footprint filter's most taps, 0 for
    // the slot's sampler alone.
    vec4 footprint_taps[(TEXEL_SLOT_COUNT + 3) / 4];
    // Surface detail: x = height scale (world units), y, z = parallax min and max steps,
    // w = relief refinement steps.
    vec4 surface;
    // Per material module (scene::kMaterialModules row i): modules[2 i] and [2 i + 1].
    vec4 modules[2 * TEXEL_MODULE_COUNT];
} material;

// The slots' textures are declared in material_slots.glsl: base colour (sRGB), metallic-
// roughness (G roughness, B metal), normal (tangent space, +Y green), occlusion (R),
// emissive (sRGB). The height texture is not a slot (it has no coordinate set of its own).
#ifdef HAVE_HEIGHT
layout(set = 1, binding = 7) uniform sampler2D height_texture;  // UNORM: R height 0..1
#endif

#endif
