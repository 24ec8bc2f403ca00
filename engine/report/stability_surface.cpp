// The surface-detail cases of `texel report stability` (report_stability.hpp): every
// surface mode at an 89.9-degree view, with height scale 0 and a huge one, one parallax
// step, a 1x1 height map, and degenerate texture coordinates (no tangent frame); each
// against the flat surface's picture or mean, or the shading model's limit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "image/image_diff.hpp"
#include "image/pyramid.hpp"
#include "render/renderer.hpp"
#include "report/stability.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

using Measure = Result<StabilityMeasure>;

constexpr scene::Surface kModes[] = {
    scene::Surface::Bump,        scene::Surface::ParallaxOffset, scene::Surface::ParallaxLimited,
    scene::Surface::Steep,       scene::Surface::Occlusion,      scene::Surface::Relief,
    scene::Surface::Displacement};

// The brightest any Blinn-Phong point of `s` can be, whatever its normal: the ambient term
// plus, per light, Lambert at N.L = 1 and the normalised specular peak, for the brightest
// base colour texel (linear) the material can show: a limit the shading model gives.
double blinn_phong_limit(const scene::Scene& s) {
    const scene::Material& m = s.materials[0];
    double base = std::max({m.base_color.r, m.base_color.g, m.base_color.b});
    if (m.base_color_texture >= 0) {
        const image::Image& t = s.textures[m.base_color_texture].pixels;
        double hi = 0.0;
        for (std::uint32_t y = 0; y < t.height(); ++y) {
            for (std::uint32_t x = 0; x < t.width(); ++x) {
                for (std::uint32_t c = 0; c < 3; ++c) {
                    hi = std::max(hi, static_cast<double>(image::srgb_to_linear(t.get(x, y, c))));
                }
            }
        }
        base *= hi;
    }
    double limit = base * std::max({s.ambient.r, s.ambient.g, s.ambient.b});
    for (const scene::Light& l : s.lights) {
        const double i = l.intensity * std::max({l.color.r, l.color.g, l.color.b});
        limit += i * (base + m.specular * (m.shininess + 8.0) / 8.0);
    }
    return limit;
}

struct ModeImage {
    scene::Surface mode;
    double mean = 0.0, max = 0.0;
    image::Image hdr;
};

// builtin:plane with `adjust` applied, rendered 48^2 flat (the reference) and in every
// surface mode: each image's mean and largest linear value (NaN/Inf counted into m).
Result<std::vector<ModeImage>> every_mode(StabilityEnv& env, StabilityMeasure& m,
                                          const std::function<void(scene::Scene&)>& adjust,
                                          double* limit = nullptr) {
    auto session = env.session();
    TEXEL_TRY(session);
    std::vector<ModeImage> out;
    std::vector<scene::Surface> modes = {scene::Surface::Flat};
    modes.insert(modes.end(), std::begin(kModes), std::end(kModes));
    for (scene::Surface mode : modes) {
        auto s = scene::make_builtin_scene("plane");
        TEXEL_TRY(s);
        for (scene::Material& mat : s->materials) {
            mat.surface = mode;
        }
        adjust(*s);
        if (limit) {
            *limit = blinn_phong_limit(*s);
        }
        render::RenderSettings settings;
        settings.width = settings.height = 48;
        settings.tonemap = render::Tonemap::None;
        auto r = (*session)->renderer->render(*s, settings);
        TEXEL_TRY(r);
        ModeImage mi{mode};
        scan_image(r->hdr, m, &mi.max);
        double sum = 0.0;
        for (std::uint32_t y = 0; y < r->hdr.height(); ++y) {
            for (std::uint32_t x = 0; x < r->hdr.width(); ++x) {
                for (std::uint32_t c = 0; c < 3; ++c) {
                    sum += r->hdr.get(x, y, c);
                }
            }
        }
        mi.mean = sum / (3.0 * r->hdr.width() * r->hdr.height());
        mi.hdr = std::move(r->hdr);
        out.push_back(std::move(mi));
    }
    return out;
}

// Expected: no value above the shading model's limit in any mode, and (with `hold_means`)
// every mode's mean within the case's bound (relative) of the flat surface's. Value: the
// worst relative mean difference (0 without hold_means), or where a value passes the limit
// 1 + its excess (the largest value over the limit without hold_means).
Measure against_flat_and_limit(StabilityEnv& env, const std::function<void(scene::Scene&)>& adjust,
                               bool hold_means) {
    StabilityMeasure m;
    double limit = 0.0;
    auto modes = every_mode(env, m, adjust, &limit);
    TEXEL_TRY(modes);
    const double flat = (*modes)[0].mean;
    double worst = 0.0, hi = (*modes)[0].max;
    std::string worst_mode = "-";
    for (std::size_t i = 1; i < modes->size(); ++i) {
        const double rel = std::fabs((*modes)[i].mean - flat) / std::max(flat, 1e-6);
        if (rel > worst) {
            worst = rel;
            worst_mode = scene::surface_name((*modes)[i].mode);
        }
        hi = std::max(hi, (*modes)[i].max);
    }
    char d[200];
    if (hold_means) {
        m.value = hi > limit ? 1.0 + (hi - limit) / limit : worst;
        std::snprintf(d, sizeof d,
                      "flat's mean %.4g; worst mode %s (%.1f %%); largest value %.4g against "
                      "the limit %.4g",
                      flat, worst_mode.c_str(), 100.0 * worst, hi, limit);
    } else {
        m.value = hi / limit;
        std::snprintf(d, sizeof d, "largest value %.4g, the limit %.4g", hi, limit);
    }
    m.detail = d;
    return m;
}

Measure within_limit(StabilityEnv& env, const std::function<void(scene::Scene&)>& adjust) {
    return against_flat_and_limit(env, adjust, false);
}

Measure means_like_flat(StabilityEnv& env, const std::function<void(scene::Scene&)>& adjust) {
    return against_flat_and_limit(env, adjust, true);
}

// Expected: every mode's picture equals the flat surface's (the height has no effect).
// Value: the largest |mode - flat| over every pixel and mode, relative to flat's largest.
Measure same_as_flat(StabilityEnv& env, const std::function<void(scene::Scene&)>& adjust,
                     bool bump_only = false) {
    StabilityMeasure m;
    auto modes = every_mode(env, m, adjust);
    TEXEL_TRY(modes);
    const ModeImage& flat = (*modes)[0];
    double worst = 0.0;
    std::string worst_mode = "-";
    for (std::size_t i = 1; i < modes->size(); ++i) {
        if (bump_only && (*modes)[i].mode != scene::Surface::Bump) {
            continue;
        }
        auto d = image::compare_images((*modes)[i].hdr, flat.hdr, {});
        TEXEL_TRY(d);
        if (d->max_abs > worst) {
            worst = d->max_abs;
            worst_mode = scene::surface_name((*modes)[i].mode);
        }
    }
    m.value = worst / std::max(flat.max, 1e-6);
    m.detail = "worst mode " + worst_mode;
    return m;
}

// The camera 0.05 above builtin:plane looking at it 89.9 degrees from its normal.
void grazing_camera(scene::Scene& s) {
    const float a = glm::radians(89.9f);
    s.camera.pose = {{0.0f, 0.05f, 0.0f}, {std::tan(a) * 0.05f, 0.0f, 0.0f}, {0, 1, 0}};
    s.camera.fov_y_deg = 10.0f;
}

constexpr double kGrazingBound = 0.25;
const char* const kGrazingWhy =
    "expected: the flat surface's mean within 25 %: the modes move where the texture is read "
    "and tilt the normals, but the field's mean albedo and mean normal are the same wherever "
    "it is read; and nothing past the shading model's limit";

constexpr const char* kMean = "worst |mode mean / flat mean - 1| (above 1: past the shading limit)";
constexpr const char* kSame = "largest |mode - flat|, relative to flat's largest value";
constexpr const char* kLimit = "largest value / the shading model's limit";
const std::string kLimitWhy =
    "expected: no value past the limit Blinn-Phong gives for any normal (ambient, plus "
    "Lambert at N.L = 1 and the normalised specular peak per light, for the brightest "
    "texel); where the search clips, clamps or lifts the surface out of view the picture "
    "may differ wholly from flat's, so its mean is not held";

std::vector<StabilityCase> surface_stability_cases_1() {
    return {
        {"surface/grazing-89.9", "every surface mode seen at 89.9 degrees from the normal", kMean,
         kGrazingBound, kGrazingWhy,
         [](StabilityEnv& e) { return means_like_flat(e, grazing_camera); }},
        {"surface/parallax-depth-grazing-89.9",
         "per-pixel displacement (the hit's depth written, clamped field clipped) at 89.9 degrees",
         kLimit, 1.0, kLimitWhy,
         [](StabilityEnv& e) {
             return within_limit(e, [](scene::Scene& s) {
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
         kSame, 2e-3,
         "expected: the flat picture (no offset, no tilt, no displacement); fp16's 2^-11 and "
         "the tessellated mesh's interpolation",
         [](StabilityEnv& e) {
             return same_as_flat(e, [](scene::Scene& s) {
                 for (scene::Material& m : s.materials) {
                     m.height_scale = 0.0f;
                 }
             });
         }},
        {"surface/height-scale-1e4", "a height scale of 1e4 world units over a 40-unit plane",
         kLimit, 1.0, kLimitWhy,
         [](StabilityEnv& e) {
             return within_limit(e, [](scene::Scene& s) {
                 for (scene::Material& m : s.materials) {
                     m.height_scale = 1e4f;
                 }
             });
         }},
        {"surface/one-step", "one parallax step (and no relief refinement)", kMean, 0.1,
         "expected: the flat surface's mean within 10 %: one step offsets the texture by at "
         "most the height scale's parallax and tilts nothing more than the field does "
         "(measured in the CSV's detail)",
         [](StabilityEnv& e) {
             return means_like_flat(e, [](scene::Scene& s) {
                 for (scene::Material& m : s.materials) {
                     m.parallax_min_steps = m.parallax_max_steps = 1;
                     m.parallax_refine = 0;
                 }
             });
         }},
        {"surface/1x1-height", "a 1x1 height map (its gradient is zero)", kSame, 2e-3,
         "expected: bump mapping gives the flat picture (a constant field tilts no normal); "
         "fp16's rounding",
         [](StabilityEnv& e) {
             return same_as_flat(
                 e,
                 [](scene::Scene& s) {
                     image::Image one(1, 1, 4, image::PixelType::U8);
                     for (std::uint32_t c = 0; c < 4; ++c) {
                         one.set(0, 0, c, 0.5f);
                     }
                     s.textures[s.materials[0].height_texture].pixels = one;
                 },
                 true);
         }},
    };
}

std::vector<StabilityCase> surface_stability_cases_2() {
    return {
        {"surface/tess-level-64",
         "displacement at tessellation level 64 (the device limit) everywhere",
         "|mean / level-16 mean - 1|", 0.02,
         "expected: the same displaced cube as at level 16 (both resolve the 256^2 field's "
         "tiles), so the means agree within 2 %",
         [](StabilityEnv& e) -> Measure {
             auto session = e.session();
             TEXEL_TRY(session);
             if (!(*session)->tessellation()) {
                 return make_error(ErrorCode::Unsupported, "no tessellation shaders");
             }
             auto mean_at = [&](float pixels, std::uint32_t level,
                                StabilityMeasure& out) -> Result<double> {
                 auto s = scene::make_builtin_scene("cube");
                 TEXEL_TRY(s);
                 scene::Material& m = s->materials[0];
                 m.surface = scene::Surface::Displacement;
                 m.tess_pixels = pixels;
                 m.tess_max_level = level;
                 render::RenderSettings settings;
                 settings.width = settings.height = 48;
                 settings.tonemap = render::Tonemap::None;
                 auto r = (*session)->renderer->render(*s, settings);
                 TEXEL_TRY(r);
                 scan_image(r->hdr, out);
                 double sum = 0.0;
                 for (std::uint32_t y = 0; y < 48; ++y) {
                     for (std::uint32_t x = 0; x < 48; ++x) {
                         sum += r->hdr.get(x, y, 1);
                     }
                 }
                 return sum / (48.0 * 48.0);
             };
             StabilityMeasure out;
             auto at64 = mean_at(0.25f, 64, out);
             TEXEL_TRY(at64);
             auto at16 = mean_at(0.25f, 16, out);
             TEXEL_TRY(at16);
             out.value = std::fabs(*at64 / *at16 - 1.0);
             char d[96];
             std::snprintf(d, sizeof d, "mean green %.5g at level 64, %.5g at 16", *at64, *at16);
             out.detail = d;
             return out;
         }},
        {"surface/degenerate-uv", "every vertex at the same texture coordinate (no frame)", kSame,
         2e-3,
         "expected: the flat picture: one texel everywhere, and no tangent frame to tilt or "
         "offset along (the modes fall back to the flat normal)",
         [](StabilityEnv& e) {
             return same_as_flat(e, [](scene::Scene& s) {
                 for (scene::Vertex& v : s.meshes[0].vertices) {
                     v.uv = glm::vec2(0.3f, 0.6f);
                 }
             });
         }},
    };
}

}  // namespace

std::vector<StabilityCase> surface_stability_cases() {
    return joined_cases({surface_stability_cases_1, surface_stability_cases_2});
}

}  // namespace texel::report
