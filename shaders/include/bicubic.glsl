// Bicubic filtering from bilinear fetches (lavapipe has no VK_EXT_filter_cubic). Both
// functions sample one mip level, whose sampler must filter LINEAR; texel centres sit at
// (i + 0.5) / size. Wrap and border behaviour come from the sampler.
//
//  - Cubic B-spline (approximating, smooth, never overshoots): all four weights per axis
//    are positive, so each pair merges into one bilinear fetch: 2x2 = 4 fetches.
//  - Catmull-Rom (interpolating, sharper, overshoots near edges): the outer weights are
//    negative, so only the middle pair merges: 3x3 = 9 fetches.
// The merge puts the fetch between two texel centres at the ratio of their weights; the
// hardware's sub-texel precision (subTexelPrecisionBits, 8 on lavapipe) bounds the error.
#ifndef TEXEL_BICUBIC_GLSL
#define TEXEL_BICUBIC_GLSL

vec4 sample_bicubic_bspline(sampler2D tex, vec2 uv, int level) {
    vec2 size = vec2(textureSize(tex, level));
    vec2 t = uv * size - 0.5;
    vec2 i = floor(t);
    vec2 f = t - i;
    vec2 f2 = f * f;
    vec2 f3 = f2 * f;
    vec2 w0 = (1.0 - 3.0 * f + 3.0 * f2 - f3) / 6.0;
    vec2 w1 = (4.0 - 6.0 * f2 + 3.0 * f3) / 6.0;
    vec2 w2 = (1.0 + 3.0 * f + 3.0 * f2 - 3.0 * f3) / 6.0;
    vec2 w3 = f3 / 6.0;
    vec2 g0 = w0 + w1;
    vec2 g1 = w2 + w3;
    // Fetch positions in texel-index space, then to normalised coordinates.
    vec2 p0 = (i - 1.0 + w1 / g0 + 0.5) / size;
    vec2 p1 = (i + 1.0 + w3 / g1 + 0.5) / size;
    float lod = float(level);
    return g0.y * (g0.x * textureLod(tex, vec2(p0.x, p0.y), lod) + g1.x * textureLod(tex, vec2(p1.x, p0.y), lod)) +
           g1.y * (g0.x * textureLod(tex, vec2(p0.x, p1.y), lod) + g1.x * textureLod(tex, vec2(p1.x, p1.y), lod));
}

vec4 sample_bicubic_catmull_rom(sampler2D tex, vec2 uv, int level) {
    vec2 size = vec2(textureSize(tex, level));
    vec2 t = uv * size - 0.5;
    vec2 i = floor(t);
    vec2 f = t - i;
    vec2 f2 = f * f;
    vec2 f3 = f2 * f;
    vec2 w0 = -0.5 * f + f2 - 0.5 * f3;
    vec2 w1 = 1.0 - 2.5 * f2 + 1.5 * f3;
    vec2 w2 = 0.5 * f + 2.0 * f2 - 1.5 * f3;
    vec2 w3 = -0.5 * f2 + 0.5 * f3;
    vec2 w12 = w1 + w2;
    vec2 p0 = (i - 1.0 + 0.5) / size;
    vec2 p12 = (i + w2 / w12 + 0.5) / size;
    vec2 p3 = (i + 2.0 + 0.5) / size;
    float lod = float(level);
    vec4 r = vec4(0.0);
    r += w0.y * (w0.x * textureLod(tex, vec2(p0.x, p0.y), lod) + w12.x * textureLod(tex, vec2(p12.x, p0.y), lod) +
                 w3.x * textureLod(tex, vec2(p3.x, p0.y), lod));
    r += w12.y * (w0.x * textureLod(tex, vec2(p0.x, p12.y), lod) + w12.x * textureLod(tex, vec2(p12.x, p12.y), lod) +
                  w3.x * textureLod(tex, vec2(p3.x, p12.y), lod));
    r += w3.y * (w0.x * textureLod(tex, vec2(p0.x, p3.y), lod) + w12.x * textureLod(tex, vec2(p12.x, p3.y), lod) +
                 w3.x * textureLod(tex, vec2(p3.x, p3.y), lod));
    return r;
}

#endif
