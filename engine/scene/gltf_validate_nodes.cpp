// glTF checks of lights, nodes and scenes (gltf_validate_checker.hpp).
#include "scene/gltf_validate_checker.hpp"

namespace texel::scene::gltf::detail {

Status Checker::lights() {
    const auto ext = m_root.find("extensions");
    if (ext == m_root.end() || !ext->is_object()) {
        return ok_status();
    }
    const auto lp = ext->find("KHR_lights_punctual");
    if (lp == ext->end() || !lp->is_object()) {
        return ok_status();
    }
    const std::string where = "extensions.KHR_lights_punctual";
    TEXEL_TRY(array_of_objects(*lp, "lights", where + ".lights"));
    m_light_count = count(*lp, "lights");
    const auto list = lp->find("lights");
    for (std::size_t i = 0; i < m_light_count; ++i) {
        const json& l = (*list)[i];
        const std::string lw = where + ".lights[" + std::to_string(i) + "]";
        const auto type = l.find("type");
        if (type == l.end() || !type->is_string() ||
            (*type != "directional" && *type != "point" && *type != "spot")) {
            return fail(lw + ".type", (type == l.end() ? std::string("missing") : show(*type)) +
                                          ": expected directional, point or spot");
        }
        TEXEL_TRY(numbers(l, "color", lw, {3}));
    }
    return ok_status();
}

Status Checker::nodes() {
    const json& list = items("nodes");
    m_parents.assign(list.size(), -1);
    for (std::size_t i = 0; i < list.size(); ++i) {
        const json& n = list[i];
        const std::string where = at("nodes", i);
        TEXEL_TRY(reference(n, "mesh", where, "meshes"));
        TEXEL_TRY(reference(n, "camera", where, "cameras"));
        TEXEL_TRY(reference(n, "skin", where, "skins"));
        {
            auto children = node_list(n, "children", where);
            TEXEL_TRY(children);
            for (std::size_t c = 0; c < children->size(); ++c) {
                const std::string cw = where + ".children[" + std::to_string(c) + "]";
                const auto v = (*children)[c];
                if (v == i) {
                    return fail(cw, "the node is its own child");
                }
                // Nodes form strict trees: a second parent would draw a subtree once per
                // path to it (2^depth times for a chain of shared children).
                auto& parent = m_parents[v];
                if (parent >= 0) {
                    return fail(cw, "nodes[" + std::to_string(v) +
                                        "] already has a parent, nodes[" + std::to_string(parent) +
                                        "] (a node has at most one)");
                }
                parent = static_cast<std::int64_t>(i);
            }
        }
        TEXEL_TRY(numbers(n, "matrix", where, {16}));
        TEXEL_TRY(numbers(n, "translation", where, {3}));
        TEXEL_TRY(numbers(n, "rotation", where, {4}));
        TEXEL_TRY(numbers(n, "scale", where, {3}));
        if (n.contains("matrix") &&
            (n.contains("translation") || n.contains("rotation") || n.contains("scale"))) {
            warn(where, "has both a matrix and translation/rotation/scale; the matrix is used");
        }
        if (const auto r = n.find("rotation"); r != n.end()) {
            double len2 = 0.0;
            for (const json& c : *r) {
                len2 += c.get<double>() * c.get<double>();
            }
            if (!(len2 > 1e-12)) {
                return fail(where + ".rotation", "is the zero quaternion (no rotation is)");
            }
            if (std::fabs(std::sqrt(len2) - 1.0) > 1e-3) {
                warn(where + ".rotation", "is not a unit quaternion (length " +
                                              std::to_string(std::sqrt(len2)) +
                                              "); it is normalised");
            }
        }
        const auto ext = n.find("extensions");
        if (ext != n.end() && ext->is_object()) {
            const auto lp = ext->find("KHR_lights_punctual");
            if (lp != ext->end() && lp->is_object()) {
                TEXEL_TRY(reference(*lp, "light", where + ".extensions.KHR_lights_punctual",
                                    "lights", true, m_light_count));
            }
        }
    }
    return ok_status();
}

Status Checker::scenes() const {
    const json& list = items("scenes");
    for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string where = at("scenes", i);
        auto roots = node_list(list[i], "nodes", where);
        TEXEL_TRY(roots);
        for (std::size_t r = 0; r < roots->size(); ++r) {
            // With one parent each, nodes on a cycle have no root: a scene's roots
            // must be roots, so no walk from them meets a cycle.
            const std::size_t v = (*roots)[r];
            if (const std::int64_t p = m_parents[v]; p >= 0) {
                return fail(where + ".nodes[" + std::to_string(r) + "]",
                            "nodes[" + std::to_string(v) + "] is not a root: nodes[" +
                                std::to_string(p) + "] is its parent");
            }
        }
    }
    if (const auto it = m_root.find("scene"); it != m_root.end()) {
        const auto v = as_integer(*it);
        if (!v || *v < 0 || static_cast<std::uint64_t>(*v) >= list.size()) {
            return fail("scene", "the default scene " + show(*it) +
                                     " is not one of the file's scenes (it has " +
                                     std::to_string(list.size()) + ")");
        }
    }
    return ok_status();
}

}  // namespace texel::scene::gltf::detail
