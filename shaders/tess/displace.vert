#version 460
// Displacement, stage 1: world-space position, normal and coordinates for the
// tessellation stages (shaders/tess/displace.tesc, .tese), and each vertex's weights: of
// the displacement (0 on UV seams and hard edges) and of the curved surface (0 on hard
// edges), scene/displacement.hpp.
#include <frame.glsl>

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 6) in vec2 in_weight;  // x displacement, y curving

layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec2 out_uv;
layout(location = 3) out vec2 out_weight;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    out_world = world.xyz;
    out_normal = mat3(draw.normal_matrix) * in_normal;
    out_uv = in_uv;
    out_weight = in_weight;
    gl_Position = frame.view_proj * world;
}
