// Environment-map lookups (mirrors engine/math/environment_math.hpp; the conventions are
// stated there): cube-face directions, the equirectangular, sphere-map and dual-paraboloid
// mappings, and box-proxy parallax correction.
#ifndef TEXEL_ENVIRONMENT_GLSL
#define TEXEL_ENVIRONMENT_GLSL

const float kEnvPi = 3.14159265358979;

// The direction through (s, t) of cube face `face` (layer order +X -X +Y -Y +Z -Z).
vec3 cube_direction(int face, vec2 st) {
    float sc = 2.0 * st.x - 1.0;
    float tc = 2.0 * st.y - 1.0;
    if (face == 0) return vec3(1.0, -tc, -sc);
    if (face == 1) return vec3(-1.0, -tc, sc);
    if (face == 2) return vec3(sc, 1.0, tc);
    if (face == 3) return vec3(sc, -1.0, -tc);
    if (face == 4) return vec3(sc, -tc, 1.0);
    return vec3(-sc, -tc, -1.0);
}

// u = 1/2 + atan2(-x, z) / 2 pi (+Z the centre, +X at 1/4: the Khronos glTF Sample
// Renderer's orientation), v = atan2(|xz|, y) / pi.
vec2 equirect_uv(vec3 d) {
    float horizontal = length(d.xz);
    float u = horizontal > 0.0 ? 0.5 + atan(-d.x, d.z) / (2.0 * kEnvPi) : 0.5;
    return vec2(u, atan(horizontal, d.y) / kEnvPi);
}

// The lecture's sphere map: eye-space reflection r, m = 2 sqrt(rx^2 + ry^2 + (rz + 1)^2),
// (s, t) = r.xy / m + 1/2, t upwards. The image stores t = 1 at its top row.
vec2 sphere_map_st(vec3 r) {
    float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    return m > 0.0 ? r.xy / m + 0.5 : vec2(1.0, 0.5);
}
vec3 sphere_map_direction(vec2 st) {
    vec2 p = (st - 0.5) * 2.0;
    float len2 = dot(p, p);
    if (len2 > 1.0) {
        p /= sqrt(len2);
    }
    vec3 n = vec3(p, sqrt(max(0.0, 1.0 - dot(p, p))));
    return vec3(2.0 * n.z * n.x, 2.0 * n.z * n.y, 2.0 * n.z * n.z - 1.0);
}

// Dual paraboloid: layer 0 holds z >= 0 at p = xy / (1 + z), layer 1 z < 0 at xy / (1 - z).
vec3 paraboloid_st(vec3 d) {
    if (d.z >= 0.0) {
        return vec3(d.xy / (1.0 + d.z) * 0.5 + 0.5, 0.0);
    }
    return vec3(d.xy / (1.0 - d.z) * 0.5 + 0.5, 1.0);
}
vec3 paraboloid_direction(int layer, vec2 st) {
    vec2 p = (st - 0.5) * 2.0;
    float r2 = dot(p, p);
    float z = (1.0 - r2) / (1.0 + r2);
    return vec3(2.0 * p / (1.0 + r2), layer == 0 ? z : -z);
}

// The direction from `capture` to where the ray (p, r) leaves the box [lo, hi].
vec3 box_parallax(vec3 p, vec3 r, vec3 lo, vec3 hi, vec3 capture) {
    p = clamp(p, lo, hi);
    float t = 3.4e38;
    for (int i = 0; i < 3; ++i) {
        if (r[i] > 0.0) {
            t = min(t, (hi[i] - p[i]) / r[i]);
        } else if (r[i] < 0.0) {
            t = min(t, (lo[i] - p[i]) / r[i]);
        }
    }
    vec3 d = p + t * r - capture;
    float len = length(d);
    return len > 0.0 && t < 3.4e38 ? d / len : r;
}

#endif
