#version 460
// Scene vertex shader: object -> world -> clip with the frame's view-projection.
#include <frame.glsl>

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
#ifdef HAVE_NORMAL_MAP
layout(location = 3) in vec4 in_tangent;  // xyz tangent, w handedness (second vertex stream)
layout(location = 3) out vec4 v_tangent;
#endif

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    v_world = world.xyz;
    v_normal = mat3(draw.normal_matrix) * in_normal;
    v_uv = in_uv;
#ifdef HAVE_NORMAL_MAP
    // Tangents transform with the model matrix; a mirroring transform (normal_matrix[3][3]
    // = -1, set by the renderer) reverses the frame's handedness.
    v_tangent = vec4(mat3(draw.model) * in_tangent.xyz, in_tangent.w * draw.normal_matrix[3][3]);
#endif
    gl_Position = frame.view_proj * world;
}
