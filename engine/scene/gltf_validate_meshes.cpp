// glTF checks of meshes, their primitives and material variants (gltf_validate_checker.hpp).
#include "scene/gltf_validate_checker.hpp"

namespace texel::scene::gltf::detail {

Status Checker::attribute_format(const std::string& name, std::int64_t accessor,
                                 const std::string& where) const {
    static const std::vector<AttributeRule> kRules = {
        {"POSITION", {"VEC3"}, {5126}},
        {"NORMAL", {"VEC3"}, {5126}},
        {"TANGENT", {"VEC4"}, {5126}},
        {"TEXCOORD_", {"VEC2"}, {5126, 5121, 5123}},
        {"COLOR_", {"VEC3", "VEC4"}, {5126, 5121, 5123}},
        {"JOINTS_", {"VEC4"}, {5121, 5123}},
        {"WEIGHTS_", {"VEC4"}, {5126, 5121, 5123}},
    };
    const AccessorInfo& a = m_accessors[static_cast<std::size_t>(accessor)];
    if (uses("KHR_mesh_quantization")) {
        const bool integer = a.component == 5120 || a.component == 5121 || a.component == 5122 ||
                             a.component == 5123;
        const bool signed_normalized = (a.component == 5120 || a.component == 5122) && a.normalized;
        if ((name == "POSITION" && a.type == "VEC3" && integer) ||
            (name.rfind("TEXCOORD_", 0) == 0 && a.type == "VEC2" && integer) ||
            (name == "NORMAL" && a.type == "VEC3" && signed_normalized) ||
            (name == "TANGENT" && a.type == "VEC4" && signed_normalized)) {
            return ok_status();
        }
    }
    for (const AttributeRule& r : kRules) {
        const std::string prefix = r.prefix;
        const bool set = prefix.back() == '_';
        if (set ? name.rfind(prefix, 0) != 0 : name != prefix) {
            continue;
        }
        const bool type_ok = std::find(r.types.begin(), r.types.end(), a.type) != r.types.end();
        const bool component_ok =
            std::find(r.components.begin(), r.components.end(), a.component) != r.components.end();
        const bool normalised_ok = a.component == 5126 || prefix == "JOINTS_" || a.normalized;
        if (!type_ok || !component_ok || !normalised_ok) {
            std::string allowed;
            for (const char* t : r.types) {
                allowed += (allowed.empty() ? "" : " or ") + std::string(t);
            }
            return fail(
                where,
                "accessors[" + std::to_string(accessor) + "] is " + a.type + " of component type " +
                    std::to_string(a.component) + (a.normalized ? " (normalized)" : "") + "; " +
                    name + " must be " + allowed +
                    (r.components.size() == 1 ? " of floats (5126)"
                                              : " of floats or normalized unsigned bytes/shorts") +
                    (uses("KHR_mesh_quantization")
                         ? " (KHR_mesh_quantization adds signed and unsigned "
                           "bytes and shorts for POSITION and TEXCOORD, "
                           "normalized signed ones for NORMAL and TANGENT)"
                         : " without KHR_mesh_quantization"));
        }
        return ok_status();
    }
    return ok_status();  // application-specific attributes (_FOO) are not read
}

Status Checker::meshes() const {
    const json& list = items("meshes");
    for (std::size_t m = 0; m < list.size(); ++m) {
        const std::string mw = at("meshes", m);
        const auto prims = list[m].find("primitives");
        if (prims == list[m].end() || !prims->is_array() || prims->empty()) {
            return fail(mw, "'primitives' is missing or empty");
        }
        TEXEL_TRY(array_of_objects(list[m], "primitives", mw + ".primitives"));
        for (std::size_t p = 0; p < prims->size(); ++p) {
            const json& prim = (*prims)[p];
            const std::string where = mw + ".primitives[" + std::to_string(p) + "]";
            const auto attributes = prim.find("attributes");
            if (attributes == prim.end() || !attributes->is_object()) {
                return fail(where, "'attributes' is missing or not an object");
            }
            for (const auto& [name, ref] : attributes->items()) {
                auto a =
                    reference(*attributes, name.c_str(), where + ".attributes", "accessors", true);
                TEXEL_TRY(a);
                TEXEL_TRY(attribute_format(name, **a, where + ".attributes." + name));
            }
            TEXEL_TRY(primitive_variants(prim, where));
            TEXEL_TRY(primitive_draco(prim, *attributes, where));
            auto indices = reference(prim, "indices", where, "accessors");
            TEXEL_TRY(indices);
            if (*indices) {
                const AccessorInfo& a = m_accessors[static_cast<std::size_t>(**indices)];
                if (a.type != "SCALAR" ||
                    (a.component != 5121 && a.component != 5123 && a.component != 5125) ||
                    a.normalized) {
                    return fail(where + ".indices",
                                "accessors[" + std::to_string(**indices) + "] is " + a.type +
                                    " of component type " + std::to_string(a.component) +
                                    "; indices are SCALAR unsigned bytes, shorts or ints");
                }
            }
            TEXEL_TRY(reference(prim, "material", where, "materials"));
            TEXEL_TRY(member_in(prim, "mode", where, {0, 1, 2, 3, 4, 5, 6}, "primitive mode"));
        }
    }
    return ok_status();
}

Status Checker::primitive_draco(const json& prim, const json& attributes,
                                const std::string& where) const {
    const json* draco = extension(prim, "KHR_draco_mesh_compression");
    if (draco == nullptr) {
        return ok_status();
    }
    const std::string dw = where + ".extensions.KHR_draco_mesh_compression";
    if (!draco->is_object()) {
        return fail(dw, "is " + article_type(*draco) + ", expected an object");
    }
    TEXEL_TRY(reference(*draco, "bufferView", dw, "bufferViews", true));
    const auto ids = draco->find("attributes");
    if (ids == draco->end() || !ids->is_object() || ids->empty()) {
        return fail(dw, "'attributes' is missing, empty or not an object");
    }
    for (const auto& [name, id] : ids->items()) {
        TEXEL_TRY(integer(*ids, name.c_str(), dw + ".attributes", 0,
                          std::numeric_limits<std::int32_t>::max(), true));
        if (!attributes.contains(name)) {
            return fail(dw + ".attributes." + name,
                        "the primitive has no attribute " + name + " for it to fill");
        }
    }
    return ok_status();
}

Status Checker::variants() {
    const auto ext = m_root.find("extensions");
    if (ext == m_root.end() || !ext->is_object()) {
        return ok_status();
    }
    const auto mv = ext->find("KHR_materials_variants");
    if (mv == ext->end()) {
        return ok_status();
    }
    const std::string where = "extensions.KHR_materials_variants";
    if (!mv->is_object()) {
        return fail(where, "is " + article_type(*mv) + ", expected an object");
    }
    const auto list = mv->find("variants");
    if (list == mv->end() || !list->is_array()) {
        return fail(where + ".variants", "is missing or not an array");
    }
    TEXEL_TRY(array_of_objects(*mv, "variants", where + ".variants"));
    for (std::size_t i = 0; i < list->size(); ++i) {
        const auto name = (*list)[i].find("name");
        if (name == (*list)[i].end() || !name->is_string()) {
            return fail(where + ".variants[" + std::to_string(i) + "].name",
                        "is missing or not a string");
        }
    }
    m_variant_count = list->size();
    return ok_status();
}

Status Checker::primitive_variants(const json& prim, const std::string& where) const {
    const json* mv = extension(prim, "KHR_materials_variants");
    if (mv == nullptr) {
        return ok_status();
    }
    const std::string w = where + ".extensions.KHR_materials_variants";
    if (!mv->is_object() || mv->find("mappings") == mv->end()) {
        return fail(w, "expected an object with 'mappings'");
    }
    TEXEL_TRY(array_of_objects(*mv, "mappings", w + ".mappings"));
    const json& mappings = (*mv)["mappings"];
    for (std::size_t i = 0; i < mappings.size(); ++i) {
        const std::string mw = w + ".mappings[" + std::to_string(i) + "]";
        TEXEL_TRY(reference(mappings[i], "material", mw, "materials", true));
        const auto vs = mappings[i].find("variants");
        if (vs == mappings[i].end() || !vs->is_array()) {
            return fail(mw + ".variants", "is missing or not an array of variant indices");
        }
        for (std::size_t k = 0; k < vs->size(); ++k) {
            const auto v = as_integer((*vs)[k]);
            if (!v || *v < 0 || static_cast<std::uint64_t>(*v) >= m_variant_count) {
                return fail(mw + ".variants[" + std::to_string(k) + "]",
                            show((*vs)[k]) + " is not one of the file's variants (it has " +
                                std::to_string(m_variant_count) + ")");
            }
        }
    }
    return ok_status();
}

}  // namespace texel::scene::gltf::detail
