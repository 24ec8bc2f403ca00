// The cases of `texel report stability` for the other cube-map uses (report_stability.hpp):
// highlights from a light cube map as the exponent goes to infinity and the roughness to
// 0, a light exactly along a cube edge and through a corner, no lights at all; projectors
// whose plane passes through the surface they light and an omni light on a wall.
#include <cmath>
#include <cstdio>
#include <memory>

#include "image/environment_image.hpp"
#include "image/image_diff.hpp"
#include "render/renderer.hpp"
#include "report/stability.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/highlight_cube.hpp"
#include "scene/primitives.hpp"
#include "scene/ray_trace.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

using Measure = Result<StabilityMeasure>;

// A white sphere lit by one directional light along `l`, seen from along `l` (the highlight
// at the image's centre, where the map's lobe is exact), 64^2.
scene::Scene lit_sphere(const scene::Material& material, glm::vec3 l) {
    scene::Scene s;
    s.name = "highlight stability sphere";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 64, 32));
    s.materials.push_back(material);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.lights = {scene::Light{}};
    s.lights[0].direction = glm::normalize(l);
    s.background = {0.0f, 0.0f, 0.0f, 1.0f};
    // Slightly off the light, so the view is not exactly the light's (a perfect mirror
    // configuration would make every term's peak the same pixel).
    const glm::vec3 eye = glm::normalize(l) * 6.0f + glm::vec3(0.0f, 0.0f, 1e-3f);
    s.camera.pose = {
        eye, glm::vec3(0.0f),
        std::fabs(glm::normalize(l).y) > 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0)};
    s.camera.fov_y_deg = 22.0f;
    return s;
}

double peak_luminance(const image::Image& hdr) {
    double hi = 0.0;
    for (std::uint32_t y = 0; y < hdr.height(); ++y) {
        for (std::uint32_t x = 0; x < hdr.width(); ++x) {
            const double l =
                0.2126 * hdr.get(x, y, 0) + 0.7152 * hdr.get(x, y, 1) + 0.0722 * hdr.get(x, y, 2);
            hi = std::isfinite(l) ? std::max(hi, l) : hi;
        }
    }
    return hi;
}

// Direct and cube renders of `s` (cube:size): both scanned; the cube's peak over direct's.
Result<double> peak_ratio(StabilityEnv& env, const scene::Scene& s, std::uint32_t size,
                          StabilityMeasure& m) {
    auto session = env.session();
    TEXEL_TRY(session);
    render::RenderSettings settings;
    settings.width = settings.height = 64;
    auto direct = (*session)->renderer->render(s, settings);
    TEXEL_TRY(direct);
    settings.highlights = render::Highlights::Cube;
    settings.highlight_size = size;
    auto cube = (*session)->renderer->render(s, settings);
    TEXEL_TRY(cube);
    double direct_hi = 0.0, cube_hi = 0.0;
    scan_image(direct->hdr, m, &direct_hi);
    scan_image(cube->hdr, m, &cube_hi);
    const double a = peak_luminance(direct->hdr), b = peak_luminance(cube->hdr);
    return a > 0.0 ? b / a : 0.0;
}

// The bake's energy against the lobe's, |sum value * solid angle / energy - 1|, for one
// light of radiance 1 along `l`.
double energy_error(const scene::HighlightLobe& lobe, glm::dvec3 l, std::uint32_t size,
                    std::uint32_t* splatted) {
    const scene::HighlightCube c =
        scene::bake_highlight_cube({{glm::normalize(l), glm::dvec3(1.0)}}, lobe, size, 8);
    double sum = 0.0;
    for (const image::Image& f : c.specular) {
        for (std::uint32_t y = 0; y < size; ++y) {
            for (std::uint32_t x = 0; x < size; ++x) {
                sum += f.get(x, y, 0) * scene::cube_texel_solid_angle(x, y, size);
            }
        }
    }
    *splatted = c.splatted;
    return std::fabs(sum / scene::lobe_energy(lobe) - 1.0);
}

Measure sharp_lobe(StabilityEnv& env, const scene::Material& material) {
    StabilityMeasure m;
    const glm::vec3 l = glm::normalize(glm::vec3(0.3f, 0.5f, 0.8f));
    std::uint32_t splatted = 0;
    m.value = energy_error(scene::material_lobe(material), glm::dvec3(l), 128, &splatted);
    auto ratio = peak_ratio(env, lit_sphere(material, l), 128, m);
    TEXEL_TRY(ratio);
    char buf[160];
    std::snprintf(buf, sizeof buf, "128^2 map, %s; rendered peak cube / direct %.3g",
                  splatted ? "splatted" : "sampled", *ratio);
    m.detail = buf;
    return m;
}

Measure on_cube_feature(StabilityEnv& env, glm::vec3 l) {
    scene::Material mat;
    mat.specular = 0.5f;
    mat.shininess = 256.0f;
    StabilityMeasure m;
    auto ratio = peak_ratio(env, lit_sphere(mat, l), 128, m);
    TEXEL_TRY(ratio);
    m.value = std::fabs(*ratio - 1.0);
    std::uint32_t splatted = 0;
    const double e = energy_error(scene::material_lobe(mat), glm::dvec3(l), 128, &splatted);
    char buf[128];
    std::snprintf(buf, sizeof buf, "peak cube / direct %.4f; bake's energy error %.2g", *ratio, e);
    m.detail = buf;
    return m;
}

scene::Scene stage() {
    auto s = scene::make_builtin_scene("stage");
    return s.ok() ? std::move(*s) : scene::Scene{};
}

// The stage with its projector rendered (linear HDR, 64^2) against the ray-traced
// reference of the same view (one ray per pixel centre, as MSAA 1 samples; the reference
// lights with the projectors exactly): value = RMSE, detail = the largest value.
Measure projector_render(StabilityEnv& env, scene::Scene s, const scene::Camera& camera) {
    auto session = env.session();
    TEXEL_TRY(session);
    render::RenderSettings settings;
    settings.width = settings.height = 64;
    settings.camera = camera;
    settings.tonemap = render::Tonemap::None;
    auto r = (*session)->renderer->render(s, settings);
    TEXEL_TRY(r);
    scene::TraceOptions trace;
    trace.width = trace.height = 64;
    auto reference = scene::trace_reference(s, camera, trace);
    TEXEL_TRY(reference);
    StabilityMeasure m;
    double hi = 0.0, ref_hi = 0.0;
    scan_image(r->hdr, m, &hi);
    scan_image(*reference, m, &ref_hi);
    m.value = image::rmse_rgb(r->hdr, *reference);
    char d[128];
    std::snprintf(d, sizeof d, "largest value %.4g (traced %.4g)", hi, ref_hi);
    m.detail = d;
    return m;
}

image::Image white_slide() {
    image::Image img(16, 16, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                img.set(x, y, c, 1.0f);
            }
        }
    }
    return img;
}

std::vector<StabilityCase> highlight_stability_cases_1() {
    return {
        {"highlights/exponent-infinite",
         "a Blinn-Phong exponent of 1e7 (a lobe far narrower than a texel) in a 128^2 light cube "
         "map, and its direct evaluation",
         "relative energy error of the map", 1e-5,
         "the lobe is splatted into the four texels around the light with its exact energy "
         "(s + 8) pi / (s + 2) -> pi, so it neither vanishes nor grows without bound; both "
         "renders finite",
         [](StabilityEnv& e) -> Measure {
             scene::Material mat;
             mat.specular = 0.5f;
             mat.shininess = 1e7f;
             return sharp_lobe(e, mat);
         }},
        {"highlights/roughness-0",
         "GGX roughness exactly 0 (clamped to 0.045, as direct shading does) in a 128^2 map",
         "relative energy error of the map", 1e-5,
         "the sampled lobe is scaled to its exact energy 4; both renders finite",
         [](StabilityEnv& e) -> Measure {
             scene::Material mat;
             mat.shading = scene::Shading::MetallicRoughness;
             mat.metallic = 1.0f;
             mat.roughness = 0.0f;
             return sharp_lobe(e, mat);
         }},
        {"highlights/light-on-cube-edge",
         "a light exactly along the edge between faces +X and +Y, exponent 256, seen along the "
         "light",
         "|peak cube / peak direct - 1|", 0.01,
         "measured 0.00095, one half-float step of the peak: the lobe straddles two faces and is "
         "read across the seam (seamless "
         "filtering); at the "
         "peak the map's lobe is exact, so what is left is the 128^2 map's bilinear "
         "reconstruction of a lobe a few texels wide",
         [](StabilityEnv& e) -> Measure {
             return on_cube_feature(e, glm::vec3(1.0f, 1.0f, 0.0f));
         }},
        {"highlights/light-on-cube-corner",
         "a light exactly through the corner of faces +X, +Y and +Z, exponent 256",
         "|peak cube / peak direct - 1|", 0.01,
         "as the edge, with three faces meeting (measured 0.00095 too: one half-float step)",
         [](StabilityEnv& e) -> Measure {
             return on_cube_feature(e, glm::vec3(1.0f, 1.0f, 1.0f));
         }},
        {"highlights/zero-lights", "--highlights cube on a scene with no lights (builtin:stage)",
         "largest |cube - direct|", 0.0,
         "the maps are black: the ambient term alone, bit for bit as direct shading gives it",
         [](StabilityEnv& e) -> Measure {
             auto session = e.session();
             TEXEL_TRY(session);
             const scene::Scene s = stage();
             render::RenderSettings settings;
             settings.width = settings.height = 64;
             auto direct = (*session)->renderer->render(s, settings);
             TEXEL_TRY(direct);
             settings.highlights = render::Highlights::Cube;
             auto cube = (*session)->renderer->render(s, settings);
             TEXEL_TRY(cube);
             StabilityMeasure m;
             scan_image(cube->hdr, m);
             auto d = image::compare_images(cube->hdr, direct->hdr, {});
             TEXEL_TRY(d);
             m.value = d->max_abs;
             return m;
         }},
    };
}

std::vector<StabilityCase> highlight_stability_cases_2() {
    return {
        {"projector/surface-in-projector-plane",
         "a slide projector standing on the floor, aimed along it (the floor is at N.L = 0 and "
         "crosses the projector's plane w = 0), repeat wrap",
         "RMSE against the traced projection", 0.02,
         "expected: the ray-traced reference (the floor unlit: N.L = 0 and w <= 0 cut; the "
         "walls lit through the divide by w, which is kept finite); 0.02 as the projector "
         "test's bound, edges of the lit walls differing by a sample",
         [](StabilityEnv& e) -> Measure {
             scene::Scene s = stage();
             scene::Projector p;
             p.kind = scene::ProjectorKind::Spot;
             p.file = "white";
             p.image = white_slide();
             p.position = {0.0f, scene::kRoomMin.y, 0.5f};
             p.target = {0.0f, scene::kRoomMin.y, -2.0f};
             p.fov_deg = 90.0f;
             p.wrap = scene::Wrap::Repeat;
             s.projectors.push_back(std::move(p));
             scene::Camera cam = s.camera;
             cam.pose = {{0.0f, 0.2f, 1.5f}, {0.0f, -0.9f, -1.0f}, {0.0f, 1.0f, 0.0f}};
             return projector_render(e, std::move(s), cam);
         }},
        {"projector/omni-on-wall",
         "an omni projector exactly on the back wall (distance 0 at the nearest point)",
         "RMSE against the traced projection", 0.05,
         "expected: the ray-traced reference; 1 / d^2 is kept finite (d^2 >= 1e-8) and the "
         "radiance clamped to the largest half in both, so the pixels next to the light agree "
         "at 65504; the cube is read at its own resolution in the render, exactly in the "
         "reference",
         [](StabilityEnv& e) -> Measure {
             scene::Scene s = stage();
             auto faces = image::builtin_environment("faces", 16);
             TEXEL_TRY(faces);
             scene::Projector p;
             p.kind = scene::ProjectorKind::Omni;
             p.file = "builtin:faces";
             p.cube = std::make_shared<const image::EnvironmentImage>(std::move(*faces));
             p.position = {0.0f, 0.25f, scene::kRoomMin.z};
             s.projectors.push_back(std::move(p));
             const scene::Camera cam = s.camera;
             return projector_render(e, std::move(s), cam);
         }},
    };
}

}  // namespace

std::vector<StabilityCase> highlight_stability_cases() {
    return joined_cases({highlight_stability_cases_1, highlight_stability_cases_2});
}

}  // namespace texel::report
