// KHR_materials_iridescence: a thin film whose interference (Belcour and Barla 2017, as the
// Khronos renderer evaluates it) replaces the surface's Fresnel term by the factor.
// Shader: materials/iridescence.glsl.
#include <limits>

#include "scene/gltf_extension_reader.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene::materials {

bool iridescence_used(const Material& m) {
    return m.iridescence > 0.0f && m.shading == Shading::MetallicRoughness;
}

Status iridescence_read(gltf::ExtensionReader& r, Material& m) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    auto factor = r.number("iridescenceFactor", 0.0f, 0.0f, 1.0f);
    TEXEL_TRY(factor);
    auto ior = r.number("iridescenceIor", 1.3f, 1.0f, kInf);
    TEXEL_TRY(ior);
    // Thicknesses in nanometres; a film thicker than 100 micrometres is no thin film.
    auto lo = r.number("iridescenceThicknessMinimum", 100.0f, 0.0f, 1e5f);
    TEXEL_TRY(lo);
    auto hi = r.number("iridescenceThicknessMaximum", 400.0f, 0.0f, 1e5f);
    TEXEL_TRY(hi);
    m.iridescence = *factor;
    m.iridescence_ior = *ior;
    m.iridescence_thickness_min = *lo;
    m.iridescence_thickness_max = *hi;
    TEXEL_TRY(r.texture(kSlotIridescence, m));
    return r.texture(kSlotIridescenceThickness, m);
}

void iridescence_params(const Material& m, ModuleParams& out) {
    out[0] = {m.iridescence, m.iridescence_ior, m.iridescence_thickness_min,
              m.iridescence_thickness_max};
}

}  // namespace texel::scene::materials
