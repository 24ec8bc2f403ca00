// Display transforms. Input is linear scene colour (exposure applied), output is linear
// display colour in [0, 1]; the sRGB render target encodes it.
#ifndef TEXEL_TONEMAP_GLSL
#define TEXEL_TONEMAP_GLSL

// ACES filmic, Stephen Hill's fit: sRGB -> AP1-ish input matrix, RRT+ODT rational fit,
// output matrix back to sRGB primaries.
vec3 tonemap_aces(vec3 color) {
    const mat3 input_matrix = mat3(0.59719, 0.07600, 0.02840,
                                   0.35458, 0.90834, 0.13383,
                                   0.04823, 0.01566, 0.83777);
    const mat3 output_matrix = mat3(1.60475, -0.10208, -0.00327,
                                    -0.53108, 1.10813, -0.07276,
                                    -0.07367, -0.00605, 1.07602);
    vec3 v = input_matrix * color;
    vec3 a = v * (v + 0.0245786) - 0.000090537;
    vec3 b = v * (0.983729 * v + 0.4329510) + 0.238081;
    return clamp(output_matrix * (a / b), 0.0, 1.0);
}

vec3 tonemap_none(vec3 color) { return clamp(color, 0.0, 1.0); }

// Khronos PBR Neutral (2024): a small toe offset removes the darkest 0.04 (up to 0.04
// subtracted), everything whose peak channel stays below 0.76 is otherwise unchanged,
// and brighter colours are compressed towards 1 along a rational curve and
// desaturated towards white in proportion to the compression.
vec3 tonemap_pbr_neutral(vec3 color) {
    const float compression_start = 0.8 - 0.04;
    const float desaturation = 0.15;
    float lowest = min(color.r, min(color.g, color.b));
    float toe = lowest < 0.08 ? lowest - 6.25 * lowest * lowest : 0.04;
    color -= toe;
    float peak = max(color.r, max(color.g, color.b));
    if (peak < compression_start) {
        return clamp(color, 0.0, 1.0);
    }
    float d = 1.0 - compression_start;
    float new_peak = 1.0 - d * d / (peak + d - compression_start);
    color *= new_peak / peak;
    float g = 1.0 - 1.0 / (desaturation * (peak - new_peak) + 1.0);
    return clamp(mix(color, vec3(new_peak), g), 0.0, 1.0);
}

// NaN and negative input become 0 and +Inf becomes the largest half value before any
// curve, so the output is always finite.
vec3 sanitize_hdr(vec3 c) {
    bvec3 bad = isnan(c);
    c = vec3(bad.x ? 0.0 : c.x, bad.y ? 0.0 : c.y, bad.z ? 0.0 : c.z);
    return clamp(c, vec3(0.0), vec3(65504.0));
}

// The sRGB transfer function (IEC 61966-2-1) and its inverse, for linear [0, 1].
vec3 srgb_encode(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

vec3 srgb_decode(vec3 e) {
    e = clamp(e, 0.0, 1.0);
    return mix(e / 12.92, pow((e + 0.055) / 1.055, vec3(2.4)), step(vec3(0.04045), e));
}

#endif
