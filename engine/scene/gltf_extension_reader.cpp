// Material modules' glTF extension objects (gltf_extension_reader.hpp) and the loader's
// walk over a material's extensions.
#include "scene/gltf_extension_reader.hpp"

#include <cmath>

#include "scene/gltf_loader_internal.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene::gltf {

Error ExtensionReader::error(const std::string& element, const std::string& what) const {
    return m_loader.error(m_where + "." + element, what);
}

namespace {
std::string range_text(float lo, float hi) {
    auto text = [](float v) {
        std::string s = std::to_string(v);
        s.erase(s.find_last_not_of('0') + 1);
        if (!s.empty() && s.back() == '.') {
            s.pop_back();
        }
        return s;
    };
    return std::isinf(hi) ? ">= " + text(lo) : "in [" + text(lo) + ", " + text(hi) + "]";
}
}  // namespace

Result<float> ExtensionReader::number(const char* key, float fallback, float lo, float hi) const {
    if (!m_object.Has(key)) {
        return fallback;
    }
    const tinygltf::Value& v = m_object.Get(key);
    const double d = v.IsNumber() ? v.GetNumberAsDouble() : NAN;
    if (!std::isfinite(d) || d < lo || d > hi) {
        return error(key, "must be a finite number " + range_text(lo, hi));
    }
    return static_cast<float>(d);
}

Result<glm::vec3> ExtensionReader::vec3(const char* key, glm::vec3 fallback, float lo,
                                        float hi) const {
    if (!m_object.Has(key)) {
        return fallback;
    }
    const tinygltf::Value& v = m_object.Get(key);
    if (!v.IsArray() || v.ArrayLen() != 3) {
        return error(key, "must be an array of 3 numbers");
    }
    glm::vec3 out{};
    for (int i = 0; i < 3; ++i) {
        const tinygltf::Value& c = v.Get(i);
        const double d = c.IsNumber() ? c.GetNumberAsDouble() : NAN;
        if (!std::isfinite(d) || d < lo || d > hi) {
            return error(std::string(key) + "[" + std::to_string(i) + "]",
                         "must be a finite number " + range_text(lo, hi));
        }
        out[i] = static_cast<float>(d);
    }
    return out;
}

Status ExtensionReader::texture(TextureSlot slot, Material& material, float* scale) {
    const TextureSlotInfo& info = kSlots[slot];
    // The row's glTF path is "extensions.EXTENSION.key".
    const std::string path = info.gltf;
    const std::string key = path.substr(path.rfind('.') + 1);
    if (scale) {
        *scale = 1.0f;
    }
    if (!m_object.Has(key)) {
        return ok_status();
    }
    const tinygltf::Value& t = m_object.Get(key);
    if (!t.IsObject()) {
        return error(key, "must be an object (a textureInfo)");
    }
    const tinygltf::Value& index = t.Get("index");
    if (!index.IsNumber()) {
        return error(key + ".index", "is missing or not a number");
    }
    const tinygltf::Value& tex_coord = t.Get("texCoord");
    const int set = tex_coord.IsNumber() ? tex_coord.GetNumberAsInt() : 0;
    tinygltf::ExtensionMap extensions;
    if (const tinygltf::Value& e = t.Get("extensions"); e.IsObject()) {
        for (const std::string& name : e.Keys()) {
            extensions[name] = e.Get(name);
        }
    }
    auto id = m_loader.texture_info(index.GetNumberAsInt(), set, extensions, info.usage,
                                    m_where + "." + key, &material.texcoords[slot]);
    TEXEL_TRY(id);
    material.*info.texture = *id;
    if (scale && t.Has("scale")) {
        const tinygltf::Value& s = t.Get("scale");
        const double d = s.IsNumber() ? s.GetNumberAsDouble() : NAN;
        if (!std::isfinite(d)) {
            return error(key + ".scale", "must be a finite number");
        }
        *scale = static_cast<float>(d);
    }
    return ok_status();
}

Status Loader::material_modules(const tinygltf::Material& gmat, const std::string& mat_name,
                                Material& mat) {
    for (const MaterialModule& module : kMaterialModules) {
        const auto it = gmat.extensions.find(module.extension);
        if (it == gmat.extensions.end()) {
            continue;
        }
        const std::string where = mat_name + ".extensions." + module.extension;
        if (!it->second.IsObject()) {
            return error(where, "must be an object");
        }
        ExtensionReader reader(*this, it->second, where);
        TEXEL_TRY(module.read(reader, mat));
    }
    return ok_status();
}

}  // namespace texel::scene::gltf
