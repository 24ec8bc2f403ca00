// The surface-detail cases of `texel report stability` (report_stability.hpp): every
// surface mode at an 89.9-degree view, with height scale 0 and a huge one, one parallax
// step, a 1x1 height map, and degenerate texture coordinates (no tangent frame).
#include <cmath>
#include <cstdio>

#include "common/render_session.hpp"
#include "render/renderer.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "texel/report_stability.hpp"

namespace texel::cli {
namespace {

using Measure = Result<StabilityMeasure>;

constexpr scene::Surface kModes[] = {
    scene::Surface::Bump,        scene::Surface::ParallaxOffset, scene::Surface::ParallaxLimited,
    scene::Surface::Steep,       scene::Surface::Occlusion,      scene::Surface::Relief,
    scene::Surface::Displacement};

// builtin:plane with every surface mode applied by `adjust`, rendered 48^2: the largest
// linear value over all modes (the HDR target holds at most 65504) and the NaN/Inf count.
Measure every_mode(StabilityEnv& env, const std::function<void(scene::Scene&)>& adjust) {
    auto session = env.session();
    TEXEL_TRY(session);
    StabilityMeasure m;
    double hi = 0.0;
    for (scene::Surface mode : kModes) {
        auto s = scene::make_builtin_scene("plane");
        TEXEL_TRY(s);
        for (scene::Material& mat : s->materials) {
            mat.surface = mode;
        }
        adjust(*s);
        render::RenderSettings settings;
        settings.width = settings.height = 48;
        auto r = (*session)->renderer->render(*s, settings);
        TEXEL_TRY(r);
        double v = 0.0;
        scan_image(r->hdr, m, &v);
        hi = std::max(hi, v);
    }
    m.value = hi;
    m.detail = "7 modes: bump, parallax-offset, -limited, steep, occlusion, relief, displacement";
    return m;
}

// The camera 0.05 above builtin:plane looking at it 89.9 degrees from its normal.
void grazing_camera(scene::Scene& s) {
    const float a = glm::radians(89.9f);
    s.camera.pose = {{0.0f, 0.05f, 0.0f}, {std::tan(a) * 0.05f, 0.0f, 0.0f}, {0, 1, 0}};
    s.camera.fov_y_deg = 10.0f;
}

}  // namespace

std::vector<StabilityCase> surface_stability_cases() {
    const char* unit = "linear value (HDR target)";
    const std::string why = "finite and within half range in every mode";
    return {
        {"surface/grazing-89.9", "every surface mode seen at 89.9 degrees from the normal", unit,
         65504.0, why, [](StabilityEnv& e) { return every_mode(e, grazing_camera); }},
        {"surface/parallax-depth-grazing-89.9",
         "per-pixel displacement (the hit's depth written, clamped field clipped) at 89.9 degrees",
         unit, 65504.0, why,
         [](StabilityEnv& e) {
             return every_mode(e, [](scene::Scene& s) {
                 grazing_camera(s);
                 for (scene::Material& m : s.materials) {
                     m.parallax_depth = true;
                 }
                 for (scene::Texture& t : s.textures) {
                     t.sampler.wrap_s = t.sampler.wrap_t = scene::Wrap::ClampToEdge;
                 }
             });
         }},
        {"surface/height-scale-0", "height scale 0 (the parallax offset's numerator vanishes)",
         unit, 65504.0, why,
         [](StabilityEnv& e) {
             return every_mode(e, [](scene::Scene& s) {
                 for (scene::Material& m : s.materials) {
                     m.height_scale = 0.0f;
                 }
             });
         }},
        {"surface/height-scale-1e4", "a height scale of 1e4 world units over a 40-unit plane", unit,
         65504.0, why,
         [](StabilityEnv& e) {
             return every_mode(e, [](scene::Scene& s) {
                 for (scene::Material& m : s.materials) {
                     m.height_scale = 1e4f;
                 }
             });
         }},
        {"surface/one-step", "one parallax step (and no relief refinement)", unit, 65504.0, why,
         [](StabilityEnv& e) {
             return every_mode(e, [](scene::Scene& s) {
                 for (scene::Material& m : s.materials) {
                     m.parallax_min_steps = m.parallax_max_steps = 1;
                     m.parallax_refine = 0;
                 }
             });
         }},
        {"surface/1x1-height", "a 1x1 height map (its gradient is zero)", unit, 65504.0, why,
         [](StabilityEnv& e) {
             return every_mode(e, [](scene::Scene& s) {
                 image::Image one(1, 1, 4, image::PixelType::U8);
                 for (std::uint32_t c = 0; c < 4; ++c) {
                     one.set(0, 0, c, 0.5f);
                 }
                 s.textures[s.materials[0].height_texture].pixels = one;
             });
         }},
        {"surface/tess-level-64",
         "displacement at tessellation level 64 (the device limit) everywhere", unit, 65504.0, why,
         [](StabilityEnv& e) -> Measure {
             auto session = e.session();
             TEXEL_TRY(session);
             if (!(*session)->context->features().tessellation_shader) {
                 return make_error(ErrorCode::Unsupported, "no tessellation shaders");
             }
             auto s = scene::make_builtin_scene("cube");
             TEXEL_TRY(s);
             scene::Material& m = s->materials[0];
             m.surface = scene::Surface::Displacement;
             m.tess_pixels = 0.25f;
             m.tess_max_level = 64;
             render::RenderSettings settings;
             settings.width = settings.height = 48;
             auto r = (*session)->renderer->render(*s, settings);
             TEXEL_TRY(r);
             StabilityMeasure out;
             scan_image(r->hdr, out, &out.value);
             out.detail = "12 triangles, each tessellated at level 64";
             return out;
         }},
        {"surface/degenerate-uv", "every vertex at the same texture coordinate (no frame)", unit,
         65504.0, why,
         [](StabilityEnv& e) {
             return every_mode(e, [](scene::Scene& s) {
                 for (scene::Vertex& v : s.meshes[0].vertices) {
                     v.uv = glm::vec2(0.3f, 0.6f);
                 }
             });
         }},
    };
}

}  // namespace texel::cli
