// The material modules' test scenes (KHR_materials_clearcoat, _specular, _ior,
// _anisotropy, _iridescence): spheres or
// quads that differ in one extension's value or texture each, under directional lights
// whose highlights land where tests/gpu/material_test.cpp measures them.
#include <cmath>
#include <string>
#include <vector>

#include "scenes/scene_helpers.hpp"

namespace texel::test_scenes {
namespace {

using image::Image;

// A directional light shining along `along` (towards the scene).
void key_light(GltfWriter& w, glm::vec3 along, float intensity = 3.0f) {
    w.use_extension("KHR_lights_punctual");
    const int l =
        w.add_light(R"({"type": "directional", "intensity": )" + std::to_string(intensity) + "}");
    w.add_node(R"({"rotation": )" + aim(along) +
               R"(, "extensions": {"KHR_lights_punctual": {"light": )" + std::to_string(l) + "}}}");
}

// A texture whose texels are `north` where t < 0.5 (a UV sphere's northern half) and
// `south` below.
Result<int> halves(GltfWriter& w, const std::string& file, glm::vec4 north, glm::vec4 south) {
    return texture(w, file,
                   rgba8(64, 64, [=](float, float v) { return v < 0.5f ? north : south; }));
}

// A sphere material over `base` with `extensions` (the JSON inside "extensions": {}).
std::string sphere_material(const std::string& name, const std::string& base,
                            const std::string& extensions) {
    return R"({"name": ")" + name + R"(", "pbrMetallicRoughness": )" + base +
           (extensions.empty() ? "" : R"(, "extensions": {)" + extensions + "}") + "}";
}

// Spheres of `radius` in a row along x, one apart and centred on 0, one per material, lit by
// the key light from the upper left and seen by the front camera from 3.9.
void sphere_row(GltfWriter& w, const std::vector<int>& materials, float radius, int segments,
                int rings) {
    const MeshData sphere = make_sphere(radius, segments, rings);
    const float first = -0.5f * static_cast<float>(materials.size() - 1);
    for (std::size_t i = 0; i < materials.size(); ++i) {
        w.add_node(node(w.add_mesh(sphere, materials[i]), {first + static_cast<float>(i), 0, 0}));
    }
    key_light(w, {1.0f, -1.0f, -1.0f});
    front_camera(w, 3.9f);
}

// Three spheres of a rough red dielectric: no coat; a coat of factor 1, roughness 0.4;
// a coat whose factor texture is 1 on the northern half and 0 on the southern, roughness
// 1 x a roughness texture of 0.4. The light comes from the upper left, so the coat's
// highlight lies on the northern halves.
Status clearcoat(GltfWriter& w) {
    w.use_extension("KHR_materials_clearcoat");
    auto factor = halves(w, "coat_factor.png", glm::vec4(1.0f), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    TEXEL_TRY(factor);
    auto rough =
        texture(w, "coat_roughness.png",
                rgba8(4, 4, [](float, float) { return glm::vec4(0.0f, 0.4f, 0.0f, 1.0f); }));
    TEXEL_TRY(rough);
    const std::string base =
        R"({"baseColorFactor": [0.7, 0.1, 0.1, 1], "metallicFactor": 0, "roughnessFactor": 0.8})";
    const int plain = w.add_material(sphere_material("no coat", base, ""));
    const int coat = w.add_material(sphere_material(
        "coat 1, roughness 0.4", base,
        R"("KHR_materials_clearcoat": {"clearcoatFactor": 1, "clearcoatRoughnessFactor": 0.4})"));
    const int textured = w.add_material(sphere_material(
        "coat textures", base,
        R"("KHR_materials_clearcoat": {"clearcoatFactor": 1, "clearcoatTexture": )" +
            tex_ref(*factor) + R"(, "clearcoatRoughnessFactor": 1, "clearcoatRoughnessTexture": )" +
            tex_ref(*rough) + "}"));
    sphere_row(w, {plain, coat, textured}, 0.42f, 48, 24);
    return ok_status();
}

// Two quads of a rough grey dielectric with a coat of roughness 0.1: the left coat is flat,
// the right one has the dome normal map (the base stays flat). Light from the upper left.
Status clearcoat_normal(GltfWriter& w) {
    w.use_extension("KHR_materials_clearcoat");
    auto domes = texture(w, "coat_domes.png", dome_normal_map(128, 2));
    TEXEL_TRY(domes);
    const std::string base =
        R"({"baseColorFactor": [0.5, 0.5, 0.5, 1], "metallicFactor": 0, "roughnessFactor": 1})";
    const std::string coat = R"("clearcoatFactor": 1, "clearcoatRoughnessFactor": 0.1)";
    const int flat = w.add_material(
        sphere_material("flat coat", base, R"("KHR_materials_clearcoat": {)" + coat + "}"));
    const int bumpy = w.add_material(sphere_material("domed coat", base,
                                                     R"("KHR_materials_clearcoat": {)" + coat +
                                                         R"(, "clearcoatNormalTexture": )" +
                                                         tex_ref(*domes, R"(, "scale": 1)") + "}"));
    const MeshData quad = make_quad({0.45f, 0.45f});
    w.add_node(node(w.add_mesh(quad, flat, "flat coat"), {-0.5f, 0, 0}));
    w.add_node(node(w.add_mesh(quad, bumpy, "domed coat"), {0.5f, 0, 0}));
    key_light(w, {1.0f, -1.0f, -1.0f});
    front_camera(w, 2.9f);
    return ok_status();
}

// Four spheres of a dark blue dielectric (roughness 0.3), lit from the upper left and the
// lower left: the glTF default; specularFactor 0; specularColorFactor (1, 0.3, 0.3); a
// specular texture (alpha 1 north, 0 south) with an orange specular colour texture.
Status specular(GltfWriter& w) {
    w.use_extension("KHR_materials_specular");
    auto strength =
        halves(w, "specular_strength.png", glm::vec4(1.0f), glm::vec4(1.0f, 1.0f, 1.0f, 0.0f));
    TEXEL_TRY(strength);
    auto color =
        texture(w, "specular_color.png",
                rgba8(4, 4, [](float, float) { return glm::vec4(1.0f, 0.5f, 0.1f, 1.0f); }));
    TEXEL_TRY(color);
    const std::string base =
        R"({"baseColorFactor": [0.05, 0.05, 0.2, 1], "metallicFactor": 0, "roughnessFactor": 0.3})";
    const int materials[4] = {
        w.add_material(sphere_material("default", base, "")),
        w.add_material(sphere_material("specular 0", base,
                                       R"("KHR_materials_specular": {"specularFactor": 0})")),
        w.add_material(
            sphere_material("specular colour", base,
                            R"("KHR_materials_specular": {"specularColorFactor": [1, 0.3, 0.3]})")),
        w.add_material(sphere_material("specular textures", base,
                                       R"("KHR_materials_specular": {"specularTexture": )" +
                                           tex_ref(*strength) + R"(, "specularColorTexture": )" +
                                           tex_ref(*color) + "}")),
    };
    const MeshData sphere = make_sphere(0.4f, 48, 24);
    for (int i = 0; i < 4; ++i) {
        w.add_node(node(w.add_mesh(sphere, materials[i]), {-1.5f + 1.0f * i, 0, 0}));
    }
    key_light(w, {1.0f, -1.0f, -1.0f});
    key_light(w, {1.0f, 1.0f, -1.0f});
    front_camera(w, 4.6f);
    return ok_status();
}

// Three black spheres (roughness 0.3), so only the specular lobe shows: ior 1 (F0 = 0),
// 1.5 (glTF's default, written out) and 3 (F0 = 0.25).
Status ior(GltfWriter& w) {
    w.use_extension("KHR_materials_ior");
    const std::string base =
        R"({"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0, "roughnessFactor": 0.3})";
    std::vector<int> materials;
    for (const std::string v : {"1", "1.5", "3"}) {
        materials.push_back(w.add_material(
            sphere_material("ior " + v, base, R"("KHR_materials_ior": {"ior": )" + v + "}")));
    }
    sphere_row(w, materials, 0.42f, 48, 24);
    return ok_status();
}

// Three white metal spheres (roughness 0.25), lit from the upper left: isotropic;
// anisotropy 0.8 along the tangent (around the sphere: the highlight stretches
// horizontally); anisotropy 0.8 with a direction texture of (0, 1), across the tangent
// (vertically).
Status anisotropy(GltfWriter& w) {
    w.use_extension("KHR_materials_anisotropy");
    auto across =
        texture(w, "anisotropy_direction.png",
                rgba8(4, 4, [](float, float) { return glm::vec4(0.5f, 1.0f, 1.0f, 1.0f); }));
    TEXEL_TRY(across);
    const std::string base =
        R"({"baseColorFactor": [0.9, 0.9, 0.9, 1], "metallicFactor": 1, "roughnessFactor": 0.25})";
    const std::vector<int> materials = {
        w.add_material(sphere_material("isotropic", base, "")),
        w.add_material(
            sphere_material("along the tangent", base,
                            R"("KHR_materials_anisotropy": {"anisotropyStrength": 0.8})")),
        w.add_material(sphere_material(
            "across the tangent", base,
            R"("KHR_materials_anisotropy": {"anisotropyStrength": 0.8, "anisotropyTexture": )" +
                tex_ref(*across) + "}")),
    };
    sphere_row(w, materials, 0.42f, 64, 32);
    return ok_status();
}

// Three dark dielectric spheres (roughness 0.25) lit from the upper left: no film; a film
// of 400 nm (the default maximum, IOR 1.3) whose interference tints the reflection; a film
// whose thickness texture is 0 with a minimum of 0 (no film: as the first).
Status iridescence(GltfWriter& w) {
    w.use_extension("KHR_materials_iridescence");
    auto thin =
        texture(w, "iridescence_thickness.png",
                rgba8(4, 4, [](float, float) { return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f); }));
    TEXEL_TRY(thin);
    const std::string base =
        R"({"baseColorFactor": [0.05, 0.05, 0.05, 1], "metallicFactor": 0, "roughnessFactor": 0.25})";
    const std::vector<int> materials = {
        w.add_material(sphere_material("no film", base, "")),
        w.add_material(sphere_material("film 400 nm", base,
                                       R"("KHR_materials_iridescence": {"iridescenceFactor": 1})")),
        w.add_material(sphere_material(
            "film 0 nm", base,
            R"("KHR_materials_iridescence": {"iridescenceFactor": 1, "iridescenceThicknessMinimum": 0, "iridescenceThicknessTexture": )" +
                tex_ref(*thin) + "}")),
    };
    sphere_row(w, materials, 0.42f, 48, 24);
    return ok_status();
}

}  // namespace

std::vector<TestScene> material_test_scenes() {
    return {
        {"clearcoat",
         "KHR_materials_clearcoat: no coat, a coat of roughness 0.4, a coat with factor and "
         "roughness textures",
         0.0f, clearcoat},
        {"clearcoat_normal", "KHR_materials_clearcoat: a flat coat and one with a normal map", 0.0f,
         clearcoat_normal},
        {"specular",
         "KHR_materials_specular: the default, factor 0, a colour, strength and colour textures",
         0.0f, specular},
        {"ior", "KHR_materials_ior: 1, 1.5 and 3 on black spheres", 0.0f, ior},
        {"anisotropy",
         "KHR_materials_anisotropy: isotropic, along the tangent, across it (direction texture)",
         0.0f, anisotropy},
        {"iridescence", "KHR_materials_iridescence: no film, 400 nm, a thickness texture of 0",
         0.0f, iridescence},
    };
}

}  // namespace texel::test_scenes
