// glTF primitives as scene meshes: attributes, triangle lists, flat normals, tangents.
#include "scene/gltf_loader_internal.hpp"
#include "scene/material_modules.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/log.hpp"
#include "scene/tangents.hpp"

namespace texel::scene::gltf {

Result<PrimitiveData> Loader::read_attributes(const tinygltf::Primitive& prim,
                                              const std::string& where) const {
    PrimitiveData d;
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
        return error(where, "has no POSITION");
    }
    auto positions = read_floats(pos_it->second, 3, where + ".attributes.POSITION");
    TEXEL_TRY(positions);
    d.positions = std::move(*positions);
    d.count = d.positions.size() / 3;
    if (auto it = prim.attributes.find("COLOR_0"); it != prim.attributes.end()) {
        if (it->second >= 0 && it->second < static_cast<int>(m_model.accessors.size()) &&
            m_model.accessors[it->second].type == TINYGLTF_TYPE_VEC3) {
            d.color_components = 3;
        }
    }
    const auto per = static_cast<std::size_t>(d.color_components);
    for (const auto& [name, data, components] : {std::tuple{"TANGENT", &d.tangents, std::size_t{4}},
                                                 std::tuple{"NORMAL", &d.normals, std::size_t{3}},
                                                 std::tuple{"TEXCOORD_0", &d.uvs, std::size_t{2}},
                                                 std::tuple{"TEXCOORD_1", &d.uvs1, std::size_t{2}},
                                                 std::tuple{"COLOR_0", &d.colors, per}}) {
        auto it = prim.attributes.find(name);
        if (it == prim.attributes.end()) {
            continue;
        }
        const std::string element = where + ".attributes." + name;
        auto values = read_floats(it->second, static_cast<int>(components), element);
        TEXEL_TRY(values);
        *data = std::move(*values);
        if (data->size() != d.count * components) {
            return error(element, "count differs from POSITION's " + std::to_string(d.count));
        }
    }
    TEXEL_TRY(check_values(d, where));
    return d;
}

Status Loader::check_values(PrimitiveData& d, const std::string& where) const {
    for (std::size_t i = 0; i < d.positions.size(); ++i) {
        if (!std::isfinite(d.positions[i])) {
            return error(where + ".attributes.POSITION",
                         "element " + std::to_string(i / 3) + " is not finite");
        }
    }
    for (float& c : d.colors) {
        if (!std::isfinite(c)) {
            return error(where + ".attributes.COLOR_0", "a value is not finite");
        }
        c = std::clamp(c, 0.0f, 1.0f);
    }
    return ok_status();
}

Result<std::vector<std::uint32_t>> Loader::triangle_list(
    const tinygltf::Primitive& prim, int mode, std::size_t count, const std::string& where,
    std::optional<std::vector<std::uint32_t>> given) const {
    std::vector<std::uint32_t> indices;
    if (given) {
        indices = std::move(*given);
    } else if (prim.indices >= 0) {
        auto idx = read_indices(prim.indices, where + ".indices");
        TEXEL_TRY(idx);
        indices = std::move(*idx);
        for (std::uint32_t i : indices) {
            if (i >= count) {
                return error(where + ".indices", "index " + std::to_string(i) +
                                                     " >= vertex count " + std::to_string(count));
            }
        }
    } else {
        for (std::uint32_t i = 0; i < count; ++i) {
            indices.push_back(i);
        }
    }
    // Strips and fans become lists.
    std::vector<std::uint32_t> tris;
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        tris.assign(indices.begin(),
                    indices.end() - static_cast<std::ptrdiff_t>(indices.size() % 3));
        return tris;
    }
    for (std::size_t i = 2; i < indices.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            const bool odd = i % 2;
            tris.insert(tris.end(),
                        {indices[i - 2], indices[odd ? i : i - 1], indices[odd ? i - 1 : i]});
        } else {
            tris.insert(tris.end(), {indices[0], indices[i - 1], indices[i]});
        }
    }
    return tris;
}

namespace {

// The scene mesh of a primitive: one vertex per glTF vertex, or, without normals, one per
// triangle corner with the face's normal (glTF: "When normals are not specified, client
// implementations MUST calculate flat normals").
Mesh build_mesh(const PrimitiveData& d, std::vector<std::uint32_t> tris, std::string name) {
    Mesh m;
    m.name = std::move(name);
    // The optional streams, per vertex like Vertex.
    auto extras = [&](std::uint32_t i) {
        if (!d.uvs1.empty()) {
            m.uv1.emplace_back(d.uvs1[i * 2], d.uvs1[i * 2 + 1]);
        }
        if (!d.colors.empty()) {
            const float* c = &d.colors[i * d.color_components];
            m.colors.emplace_back(c[0], c[1], c[2], d.color_components == 4 ? c[3] : 1.0f);
        }
    };
    auto vertex = [&](std::uint32_t i) {
        Vertex v{};
        v.position = {d.positions[i * 3], d.positions[i * 3 + 1], d.positions[i * 3 + 2]};
        if (!d.normals.empty()) {
            const glm::vec3 n{d.normals[i * 3], d.normals[i * 3 + 1], d.normals[i * 3 + 2]};
            const float len = glm::length(n);
            v.normal = std::isfinite(len) && len > 0.0f ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
        }
        if (!d.uvs.empty()) {
            v.uv = {d.uvs[i * 2], d.uvs[i * 2 + 1]};
        }
        return v;
    };
    if (d.normals.empty()) {
        for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
            Vertex a = vertex(tris[t]), b = vertex(tris[t + 1]), c = vertex(tris[t + 2]);
            const glm::vec3 n = glm::cross(b.position - a.position, c.position - a.position);
            const float len = glm::length(n);
            a.normal = b.normal = c.normal = len > 0.0f ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
            for (const Vertex& v : {a, b, c}) {
                m.indices.push_back(static_cast<std::uint32_t>(m.vertices.size()));
                m.vertices.push_back(v);
            }
            for (std::size_t k = 0; k < 3; ++k) {
                extras(tris[t + k]);
            }
        }
        return m;
    }
    for (std::uint32_t i = 0; i < d.count; ++i) {
        m.vertices.push_back(vertex(i));
        extras(i);
        if (!d.tangents.empty()) {
            m.tangents.emplace_back(d.tangents[i * 4], d.tangents[i * 4 + 1], d.tangents[i * 4 + 2],
                                    d.tangents[i * 4 + 3] < 0.0f ? -1.0f : 1.0f);
        }
    }
    m.indices = std::move(tris);
    return m;
}

}  // namespace

Result<int> Loader::primitive_material(const tinygltf::Primitive& prim, const std::string& where,
                                       const PrimitiveData& data, Mesh& mesh) {
    int material_id = -1;
    int gltf_material = prim.material;
    // The selected variant's mapping replaces the default material.
    if (auto it = prim.extensions.find("KHR_materials_variants");
        m_variant >= 0 && it != prim.extensions.end()) {
        const tinygltf::Value& mappings = it->second.Get("mappings");
        for (std::size_t i = 0; mappings.IsArray() && i < mappings.ArrayLen(); ++i) {
            const tinygltf::Value& m = mappings.Get(static_cast<int>(i));
            const tinygltf::Value& variants = m.Get("variants");
            for (std::size_t k = 0; variants.IsArray() && k < variants.ArrayLen(); ++k) {
                if (variants.Get(static_cast<int>(k)).GetNumberAsInt() == m_variant) {
                    gltf_material = m.Get("material").GetNumberAsInt();
                }
            }
        }
    }
    if (gltf_material >= 0) {
        if (gltf_material >= static_cast<int>(m_model.materials.size())) {
            return error(where + ".material",
                         "material " + std::to_string(gltf_material) + " does not exist");
        }
        auto id = material(gltf_material);
        TEXEL_TRY(id);
        material_id = *id;
    } else {
        if (m_default_material < 0) {
            Material mat;  // glTF's default: white, metallic 1, roughness 1
            mat.name = "glTF default material";
            mat.shading = Shading::MetallicRoughness;
            m_scene.materials.push_back(mat);
            m_default_material = static_cast<int>(m_scene.materials.size()) - 1;
        }
        material_id = m_default_material;
    }
    const Material& used = m_scene.materials[material_id];
    if (data.uvs1.empty()) {
        for (int slot = 0; slot < kSlotCount; ++slot) {
            if (used.texture(static_cast<TextureSlot>(slot)) >= 0 &&
                used.texcoords[slot].set == 1) {
                log::warn(m_file + ": " + where +
                          ": its material reads TEXCOORD_1, which it lacks; TEXCOORD_0 is used");
                break;
            }
        }
    }
    // A normal map (the material's, else its clear coat's) or an anisotropic lobe needs
    // tangents: generated (MikkTSpace-style) from the map's coordinate set when the file has
    // none.
    const TextureSlot normal_slot = used.normal_texture >= 0 ? kSlotNormal : kSlotClearcoatNormal;
    const int normal_set = used.texture(normal_slot) >= 0 ? used.texcoords[normal_slot].set : 0;
    if (needs_tangents(used) && mesh.tangents.size() != mesh.vertices.size()) {
        if ((normal_set == 0 && data.uvs.empty()) || (normal_set == 1 && data.uvs1.empty())) {
            log::warn(m_file + ": " + where + ": normal map or anisotropy without TEXCOORD_" +
                      std::to_string(normal_set) + "; they are ignored");
            Material plain = used;
            plain.normal_texture = -1;
            plain.clearcoat_normal_texture = -1;
            plain.anisotropy = 0.0f;
            m_scene.materials.push_back(plain);
            material_id = static_cast<int>(m_scene.materials.size()) - 1;
        } else {
            mesh = generate_tangents(mesh, nullptr, normal_set);
        }
    }
    return material_id;
}

Result<std::vector<int>> Loader::mesh(int index) {
    if (auto it = m_meshes.find(index); it != m_meshes.end()) {
        return it->second;
    }
    const tinygltf::Mesh& gm = m_model.meshes[index];
    const std::string mesh_name = "meshes[" + std::to_string(index) + "]";
    if (gm.primitives.empty()) {
        return error(mesh_name, "has no primitives");
    }
    std::vector<int> ids;
    for (std::size_t p = 0; p < gm.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = gm.primitives[p];
        const std::string where = mesh_name + ".primitives[" + std::to_string(p) + "]";
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            mode != TINYGLTF_MODE_TRIANGLE_FAN) {
            log::warn(m_file + ": " + where + ": mode " + std::to_string(mode) +
                      " (points or lines) is not drawn");
            continue;
        }
        // A Draco primitive's attributes and indices come out of its Draco data together.
        std::optional<std::vector<std::uint32_t>> draco_indices;
        if (is_draco(prim)) {
            draco_indices.emplace();
        }
        auto data =
            draco_indices ? read_draco(prim, where, &*draco_indices) : read_attributes(prim, where);
        TEXEL_TRY(data);
        auto tris = triangle_list(prim, mode, data->count, where, std::move(draco_indices));
        TEXEL_TRY(tris);
        Mesh m = build_mesh(*data, std::move(*tris), gm.name.empty() ? where : gm.name);
        if (m.indices.empty()) {
            log::warn(m_file + ": " + where + ": no complete triangle; skipped");
            continue;
        }
        auto material_id = primitive_material(prim, where, *data, m);
        TEXEL_TRY(material_id);
        m_scene.meshes.push_back(std::move(m));
        ids.push_back(static_cast<int>(m_scene.meshes.size()) - 1);
        m_scene_mesh_material[ids.back()] = *material_id;
    }
    m_meshes[index] = ids;
    return ids;
}

}  // namespace texel::scene::gltf
