// The material modules' cases of `texel report stability` (report_stability.hpp): a clear
// coat of roughness 0 and one lit at a grazing angle, the IOR at 1 (no reflection head-on),
// 3 and 0 (the extension's infinity), specular strength 0 and a specular colour far above
// 1, anisotropy 1, a thin film of thickness 0. Each is the shaded quad held pixel by pixel to the
// shader's model in double (stability_shading.hpp).
#include "report/stability_shading.hpp"

namespace texel::report {
namespace {

constexpr const char* kRel = "largest relative error against the expected value";
const std::string kSmoothWhy =
    "expected: the shader's model in double at each pixel; a smooth lobe, so only fp16's "
    "2^-11 rounding and float arithmetic remain";

StabilityCase quad_case(std::string name, std::string stresses, double bound, std::string why,
                        std::string expected, QuadShading q) {
    return {std::move(name),
            std::move(stresses),
            kRel,
            bound,
            std::move(why),
            [q](StabilityEnv& e) { return shaded_quad_case(e, q); },
            std::move(expected)};
}

QuadShading coated(float roughness, glm::vec3 towards_light) {
    QuadShading q;
    q.clearcoat = 1.0f;
    q.clearcoat_roughness = roughness;
    q.roughness = 0.7f;
    q.light = directional(towards_light, 1.0f);
    return q;
}

QuadShading dielectric(float ior, float specular = 1.0f, glm::vec3 color = glm::vec3(1.0f)) {
    QuadShading q;
    q.ior = ior;
    q.specular_factor = specular;
    q.specular_color = color;
    q.roughness = 0.5f;
    q.light = directional({0.3f, 1.0f, 0.2f}, 3.0f);
    return q;
}

QuadShading anisotropic(float strength) {
    QuadShading q;
    q.anisotropy = strength;
    q.metallic = 1.0f;
    q.roughness = 0.3f;
    q.light = directional({0.3f, 1.0f, 0.2f}, 3.0f);
    return q;
}

}  // namespace

std::vector<StabilityCase> material_stability_cases() {
    return {
        quad_case("clearcoat/roughness-0",
                  "a clear coat of roughness 0 (clamped to 0.045, alpha 0.002) over a rough "
                  "base, light along the normal: the coat's peak D = 1 / (pi alpha^2) ~ 78000",
                  0.02,
                  "expected: the layered model in double at each pixel; as ggx/roughness-0, "
                  "float cancels in (N.H)^2 (alpha^2 - 1) + 1 near N = H (up to about 1 % there)",
                  "the coat's lobe x its Fresnel share over the base x (1 - share), per pixel",
                  coated(0.0f, {0, 1, 0})),
        quad_case("clearcoat/grazing-light",
                  "a clear coat of roughness 0.3 lit 89.4 degrees from the normal (N.L = 0.01)",
                  0.002, kSmoothWhy, "the layered model in double, per pixel",
                  coated(0.3f, {1, 0.01f, 0})),
        quad_case("ior/1", "an index of refraction of 1: F0 = 0, no reflection head-on", 0.002,
                  kSmoothWhy, "diffuse plus the Schlick term's (1 - v.h)^5 alone, per pixel",
                  dielectric(1.0f)),
        quad_case("ior/3", "an index of refraction of 3: F0 = 0.25", 0.002, kSmoothWhy,
                  "the BRDF with F0 = 0.25 in double, per pixel", dielectric(3.0f)),
        quad_case("ior/0-infinite",
                  "an index of refraction of 0 (the extension's infinity): F0 = 1", 0.002,
                  kSmoothWhy, "a full-strength specular lobe and no diffuse light, per pixel",
                  dielectric(0.0f)),
        quad_case("specular/factor-0", "KHR_materials_specular strength 0: no specular lobe", 0.002,
                  kSmoothWhy, "Lambert diffuse and the ambient term alone, per pixel",
                  dielectric(1.5f, 0.0f)),
        quad_case("anisotropy/strength-1",
                  "anisotropy 1 along the tangent (alpha 1 along it, 0.09 across), light 20 "
                  "degrees off the normal",
                  0.002, kSmoothWhy, "the anisotropic GGX lobe in double, per pixel",
                  anisotropic(1.0f)),
        quad_case("iridescence/thickness-0",
                  "a thin film of factor 1 and thickness 0 nm (the film's IOR fades to air)", 0.002,
                  kSmoothWhy, "the bare surface's BRDF in double, per pixel",
                  [] {
                      QuadShading q = dielectric(1.5f);
                      q.iridescence_without_thickness = 1.0f;
                      return q;
                  }()),
        quad_case("specular/colour-1000",
                  "a specular colour of 1000: F0 = 0.04 x 1000 clamped to 1", 0.002, kSmoothWhy,
                  "F0 = 1 (the clamp), per pixel", dielectric(1.5f, 1.0f, glm::vec3(1000.0f))),
    };
}

}  // namespace texel::report
