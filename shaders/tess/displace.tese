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

// The mip level the height is read from at the spacing of the new vertices: level 0 at a
// spacing of several texels aliases (sawtooth grooves and silhouettes). The level whose
// texels are half the spacing (trilinear then averages over about one spacing): the level
// of the spacing itself blurs the grooves shallower than the dense surface (torus, 4 px:
// RMSE 0.072 against a 0.5 px, MSAA 4 render, 0.058 at half the spacing). A vertex on
// edge i (b[i] == 0) takes the level of that edge's own spacing (its uv length over its
// outer level), which the patch on the other side computes alike, so shared edges stay
// closed; an inner vertex the inner level's; the patch's own corners level 0, as every
// patch around them reads them.
float height_lod(vec3 b) {
    vec2 size = vec2(textureSize(height_texture, 0));
    vec2 e[3] = vec2[3]((in_uv[2] - in_uv[1]) * size, (in_uv[0] - in_uv[2]) * size,
                        (in_uv[1] - in_uv[0]) * size);
    int zeros = int(b.x == 0.0) + int(b.y == 0.0) + int(b.z == 0.0);
    if (zeros >= 2) {
        return 0.0;
    }
    float texels;
    if (zeros == 1) {
        int i = b.x == 0.0 ? 0 : (b.y == 0.0 ? 1 : 2);
        texels = length(e[i]) / max(gl_TessLevelOuter[i], 1.0);
    } else {
        texels = max(length(e[0]), max(length(e[1]), length(e[2]))) /
                 max(gl_TessLevelInner[0], 1.0);
    }
    return max(log2(max(texels, 1.0)) - 1.0, 0.0);
}

void main() {
    precise vec3 b = gl_TessCoord;
    precise vec3 p = b.x * in_world[0] + b.y * in_world[1] + b.z * in_world[2];
    vec3 n = b.x * in_normal[0] + b.y * in_normal[1] + b.z * in_normal[2];
    vec2 uv = b.x * in_uv[0] + b.y * in_uv[1] + b.z * in_uv[2];
    float w = b.x * in_weight[0] + b.y * in_weight[1] + b.z * in_weight[2];
    float len = length(n);
    vec3 dir = len > 0.0 ? n / len : vec3(0.0);
    float h = textureLod(height_texture, uv, height_lod(b)).r;
    precise vec3 moved = p + dir * (material.surface.x * (h - 1.0) * w);
    out_world = moved;
    out_normal = n;
    out_uv = uv;
    gl_Position = frame.view_proj * vec4(moved, 1.0);
}
