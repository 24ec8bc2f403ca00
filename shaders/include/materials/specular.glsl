// KHR_materials_specular (engine/scene/materials/specular.cpp): modules[2 kModuleSpecular]
// = (F0 colour rgb, strength). The dielectric's F0 becomes min(F0 x colour x texture rgb,
// 1) and its strength (F90, and the weight of F0) factor x texture alpha, as the Khronos
// renderer reads them.
#ifndef TEXEL_MATERIALS_SPECULAR_GLSL
#define TEXEL_MATERIALS_SPECULAR_GLSL

void specular_dielectric(inout vec3 f0, out float weight) {
    vec4 p = material.modules[2 * kModuleSpecular];
    vec3 color = p.rgb;
    weight = p.w;
#ifdef HAVE_SPECULAR_TEXTURE
    weight *= sample_slot(specular_texture, kSlotSpecular, SPECULAR_FILTER).a;
#endif
#ifdef HAVE_SPECULAR_COLOR_TEXTURE
    color *= sample_slot(specular_color_texture, kSlotSpecularColor, SPECULAR_COLOR_FILTER).rgb;
#endif
    f0 = min(f0 * color, vec3(1.0));
}

#endif
