// KHR_materials_anisotropy (engine/scene/materials/anisotropy.cpp): modules[2
// kModuleAnisotropy] = (cos, sin of the direction's rotation, strength). The direction (the
// texture's RG as 2 x - 1, else the tangent) turned by the rotation in the tangent frame;
// the strength times the texture's B. As the Khronos renderer shades it: GGX with alpha
// along the direction mix(alpha, 1, strength^2) and alpha across it, Smith's
// height-correlated visibility with the same two; the environment read about a normal
// bent towards the direction's plane (the more, the stronger and smoother the lobe). The
// light cube maps keep the isotropic lobe.
#ifndef TEXEL_MATERIALS_ANISOTROPY_GLSL
#define TEXEL_MATERIALS_ANISOTROPY_GLSL

struct Anisotropy {
    float strength;
    vec3 t;  // along the direction
    vec3 b;  // across it
};
Anisotropy g_anisotropy;

// `n`: the shading normal, facing the viewer's side.
void anisotropy_setup(vec3 n) {
    vec4 p = material.modules[2 * kModuleAnisotropy];
    vec2 direction = vec2(1.0, 0.0);
    float strength = p.z;
#ifdef HAVE_ANISOTROPY_TEXTURE
    vec3 texel = sample_slot(anisotropy_texture, kSlotAnisotropy, ANISOTROPY_FILTER).xyz;
    direction = texel.xy * 2.0 - 1.0;
    strength *= texel.z;
#endif
    direction = mat2(p.x, p.y, -p.y, p.x) * direction;
    // The tangent frame about n; a degenerate tangent takes any direction across n.
    vec3 t_raw = v_tangent.xyz - n * dot(n, v_tangent.xyz);
    vec3 any_t = normalize(cross(n, abs(n.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0)));
    vec3 t = dot(t_raw, t_raw) > 1e-12 ? normalize(t_raw) : any_t;
    vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
    g_anisotropy.t = safe_normalize(t * direction.x + b * direction.y, t);
    g_anisotropy.b = cross(n, g_anisotropy.t);
    g_anisotropy.strength = clamp(strength, 0.0, 1.0);
}

float anisotropic_lobe(vec3 n, vec3 v, vec3 l, vec3 h, float alpha) {
    float s = g_anisotropy.strength;
    float at = mix(alpha, 1.0, s * s);
    float ab = clamp(alpha, 0.001, 1.0);
    vec3 t = g_anisotropy.t, b = g_anisotropy.b;
    float n_dot_l = clamp(dot(n, l), 0.0, 1.0);
    float n_dot_v = max(dot(n, v), 1e-4);
    float n_dot_h = clamp(dot(n, h), 0.001, 1.0);
    float a2 = at * ab;
    vec3 f = vec3(ab * dot(t, h), at * dot(b, h), a2 * n_dot_h);
    float w2 = a2 / dot(f, f);
    float d = a2 * w2 * w2 / kPi;
    float gv = n_dot_l * length(vec3(at * dot(t, v), ab * dot(b, v), n_dot_v));
    float gl = n_dot_v * length(vec3(at * dot(t, l), ab * dot(b, l), max(n_dot_l, 1e-4)));
    return d * clamp(0.5 / max(gv + gl, 1e-8), 0.0, 1.0);
}

#ifdef HAVE_IBL
vec3 anisotropic_bent_normal(vec3 n, vec3 v, float roughness) {
    float s = g_anisotropy.strength;
    vec3 across = cross(g_anisotropy.b, v);
    vec3 bent = cross(across, g_anisotropy.b);
    float k = 1.0 - s * (1.0 - roughness);
    k *= k;
    k *= k;
    return safe_normalize(mix(bent, n, k), n);
}
#endif

#endif
