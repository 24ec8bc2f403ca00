// Footprint assembly: anisotropic minification in the shader. The pixel's footprint in
// texel space is the ellipse spanned by the screen-space derivatives (the columns of the
// Jacobian J = [du/dx du/dy; dv/dx dv/dy] times the texture size). Its axes are the
// singular values of J (the square roots of the eigenvalues of J J^T): the footprint's
// extent along its major and minor directions over one pixel. The filter places
// up to `max_taps` trilinear taps evenly along the major axis and reads each at the level
// of detail of what one tap covers (the major axis over the tap count, never less than the
// minor axis), then averages them (Schilling, Knittel and Strasser, "Texram: a smart memory
// for texturing", IEEE CG&A 1996; McCormack et al., "Feline: fast elliptical lines for
// anisotropic texture mapping", SIGGRAPH 1999, for the ellipse axes).
//
// The sampler still decides wrap modes, LOD bias and LOD clamps (textureLod applies them).
// Zero derivatives give one tap at the finest level; a grazing footprint gives max_taps
// taps at a finite level (the lengths are clamped away from 0 and infinity).
#ifndef TEXEL_FOOTPRINT_GLSL
#define TEXEL_FOOTPRINT_GLSL

vec4 sample_footprint(sampler2D tex, vec2 uv, vec2 dx, vec2 dy, float max_taps) {
    const vec2 size = vec2(textureSize(tex, 0));
    const vec2 jx = dx * size;  // texel-space derivative along screen x
    const vec2 jy = dy * size;
    // J J^T = [a b; b c].
    const float a = jx.x * jx.x + jy.x * jy.x;
    const float b = jx.x * jx.y + jy.x * jy.y;
    const float c = jx.y * jx.y + jy.y * jy.y;
    const float mean = 0.5 * (a + c);
    const float d = sqrt(max(0.25 * (a - c) * (a - c) + b * b, 0.0));
    const float major = sqrt(max(mean + d, 0.0));
    const float minor = sqrt(max(mean - d, 0.0));
    // The major axis' direction in texel space: an eigenvector of J J^T for mean + d (the
    // better conditioned of the two formulas; a circle has no preferred axis).
    vec2 axis = (a >= c) ? vec2(mean + d - c, b) : vec2(b, mean + d - a);
    const float axis_len = length(axis);
    axis = axis_len > 1e-20 ? axis / axis_len : vec2(1.0, 0.0);
    const float finite_major = min(major, 1e18);
    const float taps = clamp(ceil(finite_major / max(minor, 1e-6)), 1.0, max_taps);
    const float lod = log2(clamp(max(finite_major / taps, minor), 1e-8, 1e18));
    // The singular values are the footprint's extents over one pixel (a derivative is the
    // step to the next pixel): taps at (i + 0.5) / taps - 0.5 of the major extent.
    const vec2 step = axis * (finite_major / taps) / size;
    vec4 sum = vec4(0.0);
    const int n = int(taps);
    for (int i = 0; i < n; ++i) {
        sum += textureLod(tex, uv + step * (float(i) + 0.5 - 0.5 * taps), lod);
    }
    return sum / taps;
}

#endif
