#version 460
// Displacement, stage 3: each new vertex placed on the surface the patch's corners and
// normals define - the flat triangle, or with HAVE_TESS_PHONG Phong tessellation, with HAVE_TESS_PN
// a PN triangle (scene::TessSurface), either faded to flat by the curving weight on hard
// edges - then moved along the interpolated geometric normal by
// material.surface.x * (h - 1) * weight (the height field below the surface, as the
// parallax modes place it; weight 0 on seams keeps charts together).
// Equal spacing, or fractional odd spacing with HAVE_TESS_FRACTIONAL. Vulkan's tessellation
// domain has its origin at the upper left, so `cw` here keeps the triangles' own
// counter-clockwise winding (and back-face culling) as drawn without tessellation.
#include <frame.glsl>
#include <material.glsl>

#ifdef HAVE_TESS_FRACTIONAL
layout(triangles, fractional_odd_spacing, cw) in;
#else
layout(triangles, equal_spacing, cw) in;
#endif

layout(location = 0) in vec3 in_world[];
layout(location = 1) in vec3 in_normal[];
layout(location = 2) in vec2 in_uv[];
layout(location = 3) in vec2 in_weight[];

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

// A corner's unit normal (a zero one stays zero: that corner does not curve).
vec3 corner_normal(int i) {
    float len = length(in_normal[i]);
    return len > 0.0 ? in_normal[i] / len : vec3(0.0);
}

#if defined(HAVE_TESS_PHONG)
// Phong tessellation: the flat point projected onto each corner's tangent plane, those
// interpolated, mixed with the flat point by the shape factor (scene::kPhongShape).
precise vec3 curved_point(vec3 b, vec3 p) {
    precise vec3 q = vec3(0.0);
    for (int i = 0; i < 3; ++i) {
        vec3 n = corner_normal(i);
        q += b[i] * (p - dot(p - in_world[i], n) * n);
    }
    return mix(p, q, 0.75);
}
#elif defined(HAVE_TESS_PN)
// The control point a third of the way from corner i to corner j, pulled onto i's
// tangent plane.
vec3 pn_edge(int i, int j) {
    vec3 n = corner_normal(i);
    return (2.0 * in_world[i] + in_world[j] - dot(in_world[j] - in_world[i], n) * n) / 3.0;
}

// A PN triangle: the cubic Bezier triangle over the corners, the six edge points and the
// centre point b111 = E + (E - V) / 2 (E the edge points' mean, V the corners').
precise vec3 curved_point(vec3 b, vec3 p) {
    vec3 e01 = pn_edge(0, 1), e10 = pn_edge(1, 0), e12 = pn_edge(1, 2);
    vec3 e21 = pn_edge(2, 1), e20 = pn_edge(2, 0), e02 = pn_edge(0, 2);
    vec3 e = (e01 + e10 + e12 + e21 + e20 + e02) / 6.0;
    vec3 v = (in_world[0] + in_world[1] + in_world[2]) / 3.0;
    vec3 centre = e + (e - v) * 0.5;
    vec3 b2 = b * b;
    return in_world[0] * b2.x * b.x + in_world[1] * b2.y * b.y + in_world[2] * b2.z * b.z +
           3.0 * (e01 * b2.x * b.y + e10 * b2.y * b.x + e12 * b2.y * b.z + e21 * b2.z * b.y +
                  e20 * b2.z * b.x + e02 * b2.x * b.z) +
           6.0 * centre * b.x * b.y * b.z;
}
#endif

void main() {
    precise vec3 b = gl_TessCoord;
    precise vec3 p = b.x * in_world[0] + b.y * in_world[1] + b.z * in_world[2];
    vec3 n = b.x * in_normal[0] + b.y * in_normal[1] + b.z * in_normal[2];
    vec2 uv = b.x * in_uv[0] + b.y * in_uv[1] + b.z * in_uv[2];
    vec2 weights = b.x * in_weight[0] + b.y * in_weight[1] + b.z * in_weight[2];
    float w = weights.x;
#if defined(HAVE_TESS_PHONG) || defined(HAVE_TESS_PN)
    p = mix(p, curved_point(b, p), weights.y);
#endif
    float len = length(n);
    vec3 dir = len > 0.0 ? n / len : vec3(0.0);
    float h = textureLod(height_texture, uv, height_lod(b)).r;
    precise vec3 moved = p + dir * (material.surface.x * (h - 1.0) * w);
    out_world = moved;
    out_normal = n;
    out_uv = uv;
    gl_Position = frame.view_proj * vec4(moved, 1.0);
}
