// KHR_materials_clearcoat (engine/scene/materials/clearcoat.cpp): modules[2 kModuleClearcoat]
// = (factor, roughness, normal scale, F0 from the IOR). A clear dielectric coat over the
// material, layered as the Khronos renderer layers it: a GGX lobe on the coat's own normal
// (the interpolated normal, or the coat's normal map in the surface's tangent frame) for
// each light; what lies below (lights, environment, emission) is weighted by 1 - factor F
// and the coat's lights by factor F, F the coat's Schlick Fresnel at its n.v. The coat's
// environment is its split sum, factor x prefiltered x (F0 A + B), where the Khronos
// renderer weighs the prefiltered light by factor F alone: against the exact integral
// under builtin:sky that is 2.4 times the coat's light at roughness 1 (texel report
// materials), the split sum 4 %. Roughness is clamped to 0.045 like the base lobe's, so a
// coat of roughness 0 stays finite.
#ifndef TEXEL_MATERIALS_CLEARCOAT_GLSL
#define TEXEL_MATERIALS_CLEARCOAT_GLSL

struct Clearcoat {
    float factor;
    float roughness;
    float f0;
    vec3 n;
    vec3 light;        // the coat's lobe summed over the lights (and a constant ambient)
    vec3 environment;  // its image-based light, the split sum's (HAVE_IBL)
};

// `n`: the surface's normal before its own normal map, facing the front; `front`: the
// fragment faces the viewer's side (the coat's normal turns with the surface's).
Clearcoat clearcoat_setup(vec3 n, bool front) {
    vec4 p = material.modules[2 * kModuleClearcoat];
    Clearcoat c;
    c.factor = p.x;
    c.roughness = p.y;
    c.f0 = p.w;
    c.light = vec3(0.0);
    c.environment = vec3(0.0);
#ifdef HAVE_CLEARCOAT_TEXTURE
    c.factor *= sample_slot(clearcoat_texture, kSlotClearcoat, CLEARCOAT_FILTER).r;
#endif
#ifdef HAVE_CLEARCOAT_ROUGHNESS_TEXTURE
    c.roughness *= sample_slot(clearcoat_roughness_texture, kSlotClearcoatRoughness, CLEARCOAT_ROUGHNESS_FILTER).g;
#endif
    c.roughness = clamp(c.roughness, 0.0, 1.0);
    c.n = n;
#ifdef HAVE_CLEARCOAT_NORMAL_TEXTURE
    vec3 m = sample_slot(clearcoat_normal_texture, kSlotClearcoatNormal, CLEARCOAT_NORMAL_FILTER).xyz * 2.0 - 1.0;
    m.xy *= p.z;
    vec3 t_raw = v_tangent.xyz - n * dot(n, v_tangent.xyz);
    if (dot(t_raw, t_raw) > 1e-12) {
        vec3 t = normalize(t_raw);
        vec3 b = cross(n, t) * (v_tangent.w < 0.0 ? -1.0 : 1.0);
        c.n = safe_normalize(t * m.x + b * m.y + n * m.z, n);
    }
#endif
    if (!front) {
        c.n = -c.n;
    }
    return c;
}

// The coat's lobe for light l of radiance `light`: n.l D V (its Fresnel is the layer's).
vec3 clearcoat_lobe(Clearcoat c, vec3 v, vec3 l, vec3 light) {
    float alpha = ggx_alpha(c.roughness);
    vec3 h = safe_normalize(l + v, c.n);
    float n_dot_l = clamp(dot(c.n, l), 0.0, 1.0);
    float n_dot_v = max(dot(c.n, v), 1e-4);
    float n_dot_h = clamp(dot(c.n, h), 0.0, 1.0);
    return light * (n_dot_l * ggx_distribution(n_dot_h, alpha) * smith_visibility(n_dot_v, max(n_dot_l, 1e-4), alpha));
}

#ifdef HAVE_IBL
// The environment the coat reflects towards v: prefiltered at its roughness times its
// split sum F0 A + B.
vec3 clearcoat_environment(Clearcoat c, vec3 v) {
    vec2 ab = ibl_brdf_scale_bias(clamp(dot(c.n, v), 0.0, 1.0), c.roughness);
    return ibl_prefiltered(c.n, v, c.roughness) * (c.f0 * ab.x + ab.y);
}
#endif

// The coat's share of what leaves: factor x Fresnel at the coat's n.v.
float clearcoat_weight(Clearcoat c, vec3 v) {
    float f = c.f0 + (1.0 - c.f0) * pow(1.0 - clamp(dot(c.n, v), 0.0, 1.0), 5.0);
    return c.factor * f;
}

#endif
