#pragma once
// A material's shader features as a bitmask. Each bit becomes a HAVE_* define, so a
// scene compiles exactly the fragment-shader variants its materials use.

#include <cstdint>
#include <string>

#include "scene/scene.hpp"
#include "shader/shader_compiler.hpp"

namespace texel::render {

enum MaterialFeature : std::uint32_t {
    kFeatureBaseColorTexture = 1u << 0,
};

std::uint32_t material_features(const scene::Material& material);
shader::Defines feature_defines(std::uint32_t features);
// "BASE_COLOR_TEXTURE|..." or "none".
std::string feature_label(std::uint32_t features);

}  // namespace texel::render
