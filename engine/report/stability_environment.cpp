// The environment-mapping cases of `texel report stability` (report_stability.hpp):
// reflections exactly along the cube's axes, edges and corners, the sphere map's rim, a
// grazing reflection, a 1x1 face, a 60000-valued texel.
#include <cmath>
#include <cstdio>
#include <memory>

#include "image/environment_image.hpp"
#include "math/environment_math.hpp"
#include "render/renderer.hpp"
#include "report/stability.hpp"
#include "scene/primitives.hpp"
#include "scene/ray_trace.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

using Measure = Result<StabilityMeasure>;

// The smooth environment of the axis case: red = 0.5 + 0.4 y, green = 0.5 + 0.4 x,
// blue = 0.5 + 0.4 z, on 32^2 faces (texel centres exact; between them linear in the face
// coordinates, so bilinear filtering is exact up to the face's projection).
image::EnvironmentImage smooth_environment(std::uint32_t n) {
    std::array<image::Image, 6> faces;
    for (std::uint32_t f = 0; f < 6; ++f) {
        faces[f] = image::Image(n, n, 4, image::PixelType::F32);
        for (std::uint32_t y = 0; y < n; ++y) {
            for (std::uint32_t x = 0; x < n; ++x) {
                const glm::dvec3 d =
                    glm::normalize(math::cube_direction(f, {(x + 0.5) / n, (y + 0.5) / n}));
                faces[f].set(x, y, 0, static_cast<float>(0.5 + 0.4 * d.y));
                faces[f].set(x, y, 1, static_cast<float>(0.5 + 0.4 * d.x));
                faces[f].set(x, y, 2, static_cast<float>(0.5 + 0.4 * d.z));
                faces[f].set(x, y, 3, 1.0f);
            }
        }
    }
    return *image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "smooth");
}

// The largest colour value over several images (scan_image gives each one's).
void scan_max(const image::Image& img, StabilityMeasure& m, double& hi) {
    double v = 0.0;
    scan_image(img, m, &v);
    hi = std::max(hi, v);
}

// Reflections off a mirror along each of the 26 axis, edge and corner directions, read
// from the GPU cube: worst |read - the environment's value|.
Measure axis_reflections(StabilityEnv& env) {
    auto session = env.session();
    TEXEL_TRY(session);
    render::GpuLab& lab = (*session)->lab();
    scene::Environment e;
    e.image = std::make_shared<const image::EnvironmentImage>(smooth_environment(32));
    auto cube = lab.environment_cube(e);
    TEXEL_TRY(cube);
    std::vector<render::CubeProbePoint> points;
    for (int x = -1; x <= 1; ++x) {
        for (int y = -1; y <= 1; ++y) {
            for (int z = -1; z <= 1; ++z) {
                if (x || y || z) {
                    // The view ray that the mirror (normal n) turns into this direction.
                    const glm::dvec3 r = glm::normalize(glm::dvec3(x, y, z));
                    const glm::dvec3 n = glm::normalize(r + glm::dvec3(0.0, 0.0, 1.0) + 1e-3);
                    const glm::dvec3 i = math::reflect_about(r, n);
                    points.push_back({glm::vec3(math::reflect_about(i, n)), 0.0f});
                }
            }
        }
    }
    auto v = lab.sample_cube(*cube, points);
    TEXEL_TRY(v);
    StabilityMeasure m;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const glm::vec3 d = glm::normalize(points[k].direction);
        const glm::vec3 want(0.5f + 0.4f * d.y, 0.5f + 0.4f * d.x, 0.5f + 0.4f * d.z);
        for (int c = 0; c < 3; ++c) {
            if (!std::isfinite((*v)[k][c])) {
                ++m.nonfinite;
            } else {
                m.value = std::max(m.value, static_cast<double>(std::fabs((*v)[k][c] - want[c])));
            }
        }
    }
    m.detail = std::to_string(points.size()) + " directions (6 axes, 12 edges, 8 corners)";
    return m;
}

// A mirror sphere under `environment`, rendered by every method: the largest linear value
// and the NaN/Inf count over all of them (and the traced reference).
Measure mirror_methods(StabilityEnv& env,
                       std::shared_ptr<const image::EnvironmentImage> environment,
                       std::string* detail = nullptr) {
    auto session = env.session();
    TEXEL_TRY(session);
    scene::Scene s;
    s.name = "stability mirror";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 48, 24));
    scene::Material mirror;
    mirror.chrome = 1.0f;
    s.materials.push_back(mirror);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, 3.0f);
    s.environment.image = std::move(environment);
    render::Renderer& renderer = *(*session)->renderer;
    auto prepared = renderer.prepare(s);
    TEXEL_TRY(prepared);
    StabilityMeasure m;
    double hi = 0.0;
    for (const render::EnvMethod method : values_of(render::kEnvMethodNames)) {
        render::RenderSettings settings;
        settings.width = settings.height = 48;
        settings.background_environment = true;
        settings.env_method = method;
        auto r = renderer.render(**prepared, settings);
        TEXEL_TRY(r);
        scan_max(r->hdr, m, hi);
    }
    scene::TraceOptions trace;
    trace.width = trace.height = 48;
    trace.background_environment = true;
    auto traced = scene::trace_reference(s, s.camera, trace);
    TEXEL_TRY(traced);
    scan_max(*traced, m, hi);
    m.value = hi;
    if (detail) {
        m.detail = *detail;
    }
    return m;
}

// The sphere map's singular direction r = (0, 0, -1): the formula's 0/0, on the CPU
// (|direction(st(r)) - r|) and on the GPU (the silhouette of a mirror ball reads it).
Measure sphere_map_rim(StabilityEnv& env) {
    const glm::dvec3 r(0.0, 0.0, -1.0);
    const glm::dvec2 st = math::sphere_map_st(r);
    const double cpu = glm::length(math::sphere_map_direction(st) - r);
    auto sky = image::builtin_environment("sky", 32);
    TEXEL_TRY(sky);
    char d[96];
    std::snprintf(d, sizeof d, "st (%.3f, %.3f); every method rendered", st.x, st.y);
    std::string detail = d;
    auto m = mirror_methods(env, std::make_shared<const image::EnvironmentImage>(*sky), &detail);
    TEXEL_TRY(m);
    m->value = std::isfinite(cpu) ? cpu : 1.0;
    m->nonfinite += !std::isfinite(st.x) + !std::isfinite(st.y);
    return m;
}

// A mirror plane seen at 89.9 degrees from its normal (N.V = 0.0017): the reflected ray
// skims the surface; every value finite and within half range.
Measure grazing_reflection(StabilityEnv& env) {
    auto session = env.session();
    TEXEL_TRY(session);
    scene::Scene s;
    s.name = "stability grazing mirror";
    s.meshes.push_back(scene::make_plane(200.0f, 1.0f));
    scene::Material mirror;
    mirror.chrome = 1.0f;
    s.materials.push_back(mirror);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    const float angle = glm::radians(89.9f);
    s.camera.pose = {{0.0f, 1.0f, 0.0f}, {std::tan(angle), 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    s.camera.fov_y_deg = 2.0f;
    s.camera.far_plane = 1000.0f;
    auto sky = image::builtin_environment("sky", 32);
    TEXEL_TRY(sky);
    s.environment.image = std::make_shared<const image::EnvironmentImage>(*sky);
    render::RenderSettings settings;
    settings.width = settings.height = 48;
    StabilityMeasure m;
    double hi = 0.0;
    render::Renderer& renderer = *(*session)->renderer;
    auto prepared = renderer.prepare(s);
    TEXEL_TRY(prepared);
    for (auto method :
         {render::EnvMethod::Cube, render::EnvMethod::Sphere, render::EnvMethod::Paraboloid}) {
        settings.env_method = method;
        auto r = renderer.render(**prepared, settings);
        TEXEL_TRY(r);
        scan_max(r->hdr, m, hi);
    }
    // N.V of the centre ray, and its reflection's length on the CPU.
    const glm::dvec3 v = glm::normalize(glm::dvec3(std::tan(angle), -1.0, 0.0));
    const glm::dvec3 reflected = math::reflect_about(v, {0.0, 1.0, 0.0});
    m.value = std::fabs(glm::length(reflected) - 1.0);
    char d[96];
    std::snprintf(d, sizeof d, "N.V = %.5f; largest linear value %.3g", -v.y, hi);
    m.detail = d;
    m.nonfinite += hi > 65504.0;
    return m;
}

}  // namespace

std::vector<StabilityCase> environment_stability_cases() {
    return {
        {"environment/axis-reflections",
         "reflection vectors exactly along the cube's axes, edges and corners (face ties)",
         "linear value", 0.01,
         "a smooth environment read at a face edge or corner: seamless filtering blends the "
         "faces, so the value is the environment's within its variation over half a texel",
         axis_reflections},
        {"environment/sphere-map-rim", "the sphere map's singular direction r = (0, 0, -1)",
         "|direction(st(r)) - r|", 1e-12,
         "every rim point is that direction; the GPU's rim pixels read it with clamped gradients",
         sphere_map_rim},
        {"environment/grazing-reflection", "a mirror plane seen at N.V = 0.0017 (89.9 degrees)",
         "| |r| - 1 |", 1e-12, "reflect() keeps unit length; nothing beyond half range",
         grazing_reflection},
        {"environment/one-texel-face", "an environment of 1x1 faces", "linear value", 0.2 + 1e-3,
         "filtering is convex: nothing brighter than the brightest face (0.2)",
         [](StabilityEnv& e) -> Measure {
             std::array<image::Image, 6> one;
             for (std::uint32_t f = 0; f < 6; ++f) {
                 one[f] = image::Image(1, 1, 4, image::PixelType::F32);
                 for (std::uint32_t c = 0; c < 4; ++c) {
                     one[f].set(0, 0, c, c == 3 ? 1.0f : 0.2f * static_cast<float>(f + 1) / 6.0f);
                 }
             }
             auto tiny = image::environment_from_faces(one, image::EnvironmentLayout::Faces, "1x1");
             TEXEL_TRY(tiny);
             return mirror_methods(e, std::make_shared<const image::EnvironmentImage>(*tiny));
         }},
        {"environment/60000-texel", "one texel of 60000 (near fp16's maximum) in the sky",
         "largest linear value", 60000.0,
         "expected: no value above the brightest texel (60000): every map and lookup filters "
         "convexly, so a mirror cannot be brighter than what it reflects",
         [](StabilityEnv& e) -> Measure {
             auto sky = image::builtin_environment("sky", 16);
             TEXEL_TRY(sky);
             image::EnvironmentImage hot = *sky;
             hot.faces[4].set(8, 8, 0, 60000.0f);
             hot.faces[4].set(8, 8, 1, 60000.0f);
             return mirror_methods(e, std::make_shared<const image::EnvironmentImage>(hot));
         }},
    };
}

}  // namespace texel::report
