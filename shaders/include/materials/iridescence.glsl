// KHR_materials_iridescence (engine/scene/materials/iridescence.cpp): modules[2
// kModuleIridescence] = (factor, film IOR, thickness minimum, maximum in nm). A thin film
// over the surface: light reflected at its top and, after a path of 2 ior d cos(theta_2),
// at the surface below interferes, so the reflectance depends on wavelength. Belcour and
// Barla's model (2017): the Airy sum of the film's first reflections with Fresnel phase
// shifts, integrated against the CIE observer (their Gaussian fit of its spectrum in the
// optical path difference's Fourier domain) and taken to linear Rec.709. As the Khronos
// renderer uses it, the film's Fresnel at n.v replaces the surface's (every light's and the
// environment's) by the factor (texture R); the thickness is the maximum, or the thickness
// texture's G between minimum and maximum; a thickness of 0 is no film.
#ifndef TEXEL_MATERIALS_IRIDESCENCE_GLSL
#define TEXEL_MATERIALS_IRIDESCENCE_GLSL

// CIE XYZ to linear Rec.709 (columns: X, Y, Z's contributions to R, G, B).
const mat3 kXyzToRec709 = mat3(3.2404542, -0.9692660, 0.0556434, -1.5371385, 1.8760108, -0.2040259,
                               -0.4985314, 0.0415560, 1.0572252);

// The observer's response to an optical path difference `opd` (nm) with phase `shift`.
vec3 film_sensitivity(float opd, vec3 shift) {
    float phase = 2.0 * kPi * opd * 1.0e-9;
    const vec3 amplitude = vec3(5.4856e-13, 4.4201e-13, 5.2481e-13);
    const vec3 centre = vec3(1.6810e+06, 1.7953e+06, 2.2084e+06);
    const vec3 spread = vec3(4.3278e+09, 9.3046e+09, 6.6121e+09);
    vec3 xyz = amplitude * sqrt(2.0 * kPi * spread) * cos(centre * phase + shift) * exp(-phase * phase * spread);
    xyz.x += 9.7470e-14 * sqrt(2.0 * kPi * 4.5282e+09) * cos(2.2399e+06 * phase + shift.x) *
             exp(-4.5282e+09 * phase * phase);
    return kXyzToRec709 * (xyz / 1.0685e-7);
}

vec3 ior_f0(vec3 inside, float outside) {
    vec3 r = (inside - outside) / (inside + outside);
    return r * r;
}

// The film's reflectance seen at cos_outside from air, over a surface of reflectance
// `base_f0` (its IOR from that F0).
vec3 thin_film_fresnel(float cos_outside, float film_ior, float thickness, vec3 base_f0) {
    // A vanishing film fades into the air, so thickness 0 is the bare surface.
    float eta = mix(1.0, film_ior, smoothstep(0.0, 0.03, thickness));
    float sin_inside_sq = (1.0 - cos_outside * cos_outside) / (eta * eta);
    float cos_inside_sq = 1.0 - sin_inside_sq;
    float cos_inside = sqrt(max(cos_inside_sq, 0.0));
    // Air -> film: Schlick from the film's F0; a film of lower index reflects with a phase
    // of pi on the way back.
    float r12 = ior_f0(vec3(eta), 1.0).x;
    float f12 = r12 + (1.0 - r12) * pow(1.0 - clamp(cos_outside, 0.0, 1.0), 5.0);
    float t121 = 1.0 - f12;
    float phi21 = eta < 1.0 ? 0.0 : kPi;
    // Film -> surface.
    vec3 root = sqrt(clamp(base_f0, 0.0, 0.9999));
    vec3 base_ior = (1.0 + root) / (1.0 - root);
    vec3 r23 = ior_f0(base_ior, eta);
    vec3 f23 = r23 + (1.0 - r23) * pow(1.0 - cos_inside, 5.0);
    vec3 phi23 = mix(vec3(0.0), vec3(kPi), lessThan(base_ior, vec3(eta)));
    float opd = 2.0 * eta * thickness * cos_inside;
    vec3 phi = vec3(phi21) + phi23;
    // The Airy sum: the direct reflection, the series' mean, and its first two orders.
    vec3 r123 = clamp(f12 * f23, 1e-5, 0.9999);
    vec3 rs = t121 * t121 * f23 / (1.0 - r123);
    vec3 total = f12 + rs;
    vec3 order = rs - t121;
    for (int k = 1; k <= 2; ++k) {
        order *= sqrt(r123);
        total += order * 2.0 * film_sensitivity(float(k) * opd, float(k) * phi);
    }
    // Total internal reflection in the film reflects everything.
    return cos_inside_sq < 0.0 ? vec3(1.0) : max(total, vec3(0.0));
}

struct Iridescence {
    float factor;
    vec3 fresnel;  // the film's, mixed between the dielectric's and the metal's
};
Iridescence g_iridescence;

void iridescence_setup(float n_dot_v, vec3 dielectric_f0, vec3 base, float metallic) {
    vec4 p = material.modules[2 * kModuleIridescence];
    float factor = p.x;
    float thickness = p.w;
#ifdef HAVE_IRIDESCENCE_TEXTURE
    factor *= sample_slot(iridescence_texture, kSlotIridescence, IRIDESCENCE_FILTER).r;
#endif
#ifdef HAVE_IRIDESCENCE_THICKNESS_TEXTURE
    thickness = mix(p.z, p.w, sample_slot(iridescence_thickness_texture, kSlotIridescenceThickness,
                                          IRIDESCENCE_THICKNESS_FILTER).g);
#endif
    vec3 dielectric = thin_film_fresnel(n_dot_v, p.y, thickness, dielectric_f0);
    vec3 metal = thin_film_fresnel(n_dot_v, p.y, thickness, base);
    g_iridescence.fresnel = mix(dielectric, metal, metallic);
    g_iridescence.factor = thickness > 0.0 ? factor : 0.0;
}

vec3 iridescent_fresnel(vec3 f) {
    return mix(f, g_iridescence.fresnel, g_iridescence.factor);
}

#endif
