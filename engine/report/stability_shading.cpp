// The shaded-quad cases (stability_shading.hpp): the shader's metallic-roughness model in
// double, with the material modules' terms.
#include "report/stability_shading.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "math/ibl_math.hpp"
#include "render/renderer.hpp"
#include "scene/material_modules.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

constexpr double kPi = 3.14159265358979;

double ggx_lobe(double ndh, double ndv, double ndl, double roughness) {
    const double perceptual = std::clamp(roughness, 0.045, 1.0);
    const double alpha = perceptual * perceptual, a2 = alpha * alpha;
    const double d = ndh * ndh * (a2 - 1.0) + 1.0;
    const double dist = a2 / (kPi * d * d);
    const double nl = std::max(ndl, 1e-4);
    const double gv = nl * std::sqrt(ndv * ndv * (1.0 - a2) + a2);
    const double gl = ndv * std::sqrt(nl * nl * (1.0 - a2) + a2);
    return dist * 0.5 / std::max(gv + gl, 1e-8);
}

// The specular reflectance at normal incidence and at grazing angles: the dielectric's
// (its IOR, specular colour and strength) mixed with the metal's (shaders/basic/lit.frag).
void reflectance(const QuadShading& q, glm::dvec3& f0, glm::dvec3& f90) {
    const double m = std::clamp(static_cast<double>(q.metallic), 0.0, 1.0);
    const glm::dvec3 dielectric =
        glm::min(glm::dvec3(scene::materials::ior_f0(q.ior)) * glm::dvec3(q.specular_color),
                 glm::dvec3(1.0));
    const double w = q.specular_factor;
    f0 = glm::mix(dielectric * w, glm::dvec3(q.base), m);
    f90 = glm::mix(glm::dvec3(w), glm::dvec3(1.0), m);
}

// The shader's direct metallic-roughness term (shaders/include/pbr.glsl) in double; `t`:
// the tangent (for the anisotropic lobe).
glm::dvec3 direct_light(const QuadShading& q, glm::dvec3 n, glm::dvec3 t, glm::dvec3 v,
                        glm::dvec3 l, glm::dvec3 light) {
    const glm::dvec3 base(q.base);
    const double metallic = std::clamp(static_cast<double>(q.metallic), 0.0, 1.0);
    glm::dvec3 h = l + v;
    h = glm::length(h) > 0.0 ? glm::normalize(h) : n;
    const double ndl = std::clamp(glm::dot(n, l), 0.0, 1.0);
    const double ndv = std::max(glm::dot(n, v), 1e-4);
    const double ndh = std::clamp(glm::dot(n, h), 0.0, 1.0);
    const double vdh = std::clamp(glm::dot(v, h), 0.0, 1.0);
    glm::dvec3 f0, f90;
    reflectance(q, f0, f90);
    const glm::dvec3 f = f0 + (f90 - f0) * std::pow(1.0 - vdh, 5.0);
    const glm::dvec3 diffuse = (1.0 - f) * (1.0 - metallic) * base / kPi;
    const double lobe =
        q.anisotropy > 0.0f
            ? math::anisotropic_ggx(q.anisotropy, math::ggx_alpha(q.roughness), n, t, v, l)
            : ggx_lobe(ndh, ndv, ndl, q.roughness);
    return (diffuse + f * lobe) * light * ndl;
}

// What leaves towards v: ambient, the light, emission, under the clear coat (its lobe on
// the same normal, its share factor x Fresnel at n.v; materials/clearcoat.glsl).
glm::dvec3 expected_radiance(const QuadShading& q, glm::dvec3 ambient_light, glm::dvec3 n,
                             glm::dvec3 t, glm::dvec3 v, glm::dvec3 l, glm::dvec3 radiance) {
    const glm::dvec3 base(q.base);
    const double metallic = std::clamp(static_cast<double>(q.metallic), 0.0, 1.0);
    glm::dvec3 f0, f90;
    reflectance(q, f0, f90);
    const glm::dvec3 below =
        ambient_light * (base * (1.0 - metallic) + f0) + direct_light(q, n, t, v, l, radiance);
    if (q.clearcoat <= 0.0f) {
        return below + glm::dvec3(q.emissive);
    }
    glm::dvec3 h = l + v;
    h = glm::length(h) > 0.0 ? glm::normalize(h) : n;
    const double ndl = std::clamp(glm::dot(n, l), 0.0, 1.0);
    const double coat_lobe =
        ndl * ggx_lobe(std::clamp(glm::dot(n, h), 0.0, 1.0), std::max(glm::dot(n, v), 1e-4), ndl,
                       q.clearcoat_roughness);
    const double cf0 = scene::materials::ior_f0(q.ior);
    const double share =
        q.clearcoat *
        (cf0 + (1.0 - cf0) * std::pow(1.0 - std::clamp(glm::dot(n, v), 0.0, 1.0), 5.0));
    const glm::dvec3 coat = ambient_light + radiance * coat_lobe;
    return (below + glm::dvec3(q.emissive)) * (1.0 - share) + coat * share;
}

render::RenderSettings small_settings(std::uint32_t size) {
    render::RenderSettings r;
    r.width = r.height = size;
    return r;
}

}  // namespace

scene::Light directional(glm::vec3 towards, float intensity) {
    scene::Light l;
    l.direction = towards;
    l.intensity = intensity;
    return l;
}

Result<StabilityMeasure> shaded_quad_case(StabilityEnv& env, const QuadShading& q) {
    auto session = env.session();
    TEXEL_TRY(session);
    constexpr std::uint32_t kSize = 32;
    scene::Scene s;
    s.name = "stability shaded quad";
    s.meshes.push_back(scene::generate_tangents(scene::make_quad(4.0f, {0, 0}, {1, 1})));
    scene::Material m;
    m.shading = scene::Shading::MetallicRoughness;
    m.roughness = q.roughness;
    m.metallic = q.metallic;
    m.base_color = glm::vec4(q.base, 1.0f);
    m.emissive = q.emissive;
    m.ior = q.ior;
    m.specular_factor = q.specular_factor;
    m.specular_color = q.specular_color;
    m.clearcoat = q.clearcoat;
    m.clearcoat_roughness = q.clearcoat_roughness;
    m.anisotropy = q.anisotropy;
    m.iridescence = q.iridescence_without_thickness;
    m.iridescence_thickness_min = m.iridescence_thickness_max = 0.0f;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.lights = {q.light};
    s.ambient = glm::vec3(0.03f);
    s.camera.pose = {{0.0f, 3.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_ymag = 1.0f;
    render::RenderSettings settings = small_settings(kSize);
    settings.ibl.enabled = false;
    settings.tonemap = render::Tonemap::None;
    auto r = (*session)->renderer->render(s, settings);
    TEXEL_TRY(r);
    StabilityMeasure out;
    scan_image(r->hdr, out);
    const glm::dvec3 n(0.0, 1.0, 0.0), eye(s.camera.pose.eye);
    const glm::dvec3 t = glm::normalize(glm::dvec3(glm::vec3(s.meshes[0].tangents[0])));
    double centre_expected = 0.0, centre_measured = 0.0;
    for (std::uint32_t y = 0; y < kSize; ++y) {
        for (std::uint32_t x = 0; x < kSize; ++x) {
            // Image right is +x, image up is -z.
            const glm::dvec3 p(-1.0 + 2.0 * (x + 0.5) / kSize, 0.0, -1.0 + 2.0 * (y + 0.5) / kSize);
            const glm::dvec3 v = glm::normalize(eye - p);
            glm::dvec3 l, radiance;
            if (q.light.type == scene::LightType::Directional) {
                l = glm::normalize(glm::dvec3(q.light.direction));
                radiance = glm::dvec3(q.light.color) * static_cast<double>(q.light.intensity);
            } else {
                const glm::dvec3 to = glm::dvec3(q.light.position) - p;
                const double d2 = std::max(glm::dot(to, to), 1e-8);
                l = to / std::sqrt(d2);
                radiance = glm::dvec3(q.light.color) * static_cast<double>(q.light.intensity) / d2;
            }
            radiance = glm::min(radiance, glm::dvec3(65504.0));
            const glm::dvec3 want =
                glm::min(expected_radiance(q, glm::dvec3(s.ambient), n, t, v, l, radiance),
                         glm::dvec3(65504.0));
            for (int c = 0; c < 3; ++c) {
                const double got = r->hdr.get(x, y, static_cast<std::uint32_t>(c));
                out.value = std::max(out.value, std::fabs(got - want[c]) / std::max(want[c], 1e-3));
                if (x == kSize / 2 && y == kSize / 2 && c == 0) {
                    centre_expected = want[c];
                    centre_measured = got;
                }
            }
        }
    }
    char d[160];
    std::snprintf(d, sizeof d, "at the centre, red: expected %.6g, measured %.6g", centre_expected,
                  centre_measured);
    out.detail = d;
    return out;
}

}  // namespace texel::report
