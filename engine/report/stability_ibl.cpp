// The image-based-lighting cases of `texel report stability` (report_stability.hpp):
// roughness exactly 0 and 1 against the exact lobe, n.v -> 0 in the BRDF table and at a
// silhouette, a single-texel sun of 60000, an all-black environment and a 1x1 one.
#include <cmath>
#include <cstdio>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>

#include "image/environment_image.hpp"
#include "image/environment_integrals.hpp"
#include "math/ibl_math.hpp"
#include "render/ibl.hpp"
#include "render/renderer.hpp"
#include "report/ibl.hpp"
#include "report/stability.hpp"
#include "scene/primitives.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

using Measure = Result<StabilityMeasure>;

using math::luminance;

// The default prefilter of `env` read at `roughness` against the exact lobe over 64
// directions: relative RMS (luminance).
Measure prefilter_error(StabilityEnv& env, const image::EnvironmentImage& source,
                        double roughness) {
    auto session = env.session();
    TEXEL_TRY(session);
    render::GpuLab& lab = (*session)->lab();
    scene::Environment e;
    e.image = std::make_shared<const image::EnvironmentImage>(source);
    auto cube = lab.environment_cube(e);
    TEXEL_TRY(cube);
    const render::IblSettings defaults;
    const std::uint32_t levels = render::prefilter_levels(defaults.size);
    auto map = lab.prefiltered(*cube, defaults.size, levels, defaults.samples, 0.0f);
    TEXEL_TRY(map);
    const std::vector<glm::dvec3> dirs = math::sphere_points(64);
    std::vector<render::CubeProbePoint> points;
    for (const glm::dvec3& d : dirs) {
        points.push_back(
            {glm::vec3(d), render::prefilter_lod(static_cast<float>(roughness), levels)});
    }
    auto got = lab.sample_cube(*map, points);
    TEXEL_TRY(got);
    const auto texels = image::environment_texels(source);
    StabilityMeasure m;
    double sq = 0.0, ref = 0.0;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
        const glm::vec4 g = (*got)[i];
        for (int c = 0; c < 4; ++c) {
            m.nonfinite += std::isfinite(g[c]) ? 0 : 1;
        }
        const double want = luminance(image::exact_prefiltered(texels, dirs[i], roughness));
        const double have = luminance(glm::dvec3(g));
        sq += (have - want) * (have - want);
        ref += want;
    }
    m.value = ref > 0.0 ? std::sqrt(sq / dirs.size()) / (ref / dirs.size()) : std::sqrt(sq);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%u^2 map, %u samples, mean exact luminance %.4g", defaults.size,
                  defaults.samples, ref / dirs.size());
    m.detail = buf;
    return m;
}

// Metal and dielectric spheres (roughness 0, 0.5, 1) under `source`, no lights, 64^2:
// the NaN/Inf count and the largest value.
Measure spheres_under(StabilityEnv& env, const image::EnvironmentImage& source, StabilityMeasure& m,
                      double& hi) {
    auto session = env.session();
    TEXEL_TRY(session);
    scene::Scene s;
    s.name = "ibl stability spheres";
    s.meshes.push_back(scene::make_uv_sphere(0.45f, 32, 16));
    for (int i = 0; i < 6; ++i) {
        scene::Material mat;
        mat.shading = scene::Shading::MetallicRoughness;
        mat.base_color = {0.9f, 0.7f, 0.4f, 1.0f};
        mat.metallic = i < 3 ? 1.0f : 0.0f;
        mat.roughness = 0.5f * (i % 3);
        s.materials.push_back(mat);
        s.instances.push_back(
            {0, i,
             glm::translate(glm::mat4(1.0f), {(i % 3 - 1) * 1.05f, i < 3 ? 0.55f : -0.55f, 0.0f})});
    }
    s.lights.clear();
    s.background = {0.0f, 0.0f, 0.0f, 1.0f};
    s.environment.image = std::make_shared<const image::EnvironmentImage>(source);
    s.camera.pose = {{0.0f, 0.0f, 4.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    render::RenderSettings settings;
    settings.width = settings.height = 64;
    auto r = (*session)->renderer->render(s, settings);
    TEXEL_TRY(r);
    double v = 0.0;
    scan_image(r->hdr, m, &v);
    hi = std::max(hi, v);
    return m;
}

// A single-texel sun of `radiance` on black: the prefilter at roughness 0.5 against the
// exact lobe, and the spheres rendered under it.
Measure sun_case(StabilityEnv& env, float radiance) {
    const image::EnvironmentImage sun = single_texel_sun(256, radiance);
    auto m = prefilter_error(env, sun, 0.5);
    TEXEL_TRY(m);
    double hi = 0.0;
    TEXEL_TRY(spheres_under(env, sun, *m, hi));
    m->detail += "; render's largest value " + std::to_string(hi);
    return m;
}

std::vector<StabilityCase> ibl_stability_cases_1() {
    return {
        {"ibl/roughness-0", "the mirror level (roughness exactly 0) of builtin:sky's prefilter",
         "relative RMS error", 0.05,
         "the map's texels against the exact lobe (a sub-texel delta): bilinear reconstruction of "
         "a 128^2 face from 64^2 source faces, measured 0.036; the sun's disc edge dominates",
         [](StabilityEnv& e) -> Measure {
             auto sky = image::builtin_environment("sky", 64);
             TEXEL_TRY(sky);
             return prefilter_error(e, *sky, 0.0);
         }},
        {"ibl/roughness-1",
         "the last level (roughness exactly 1: alpha 1, a lobe over the hemisphere)",
         "relative RMS error", 0.05,
         "256 GGX samples of a half-sphere lobe read at coarse levels, on a 4^2 face: measured "
         "0.024",
         [](StabilityEnv& e) -> Measure {
             auto sky = image::builtin_environment("sky", 64);
             TEXEL_TRY(sky);
             return prefilter_error(e, *sky, 1.0);
         }},
        {"ibl/n-dot-v-0",
         "the BRDF table at n.v = 0 and 1e-6 for every roughness, and spheres "
         "whose silhouettes are seen edge-on",
         "A + B (f0 = 1)", 1.0 + 1e-9,
         "single scattering returns at most what arrives; the grazing estimate is scaled back to 1",
         [](StabilityEnv& e) -> Measure {
             StabilityMeasure m;
             double worst = 0.0;
             for (double nv : {0.0, 1e-6}) {
                 for (int j = 0; j <= 10; ++j) {
                     const glm::dvec2 ab = math::brdf_integral(nv, j / 10.0, 1024);
                     m.nonfinite += (std::isfinite(ab.x) ? 0 : 1) + (std::isfinite(ab.y) ? 0 : 1);
                     worst = std::max(worst, ab.x + ab.y);
                 }
             }
             auto sky = image::builtin_environment("sky", 32);
             TEXEL_TRY(sky);
             double hi = 0.0;
             TEXEL_TRY(spheres_under(e, *sky, m, hi));
             m.value = worst;
             char buf[64];
             std::snprintf(buf, sizeof buf, "render's largest value %.4g", hi);
             m.detail = buf;
             return m;
         }},
        {"ibl/single-texel-sun-60000",
         "one texel of 60000 on black (256x128), prefiltered at "
         "roughness 0.5 with the default 256 samples",
         "relative RMS error", 0.35,
         "filtered importance sampling reads the sun at the level of each sample's solid angle, "
         "so it is spread, not a firefly; measured 0.21 against the exact lobe (no clamp; 0.49 "
         "with 64 samples)",
         [](StabilityEnv& e) { return sun_case(e, 60000.0f); }},
        {"ibl/prefilter-above-fp16",
         "one texel of 1e6 (above fp16's 65504) on black, prefiltered at roughness 0.5",
         "relative RMS error", 0.35,
         "expected: the exact lobe of the unclamped source, as the 60000 sun (the error is "
         "relative, so scaling the sun changes nothing) - unless the environment cube or a "
         "prefilter sample clamps the texel to fp16 on the way, which would lose 94 % of it",
         [](StabilityEnv& e) { return sun_case(e, 1e6f); }},
        {"ibl/black-environment", "an all-black environment and no lights", "largest linear value",
         0.0,
         "nothing lights the spheres: exactly black, with no NaN from 0 / 0 (mean luminance "
         "0, the SH window, the clamp)",
         [](StabilityEnv& e) -> Measure {
             StabilityMeasure m;
             double hi = 0.0;
             TEXEL_TRY(spheres_under(e, single_texel_sun(64, 0.0f), m, hi));
             m.value = hi;
             return m;
         }},
    };
}

std::vector<StabilityCase> ibl_stability_cases_2() {
    return {
        {"ibl/1x1-environment", "six 1x1 faces of radiance 0.5 (a one-texel cube, one level)",
         "largest |value - 0.5| of a white dielectric", 0.01,
         "a uniform environment: the white furnace, whatever the cube's size (fp16 and the BRDF "
         "table's interpolation)",
         [](StabilityEnv& e) -> Measure {
             auto session = e.session();
             TEXEL_TRY(session);
             std::array<image::Image, 6> faces;
             for (image::Image& f : faces) {
                 f = image::Image(1, 1, 4, image::PixelType::F32);
                 for (std::uint32_t c = 0; c < 3; ++c) {
                     f.set(0, 0, c, 0.5f);
                 }
                 f.set(0, 0, 3, 1.0f);
             }
             auto env =
                 image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "1x1");
             TEXEL_TRY(env);
             scene::Scene s;
             s.name = "1x1 furnace";
             s.meshes.push_back(scene::make_uv_sphere(1.0f, 32, 16));
             scene::Material mat;
             mat.shading = scene::Shading::MetallicRoughness;
             mat.metallic = 0.0f;
             mat.roughness = 0.5f;
             s.materials.push_back(mat);
             s.instances.push_back({0, 0, glm::mat4(1.0f)});
             s.lights.clear();
             s.environment.image = std::make_shared<const image::EnvironmentImage>(std::move(*env));
             s.camera.pose = {{0.0f, 0.0f, 3.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
             render::RenderSettings settings;
             settings.width = settings.height = 32;
             auto r = (*session)->renderer->render(s, settings);
             TEXEL_TRY(r);
             StabilityMeasure m;
             scan_image(r->hdr, m);
             double worst = 0.0;
             for (std::uint32_t y = 10; y < 22; ++y) {
                 for (std::uint32_t x = 10; x < 22; ++x) {
                     worst = std::max(worst, std::abs(r->hdr.get(x, y, 1) - 0.5));
                 }
             }
             m.value = worst;
             return m;
         }},
    };
}

}  // namespace

std::vector<StabilityCase> ibl_stability_cases() {
    return joined_cases({ibl_stability_cases_1, ibl_stability_cases_2});
}

}  // namespace texel::report
