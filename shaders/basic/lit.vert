#version 460
// Scene vertex shader: object -> world -> clip with the frame's view-projection. The
// optional streams (tangents, vertex colours, a second coordinate set) are read only by
// the variants whose materials use them.
#include <frame.glsl>

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
#if defined(HAVE_NORMAL_MAP) || defined(HAVE_CLEARCOAT_NORMAL_TEXTURE) || defined(HAVE_TANGENT_FRAME)
layout(location = 3) in vec4 in_tangent;  // xyz tangent, w handedness (stream 1)
layout(location = 3) out vec4 v_tangent;
#endif
#ifdef HAVE_VERTEX_COLOR
layout(location = 4) in vec4 in_color;    // linear rgba (stream 2)
layout(location = 4) out vec4 v_color;
#endif
#ifdef HAVE_UV1
layout(location = 5) in vec2 in_uv1;      // TEXCOORD_1 (stream 3)
layout(location = 5) out vec2 v_uv1;
#endif

#ifdef HAVE_TRIPLANAR
// Blended box mapping: the point in its mesh's box (-1..1 on each axis; the renderer puts
// the box's centre in normal_matrix[3].xyz and its inverse half extents in the last row)
// and the object-space normal, whose components weigh the three projections.
layout(location = 6) out vec3 v_box;
layout(location = 7) out vec3 v_box_normal;
#endif

layout(location = 0) out vec3 v_world;
layout(location = 1) out vec3 v_normal;
layout(location = 2) out vec2 v_uv;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    v_world = world.xyz;
    v_normal = mat3(draw.normal_matrix) * in_normal;
    v_uv = in_uv;
#ifdef HAVE_TRIPLANAR
    vec3 inverse_half = vec3(draw.normal_matrix[0][3], draw.normal_matrix[1][3], draw.normal_matrix[2][3]);
    v_box = (in_position - draw.normal_matrix[3].xyz) * inverse_half;
    v_box_normal = in_normal;
#endif
#if defined(HAVE_NORMAL_MAP) || defined(HAVE_CLEARCOAT_NORMAL_TEXTURE) || defined(HAVE_TANGENT_FRAME)
    // Tangents transform with the model matrix; a mirroring transform (normal_matrix[3][3]
    // = -1, set by the renderer) reverses the frame's handedness.
    v_tangent = vec4(mat3(draw.model) * in_tangent.xyz, in_tangent.w * draw.normal_matrix[3][3]);
#endif
#ifdef HAVE_VERTEX_COLOR
    v_color = in_color;
#endif
#ifdef HAVE_UV1
    v_uv1 = in_uv1;
#endif
    gl_Position = frame.view_proj * world;
}
