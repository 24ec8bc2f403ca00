// The material modules' glTF extensions (scene/material_modules.hpp): KHR_materials_ior,
// _specular and _clearcoat read into the material with their textures (KHR_texture_transform
// on each), and bad values named by their element.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/log.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/material_modules.hpp"
#include "scenes/gltf_writer.hpp"

namespace texel::scene {
namespace {
namespace fs = std::filesystem;

// A quad whose material is `material` (JSON, "TEX" standing for texture 0: a 4x4 grey
// PNG), written as NAME.gltf; its load and the warnings it gave.
struct Loaded {
    Result<Scene> scene = make_error(ErrorCode::NotFound, "not loaded");
    std::string warnings;
};
Loaded load_material(const std::string& name, std::string material) {
    const fs::path folder = fs::path(TEXEL_TEST_OUTPUT_DIR) / "gltf_materials" / name;
    fs::create_directories(folder);
    test_scenes::GltfWriter w(folder);
    image::Image grey(4, 4, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 4; ++y) {
        for (std::uint32_t x = 0; x < 4; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                grey.set(x, y, c, 0.5f);
            }
        }
    }
    auto image = w.add_image("grey.png", grey);
    EXPECT_TRUE(image.ok());
    const int tex = w.add_texture(image ? *image : 0, -1);
    for (std::size_t at = material.find("TEX"); at != std::string::npos;
         at = material.find("TEX")) {
        material.replace(at, 3, std::to_string(tex));
    }
    const int mat = w.add_material(material);
    w.add_node(R"({"mesh": )" + std::to_string(w.add_mesh(test_scenes::make_quad({1, 1}), mat)) +
               "}");
    for (const MaterialModule& m : kMaterialModules) {
        w.use_extension(m.extension);
    }
    w.use_extension("KHR_texture_transform");
    auto path = w.write(name);
    EXPECT_TRUE(path.ok());
    Loaded out;
    log::capture(&out.warnings);
    out.scene = load_gltf(*path);
    log::capture(nullptr);
    return out;
}

TEST(GltfMaterials, ModulesReadTheirFactorsAndTexturesWithTransforms) {
    const Loaded l = load_material("all", R"({"pbrMetallicRoughness": {"metallicFactor": 0},
        "extensions": {
         "KHR_materials_ior": {"ior": 1.33},
         "KHR_materials_specular": {"specularFactor": 0.5, "specularColorFactor": [1, 0.5, 0.25],
           "specularTexture": {"index": TEX}, "specularColorTexture": {"index": TEX}},
         "KHR_materials_clearcoat": {"clearcoatFactor": 0.7, "clearcoatRoughnessFactor": 0.2,
           "clearcoatTexture": {"index": TEX, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0]}}},
           "clearcoatRoughnessTexture": {"index": TEX, "texCoord": 0},
           "clearcoatNormalTexture": {"index": TEX, "scale": 0.5}},
         "KHR_materials_anisotropy": {"anisotropyStrength": 0.6, "anisotropyRotation": 1.5,
           "anisotropyTexture": {"index": TEX}},
         "KHR_materials_iridescence": {"iridescenceFactor": 0.9, "iridescenceIor": 1.8,
           "iridescenceThicknessMinimum": 50, "iridescenceThicknessMaximum": 700,
           "iridescenceTexture": {"index": TEX}, "iridescenceThicknessTexture": {"index": TEX}}}})");
    ASSERT_TRUE(l.scene.ok()) << l.scene.error().message;
    EXPECT_EQ(l.warnings.find("not supported"), std::string::npos) << l.warnings;
    const Scene& s = *l.scene;
    ASSERT_EQ(s.materials.size(), 1u);
    const Material& m = s.materials[0];
    EXPECT_FLOAT_EQ(m.ior, 1.33f);
    EXPECT_FLOAT_EQ(m.specular_factor, 0.5f);
    EXPECT_EQ(m.specular_color, glm::vec3(1.0f, 0.5f, 0.25f));
    EXPECT_FLOAT_EQ(m.clearcoat, 0.7f);
    EXPECT_FLOAT_EQ(m.clearcoat_roughness, 0.2f);
    EXPECT_FLOAT_EQ(m.clearcoat_normal_scale, 0.5f);
    EXPECT_FLOAT_EQ(m.anisotropy, 0.6f);
    EXPECT_FLOAT_EQ(m.anisotropy_rotation, 1.5f);
    EXPECT_FLOAT_EQ(m.iridescence, 0.9f);
    EXPECT_FLOAT_EQ(m.iridescence_ior, 1.8f);
    EXPECT_FLOAT_EQ(m.iridescence_thickness_min, 50.0f);
    EXPECT_FLOAT_EQ(m.iridescence_thickness_max, 700.0f);
    for (TextureSlot slot :
         {kSlotSpecular, kSlotSpecularColor, kSlotClearcoat, kSlotClearcoatRoughness,
          kSlotClearcoatNormal, kSlotAnisotropy, kSlotIridescence, kSlotIridescenceThickness}) {
        ASSERT_GE(m.texture(slot), 0) << kSlots[slot].gltf;
        EXPECT_EQ(s.textures[m.texture(slot)].format,
                  kSlots[slot].usage == image::TextureUsage::Color ? image::TexelFormat::Rgba8Srgb
                                                                   : image::TexelFormat::Rgba8Unorm)
            << kSlots[slot].gltf;
    }
    EXPECT_EQ(m.texcoords[kSlotClearcoat].offset, glm::vec2(0.5f, 0.0f));
    EXPECT_FALSE(m.texcoords[kSlotClearcoatRoughness].has_transform());
    for (const MaterialModule& module : kMaterialModules) {
        EXPECT_TRUE(module.used(m)) << module.extension;
    }
    EXPECT_FALSE(s.meshes[0].tangents.empty()) << "the coat's normal map needs tangents";
    // The parameters the shaders read.
    ModuleParams p{};
    find_material_module("KHR_materials_clearcoat")->params(m, p);
    EXPECT_NEAR(p[0].w, materials::ior_f0(1.33f), 1e-7f) << "the coat's F0 from the IOR";
    EXPECT_NEAR(materials::ior_f0(1.5f), 0.04f, 1e-7f);
    EXPECT_EQ(materials::ior_f0(0.0f), 1.0f) << "0 is the extension's infinity";
}

// A default-valued extension is not a use: nothing of the module compiles.
TEST(GltfMaterials, DefaultValuesUseNoModule) {
    const Loaded l = load_material("defaults", R"({"extensions": {"KHR_materials_ior": {"ior": 1.5},
        "KHR_materials_specular": {}, "KHR_materials_clearcoat": {"clearcoatFactor": 0,
        "clearcoatTexture": {"index": TEX}}, "KHR_materials_anisotropy": {"anisotropyTexture": {"index": TEX}}}})");
    ASSERT_TRUE(l.scene.ok()) << l.scene.error().message;
    for (const MaterialModule& module : kMaterialModules) {
        EXPECT_FALSE(module.used(l.scene->materials[0])) << module.extension;
    }
}

TEST(GltfMaterials, BadValuesNameTheElement) {
    struct Bad {
        const char* name;
        const char* material;
        const char* message;
    };
    const Bad cases[] = {
        {"coat_factor", R"({"extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 2}}})",
         "materials[0].extensions.KHR_materials_clearcoat.clearcoatFactor: must be a finite "
         "number in [0, 1]"},
        {"coat_roughness",
         R"({"extensions": {"KHR_materials_clearcoat": {"clearcoatRoughnessFactor": "rough"}}})",
         "KHR_materials_clearcoat.clearcoatRoughnessFactor: must be a finite number in [0, 1]"},
        {"ior_below_1", R"({"extensions": {"KHR_materials_ior": {"ior": 0.5}}})",
         "materials[0].extensions.KHR_materials_ior.ior: must be 0 or a finite number >= 1"},
        {"ior_negative", R"({"extensions": {"KHR_materials_ior": {"ior": -1}}})",
         "KHR_materials_ior.ior: must be a finite number >= 0"},
        {"specular_colour",
         R"({"extensions": {"KHR_materials_specular": {"specularColorFactor": [1, 1]}}})",
         "KHR_materials_specular.specularColorFactor: must be an array of 3 numbers"},
        {"specular_colour_negative",
         R"({"extensions": {"KHR_materials_specular": {"specularColorFactor": [1, -1, 1]}}})",
         "KHR_materials_specular.specularColorFactor[1]: must be a finite number >= 0"},
        {"coat_texture",
         R"({"extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1, "clearcoatTexture": {"index": 7}}}})",
         "materials[0].extensions.KHR_materials_clearcoat.clearcoatTexture"},
        {"coat_texture_kind",
         R"({"extensions": {"KHR_materials_clearcoat": {"clearcoatNormalTexture": 3}}})",
         "KHR_materials_clearcoat.clearcoatNormalTexture"},
        {"anisotropy_strength",
         R"({"extensions": {"KHR_materials_anisotropy": {"anisotropyStrength": 1.5}}})",
         "materials[0].extensions.KHR_materials_anisotropy.anisotropyStrength: must be a finite "
         "number in [0, 1]"},
        {"film_ior", R"({"extensions": {"KHR_materials_iridescence": {"iridescenceIor": 0.5}}})",
         "KHR_materials_iridescence.iridescenceIor: must be a finite number >= 1"},
        {"film_thickness",
         R"({"extensions": {"KHR_materials_iridescence": {"iridescenceThicknessMaximum": -4}}})",
         "KHR_materials_iridescence.iridescenceThicknessMaximum: must be a finite number in [0, "
         "100000]"},
        {"not_object", R"({"extensions": {"KHR_materials_clearcoat": 5}})",
         "materials[0].extensions.KHR_materials_clearcoat: is a number, expected an object"},
        {"ior_not_object", R"({"extensions": {"KHR_materials_ior": [1.5]}})",
         "materials[0].extensions.KHR_materials_ior: is an array, expected an object"},
    };
    for (const Bad& b : cases) {
        const Loaded l = load_material(b.name, b.material);
        ASSERT_FALSE(l.scene.ok()) << b.name;
        EXPECT_NE(l.scene.error().message.find(b.message), std::string::npos)
            << b.name << ": " << l.scene.error().message;
        EXPECT_NE(l.scene.error().message.find(std::string(b.name) + ".gltf"), std::string::npos)
            << "names the file: " << l.scene.error().message;
    }
}

}  // namespace
}  // namespace texel::scene
