#pragma once
// Brute-force integrals over an environment image in double precision: every source texel
// is a patch of constant radiance with its exact solid angle (equirectangular rows:
// (2 pi / W)(cos theta0 - cos theta1); cube-face texels: the signed-area formula of the
// face's projected square). The references of image-based lighting (texel report ibl, the
// closed-form tests) and the spherical-harmonic projection are built on them.

#include <glm/glm.hpp>

#include <array>
#include <functional>
#include <vector>

#include "image/environment_image.hpp"
#include "math/ibl_math.hpp"

namespace texel::image {

struct EnvironmentTexel {
    glm::dvec3 direction;  // unit, world space (turned by the environment's rotation)
    double solid_angle;
    glm::dvec3 radiance;  // scaled by the environment's intensity
    // The texel's corners (unit, world space; (s0 t0), (s1 t0), (s0 t1), (s1 t1)): a lobe
    // narrower than the texel is integrated over sub-patches between them.
    std::array<glm::vec3, 4> corners;
};

// Calls `fn` for every texel without keeping them (the renderer's projection of a large
// environment); `corners` false leaves EnvironmentTexel::corners unset (faster).
void for_each_texel(const EnvironmentImage& env, double rotation_deg, double intensity,
                    const std::function<void(const EnvironmentTexel&)>& fn, bool corners = true);

// Every texel of `env` as world-space patches (equirectangular rows at their solid-angle
// centroid's height, cube texels at their centre's direction): world direction d sees the image's
// direction R_y(-rotation) d (scene::Environment's convention). The solid angles sum to 4 pi.
std::vector<EnvironmentTexel> environment_texels(const EnvironmentImage& env,
                                                 double rotation_deg = 0.0, double intensity = 1.0);

// The projection onto bands 0..2: L_lm = sum L(d) Y_lm(d) dOmega.
math::ShCoefficients project_sh(const std::vector<EnvironmentTexel>& texels);
// The same streamed over the image, with the mean radiance.
struct ShProjection {
    math::ShCoefficients sh{};
    glm::dvec3 mean{0.0};
};
ShProjection project_sh(const EnvironmentImage& env, double rotation_deg, double intensity);
// Irradiance E(n) = sum L max(n.l, 0) dOmega at the centre direction of every texel of a
// size^2 cube (RGBA F32 faces, Vulkan's order and orientation, alpha 1): the diffuse light
// of image-based lighting, exact where 9 spherical-harmonic coefficients ring (a studio's
// key light: SH9 puts 22% too much on the side facing away from it and 29% too little
// below). The source texels are gathered first into 128 x 64 latitude-longitude bins, each
// its power and its power-weighted mean direction (a sun keeps its direction), so the cost
// is the bins, not the source's size; rows are shared among `threads` (0: the hardware's).
std::array<Image, 6> irradiance_cube(const EnvironmentImage& env, double rotation_deg,
                                     double intensity, std::uint32_t size,
                                     std::uint32_t threads = 0);

// Mean radiance over the sphere.
glm::dvec3 mean_radiance(const std::vector<EnvironmentTexel>& texels);

// Irradiance at normal n: sum L max(n.l, 0) dOmega (exact, cosine-weighted).
glm::dvec3 exact_irradiance(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n);
// Specular radiance towards v from a surface with normal n: sum L f(v, l) n.l dOmega, f the
// GGX specular BRDF of shaders/include/pbr.glsl (Schlick Fresnel with f0, Smith
// height-correlated visibility), roughness clamped like the shading. Texels near the lobe
// are split into up to 64 x 64 sub-patches, finer than the lobe, so a mirror-like lobe
// narrower than a texel is still integrated over the texel it falls in.
glm::dvec3 exact_specular(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n, glm::dvec3 v,
                          double roughness, glm::dvec3 f0);
// The whole metallic-roughness BRDF of shaders/include/pbr.glsl (f0 = mix(0.04, base,
// metallic); diffuse (1 - F)(1 - metallic) base / pi; specular F D V) times the radiance
// and n.l, summed like exact_specular: the reference a split-sum shading approximates.
// The specular part is scaled by the multiple-scattering energy the shading adds
// (shaders/include/ibl.glsl): 1 + F_avg E_ms / (1 - F_avg E_ms), E_ms = 1 - (A + B) of
// math::brdf_integral at this n.v and roughness, F_avg = f0 + (1 - f0) / 21. The single
// scattering is summed; the multiple scattering is that model's, not a random walk.
glm::dvec3 exact_radiance(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n, glm::dvec3 v,
                          glm::dvec3 base, double metallic, double roughness);

// True when exact_specular's sub-patches cannot resolve the lobe (a near-mirror seen at a
// grazing angle: the lobe's width across the plane of incidence shrinks with n.v), so
// sampled_specular is the reference there.
bool specular_lobe_unresolved(double texel_angle, double n_dot_v, double roughness);
// The same integral by importance sampling: `samples` GGX half vectors (Hammersley), each
// reflected direction reading the texel it falls in (nearest: the environment as constant
// patches, exactly the function exact_specular sums).
glm::dvec3 sampled_specular(const EnvironmentImage& env, glm::dvec3 n, glm::dvec3 v,
                            double roughness, glm::dvec3 f0, std::uint32_t samples);

// The split sum's first factor computed exactly: the radiance weighted by D(h) n.l about
// r with n = v = r (the prefiltered map's ideal value at direction r).
glm::dvec3 exact_prefiltered(const std::vector<EnvironmentTexel>& texels, glm::dvec3 r,
                             double roughness);

}  // namespace texel::image
