// Material block (std140; mirrors MaterialUniforms in engine/render/gpu_scene.hpp).
#ifndef TEXEL_MATERIAL_GLSL
#define TEXEL_MATERIAL_GLSL

layout(set = 1, binding = 0, std140) uniform Material {
    vec4 base_color;  // linear rgba
    float specular;   // Blinn-Phong: specular reflectance
    float shininess;  // Blinn-Phong: exponent
    float metallic;   // PBR
    float roughness;  // PBR, perceptual
    float normal_scale;
} material;

#ifdef HAVE_BASE_COLOR_TEXTURE
layout(set = 1, binding = 1) uniform sampler2D base_color_texture;  // sRGB format: reads linear
#endif

#ifdef HAVE_NORMAL_MAP
layout(set = 1, binding = 4) uniform sampler2D normal_texture;  // UNORM, tangent space, +Y green
#endif

#ifdef HAVE_METALLIC_ROUGHNESS_TEXTURE
layout(set = 1, binding = 3) uniform sampler2D metallic_roughness_texture;  // UNORM: G roughness, B metal
#endif

#endif
