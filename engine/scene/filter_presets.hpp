#pragma once
// The texture-filtering settings texel compares: the sampler states of the lecture's
// minification methods, by name. Shared by the minification sample and the filtering
// report so both show the same settings.

#include <optional>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace texel::scene {

struct FilterPreset {
    std::string name;  // "point", "bilinear", "nearest-mipmap-nearest", ..., "aniso-16"
    Sampler sampler;
};

// point, bilinear (no mips), the four GL mipmap modes, trilinear + anisotropy 2/4/8/16,
// rip-maps (all levels, 2:1-limited, 4:1-limited).
std::vector<FilterPreset> minification_presets();

// nearest, bilinear, bicubic-bspline, bicubic-catmull-rom (level 0 only).
std::vector<FilterPreset> magnification_presets();

// What `texel render --filter` accepts (and the filtering report measures): the
// minification presets, then bicubic-bspline and catmull-rom (bicubic where magnified,
// trilinear where minified), then footprint-2, -4 and -8 (shader anisotropic filtering with
// at most that many trilinear taps per pixel).
std::vector<FilterPreset> render_filter_presets();

// The render_filter_presets() entry called `name`, or nothing.
std::optional<Sampler> find_render_filter(const std::string& name);

}  // namespace texel::scene
