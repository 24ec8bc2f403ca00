#include "scene/material_modules.hpp"

namespace texel::scene {

// One row per module, in the order of their constants in the shaders.
const std::array<MaterialModule, kMaterialModuleCount> kMaterialModules = {{
    {"KHR_materials_ior", "IOR", materials::ior_used, materials::ior_read, materials::ior_params,
     0},
    {"KHR_materials_specular", "SPECULAR", materials::specular_used, materials::specular_read,
     materials::specular_params, slot_bit(kSlotSpecular) | slot_bit(kSlotSpecularColor)},
    {"KHR_materials_clearcoat", "CLEARCOAT", materials::clearcoat_used, materials::clearcoat_read,
     materials::clearcoat_params,
     slot_bit(kSlotClearcoat) | slot_bit(kSlotClearcoatRoughness) | slot_bit(kSlotClearcoatNormal)},
    {"KHR_materials_anisotropy", "ANISOTROPY", materials::anisotropy_used,
     materials::anisotropy_read, materials::anisotropy_params, slot_bit(kSlotAnisotropy), true},
    {"KHR_materials_iridescence", "IRIDESCENCE", materials::iridescence_used,
     materials::iridescence_read, materials::iridescence_params,
     slot_bit(kSlotIridescence) | slot_bit(kSlotIridescenceThickness)},
}};

bool needs_tangents(const Material& material) {
    if (material.normal_texture >= 0 || material.clearcoat_normal_texture >= 0) {
        return true;
    }
    for (const MaterialModule& m : kMaterialModules) {
        if (m.tangents && m.used(material)) {
            return true;
        }
    }
    return false;
}

const MaterialModule* find_material_module(const std::string& extension) {
    for (const MaterialModule& m : kMaterialModules) {
        if (extension == m.extension) {
            return &m;
        }
    }
    return nullptr;
}

}  // namespace texel::scene
