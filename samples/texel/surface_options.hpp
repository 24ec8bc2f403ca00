#pragma once
// The surface-detail options of `texel render` (--surface, --height, --height-scale,
// --parallax-steps, --parallax-refine): checked without a file or device, then applied to
// a loaded scene.

#include <optional>
#include <string>

#include "core/result.hpp"
#include "scene/scene.hpp"
#include "texel/cli_options.hpp"

namespace texel::cli {

struct SurfacePlan {
    std::optional<scene::Surface> surface;
    std::string height;  // "" keeps the scene's height maps
    std::optional<float> height_scale;
    std::optional<std::uint32_t> steps;
    std::optional<std::uint32_t> refine;
    bool toksvig = false;  // --normal-filter toksvig
    std::optional<float> tess_pixels;
    std::optional<std::uint32_t> tess_max_level;
    std::optional<scene::TessSurface> tess_surface;
    bool fractional = false;
    bool shadows = false;  // --parallax-shadows
    bool depth = false;    // --parallax-depth
};

Result<scene::Surface> parse_surface(const std::string& name);
Result<SurfacePlan> plan_surface(const RenderOptions& o);
std::string surface_scene_key(const RenderOptions& o);
// Every lit material gets the surface mode and knobs; --height replaces (or gives) every
// lit material's height map. A surface mode on a scene whose materials have no height
// map is an error naming the scene.
Status apply_surface(const SurfacePlan& plan, scene::Scene& scene);

}  // namespace texel::cli
