// Image-based lighting (engine/render/ibl.hpp): set 3 holds the prefiltered specular cube
// (levels spread by render::RoughnessLevels::Resolved, read at prefilter_lod), the split
// sum's BRDF table, the irradiance coefficients (bands 0..2, the kernel and the window
// folded in) and the irradiance cube.
#ifndef TEXEL_IBL_GLSL
#define TEXEL_IBL_GLSL

layout(set = 3, binding = 0) uniform samplerCube ibl_specular;
layout(set = 3, binding = 1) uniform sampler2D ibl_brdf;
layout(set = 3, binding = 2, std140) uniform Ibl {
    vec4 sh[9];  // E(n) = sum sh[i] * basis_i(n)
    vec4 info;   // x = prefiltered levels - 1, y = BRDF table size
} ibl;

// Irradiance E(n) (not divided by pi): the exact cosine-weighted sum, kIrradianceSize^2.
layout(set = 3, binding = 3) uniform samplerCube ibl_irradiance_cube;

vec3 ibl_irradiance(vec3 n) {
    return textureLod(ibl_irradiance_cube, n, 0.0).rgb;
}

// The same from the 9 coefficients (kept for comparison; they ring under a key light).
vec3 ibl_irradiance_sh(vec3 n) {
    vec3 e = ibl.sh[0].rgb * 0.282094791773878;
    e += ibl.sh[1].rgb * (0.488602511902920 * n.y);
    e += ibl.sh[2].rgb * (0.488602511902920 * n.z);
    e += ibl.sh[3].rgb * (0.488602511902920 * n.x);
    e += ibl.sh[4].rgb * (1.092548430592079 * n.x * n.y);
    e += ibl.sh[5].rgb * (1.092548430592079 * n.y * n.z);
    e += ibl.sh[6].rgb * (0.315391565252520 * (3.0 * n.z * n.z - 1.0));
    e += ibl.sh[7].rgb * (1.092548430592079 * n.x * n.z);
    e += ibl.sh[8].rgb * (0.546274215296040 * (n.x * n.x - n.y * n.y));
    return max(e, vec3(0.0));
}

// The prefiltered environment in the mirror direction of v about n, at roughness r (0..1).
vec3 ibl_prefiltered(vec3 n, vec3 v, float r) {
    return textureLod(ibl_specular, reflect(-v, n), prefilter_lod(r, ibl.info.x + 1.0)).rgb;
}

// (A, B) of the split sum: f0 A + B integrates the specular BRDF times n.l. The table's
// texels sit at n.v, roughness = i / (size - 1), so the lookup lands on texel centres.
vec2 ibl_brdf_scale_bias(float n_dot_v, float roughness) {
    float size = ibl.info.y;
    vec2 uv = (clamp(vec2(n_dot_v, roughness), 0.0, 1.0) * (size - 1.0) + 0.5) / size;
    return textureLod(ibl_brdf, uv, 0.0).rg;
}

#ifdef HAVE_ANISOTROPY
// The normal an anisotropic lobe reads the environment about (materials/anisotropy.glsl).
vec3 anisotropic_bent_normal(vec3 n, vec3 v, float roughness);
#endif

// Specular and diffuse image-based light leaving towards v (occlusion applied by the
// caller). Single scattering: the diffuse part takes what the specular split sum left,
// 1 - (f0 A + B), so a white dielectric in a uniform environment L returns exactly L.
// The specular reflectance rises from f0 to f90 (the metallic mix already made; glTF's
// dielectric: 0.04 and 1): the split sum is f0 A + f90 B.
vec3 ibl_radiance_f0(vec3 base, float metallic, float roughness, vec3 f0, vec3 f90, vec3 n, vec3 v) {
    float n_dot_v = clamp(dot(n, v), 0.0, 1.0);
    float r = clamp(roughness, 0.0, 1.0);
    vec2 ab = ibl_brdf_scale_bias(n_dot_v, r);
    vec3 specular_weight = f0 * ab.x + f90 * ab.y;
    // Multiple scattering (Fdez-Aguera 2019, as the Khronos Sample Renderer and three.js
    // add it): single-scattering GGX loses the energy 1 - (A + B), up to half of a rough
    // metal's light; a geometric series with the mean Fresnel f0 + (f90 - f0) / 21 returns it.
    float e_ms = 1.0 - (ab.x + ab.y);
    vec3 f_avg = f0 + (f90 - f0) / 21.0;
    specular_weight *= 1.0 + e_ms * f_avg / (1.0 - f_avg * e_ms);
#ifdef HAVE_IRIDESCENCE
    specular_weight = iridescent_fresnel(specular_weight);
#endif
#ifdef HAVE_ANISOTROPY
    vec3 prefiltered = ibl_prefiltered(anisotropic_bent_normal(n, v, r), v, r);
#else
    vec3 prefiltered = ibl_prefiltered(n, v, r);
#endif
    vec3 diffuse = ibl_irradiance(n) * (1.0 / 3.14159265358979) * base * (1.0 - metallic);
    return prefiltered * specular_weight + diffuse * (vec3(1.0) - specular_weight);
}

vec3 ibl_radiance(vec3 base, float metallic, float roughness, vec3 n, vec3 v) {
    return ibl_radiance_f0(base, metallic, roughness, mix(vec3(0.04), base, metallic), vec3(1.0), n, v);
}

#endif
