#version 460
// HDR -> display: exposure, then TONEMAP_NONE (clamp), TONEMAP_ACES or TONEMAP_PBR_NEUTRAL,
// composited over a background with COMPOSITE. The render target is an _SRGB format,
// which applies the sRGB encoding on write. Every choice is a define, not a uniform: a CPU
// driver runs both sides of a branch, so a runtime test would pay for both paths.
#include <tonemap.glsl>

#ifdef HDR_SAMPLES
// The multisampled HDR image itself: each sample is tonemapped and encoded, and the
// encoded values averaged (the display-space resolve of a WebGL canvas, and what an 8-bit
// swapchain's resolve does), so an edge between a bright and a dark surface blends as the
// reference viewers blend it rather than as linear light.
layout(set = 0, binding = 0) uniform sampler2DMS hdr_image;
#else
layout(set = 0, binding = 0) uniform sampler2D hdr_image;
#endif
layout(push_constant, std430) uniform Post {
    float exposure_scale;
    float pad0, pad1, pad2;
    // With COMPOSITE the HDR image holds the scene drawn over nothing (colour premultiplied
    // by coverage, alpha = coverage) and the output is the tonemapped scene over this:
    // linear display colour, straight alpha (not exposed or tonemapped).
    vec4 background;
} post;

layout(location = 0) out vec4 out_color;

vec3 display(vec3 hdr) {
#if defined(TONEMAP_ACES)
    return tonemap_aces(hdr);
#elif defined(TONEMAP_PBR_NEUTRAL)
    return tonemap_pbr_neutral(hdr);
#elif defined(TONEMAP_NONE)
    return tonemap_none(hdr);
#else
#error "define TONEMAP_ACES, TONEMAP_PBR_NEUTRAL or TONEMAP_NONE"
#endif
}

// One sample over the background, in encoded values: (encoded colour times alpha, alpha).
vec4 over_encoded(vec4 texel) {
    float a = clamp(isnan(texel.a) ? 0.0 : texel.a, 0.0, 1.0);
    vec3 surface = a > 0.0 ? display(sanitize_hdr(texel.rgb / a) * post.exposure_scale) : vec3(0.0);
    float bg_a = clamp(post.background.a, 0.0, 1.0);
    return vec4(srgb_encode(surface) * a + srgb_encode(post.background.rgb) * (bg_a * (1.0 - a)),
                a + bg_a * (1.0 - a));
}

// The pixel's sample `i` (its only one without MSAA) and the image's size.
#ifdef HDR_SAMPLES
const int samples = HDR_SAMPLES;
vec4 hdr_texel(ivec2 xy, int i) { return texelFetch(hdr_image, xy, i); }
ivec2 hdr_size() { return textureSize(hdr_image); }
#else
const int samples = 1;
vec4 hdr_texel(ivec2 xy, int i) { return texelFetch(hdr_image, xy, 0); }
ivec2 hdr_size() { return textureSize(hdr_image, 0); }
#endif

void main() {
    // The camera's target holds the picture bottom row first (render::camera_view).
    ivec2 xy = ivec2(int(gl_FragCoord.x), hdr_size().y - 1 - int(gl_FragCoord.y));
#if !defined(HDR_SAMPLES) && !defined(COMPOSITE)
    // One sample, nothing under it: the sRGB target encodes the display colour.
    out_color = vec4(display(sanitize_hdr(hdr_texel(xy, 0).rgb) * post.exposure_scale), 1.0);
#else
    // Each sample tonemapped and encoded, "over" the background in the encoded (sRGB)
    // values as every viewer composites a PNG's straight alpha (a colour background gives
    // the same picture as the transparent one laid over it), then averaged. The output is
    // straight alpha, decoded again for the sRGB target (which re-encodes it exactly).
    // Where the samples are alike to the bit (every pixel but the edges) one of them is
    // tonemapped: the loop runs as many times as there are different samples to average,
    // 1 or `samples`. A loop, not an if: a CPU driver runs both sides of a branch (its
    // lanes share one instruction stream) but leaves a loop once no lane goes on, so
    // blocks without an edge pay for one sample. The mean of n equal values e, summed in
    // order and divided by n, is e exactly for n = 1, 2 and 4 (e + e and 3e + e round to
    // 2e and 4e, and the division by a power of two is exact): either count gives the
    // same bits.
    vec4 texels[samples];
    int count = 1;
    for (int i = 0; i < samples; ++i) {
        texels[i] = hdr_texel(xy, i);
        if (any(notEqual(floatBitsToUint(texels[i]), floatBitsToUint(texels[0])))) {
            count = samples;
        }
    }
    vec4 sum = vec4(0.0);
    for (int i = 0; i < count; ++i) {
#ifdef COMPOSITE
        sum += over_encoded(texels[i]);
#else
        sum += vec4(srgb_encode(display(sanitize_hdr(texels[i].rgb) * post.exposure_scale)), 1.0);
#endif
    }
    vec4 mean = sum / float(count);
    out_color = vec4(mean.a > 0.0 ? srgb_decode(mean.rgb / mean.a) : vec3(0.0), mean.a);
#endif
}
