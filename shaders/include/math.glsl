// Small helpers that keep degenerate inputs finite.
#ifndef TEXEL_MATH_GLSL
#define TEXEL_MATH_GLSL

// normalize() of a zero vector is NaN; return `fallback` instead.
vec3 safe_normalize(vec3 v, vec3 fallback) {
    float len2 = dot(v, v);
    return len2 > 1e-20 ? v * inversesqrt(len2) : fallback;
}

// The level of a prefiltered cube of `levels` levels (down to 4^2) that holds `roughness`:
// render::prefilter_lod for RoughnessLevels::Resolved (engine/render/ibl.hpp). Level k in
// 0 < k < L - 1 holds roughness sqrt(3 * 2 / side_k), side_k = 4 * 2^(L - 1 - k).
float prefilter_lod(float roughness, float levels) {
    float r = clamp(roughness, 0.0, 1.0);
    if (levels < 1.5) {
        return 0.0;
    }
    if (levels < 2.5) {
        return r;
    }
    float r1 = sqrt(6.0 / (4.0 * exp2(levels - 2.0)));
    float rl = sqrt(6.0 / 8.0);
    if (r <= r1) {
        return r / r1;
    }
    if (r <= rl) {
        return 1.0 + 2.0 * log2(r / r1);
    }
    return levels - 2.0 + (r - rl) / (1.0 - rl);
}

#endif
