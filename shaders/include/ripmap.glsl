// Rip-map sampling (HAVE_RIPMAP): the base colour texture is an atlas of rectangular
// levels (w / 2^i) x (h / 2^j) described by the Ripmap block (engine/render/gpu_scene.cpp
// fills it from image::RipMap). The level pair comes from the screen-space footprint along
// s and t separately; the four surrounding levels are blended (the rip-map analogue of
// trilinear filtering). Inside a level: repeat wrap, bilinear, clamped half a texel from
// the level's edge so no neighbour bleeds in (which leaves a faint seam where the texture
// repeats: the bilinear filter does not wrap across it).
#ifndef TEXEL_RIPMAP_GLSL
#define TEXEL_RIPMAP_GLSL

const int kMaxRipLevels = 13;

layout(set = 1, binding = 2, std140) uniform Ripmap {
    ivec4 info;        // levels in s, levels in t, ratio limit (0: every level kept), unused
    vec4 sizes;        // atlas width, atlas height, base width, base height
    vec4 rects[kMaxRipLevels * kMaxRipLevels];  // (x, y, w, h) of level (i, j) at j * levels_s + i
} ripmap;

// Moves (i, j) into the kept set: a pair more unequal than the ratio limit reads the level
// with the smaller reduction raised, i.e. more blur along the short axis.
ivec2 ripmap_kept(ivec2 l) {
    int k = ripmap.info.z;
    if (k > 0) {
        if (l.x - l.y > k) {
            l.y = l.x - k;
        } else if (l.y - l.x > k) {
            l.x = l.y - k;
        }
    }
    return l;
}

vec4 ripmap_fetch(sampler2D atlas, vec2 uv, ivec2 level) {
    level = ripmap_kept(level);
    vec4 r = ripmap.rects[level.y * ripmap.info.x + level.x];
    vec2 p = clamp(fract(uv) * r.zw, vec2(0.5), r.zw - 0.5);
    return textureLod(atlas, (r.xy + p) / ripmap.sizes.xy, 0.0);
}

vec4 sample_ripmap(sampler2D atlas, vec2 uv) {
    vec2 dx = dFdx(uv) * ripmap.sizes.zw;
    vec2 dy = dFdy(uv) * ripmap.sizes.zw;
    vec2 extent = max(abs(dx), abs(dy));  // footprint along s and along t, in level-0 texels
    vec2 max_lod = vec2(ripmap.info.xy - 1);
    vec2 lod = clamp(log2(max(extent, vec2(1e-8))), vec2(0.0), max_lod);
    float k = float(ripmap.info.z);
    if (k > 0.0) {
        if (lod.x - lod.y > k) {
            lod.y = lod.x - k;
        } else if (lod.y - lod.x > k) {
            lod.x = lod.y - k;
        }
    }
    ivec2 l0 = ivec2(floor(lod));
    ivec2 l1 = min(l0 + 1, ripmap.info.xy - 1);
    vec2 f = lod - vec2(l0);
    vec4 a = mix(ripmap_fetch(atlas, uv, l0), ripmap_fetch(atlas, uv, ivec2(l1.x, l0.y)), f.x);
    vec4 b = mix(ripmap_fetch(atlas, uv, ivec2(l0.x, l1.y)), ripmap_fetch(atlas, uv, l1), f.x);
    return mix(a, b, f.y);
}

#endif
