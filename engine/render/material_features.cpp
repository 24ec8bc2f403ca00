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
};
}  // namespace

std::uint32_t material_features(const scene::Scene& scene, const scene::Material& material, DebugView view) {
    std::uint32_t f = 0;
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
