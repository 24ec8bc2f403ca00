#pragma once
// What a material module (scene/material_modules.hpp) reads its glTF extension object
// with: numbers and colours checked where they are read, and textureInfos read as the
// core slots' are (texture, coordinate set, KHR_texture_transform). Every error names the
// file and the element ("materials[2].extensions.KHR_materials_clearcoat.clearcoatFactor").

#include <glm/glm.hpp>

#include <string>

#include "core/result.hpp"
#include "scene/scene.hpp"

namespace tinygltf {
class Value;
}

namespace texel::scene::gltf {

class Loader;

class ExtensionReader {
public:
    // `where`: the extension object's element name.
    ExtensionReader(Loader& loader, const tinygltf::Value& object, std::string where)
        : m_loader(loader), m_object(object), m_where(std::move(where)) {}

    // A number member (absent: `fallback`), finite and within [lo, hi].
    Result<float> number(const char* key, float fallback, float lo, float hi) const;
    // An array of three numbers (absent: `fallback`), each finite and within [lo, hi].
    Result<glm::vec3> vec3(const char* key, glm::vec3 fallback, float lo, float hi) const;
    // The textureInfo the slot's kSlots row names (the part after the extension name) into
    // the material's slot; absent: the slot stays empty. `scale`, when given, receives its
    // "scale" member (normal textures; 1 when absent).
    Status texture(TextureSlot slot, Material& material, float* scale = nullptr);

    const std::string& where() const { return m_where; }

private:
    Error error(const std::string& element, const std::string& what) const;

    Loader& m_loader;
    const tinygltf::Value& m_object;
    std::string m_where;
};

}  // namespace texel::scene::gltf
