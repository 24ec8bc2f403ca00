// Rip-map sampling (HAVE_RIPMAP): a texture slot whose texture is an atlas of rectangular
// levels (w / 2^i) x (h / 2^j), each framed by a 1-texel wrap gutter, described by one
// table in the scene's rip-map table buffer (engine/render/gpu_scene.cpp fills it from
// image::RipMap). The level pair comes from the screen-space footprint along s and t
// separately; the four surrounding levels are blended (the rip-map analogue of trilinear
// filtering). Inside a level the coordinate is wrapped by the texture's own wrap mode and
// read with one bilinear tap; the gutter supplies what lies beyond the edge (the
// opposite edge, the edge texel or the border colour), so the filter wraps seamlessly.
#ifndef TEXEL_RIPMAP_GLSL
#define TEXEL_RIPMAP_GLSL

const int kMaxRipLevels = 15;

// Wrap modes (RipTable::wrap): scene::Wrap's values (engine/render/gpu_scene.cpp).
const int kRipRepeat = 0;
const int kRipMirroredRepeat = 1;
const int kRipClampToEdge = 2;
const int kRipClampToBorder = 3;
const int kRipMirrorClampToEdge = 4;

struct RipTable {
    ivec4 info;   // levels in s, levels in t, ratio limit (0: every level kept), unused
    ivec4 wrap;   // wrap mode along s, along t, unused, unused
    vec4 sizes;   // atlas width, atlas height, base width, base height
    vec4 rects[kMaxRipLevels * kMaxRipLevels];  // (x, y, w, h) of level (i, j) at j * levels_s + i
};

layout(set = 1, binding = 2, std430) readonly buffer Ripmaps {
    RipTable tables[];
} ripmaps;

// Moves (i, j) into the kept set: a pair more unequal than the ratio limit reads the level
// with the smaller reduction raised, i.e. more blur along the short axis.
ivec2 ripmap_kept(int k, ivec2 l) {
    int limit = ripmaps.tables[k].info.z;
    if (limit > 0) {
        if (l.x - l.y > limit) {
            l.y = l.x - limit;
        } else if (l.y - l.x > limit) {
            l.x = l.y - limit;
        }
    }
    return l;
}

// Texel-space position inside a level of `size` texels for coordinate u; the result lies
// in [-0.5, size + 0.5], where the gutter completes the bilinear footprint.
float ripmap_wrap(float u, float size, int mode) {
    if (mode == kRipRepeat) {
        return fract(u) * size;
    }
    if (mode == kRipMirroredRepeat) {
        float m = u - 2.0 * floor(0.5 * u);  // [0, 2)
        return (m <= 1.0 ? m : 2.0 - m) * size;
    }
    if (mode == kRipClampToEdge) {
        return clamp(u * size, 0.5, size - 0.5);
    }
    if (mode == kRipClampToBorder) {
        return clamp(u * size, -0.5, size + 0.5);
    }
    return min(abs(u), 1.0) * size;  // mirror once, then clamp to the edge
}

vec4 ripmap_fetch(sampler2D atlas, int k, vec2 uv, ivec2 level) {
    level = ripmap_kept(k, level);
    vec4 r = ripmaps.tables[k].rects[level.y * ripmaps.tables[k].info.x + level.x];
    ivec4 wrap = ripmaps.tables[k].wrap;
    vec2 p = vec2(ripmap_wrap(uv.x, r.z, wrap.x), ripmap_wrap(uv.y, r.w, wrap.y));
    return textureLod(atlas, (r.xy + p) / ripmaps.tables[k].sizes.xy, 0.0);
}

// `duv_dx`, `duv_dy`: the coordinate's screen derivatives (taken in uniform control flow).
vec4 sample_ripmap(sampler2D atlas, int k, vec2 uv, vec2 duv_dx, vec2 duv_dy) {
    vec2 base_size = ripmaps.tables[k].sizes.zw;
    vec2 dx = duv_dx * base_size;
    vec2 dy = duv_dy * base_size;
    vec2 extent = max(abs(dx), abs(dy));  // footprint along s and along t, in level-0 texels
    ivec2 levels = ripmaps.tables[k].info.xy;
    vec2 lod = clamp(log2(max(extent, vec2(1e-8))), vec2(0.0), vec2(levels - 1));
    float limit = float(ripmaps.tables[k].info.z);
    if (limit > 0.0) {
        if (lod.x - lod.y > limit) {
            lod.y = lod.x - limit;
        } else if (lod.y - lod.x > limit) {
            lod.x = lod.y - limit;
        }
    }
    ivec2 l0 = ivec2(floor(lod));
    ivec2 l1 = min(l0 + 1, levels - 1);
    vec2 f = lod - vec2(l0);
    vec4 a = mix(ripmap_fetch(atlas, k, uv, l0), ripmap_fetch(atlas, k, uv, ivec2(l1.x, l0.y)), f.x);
    vec4 b = mix(ripmap_fetch(atlas, k, uv, ivec2(l0.x, l1.y)), ripmap_fetch(atlas, k, uv, l1), f.x);
    return mix(a, b, f.y);
}

#endif
