// Per-view data shared by every scene shader (std140; mirrors FrameUniforms in
// engine/render/view.hpp). One block per view, bound at a dynamic offset.
#ifndef TEXEL_FRAME_GLSL
#define TEXEL_FRAME_GLSL

const int kMaxLights = 16;
const int kLightDirectional = 0;
const int kLightPoint = 1;
const int kLightSpot = 2;

struct PunctualLight {
    vec4 position;   // xyz world position (point, spot), w = type
    vec4 direction;  // xyz towards the light (directional, spot), w = range (0 = unlimited)
    vec4 color;      // linear rgb times intensity
    vec4 cone;       // spot: x = 1 / (cos inner - cos outer), y = -cos outer * x
};

layout(set = 0, binding = 0, std140) uniform Frame {
    mat4 view_proj;
    vec4 camera_position;  // world space, w = 1
    vec4 ambient;          // linear rgb
    ivec4 light_count;     // x = lights in use
    PunctualLight lights[kMaxLights];
} frame;

layout(push_constant, std430) uniform Draw {
    mat4 model;
    mat4 normal_matrix;  // inverse transpose of model's upper 3x3; [3][3] = mirroring sign
} draw;

#endif
