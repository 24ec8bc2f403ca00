#include "texel/surface_options.hpp"

#include <algorithm>

#include <sstream>

#include "image/texture_load.hpp"

namespace texel::cli {

Result<scene::Surface> parse_surface(const std::string& name) {
    if (auto s = from_name(scene::kSurfaceNames, name)) {
        return *s;
    }
    return make_error(ErrorCode::InvalidArgument,
                      "--surface " + name + ": " + names_list(scene::kSurfaceNames));
}

Result<SurfacePlan> plan_surface(const RenderOptions& o) {
    SurfacePlan plan;
    if (!o.surface.empty()) {
        auto s = parse_surface(o.surface);
        TEXEL_TRY(s);
        plan.surface = *s;
    }
    plan.height = o.height;
    plan.height_scale = o.height_scale;
    plan.steps = o.parallax_steps;
    plan.refine = o.parallax_refine;
    plan.toksvig = o.normal_filter == "toksvig";
    plan.tess_pixels = o.tess_pixels;
    plan.tess_max_level = o.tess_max_level;
    plan.fractional = o.tess_spacing == "fractional";
    if (!o.tess_surface.empty()) {
        plan.tess_surface = from_name(scene::kTessSurfaceNames, o.tess_surface);
    }
    plan.shadows = o.parallax_shadows;
    plan.depth = o.parallax_depth;
    const bool parallax = plan.surface && *plan.surface >= scene::Surface::ParallaxOffset &&
                          *plan.surface <= scene::Surface::Relief;
    if ((plan.shadows || plan.depth) && !parallax) {
        return make_error(ErrorCode::InvalidArgument,
                          std::string(plan.shadows ? "--parallax-shadows" : "--parallax-depth") +
                              " needs --surface parallax-offset, parallax-limited, steep, "
                              "occlusion or relief");
    }
    if ((o.tess_pixels || o.tess_max_level || !o.tess_spacing.empty() || !o.tess_surface.empty()) &&
        (!plan.surface || *plan.surface != scene::Surface::Displacement)) {
        return make_error(ErrorCode::InvalidArgument,
                          "--tess-pixels, --tess-max-level, --tess-spacing and --tess-surface "
                          "need --surface displacement");
    }
    if ((o.height_scale || o.parallax_steps || o.parallax_refine || !o.height.empty()) &&
        (!plan.surface || *plan.surface == scene::Surface::Flat)) {
        return make_error(ErrorCode::InvalidArgument,
                          "--height, --height-scale, --parallax-steps and --parallax-refine "
                          "need --surface bump, parallax-offset, parallax-limited, steep, "
                          "occlusion or relief");
    }
    if (o.height_scale && !(*o.height_scale >= 0.0f && *o.height_scale < 1e6f)) {
        return make_error(ErrorCode::InvalidArgument, "--height-scale must be finite and >= 0");
    }
    return plan;
}

std::string surface_scene_key(const RenderOptions& o) {
    std::ostringstream key;
    key << o.surface << '\n'
        << o.height << '\n'
        << o.height_scale.value_or(-1.0f) << '\n'
        << o.parallax_steps.value_or(0) << '\n'
        << o.parallax_refine.value_or(99) << '\n'
        << o.normal_filter << '\n'
        << o.tess_pixels.value_or(0.0f) << '\n'
        << o.tess_max_level.value_or(0) << '\n'
        << o.tess_spacing << '\n'
        << o.tess_surface << '\n'
        << o.parallax_shadows << '\n'
        << o.parallax_depth;
    return key.str();
}

Status apply_surface(const SurfacePlan& plan, scene::Scene& scene) {
    if (plan.toksvig) {
        for (scene::Material& m : scene.materials) {
            m.normal_toksvig = true;
        }
    }
    if (!plan.surface) {
        return ok_status();
    }
    int height = -1;
    if (!plan.height.empty()) {
        auto tex = image::load_texture(plan.height, image::TextureUsage::Data, 16384);
        if (!tex.ok()) {
            return make_error(tex.error().code, "--height " + tex.error().message);
        }
        scene::Texture t;
        t.name = plan.height;
        t.pixels = std::move(tex->pixels);
        t.format = tex->format;
        scene.textures.push_back(std::move(t));
        height = static_cast<int>(scene.textures.size()) - 1;
    }
    bool any = false;
    for (scene::Material& m : scene.materials) {
        if (m.unlit) {
            continue;
        }
        if (height >= 0) {
            m.height_texture = height;
        }
        m.surface = *plan.surface;
        if (plan.height_scale) {
            m.height_scale = *plan.height_scale;
        }
        if (plan.steps) {
            m.parallax_max_steps = *plan.steps;
            m.parallax_min_steps = std::max(1u, *plan.steps / 4);
        }
        if (plan.refine) {
            m.parallax_refine = *plan.refine;
        }
        if (plan.tess_pixels) {
            m.tess_pixels = *plan.tess_pixels;
        }
        if (plan.tess_max_level) {
            m.tess_max_level = *plan.tess_max_level;
        }
        m.tess_fractional = plan.fractional;
        if (plan.tess_surface) {
            m.tess_surface = *plan.tess_surface;
        }
        m.parallax_shadows = plan.shadows;
        m.parallax_depth = plan.depth;
        any = any || m.height_texture >= 0;
    }
    const bool lit = std::any_of(scene.materials.begin(), scene.materials.end(),
                                 [](const scene::Material& m) { return !m.unlit; });
    if (*plan.surface != scene::Surface::Flat && !lit) {
        return make_error(ErrorCode::InvalidArgument,
                          "--surface " + std::string(scene::surface_name(*plan.surface)) + ": " +
                              scene.name +
                              " has only unlit materials, which have no surface detail");
    }
    if (*plan.surface != scene::Surface::Flat && !any) {
        return make_error(ErrorCode::InvalidArgument,
                          "--surface " + std::string(scene::surface_name(*plan.surface)) + ": " +
                              scene.name + " has no height map; give one with --height FILE");
    }
    return ok_status();
}

}  // namespace texel::cli
