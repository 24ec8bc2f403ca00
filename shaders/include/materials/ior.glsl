// KHR_materials_ior (engine/scene/materials/ior.cpp): the dielectric's F0 from its index
// of refraction, modules[2 kModuleIor].x = ((ior - 1) / (ior + 1))^2.
#ifndef TEXEL_MATERIALS_IOR_GLSL
#define TEXEL_MATERIALS_IOR_GLSL

vec3 ior_dielectric_f0() {
    return vec3(material.modules[2 * kModuleIor].x);
}

#endif
