#version 460
// Displacement, stage 3: each new vertex interpolated and moved along the interpolated
// geometric normal by material.surface.x * (h - 1) * weight (the height field below the
// surface, as the parallax modes place it; weight 0 on seams keeps charts together).
// Equal spacing, or fractional odd spacing with TESS_FRACTIONAL. Vulkan's tessellation
// domain has its origin at the upper left, so `cw` here keeps the triangles' own
// counter-clockwise winding (and back-face culling) as drawn without tessellation.
#include <frame.glsl>
#include <material.glsl>

#ifdef TESS_FRACTIONAL
layout(triangles, fractional_odd_spacing, cw) in;
#else
layout(triangles, equal_spacing, cw) in;
#endif

layout(location = 0) in vec3 in_world[];
layout(location = 1) in vec3 in_normal[];
layout(location = 2) in vec2 in_uv[];
layout(location = 3) in float in_weight[];

layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec2 out_uv;

void main() {
    precise vec3 b = gl_TessCoord;
    precise vec3 p = b.x * in_world[0] + b.y * in_world[1] + b.z * in_world[2];
    vec3 n = b.x * in_normal[0] + b.y * in_normal[1] + b.z * in_normal[2];
    vec2 uv = b.x * in_uv[0] + b.y * in_uv[1] + b.z * in_uv[2];
    float w = b.x * in_weight[0] + b.y * in_weight[1] + b.z * in_weight[2];
    float len = length(n);
    vec3 dir = len > 0.0 ? n / len : vec3(0.0);
    float h = textureLod(height_texture, uv, 0.0).r;
    precise vec3 moved = p + dir * (material.surface.x * (h - 1.0) * w);
    out_world = moved;
    out_normal = n;
    out_uv = uv;
    gl_Position = frame.view_proj * vec4(moved, 1.0);
}
