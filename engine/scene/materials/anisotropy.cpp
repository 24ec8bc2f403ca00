// KHR_materials_anisotropy: the specular lobe stretched along a direction of the tangent
// frame (anisotropic GGX, and the bent normal the Khronos renderer reads the environment
// with). Shader: materials/anisotropy.glsl.
#include <cmath>

#include "scene/gltf_extension_reader.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene::materials {

bool anisotropy_used(const Material& m) {
    return m.anisotropy > 0.0f && m.shading == Shading::MetallicRoughness;
}

Status anisotropy_read(gltf::ExtensionReader& r, Material& m) {
    auto strength = r.number("anisotropyStrength", 0.0f, 0.0f, 1.0f);
    TEXEL_TRY(strength);
    constexpr float kTurn = 6.28318531f;
    auto rotation = r.number("anisotropyRotation", 0.0f, -1e6f, 1e6f);
    TEXEL_TRY(rotation);
    m.anisotropy = *strength;
    m.anisotropy_rotation = std::fmod(*rotation, kTurn);
    return r.texture(kSlotAnisotropy, m);
}

void anisotropy_params(const Material& m, ModuleParams& out) {
    out[0] = {std::cos(m.anisotropy_rotation), std::sin(m.anisotropy_rotation), m.anisotropy, 0.0f};
}

}  // namespace texel::scene::materials
