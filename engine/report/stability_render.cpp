// The shading, tonemap, texture, grazing-angle and scale cases of `texel report
// stability` (report_stability.hpp), each rendered on the device.
#include "report/stability.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/image_io.hpp"
#include "image/mip.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "math/quadratic.hpp"
#include "math/two_part_mapping.hpp"
#include "render/gpu_lab.hpp"
#include "render/renderer.hpp"
#include "report/output.hpp"
#include "report/stability_shading.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "session/device.hpp"
namespace texel::report {
namespace {
namespace fs = std::filesystem;

using Measure = Result<StabilityMeasure>;

scene::Scene sphere_scene(const scene::Material& material, const scene::Light& light) {
    scene::Scene s;
    s.name = "stability sphere";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 48, 24));
    s.materials.push_back(material);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.lights = {light};
    s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, 3.0f);
    return s;
}

render::RenderSettings small_settings(std::uint32_t size = 48) {
    render::RenderSettings r;
    r.width = r.height = size;
    return r;
}

// A unlit quad filling the view: its one colour after each tonemap, against `expected`
// (display value 0..1), in 1/255 steps.
Measure tonemap_case(StabilityEnv& env, float linear, float expected) {
    scene::Scene s;
    s.name = "stability tonemap";
    s.meshes.push_back(scene::make_quad(4.0f, {0, 0}, {1, 1}));
    scene::Material m;
    m.unlit = true;
    m.base_color = glm::vec4(linear, linear, linear, 1.0f);
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 3.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    StabilityMeasure out;
    for (render::Tonemap t :
         {render::Tonemap::None, render::Tonemap::Aces, render::Tonemap::PbrNeutral}) {
        render::RenderSettings settings = small_settings(16);
        settings.tonemap = t;
        auto session = env.session();
        TEXEL_TRY(session);
        auto r = (*session)->renderer->render(s, settings);
        TEXEL_TRY(r);
        scan_image(r->hdr, out);
        const double shown = r->ldr.get(8, 8, 0);
        // ACES's fit saturates at 2.51 / 2.43 before the clamp: 1.0 either way.
        out.value = std::max(out.value, std::fabs(shown - expected) * 255.0);
        out.detail += std::string(out.detail.empty() ? "" : ", ") + render::tonemap_name(t) + " " +
                      std::to_string(static_cast<int>(std::lround(shown * 255.0)));
    }
    return out;
}

// A texture of w x h through upload and the mip chain: |levels - expected| (0 when every
// level is there), NaN/Inf in the last level counted.
Measure texture_case(StabilityEnv& env, std::uint32_t w, std::uint32_t h, float value,
                     image::TexelFormat format) {
    auto session = env.session();
    TEXEL_TRY(session);
    render::GpuLab& lab = (*session)->lab();
    image::Image pixels(w, h, 4, image::texel_pixel_type(format));
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                pixels.set(x, y, c, c == 3 ? 1.0f : value * static_cast<float>((x + y) % 2));
            }
        }
    }
    auto tex = lab.upload_texture(pixels, format, true, "stability texture");
    TEXEL_TRY(tex);
    const std::uint32_t levels = tex->image.levels();
    auto last = lab.download_level(tex->image, format, levels - 1);
    TEXEL_TRY(last);
    StabilityMeasure m;
    double hi = 0.0;
    scan_image(*last, m, &hi);
    m.value =
        std::fabs(static_cast<double>(levels) - static_cast<double>(image::mip_level_count(w, h)));
    char d[160];
    std::snprintf(d, sizeof d, "%u levels, %s mips, last level max %.6g", levels,
                  tex->mip_path.c_str(), hi);
    m.detail = d;
    return m;
}

// An EXR of 1e6 / 0 texels through load_texture (its format choice) and the mip chain.
Measure above_fp16_case(StabilityEnv& env) {
    image::Image img(64, 64, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                img.set(x, y, c, c == 3 ? 1.0f : ((x + y) % 2 ? 1e6f : 0.0f));
            }
        }
    }
    std::error_code ec;
    fs::create_directories(env.scratch(), ec);
    const fs::path file = env.scratch() / "above_fp16.exr";
    TEXEL_TRY(image::save_image(file, img));
    auto loaded = image::load_texture(file, image::TextureUsage::Hdr, 16384);
    TEXEL_TRY(loaded);
    auto session = env.session();
    TEXEL_TRY(session);
    render::GpuLab& lab = (*session)->lab();
    auto tex = lab.upload_texture(loaded->pixels, loaded->format, true, "above fp16");
    TEXEL_TRY(tex);
    auto last = lab.download_level(tex->image, loaded->format, tex->image.levels() - 1);
    TEXEL_TRY(last);
    StabilityMeasure m;
    double hi = 0.0;
    scan_image(*last, m, &hi);
    m.value = std::fabs(hi - 5e5) / 5e5;
    m.detail = std::string("stored as ") + image::texel_format_name(loaded->format) + ", " +
               tex->mip_path + " mips";
    return m;
}

// An EXR with one bad texel: value 0 when load_texture refuses it naming the pixel.
Measure bad_texel_case(StabilityEnv& env, float bad) {
    image::Image img(4, 4, 4, image::PixelType::F32);
    for (std::uint32_t i = 0; i < 16; ++i) {
        for (std::uint32_t c = 0; c < 4; ++c) {
            img.set(i % 4, i / 4, c, 0.5f);
        }
    }
    img.set(2, 1, 0, bad);
    std::error_code ec;
    fs::create_directories(env.scratch(), ec);
    const fs::path file = env.scratch() / (std::isnan(bad) ? "nan_texel.exr" : "inf_texel.exr");
    TEXEL_TRY(image::save_image(file, img));
    auto loaded = image::load_texture(file, image::TextureUsage::Hdr, 16384);
    StabilityMeasure m;
    if (loaded) {
        m.value = 1.0;
        m.detail = "accepted";
        return m;
    }
    const bool named = loaded.error().message.find("pixel (2, 1)") != std::string::npos;
    m.value = named ? 0.0 : 1.0;
    m.detail = "refused: " + loaded.error().message.substr(loaded.error().message.rfind(':') + 1);
    return m;
}

// An unlit plane with a 0/1 checker (8-texel squares) seen from 1 above, 89.9 degrees
// from its normal. Expected: every value within [0, 1] (filtering is a convex
// combination), and in the upper half of the plane's rows, where a pixel's footprint
// spans dozens of squares along the view, the texture's mean 0.5. Value: the larger of
// the mean |v - 0.5| there and the largest step outside [0, 1].
Measure grazing_case(StabilityEnv& env, const char* filter) {
    scene::Scene s;
    s.name = "stability grazing";
    s.meshes.push_back(scene::make_plane(100.0f, 200.0f));
    scene::Texture t{"checker", image::Image(64, 64, 4, image::PixelType::U8),
                     image::TexelFormat::Rgba8Srgb};
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const float v = ((x / 8 + y / 8) % 2) ? 1.0f : 0.0f;
            for (std::uint32_t c = 0; c < 3; ++c) {
                t.pixels.set(x, y, c, v);
            }
            t.pixels.set(x, y, 3, 1.0f);
        }
    }
    t.sampler = *scene::find_render_filter(filter);
    s.textures.push_back(t);
    scene::Material m;
    m.unlit = true;
    m.base_color_texture = 0;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.background = glm::vec4(0.25f, 0.25f, 0.25f, 0.0f);  // alpha 0 tells the sky apart
    const float angle = glm::radians(89.9f);
    s.camera.pose.eye = {0.0f, 1.0f, 0.0f};
    s.camera.pose.target = s.camera.pose.eye + glm::vec3(0.0f, -std::cos(angle), -std::sin(angle));
    auto session = env.session();
    TEXEL_TRY(session);
    render::RenderSettings settings = small_settings(64);
    settings.tonemap = render::Tonemap::None;
    auto r = (*session)->renderer->render(s, settings);
    TEXEL_TRY(r);
    StabilityMeasure out;
    scan_image(r->hdr, out);
    const image::Image& img = r->hdr;
    // The plane's rows: from the first covered one (just below the horizon) down.
    std::uint32_t first = img.height();
    for (std::uint32_t y = 0; y < img.height() && first == img.height(); ++y) {
        if (img.get(img.width() / 2, y, 3) > 0.5f) {
            first = y;
        }
    }
    const std::uint32_t far_end = first + (img.height() - first) / 2;
    double far_sum = 0.0, far_n = 0.0, outside = 0.0;
    for (std::uint32_t y = first; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double v = img.get(x, y, c);
                outside = std::max({outside, -v, v - 1.0});
                if (y < far_end) {
                    far_sum += std::fabs(v - 0.5);
                    far_n += 1.0;
                }
            }
        }
    }
    const double far_dev = far_n > 0.0 ? far_sum / far_n : 1.0;
    out.value = std::max(far_dev, outside);
    char d[160];
    std::snprintf(d, sizeof d, "rows %u-%u: mean |v - 0.5| %.4f; largest step outside [0, 1] %.3g",
                  first, far_end, far_dev, outside);
    out.detail = d;
    return out;
}

// A sphere of radius `scale` framed by the automatic camera against the unit sphere:
// mean absolute difference in 1/255 steps (depth and coordinate precision at that scale).
Measure scale_case(StabilityEnv& env, float scale) {
    auto session = env.session();
    TEXEL_TRY(session);
    auto picture = [&](float k) -> Result<image::Image> {
        scene::Material m;
        scene::Light light;
        scene::Scene s = sphere_scene(m, light);
        s.instances[0].transform = glm::scale(glm::mat4(1.0f), glm::vec3(k));
        s.camera = scene::frame_scene(s, scene::AutoCamera{}, 1.0f);
        auto r = (*session)->renderer->render(s, small_settings(64));
        TEXEL_TRY(r);
        return r->ldr;
    };
    auto unit = picture(1.0f);
    TEXEL_TRY(unit);
    auto scaled = picture(scale);
    TEXEL_TRY(scaled);
    StabilityMeasure m;
    scan_image(*scaled, m);
    double sum = 0.0, worst = 0.0;
    for (std::uint32_t y = 0; y < unit->height(); ++y) {
        for (std::uint32_t x = 0; x < unit->width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = std::fabs(unit->get(x, y, c) - scaled->get(x, y, c)) * 255.0;
                sum += d;
                worst = std::max(worst, d);
            }
        }
    }
    m.value = sum / (3.0 * unit->width() * unit->height());
    m.detail = "largest difference " + std::to_string(static_cast<int>(worst)) + "/255";
    return m;
}

constexpr const char* kRel = "largest relative error against the expected value";
constexpr const char* kGrazing = "far rows' mean |v - 0.5|, or a step outside [0, 1]";
const std::string kGrazingWhy =
    "expected 0.5 (the checker's mean) where footprints span many squares, and no value "
    "outside the texels' [0, 1]; a box average of k squares is within 1 / (2k) of the "
    "mean, and k > 10 in those rows";

std::vector<StabilityCase> render_stability_cases_1() {
    return {
        {"ggx/roughness-0",
         "GGX at roughness 0 (clamped to 0.045, alpha 0.002), light along the normal: the "
         "highlight at N = H is D = 1 / (pi alpha^2) ~ 78000 times the rest",
         kRel, 0.02,
         "expected: the shader's BRDF in double at each pixel; fp16 rounds to 2^-11, and float "
         "cancels in (N.H)^2 (alpha^2 - 1) + 1 with N.H within 4e-5 of 1 (up to about 1 % of D "
         "there; measured 0.4 %)",
         [](StabilityEnv& e) {
             QuadShading q;
             q.roughness = 0.0f;
             q.metallic = 1.0f;
             q.light = directional({0, 1, 0}, 1.0f);
             return shaded_quad_case(e, q);
         }},
        {"ggx/roughness-1", "GGX at roughness 1, light 89.4 degrees from the normal (N.L = 0.01)",
         kRel, 0.002,
         "expected: the BRDF in double; a smooth lobe, so only fp16's 2^-11 rounding and float "
         "arithmetic remain",
         [](StabilityEnv& e) {
             QuadShading q;
             q.roughness = 1.0f;
             q.light = directional({1, 0.01f, 0}, 3.0f);
             return shaded_quad_case(e, q);
         }},
        {"light/on-surface",
         "a point light lying in the lit plane (N.L = 0 at every other point, distance 0 at "
         "its own)",
         kRel, 0.002,
         "expected: the ambient term alone (the light is edge-on to every point; its own "
         "point sits between pixel centres, and 1 / d^2 is kept finite)",
         [](StabilityEnv& e) {
             QuadShading q;
             q.light.type = scene::LightType::Point;
             q.light.position = {0.0f, 0.0f, 0.0f};
             q.light.intensity = 10.0f;
             return shaded_quad_case(e, q);
         }},
        {"light/1e30-intensity", "a directional light of intensity 1e30, along the normal", kRel,
         0.002,
         "expected: the light's radiance clamped to 65504 (lights.glsl) times the BRDF: about "
         "10000, not 65504 and never Inf; fp16 rounding",
         [](StabilityEnv& e) {
             QuadShading q;
             q.light = directional({0, 1, 0}, 1e30f);
             return shaded_quad_case(e, q);
         }},
        {"emission/1e6", "emission 1e6 (above the fp16 maximum)", kRel, 0.0,
         "expected: 65504 exactly, the clamp before the RGBA16F target (min is exact)",
         [](StabilityEnv& e) {
             QuadShading q;
             q.emissive = glm::vec3(1e6f);
             return shaded_quad_case(e, q);
         }},
        {"texture/1x1", "a 1x1 texture: one level", "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 1, 1, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/1xN", "a 1x256 texture", "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 1, 256, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/Nx1", "a 256x1 texture", "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 256, 1, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/2x1", "a 2x1 texture (two levels, the last 1x1)", "missing levels", 0.0,
         "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 2, 1, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
    };
}

std::vector<StabilityCase> render_stability_cases_2() {
    return {
        {"texture/max-dimension",
         "16384x4 (lavapipe's maxImageDimension2D wide; 16384^2 would "
         "need 1 GiB)",
         "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 16384, 4, 1.0f, image::TexelFormat::Rgba8Unorm);
         }},
        {"texture/above-fp16",
         "HDR texels of 1e6 (above fp16's 65504) read from an EXR and "
         "through the mip chain",
         "relative error of the 1x1 level", 1e-6,
         "load_texture keeps such images in RGBA32F (never clamped to fp16): the average of "
         "1e6 and 0 is 5e5 to float rounding",
         [](StabilityEnv& e) { return above_fp16_case(e); }},
        {"texture/nan-input", "a NaN texel in an EXR", "accepted (1) / refused (0)", 0.0,
         "refused, naming the file and the pixel",
         [](StabilityEnv& e) {
             return bad_texel_case(e, std::numeric_limits<float>::quiet_NaN());
         }},
        {"texture/inf-input", "an infinite texel in an EXR", "accepted (1) / refused (0)", 0.0,
         "refused, naming the file and the pixel",
         [](StabilityEnv& e) { return bad_texel_case(e, std::numeric_limits<float>::infinity()); }},
        {"plane/grazing-trilinear", "a plane at 89.9 degrees, trilinear", kGrazing, 0.05,
         kGrazingWhy, [](StabilityEnv& e) { return grazing_case(e, "linear-mipmap-linear"); }},
        {"plane/grazing-aniso-16", "a plane at 89.9 degrees, anisotropy 16", kGrazing, 0.05,
         kGrazingWhy, [](StabilityEnv& e) { return grazing_case(e, "aniso-16"); }},
        {"plane/grazing-footprint-8", "a plane at 89.9 degrees, the shader's footprint filter",
         kGrazing, 0.05, kGrazingWhy,
         [](StabilityEnv& e) { return grazing_case(e, "footprint-8"); }},
        {"plane/grazing-ripmap", "a plane at 89.9 degrees, rip-map", kGrazing, 0.05, kGrazingWhy,
         [](StabilityEnv& e) { return grazing_case(e, "ripmap"); }},
        {"scale/1e6-units", "a sphere of radius 1e6 framed by the automatic camera",
         "mean |diff| in 1/255", 0.5,
         "the camera's near/far follow the scene: the picture matches the unit sphere's",
         [](StabilityEnv& e) { return scale_case(e, 1e6f); }},
        {"scale/1e-6-units", "a sphere of radius 1e-6 framed by the automatic camera",
         "mean |diff| in 1/255", 0.5, "as above, at the small end",
         [](StabilityEnv& e) { return scale_case(e, 1e-6f); }},
        {"tonemap/zero", "tonemapping 0", "1/255 steps", 0.5, "black is 0 in every tonemap",
         [](StabilityEnv& e) { return tonemap_case(e, 0.0f, 0.0f); }},
        {"tonemap/denormal", "tonemapping a float denormal (1e-40)", "1/255 steps", 0.5,
         "below one code value: 0", [](StabilityEnv& e) { return tonemap_case(e, 1e-40f, 0.0f); }},
        {"tonemap/negative", "tonemapping -1 (an unlit colour below zero)", "1/255 steps", 0.5,
         "expected 0: negative light is clamped to black, never wrapped or NaN",
         [](StabilityEnv& e) { return tonemap_case(e, -1.0f, 0.0f); }},
        {"tonemap/65504", "tonemapping fp16's maximum", "1/255 steps", 0.5, "saturates to white",
         [](StabilityEnv& e) { return tonemap_case(e, 65504.0f, 1.0f); }},
        {"tonemap/inf", "tonemapping +Inf (a material colour of infinity)", "1/255 steps", 0.5,
         "clamped to 65504 before the target: white, never NaN",
         [](StabilityEnv& e) {
             return tonemap_case(e, std::numeric_limits<float>::infinity(), 1.0f);
         }},
    };
}

}  // namespace

std::vector<StabilityCase> render_stability_cases() {
    return joined_cases({render_stability_cases_1, render_stability_cases_2});
}

}  // namespace texel::report
