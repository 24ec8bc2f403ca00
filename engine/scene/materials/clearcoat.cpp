// KHR_materials_clearcoat: a clear coat over the material, a second GGX lobe on its own
// normal with its F0 from the IOR, that takes from the light below what it reflects.
// Shader: materials/clearcoat.glsl.
#include "scene/gltf_extension_reader.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene::materials {

bool clearcoat_used(const Material& m) {
    return m.clearcoat > 0.0f && m.shading == Shading::MetallicRoughness;
}

Status clearcoat_read(gltf::ExtensionReader& r, Material& m) {
    auto factor = r.number("clearcoatFactor", 0.0f, 0.0f, 1.0f);
    TEXEL_TRY(factor);
    auto roughness = r.number("clearcoatRoughnessFactor", 0.0f, 0.0f, 1.0f);
    TEXEL_TRY(roughness);
    m.clearcoat = *factor;
    m.clearcoat_roughness = *roughness;
    TEXEL_TRY(r.texture(kSlotClearcoat, m));
    TEXEL_TRY(r.texture(kSlotClearcoatRoughness, m));
    return r.texture(kSlotClearcoatNormal, m, &m.clearcoat_normal_scale);
}

void clearcoat_params(const Material& m, ModuleParams& out) {
    out[0] = {m.clearcoat, m.clearcoat_roughness, m.clearcoat_normal_scale, ior_f0(m.ior)};
}

}  // namespace texel::scene::materials
