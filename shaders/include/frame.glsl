// Per-frame data shared by every scene shader (std140; mirrors FrameUniforms in
// engine/render/renderer.cpp).
#ifndef TEXEL_FRAME_GLSL
#define TEXEL_FRAME_GLSL

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;
    vec4 camera_position;  // world space, w = 1
    vec4 light_direction;  // towards the light, normalised
    vec4 light_color;      // linear rgb times intensity
    vec4 ambient;          // linear rgb
} frame;

layout(push_constant, std430) uniform Draw {
    mat4 model;
    mat4 normal_matrix;  // inverse transpose of model's upper 3x3
} draw;

#endif
