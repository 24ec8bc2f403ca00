// glTF checks of images, samplers, textures and materials (gltf_validate_checker.hpp).
#include "scene/gltf_validate_checker.hpp"

#include <string_view>

#include "scene/material_modules.hpp"
#include "scene/scene.hpp"

namespace texel::scene::gltf::detail {

Status Checker::images() {
    const json& list = items("images");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = at("images", i);
        auto view = reference(list[i], "bufferView", where, "bufferViews");
        TEXEL_TRY(view);
        const bool has_uri = list[i].contains("uri");
        if (*view && has_uri) {
            return fail(where, "has both a uri and a bufferView");
        }
        if (!*view && !has_uri) {
            return fail(where, "has neither a uri nor a bufferView");
        }
        const auto mime = list[i].find("mimeType");
        if (*view && mime == list[i].end()) {
            return fail(where, "'mimeType' is missing (required with a bufferView)");
        }
        if (mime != list[i].end() &&
            (!mime->is_string() || (*mime != "image/png" && *mime != "image/jpeg" &&
                                    *mime != "image/webp" && *mime != "image/ktx2"))) {
            warn(where + ".mimeType", show(*mime) +
                                          " is not image/png, image/jpeg, image/webp or "
                                          "image/ktx2; the image is decoded by its contents");
        }
        TEXEL_TRY(uri(list[i], where));
    }
    return ok_status();
}

Status Checker::samplers_and_textures() const {
    const json& samplers = items("samplers");
    for (std::size_t i = 0; i < samplers.size(); ++i) {
        const std::string where = at("samplers", i);
        TEXEL_TRY(member_in(samplers[i], "magFilter", where, {9728, 9729}, "magnification filter"));
        TEXEL_TRY(member_in(samplers[i], "minFilter", where, {9728, 9729, 9984, 9985, 9986, 9987},
                            "minification filter"));
        for (const char* key : {"wrapS", "wrapT"}) {
            TEXEL_TRY(member_in(samplers[i], key, where, {33071, 33648, 10497}, "wrap mode"));
        }
    }
    const json& textures = items("textures");
    for (std::size_t i = 0; i < textures.size(); ++i) {
        const std::string where = at("textures", i);
        TEXEL_TRY(reference(textures[i], "sampler", where, "samplers"));
        TEXEL_TRY(reference(textures[i], "source", where, "images"));
        // EXT_texture_webp and KHR_texture_basisu: their source is the image texel
        // reads (the plain source, if any, is the fallback for viewers without them).
        if (const auto ext = textures[i].find("extensions");
            ext != textures[i].end() && ext->is_object()) {
            for (const char* name : {"EXT_texture_webp", "KHR_texture_basisu"}) {
                const auto e = ext->find(name);
                if (e == ext->end()) {
                    continue;
                }
                const std::string ew = where + ".extensions." + name;
                if (!e->is_object()) {
                    return fail(ew, "is " + article_type(*e) + ", expected an object");
                }
                TEXEL_TRY(reference(*e, "source", ew, "images", true));
            }
        }
    }
    return ok_status();
}

Status Checker::texture_info(const json& parent, const char* key, const std::string& where) const {
    const auto it = parent.find(key);
    if (it == parent.end()) {
        return ok_status();
    }
    const std::string name = where + "." + key;
    if (!it->is_object()) {
        return fail(name, "is " + article_type(*it) + ", expected an object");
    }
    TEXEL_TRY(reference(*it, "index", name, "textures", true));
    TEXEL_TRY(integer(*it, "texCoord", name, 0, 31));
    return ok_status();
}

// The material modules' extension objects (scene/material_modules.hpp) and their
// textureInfos (the kSlots rows the module names, at "extensions.EXTENSION.key").
Status Checker::module_textures(const json& material, const std::string& where) const {
    const auto ext = material.find("extensions");
    if (ext == material.end() || !ext->is_object()) {
        return ok_status();
    }
    for (const MaterialModule& module : kMaterialModules) {
        const auto e = ext->find(module.extension);
        if (e == ext->end()) {
            continue;
        }
        const std::string ew = where + ".extensions." + module.extension;
        if (!e->is_object()) {
            return fail(ew, "is " + article_type(*e) + ", expected an object");
        }
        for (const TextureSlotInfo& slot : kSlots) {
            if (module.slots & slot_bit(slot.slot)) {
                const std::string_view path = slot.gltf;
                const std::string key(path.substr(path.rfind('.') + 1));
                TEXEL_TRY(texture_info(*e, key.c_str(), ew));
            }
        }
    }
    return ok_status();
}

Status Checker::materials() const {
    const json& list = items("materials");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const json& m = list[i];
        const std::string where = at("materials", i);
        if (const auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end()) {
            const std::string pw = where + ".pbrMetallicRoughness";
            if (!pbr->is_object()) {
                return fail(pw, "is " + article_type(*pbr) + ", expected an object");
            }
            TEXEL_TRY(numbers(*pbr, "baseColorFactor", pw, {4}));
            TEXEL_TRY(texture_info(*pbr, "baseColorTexture", pw));
            TEXEL_TRY(texture_info(*pbr, "metallicRoughnessTexture", pw));
        }
        for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"}) {
            TEXEL_TRY(texture_info(m, key, where));
        }
        TEXEL_TRY(numbers(m, "emissiveFactor", where, {3}));
        TEXEL_TRY(module_textures(m, where));
        if (const auto mode = m.find("alphaMode"); mode != m.end()) {
            if (!mode->is_string() || (*mode != "OPAQUE" && *mode != "MASK" && *mode != "BLEND")) {
                return fail(where + ".alphaMode", show(*mode) + " is not OPAQUE, MASK or BLEND");
            }
        }
    }
    return ok_status();
}

}  // namespace texel::scene::gltf::detail
