#include "render/material_features.hpp"

namespace texel::render {
namespace {
struct FeatureName {
    std::uint32_t bit;
    const char* name;
};
constexpr FeatureName kFeatures[] = {
    {kFeatureBaseColorTexture, "BASE_COLOR_TEXTURE"},
};
}  // namespace

std::uint32_t material_features(const scene::Material& material) {
    std::uint32_t f = 0;
    if (material.base_color_texture >= 0) {
        f |= kFeatureBaseColorTexture;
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
            s += (s.empty() ? "" : "|") + std::string(f.name);
        }
    }
    return s.empty() ? "none" : s;
}

}  // namespace texel::render
