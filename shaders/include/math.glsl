// Small helpers that keep degenerate inputs finite.
#ifndef TEXEL_MATH_GLSL
#define TEXEL_MATH_GLSL

// normalize() of a zero vector is NaN; return `fallback` instead.
vec3 safe_normalize(vec3 v, vec3 fallback) {
    float len2 = dot(v, v);
    return len2 > 1e-20 ? v * inversesqrt(len2) : fallback;
}

#endif
