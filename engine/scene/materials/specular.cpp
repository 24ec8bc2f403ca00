// KHR_materials_specular: the dielectric's specular strength (F90, scaling F0; texture
// alpha) and F0's colour (texture rgb), F0 = min(ior F0 x colour, 1). Shader:
// materials/specular.glsl.
#include <limits>

#include "scene/gltf_extension_reader.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene::materials {

bool specular_used(const Material& m) {
    return m.shading == Shading::MetallicRoughness &&
           (m.specular_factor != 1.0f || m.specular_color != glm::vec3(1.0f) ||
            m.specular_texture >= 0 || m.specular_color_texture >= 0);
}

Status specular_read(gltf::ExtensionReader& r, Material& m) {
    auto factor = r.number("specularFactor", 1.0f, 0.0f, 1.0f);
    TEXEL_TRY(factor);
    auto color = r.vec3("specularColorFactor", glm::vec3(1.0f), 0.0f,
                        std::numeric_limits<float>::infinity());
    TEXEL_TRY(color);
    m.specular_factor = *factor;
    m.specular_color = *color;
    TEXEL_TRY(r.texture(kSlotSpecular, m));
    return r.texture(kSlotSpecularColor, m);
}

void specular_params(const Material& m, ModuleParams& out) {
    out[0] = {m.specular_color, m.specular_factor};
}

}  // namespace texel::scene::materials
