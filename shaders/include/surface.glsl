// Surface detail from the height texture (mirrors engine/math/surface_detail.hpp; the
// conventions are stated there): bump mapping in surface-gradient form and the parallax
// family. Everything runs on screen-space derivatives of the position and the base
// coordinates, so no stored tangents are needed and mirrored UVs work.
//   SURFACE = SURFACE_BUMP: the shading normal only.
//   SURFACE_PARALLAX_OFFSET / _LIMITED / _STEEP / _OCCLUSION / _RELIEF: the coordinates
//   move first (every texture slot then reads the moved ones), then the bump normal is
//   taken there.
// Height h (R channel, 0..1) lies material.surface.x * (1 - h) below the geometric
// surface. Moved coordinates follow the texture's wrap mode at tile edges; silhouettes
// keep the geometry's outline (nothing is discarded) unless per-pixel displacement
// (HAVE_PARALLAX_DEPTH) writes the hit's depth and, for a clamped height texture
// (HAVE_PARALLAX_CLIP), discards rays that leave its [0, 1] square.
#ifndef TEXEL_SURFACE_GLSL
#define TEXEL_SURFACE_GLSL

#define SURFACE_FLAT 0
#define SURFACE_BUMP 1
#define SURFACE_PARALLAX_OFFSET 2
#define SURFACE_PARALLAX_LIMITED 3
#define SURFACE_STEEP 4
#define SURFACE_OCCLUSION 5
#define SURFACE_RELIEF 6
#define SURFACE_DISPLACEMENT 7  // geometry moved by tess/displace.tese; shaded like bump

// The screen-space derivatives every step uses, taken once, outside any loop.
struct SurfaceFrame {
    vec3 dpdx, dpdy;  // world position
    vec2 dudx, dudy;  // base coordinates
    vec3 n;           // unit geometric (interpolated) normal, facing the viewer's side
};

SurfaceFrame surface_frame(vec3 world, vec2 uv, vec3 n) {
    SurfaceFrame f;
    f.dpdx = dFdx(world);
    f.dpdy = dFdy(world);
    f.dudx = dFdx(uv);
    f.dudy = dFdy(uv);
    f.n = n;
    return f;
}

float height_at(vec2 uv, SurfaceFrame f) {
    return textureGrad(height_texture, uv, f.dudx, f.dudy).r;
}

// dh/du, dh/dv by central differences in texture space, over the pixel's footprint (at
// least one texel): smooth under magnification, unlike screen-space derivatives of one
// bilinear fetch.
vec2 height_gradient(vec2 uv, SurfaceFrame f) {
    vec2 texel = 1.0 / vec2(textureSize(height_texture, 0));
    vec2 e = max(max(abs(f.dudx), abs(f.dudy)), texel);
    float hu = height_at(uv + vec2(e.x, 0.0), f) - height_at(uv - vec2(e.x, 0.0), f);
    float hv = height_at(uv + vec2(0.0, e.y), f) - height_at(uv - vec2(0.0, e.y), f);
    return vec2(hu / (2.0 * e.x), hv / (2.0 * e.y));
}

// n - grad_s d with d = scale * h, the surface gradient from the screen-space frame:
// grad_s d = (dd/dx (dp/dy x n) + dd/dy (n x dp/dx)) / (dp/dx . (dp/dy x n)).
vec3 bump_normal(vec2 uv, SurfaceFrame f) {
    vec2 g = height_gradient(uv, f) * material.surface.x;
    float ddx = dot(g, f.dudx);
    float ddy = dot(g, f.dudy);
    vec3 r1 = cross(f.dpdy, f.n);
    vec3 r2 = cross(f.n, f.dpdx);
    float det = dot(f.dpdx, r1);
    if (abs(det) < 1e-20) {
        return f.n;
    }
    vec3 grad = (ddx * r1 + ddy * r2) / det;
    return safe_normalize(f.n - grad, f.n);
}

#if SURFACE != SURFACE_BUMP && SURFACE != SURFACE_DISPLACEMENT
// The view vector (surface to eye) in texture terms: its coordinates along the dual basis
// of (P_u, P_v) and along n. P_u, P_v solve [dp/dx dp/dy] = [P_u P_v] [du/dx du/dy].
vec3 view_in_texture(vec3 v, SurfaceFrame f) {
    float det = f.dudx.x * f.dudy.y - f.dudx.y * f.dudy.x;
    if (abs(det) < 1e-30) {
        return vec3(0.0, 0.0, 1.0);
    }
    vec3 pu = (f.dpdx * f.dudy.y - f.dpdy * f.dudx.y) / det;
    vec3 pv = (f.dpdy * f.dudx.x - f.dpdx * f.dudy.x) / det;
    vec3 big_n = cross(pu, pv);
    float len2 = dot(big_n, big_n);
    if (!(len2 > 0.0)) {
        return vec3(0.0, 0.0, 1.0);
    }
    // Orient N with the shading normal (mirrored charts flip it).
    float side = dot(big_n, f.n) < 0.0 ? -1.0 : 1.0;
    return vec3(dot(v, cross(pv, big_n)) / len2, dot(v, cross(big_n, pu)) / len2,
                side * dot(v, big_n) * inversesqrt(len2));
}

// The depth below the top (world units, along the geometric normal) at which parallax_uv's
// ray met the field: per-pixel displacement writes the depth of that point.
float g_parallax_depth = 0.0;

// The coordinates the view ray through this pixel meets the height field at.
vec2 parallax_uv(vec2 uv, vec3 v, SurfaceFrame f) {
    float scale = material.surface.x;
    vec3 t = view_in_texture(v, f);
    // Grazing rays (V.n -> 0) would move without bound: 1e-3 keeps every step finite.
    float vz = max(t.z, 1e-3);
    vec2 per_depth = -t.xy / vz;
#if SURFACE == SURFACE_PARALLAX_OFFSET
    g_parallax_depth = scale * (1.0 - height_at(uv, f));
    return uv + per_depth * g_parallax_depth;
#elif SURFACE == SURFACE_PARALLAX_LIMITED
    // Offset limiting: the shift is h V.xy, not h V.xy / V.z.
    g_parallax_depth = scale * (1.0 - height_at(uv, f));
    return uv - t.xy * g_parallax_depth;
#else
    // Steps adapted to the view angle: the minimum head-on, the maximum at grazing.
    float steps = floor(mix(material.surface.z, material.surface.y, clamp(vz, 0.0, 1.0)) + 0.5);
    float dt = scale / max(steps, 1.0);
    float t_prev = 0.0;
    float gap_prev = -scale * (1.0 - height_at(uv, f));  // depth - field depth at t = 0
    float t_hit = scale;
    float gap_hit = 0.0;
    bool hit = false;
    for (int i = 1; i <= int(steps); ++i) {
        float td = dt * float(i);
        float gap = td - scale * (1.0 - height_at(uv + per_depth * td, f));
        if (gap >= 0.0) {
            t_hit = td;
            gap_hit = gap;
            hit = true;
            break;
        }
        t_prev = td;
        gap_prev = gap;
    }
    if (!hit || scale <= 0.0) {
        g_parallax_depth = hit ? t_hit : scale;
        return uv + per_depth * g_parallax_depth;
    }
#if SURFACE == SURFACE_STEEP
    g_parallax_depth = t_hit;
    return uv + per_depth * t_hit;
#elif SURFACE == SURFACE_OCCLUSION
    // The crossing of the ray and the field, linear between the last two steps.
    float w = gap_hit / max(gap_hit - gap_prev, 1e-12);
    g_parallax_depth = mix(t_hit, t_prev, w);
    return uv + per_depth * g_parallax_depth;
#else
    // Relief: binary refinement between the last step above and the first below.
    float lo = t_prev;
    float hi = t_hit;
    for (int k = 0; k < int(material.surface.w); ++k) {
        float mid = 0.5 * (lo + hi);
        if (mid - scale * (1.0 - height_at(uv + per_depth * mid, f)) >= 0.0) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    g_parallax_depth = hi;
    return uv + per_depth * hi;
#endif
#endif
}

#ifdef HAVE_PARALLAX_SHADOWS
// Self-shadowing of the height field: from the point the view ray found (uv, at its depth
// below the top), march towards the light (l, world space, unit) until the top; any
// sample where the field stands above the ray shadows it. The result fades over the last
// tenth of the field's height, so the shadow's edge is not a step.
float parallax_shadow(vec2 uv, vec3 l, SurfaceFrame f) {
    float scale = material.surface.x;
    vec3 t = view_in_texture(l, f);
    if (scale <= 0.0 || t.z <= 1e-3) {
        return t.z <= 1e-3 ? 0.0 : 1.0;  // a light below the surface lights nothing
    }
    vec2 per_rise = t.xy / t.z;
    float depth = scale * (1.0 - height_at(uv, f));
    const int steps = 16;
    float lit = 1.0;
    for (int i = 1; i <= steps; ++i) {
        float rise = depth * float(i) / float(steps);
        float ray_depth = depth - rise;
        float field_depth = scale * (1.0 - height_at(uv + per_rise * rise, f));
        // How far the field stands above the ray, in tenths of the field's height.
        lit = min(lit, clamp(1.0 - (ray_depth - field_depth) / (0.1 * scale), 0.0, 1.0));
    }
    return lit;
}
#endif
#endif

#endif
