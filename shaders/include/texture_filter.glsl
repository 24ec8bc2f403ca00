// One entry point for every material texture read: the slot's filter (a compile-time
// constant per slot, engine/render/material_features.hpp SlotFilter) picks the hardware
// sampler, bicubic magnification or the rip-map atlas, so every --filter preset works on
// every slot. The branches on the constant fold away when the shader is compiled.
#ifndef TEXEL_TEXTURE_FILTER_GLSL
#define TEXEL_TEXTURE_FILTER_GLSL

#include <bicubic.glsl>
#ifdef HAVE_RIPMAP
#include <ripmap.glsl>
#endif
#ifdef HAVE_FOOTPRINT
#include <footprint.glsl>
#endif

#define FILTER_HARDWARE 0
#define FILTER_BICUBIC_BSPLINE 1
#define FILTER_CATMULL_ROM 2
#define FILTER_RIPMAP 3

// Each slot's NAME_FILTER defaults to FILTER_HARDWARE in material_slots.glsl.

// Reads `tex` at `uv` with filter `kind`. Must be called in uniform control flow (it takes
// screen-space derivatives). `rip_table` is the slot's table in the rip-map buffer;
// `footprint_taps` the slot's most footprint taps (0: the hardware sampler).
vec4 sample_filtered(sampler2D tex, vec2 uv, int kind, int rip_table, float footprint_taps) {
    if (kind == FILTER_HARDWARE) {
#ifdef HAVE_FOOTPRINT
        if (footprint_taps > 0.0) {
            return sample_footprint(tex, uv, dFdx(uv), dFdy(uv), footprint_taps);
        }
#endif
        return texture(tex, uv);
    }
    vec2 dx = dFdx(uv);
    vec2 dy = dFdy(uv);
#ifdef HAVE_RIPMAP
    if (kind == FILTER_RIPMAP) {
        return sample_ripmap(tex, rip_table, uv, dx, dy);
    }
#endif
    // Bicubic where level 0 is magnified (the footprint's longer side spans at most one
    // texel: lambda <= 0, where the hardware would use the magnification filter); where
    // minified, the sampler's own filter with the same derivatives.
    vec2 size = vec2(textureSize(tex, 0));
    float rho2 = max(dot(dx * size, dx * size), dot(dy * size, dy * size));
    if (rho2 <= 1.0) {
        return kind == FILTER_BICUBIC_BSPLINE ? sample_bicubic_bspline(tex, uv, 0)
                                              : sample_bicubic_catmull_rom(tex, uv, 0);
    }
    return textureGrad(tex, uv, dx, dy);
}

#endif
