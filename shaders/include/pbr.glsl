// PBR-lite metallic-roughness shading for one light (glTF 2.0 appendix B):
// GGX / Trowbridge-Reitz distribution, Smith height-correlated visibility, Schlick
// Fresnel, Lambert diffuse. Every term stays finite: perceptual roughness is clamped to
// [0.045, 1] (alpha >= 0.002), and N.V and N.L to at least 1e-4 where they divide.
#ifndef TEXEL_PBR_GLSL
#define TEXEL_PBR_GLSL

const float kPi = 3.14159265358979;

float ggx_distribution(float n_dot_h, float alpha) {
    float a2 = alpha * alpha;
    float d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

float smith_visibility(float n_dot_v, float n_dot_l, float alpha) {
    float a2 = alpha * alpha;
    float gv = n_dot_l * sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    float gl = n_dot_v * sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / max(gv + gl, 1e-8);
}

// Reflectance f0 at normal incidence rising to f90 at grazing angles.
vec3 schlick_fresnel_f90(vec3 f0, vec3 f90, float v_dot_h) {
    return f0 + (f90 - f0) * pow(1.0 - clamp(v_dot_h, 0.0, 1.0), 5.0);
}

vec3 schlick_fresnel(vec3 f0, float v_dot_h) {
    return schlick_fresnel_f90(f0, vec3(1.0), v_dot_h);
}

// GGX's alpha from perceptual roughness, clamped away from the delta lobe.
float ggx_alpha(float roughness) {
    float perceptual = clamp(roughness, 0.045, 1.0);
    return perceptual * perceptual;
}

#ifdef HAVE_ANISOTROPY
// D V of the anisotropic lobe (shaders/include/materials/anisotropy.glsl).
float anisotropic_lobe(vec3 n, vec3 v, vec3 l, vec3 h, float alpha);
#endif
#ifdef HAVE_IRIDESCENCE
// The thin film's Fresnel mixed in (shaders/include/materials/iridescence.glsl).
vec3 iridescent_fresnel(vec3 f);
#endif

// Outgoing radiance towards v for light l of radiance `light` (linear rgb), the specular
// reflectance rising from f0 to f90 (the metallic mix already made: glTF's dielectric has
// 0.04 and 1, KHR_materials_ior and _specular change them).
vec3 shade_specular_f0(vec3 base, float metallic, float roughness, vec3 f0, vec3 f90, vec3 n, vec3 v, vec3 l,
                       vec3 light) {
    float alpha = ggx_alpha(roughness);
    metallic = clamp(metallic, 0.0, 1.0);
    vec3 h = safe_normalize(l + v, n);
    float n_dot_l = clamp(dot(n, l), 0.0, 1.0);
    float n_dot_v = max(dot(n, v), 1e-4);
    float n_dot_h = clamp(dot(n, h), 0.0, 1.0);
    float v_dot_h = clamp(dot(v, h), 0.0, 1.0);
    vec3 f = schlick_fresnel_f90(f0, f90, v_dot_h);
#ifdef HAVE_IRIDESCENCE
    f = iridescent_fresnel(f);
#endif
#ifdef HAVE_ANISOTROPY
    vec3 specular = f * anisotropic_lobe(n, v, l, h, alpha);
#else
    vec3 specular = f * ggx_distribution(n_dot_h, alpha) * smith_visibility(n_dot_v, max(n_dot_l, 1e-4), alpha);
#endif
    vec3 diffuse = (1.0 - f) * (1.0 - metallic) * base / kPi;
    return (diffuse + specular) * light * n_dot_l;
}

vec3 shade_metallic_roughness(vec3 base, float metallic, float roughness, vec3 n, vec3 v, vec3 l, vec3 light) {
    float m = clamp(metallic, 0.0, 1.0);
    return shade_specular_f0(base, m, roughness, mix(vec3(0.04), base, m), vec3(1.0), n, v, l, light);
}

#endif
