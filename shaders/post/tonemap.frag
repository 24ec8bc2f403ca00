#version 460
// HDR -> display: exposure, then TONEMAP_NONE (clamp), TONEMAP_ACES or TONEMAP_PBR_NEUTRAL,
// optionally composited over a background. The render target is an _SRGB format, which
// applies the sRGB encoding on write.
#include <tonemap.glsl>

layout(set = 0, binding = 0) uniform sampler2D hdr_image;
layout(push_constant, std430) uniform Post {
    float exposure_scale;
    // 1: the HDR image holds the scene drawn over nothing (colour premultiplied by
    // coverage, alpha = coverage); the output is the tonemapped scene over `background`.
    float composite;
    vec2 pad;
    vec4 background;  // linear display colour, straight alpha (not exposed or tonemapped)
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

void main() {
    vec4 texel = texelFetch(hdr_image, ivec2(gl_FragCoord.xy), 0);
    if (post.composite < 0.5) {
        out_color = vec4(display(sanitize_hdr(texel.rgb) * post.exposure_scale), 1.0);
        return;
    }
    // Un-premultiply, tonemap the surface colour, then "over" in display space; the
    // output is straight alpha (the sRGB target encodes the colour, alpha stays linear).
    float a = clamp(isnan(texel.a) ? 0.0 : texel.a, 0.0, 1.0);
    vec3 surface = a > 0.0 ? display(sanitize_hdr(texel.rgb / a) * post.exposure_scale) : vec3(0.0);
    float bg_a = clamp(post.background.a, 0.0, 1.0);
    float out_a = a + bg_a * (1.0 - a);
    vec3 premultiplied = surface * a + post.background.rgb * bg_a * (1.0 - a);
    out_color = vec4(out_a > 0.0 ? premultiplied / out_a : vec3(0.0), out_a);
}
