// KHR_materials_ior: the dielectric's index of refraction sets its F0 (glTF's 0.04 is
// ior 1.5). Read by the specular and clearcoat modules too. Shader: materials/ior.glsl.
#include <limits>

#include "scene/gltf_extension_reader.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene::materials {

float ior_f0(float ior) {
    if (ior == 0.0f) {
        return 1.0f;  // the extension's "infinite" index: the layer reflects fully
    }
    const float r = (ior - 1.0f) / (ior + 1.0f);
    return r * r;
}

bool ior_used(const Material& m) {
    return m.ior != 1.5f && m.shading == Shading::MetallicRoughness;
}

Status ior_read(gltf::ExtensionReader& r, Material& m) {
    // 0 or at least 1 (the extension's valid values).
    auto ior = r.number("ior", 1.5f, 0.0f, std::numeric_limits<float>::infinity());
    TEXEL_TRY(ior);
    if (*ior != 0.0f && *ior < 1.0f) {
        return make_error(ErrorCode::ParseError,
                          r.where() + ".ior: must be 0 or a finite number >= 1");
    }
    m.ior = *ior;
    return ok_status();
}

void ior_params(const Material& m, ModuleParams& out) {
    out[0] = {ior_f0(m.ior), m.ior, 0.0f, 0.0f};
}

}  // namespace texel::scene::materials
