#version 460
// Displacement, stage 2: one tessellation factor per edge from its projected length in
// pixels over material.surface.y (--tess-pixels), clamped to 1..material.surface.z. Each
// edge's factor depends only on its two end points, projected one at a time, so the two
// triangles sharing an edge compute the same factor whichever way round they list it:
// no T-junctions, no cracks.
#include <frame.glsl>
#include <material.glsl>

layout(vertices = 3) out;

layout(location = 0) in vec3 in_world[];
layout(location = 1) in vec3 in_normal[];
layout(location = 2) in vec2 in_uv[];
layout(location = 3) in vec2 in_weight[];

layout(location = 0) out vec3 out_world[];
layout(location = 1) out vec3 out_normal[];
layout(location = 2) out vec2 out_uv[];
layout(location = 3) out vec2 out_weight[];

// A point in pixels, or nothing useful behind the eye (w <= 0).
precise vec3 to_pixels(vec3 p) {
    precise vec4 clip = frame.view_proj * vec4(p, 1.0);
    if (clip.w <= 1e-6) {
        return vec3(0.0, 0.0, -1.0);
    }
    return vec3((clip.xy / clip.w * 0.5 + 0.5) * frame.extent.xy, 1.0);
}

precise float edge_factor(vec3 a, vec3 b) {
    precise vec3 pa = to_pixels(a);
    precise vec3 pb = to_pixels(b);
    if (pa.z < 0.0 || pb.z < 0.0) {
        return 1.0;
    }
    precise float len = distance(pa.xy, pb.xy);
    return clamp(len / max(material.surface.y, 0.25), 1.0, max(material.surface.z, 1.0));
}

void main() {
    out_world[gl_InvocationID] = in_world[gl_InvocationID];
    out_normal[gl_InvocationID] = in_normal[gl_InvocationID];
    out_uv[gl_InvocationID] = in_uv[gl_InvocationID];
    out_weight[gl_InvocationID] = in_weight[gl_InvocationID];
    if (gl_InvocationID == 0) {
        // Outer level i belongs to the edge opposite vertex i.
        gl_TessLevelOuter[0] = edge_factor(in_world[1], in_world[2]);
        gl_TessLevelOuter[1] = edge_factor(in_world[2], in_world[0]);
        gl_TessLevelOuter[2] = edge_factor(in_world[0], in_world[1]);
        gl_TessLevelInner[0] = max(gl_TessLevelOuter[0], max(gl_TessLevelOuter[1], gl_TessLevelOuter[2]));
    }
}
