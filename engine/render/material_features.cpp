#include "render/material_features.hpp"

namespace texel::render {
namespace {
struct FeatureName {
    std::uint32_t bit;
    const char* name;
};
constexpr FeatureName kFeatures[] = {
    {kFeatureBaseColorTexture, "BASE_COLOR_TEXTURE"},
    {kFeatureBicubicBSpline, "BICUBIC_BSPLINE"},
    {kFeatureBicubicCatmullRom, "BICUBIC_CATMULL_ROM"},
    {kFeatureMipLevelView, "MIP_LEVEL_VIEW"},
    {kFeatureRipmap, "RIPMAP"},
    {kFeaturePbr, "PBR"},
    {kFeatureMetallicRoughnessTexture, "METALLIC_ROUGHNESS_TEXTURE"},
    {kFeatureNormalMap, "NORMAL_MAP"},
    {kFeatureOcclusionTexture, "OCCLUSION_TEXTURE"},
    {kFeatureEmissive, "EMISSIVE"},
    {kFeatureEmissiveTexture, "EMISSIVE_TEXTURE"},
    {kFeatureVertexColor, "VERTEX_COLOR"},
    {kFeatureTextureTransform, "TEXTURE_TRANSFORM"},
    {kFeatureUv1, "UV1"},
    {kFeatureAlphaMask, "ALPHA_MASK"},
    {kFeatureAlphaBlend, "ALPHA_BLEND"},
    {kFeatureUnlit, "UNLIT"},
};
}  // namespace

std::uint32_t material_features(const scene::Scene& scene, const scene::Material& material, DebugView view) {
    std::uint32_t f = 0;
    switch (material.alpha_mode) {
        case scene::AlphaMode::Opaque: break;
        case scene::AlphaMode::Mask: f |= kFeatureAlphaMask; break;
        case scene::AlphaMode::Blend: f |= kFeatureAlphaBlend; break;
    }
    for (int slot = 0; slot < scene::kSlotCount; ++slot) {
        if (material.texture(static_cast<scene::TextureSlot>(slot)) >= 0) {
            const scene::TexCoordMap& map = material.texcoords[slot];
            if (map.has_transform()) {
                f |= kFeatureTextureTransform;
            }
            if (map.set == 1) {
                f |= kFeatureUv1;  // kept only when the mesh has the set (instance_features)
            }
        }
    }
    if (material.unlit) {
        // Unlit: base colour (texture, factor, vertex colour) and alpha only.
        f |= kFeatureUnlit;
        if (material.base_color_texture >= 0) {
            f |= kFeatureBaseColorTexture;
        }
        if (!(f & kFeatureBaseColorTexture) || material.texcoords[scene::kSlotBaseColor].set != 1) {
            f &= ~kFeatureUv1;
        }
        if (!(f & kFeatureBaseColorTexture) || !material.texcoords[scene::kSlotBaseColor].has_transform()) {
            f &= ~kFeatureTextureTransform;
        }
        return f;
    }
    if (material.occlusion_texture >= 0) {
        f |= kFeatureOcclusionTexture;
    }
    if (material.emissive != glm::vec3(0.0f)) {
        f |= kFeatureEmissive;
        if (material.emissive_texture >= 0) {
            f |= kFeatureEmissiveTexture;
        }
    }
    if (material.shading == scene::Shading::MetallicRoughness) {
        f |= kFeaturePbr;
        if (material.metallic_roughness_texture >= 0) {
            f |= kFeatureMetallicRoughnessTexture;
        }
    }
    if (material.normal_texture >= 0) {
        f |= kFeatureNormalMap;
    }
    if (material.base_color_texture >= 0) {
        f |= kFeatureBaseColorTexture;
        switch (scene.textures[material.base_color_texture].sampler.shader_filter) {
            case scene::ShaderFilter::None: break;
            case scene::ShaderFilter::BicubicBSpline: f |= kFeatureBicubicBSpline; break;
            case scene::ShaderFilter::BicubicCatmullRom: f |= kFeatureBicubicCatmullRom; break;
        }
        if (scene.textures[material.base_color_texture].sampler.ripmap != scene::RipMap::None) {
            f |= kFeatureRipmap;
        }
        if (view == DebugView::MipLevel) {
            f |= kFeatureMipLevelView;
        }
    }
    return f;
}

std::uint32_t instance_features(const scene::Scene& scene, const scene::Instance& instance, DebugView view) {
    std::uint32_t f = material_features(scene, scene.materials[instance.material], view);
    const scene::Mesh& mesh = scene.meshes[instance.mesh];
    if (!mesh.colors.empty()) {
        f |= kFeatureVertexColor;
    }
    if (mesh.uv1.size() != mesh.vertices.size()) {
        f &= ~kFeatureUv1;
    }
    return f;
}

shader::Defines feature_defines(std::uint32_t features) {
    shader::Defines d;
    for (const auto& f : kFeatures) {
        if (features & f.bit) {
            d.emplace_back(std::string("HAVE_") + f.name, "1");
        }
    }
    return d;
}

std::string feature_label(std::uint32_t features) {
    std::string s;
    for (const auto& f : kFeatures) {
        if (features & f.bit) {
            if (!s.empty()) {
                s += '|';
            }
            s += f.name;
        }
    }
    return s.empty() ? "none" : s;
}

}  // namespace texel::render
