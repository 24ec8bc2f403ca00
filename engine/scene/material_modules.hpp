#pragma once
// Material modules: each glTF KHR_materials_* extension texel draws is one row of
// kMaterialModules, its own source file (engine/scene/materials/NAME.cpp: what the
// material needs it for, how the loader reads it, the numbers its shader reads) and its
// shader (shaders/include/materials/NAME.glsl, included by lit.frag under HAVE_<define>).
// Its textures are rows of scene::kSlots. The loader reads an extension a row names; the
// renderer adds a module's define, textures and parameters only to the draws whose
// materials use it (render::material_features), so a scene without it compiles, binds and
// uploads nothing of it.

#include <glm/glm.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/result.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

namespace gltf {
class ExtensionReader;
}

// A module's parameters in the material block: two vec4s (material.modules[2 i], [2 i + 1]
// for the module of row i; shaders/include/material.glsl).
using ModuleParams = std::array<glm::vec4, 2>;

struct MaterialModule {
    const char* extension;  // the glTF extension it implements ("KHR_materials_clearcoat")
    // HAVE_<define> in the shaders; its constant kModule<Define> is its row's index.
    const char* define;
    // The material draws differently with it than without (its factors are not the
    // extension's defaults, or it has a texture).
    bool (*used)(const Material& material);
    // The extension object into the material (factors checked, textures read).
    Status (*read)(gltf::ExtensionReader& reader, Material& material);
    void (*params)(const Material& material, ModuleParams& out);
    // Its texture slots (bit TextureSlot): sampled where the module is used and the
    // material has a texture there.
    std::uint32_t slots;
    // It reads the tangent frame (the vertex tangents, generated when the file has none).
    bool tangents = false;
};
constexpr std::uint32_t slot_bit(TextureSlot slot) {
    return 1u << static_cast<unsigned>(slot);
}

inline constexpr std::size_t kMaterialModuleCount = 5;
extern const std::array<MaterialModule, kMaterialModuleCount> kMaterialModules;

// The material needs the tangent frame: a normal map (its own or its coat's), or a used
// module that reads the frame.
bool needs_tangents(const Material& material);

// The row of `extension`, or nullptr.
const MaterialModule* find_material_module(const std::string& extension);

// The modules, one function triple each (engine/scene/materials/*.cpp).
namespace materials {
bool ior_used(const Material& m);
Status ior_read(gltf::ExtensionReader& r, Material& m);
void ior_params(const Material& m, ModuleParams& out);
bool specular_used(const Material& m);
Status specular_read(gltf::ExtensionReader& r, Material& m);
void specular_params(const Material& m, ModuleParams& out);
bool clearcoat_used(const Material& m);
Status clearcoat_read(gltf::ExtensionReader& r, Material& m);
void clearcoat_params(const Material& m, ModuleParams& out);
bool anisotropy_used(const Material& m);
Status anisotropy_read(gltf::ExtensionReader& r, Material& m);
void anisotropy_params(const Material& m, ModuleParams& out);
bool iridescence_used(const Material& m);
Status iridescence_read(gltf::ExtensionReader& r, Material& m);
void iridescence_params(const Material& m, ModuleParams& out);
// The dielectric's F0 from an index of refraction (0 = infinity: 1).
float ior_f0(float ior);
}  // namespace materials

}  // namespace texel::scene
