#pragma once
// Brute-force integrals over an environment image in double precision: every source texel
// is a patch of constant radiance with its exact solid angle (equirectangular rows:
// (2 pi / W)(cos theta0 - cos theta1); cube-face texels: the signed-area formula of the
// face's projected square). The references of image-based lighting (texel report ibl, the
// closed-form tests) and the spherical-harmonic projection are built on them.

#include <glm/glm.hpp>

#include <vector>

#include "image/environment_image.hpp"
#include "math/ibl_math.hpp"

namespace texel::image {

struct EnvironmentTexel {
    glm::dvec3 direction;  // unit, world space (turned by the environment's rotation)
    double solid_angle;
    glm::dvec3 radiance;   // scaled by the environment's intensity
};

// Every texel of `env` as world-space patches: world direction d sees the image's
// direction R_y(-rotation) d (scene::Environment's convention). The solid angles sum to 4 pi.
std::vector<EnvironmentTexel> environment_texels(const EnvironmentImage& env,
                                                 double rotation_deg = 0.0,
                                                 double intensity = 1.0);

// The projection onto bands 0..2: L_lm = sum L(d) Y_lm(d) dOmega.
math::ShCoefficients project_sh(const std::vector<EnvironmentTexel>& texels);
// Mean radiance over the sphere.
glm::dvec3 mean_radiance(const std::vector<EnvironmentTexel>& texels);

// Irradiance at normal n: sum L max(n.l, 0) dOmega (exact, cosine-weighted).
glm::dvec3 exact_irradiance(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n);
// Specular radiance towards v from a surface with normal n: sum L f(v, l) n.l dOmega, f the
// GGX specular BRDF of shaders/include/pbr.glsl (Schlick Fresnel with f0, Smith
// height-correlated visibility), roughness clamped like the shading.
glm::dvec3 exact_specular(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n,
                          glm::dvec3 v, double roughness, glm::dvec3 f0);
// The split sum's first factor computed exactly: the radiance weighted by D(h) n.l about
// r with n = v = r (the prefiltered map's ideal value at direction r).
glm::dvec3 exact_prefiltered(const std::vector<EnvironmentTexel>& texels, glm::dvec3 r,
                             double roughness);

}  // namespace texel::image
