#version 460
// HDR -> display: exposure, then TONEMAP_NONE (clamp), TONEMAP_ACES or TONEMAP_PBR_NEUTRAL. The render
// target is an _SRGB format, which applies the sRGB encoding on write.
#include <tonemap.glsl>

layout(set = 0, binding = 0) uniform sampler2D hdr_image;
layout(push_constant, std430) uniform Post {
    float exposure_scale;
} post;

layout(location = 0) out vec4 out_color;

void main() {
    vec3 hdr = sanitize_hdr(texelFetch(hdr_image, ivec2(gl_FragCoord.xy), 0).rgb) * post.exposure_scale;
#if defined(TONEMAP_ACES)
    vec3 ldr = tonemap_aces(hdr);
#elif defined(TONEMAP_PBR_NEUTRAL)
    vec3 ldr = tonemap_pbr_neutral(hdr);
#elif defined(TONEMAP_NONE)
    vec3 ldr = tonemap_none(hdr);
#else
#error "define TONEMAP_ACES, TONEMAP_PBR_NEUTRAL or TONEMAP_NONE"
#endif
    out_color = vec4(ldr, 1.0);
}
