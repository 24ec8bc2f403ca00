#pragma once
// The mathematics of image-based lighting for the metallic-roughness BRDF
// (shaders/include/pbr.glsl; shaders/include/ibl.glsl mirrors what the shaders use):
//
//  - GGX importance sampling: Hammersley points mapped to half vectors about +Z with the
//    density D(h) (n.h); a reflected direction l = 2 (v.h) h - v then has the density
//    p(l) = D(h) (n.h) / (4 v.h).
//  - The split sum (Karis 2013): the specular integral of the BRDF times the radiance is
//    approximated by (the radiance convolved with the GGX lobe about the reflection
//    vector, assuming n = v = r) times (the BRDF's own integral, f0 A + B: the "BRDF
//    table" of (n.v, roughness)).
//  - Irradiance from real spherical harmonics of bands 0..2 (Ramamoorthi and Hanrahan
//    2001): E(n) = sum over l, m of A_l w_l L_lm Y_lm(n), A = (pi, 2 pi / 3, pi / 4), w the
//    window (kShWindow).
//
// Roughness is perceptual roughness, clamped below to kMinRoughness as the shading does
// (alpha = roughness^2).

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace texel::math {

inline constexpr double kMinRoughness = 0.045;
double ggx_alpha(double roughness);

// n unit directions spread evenly over the sphere (a Fibonacci lattice), from +Y down.
std::vector<glm::dvec3> sphere_points(std::uint32_t n);
// Rec. 709 luminance of linear rgb.
inline double luminance(glm::dvec3 c) {
    return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
}

// Point i of n of the Hammersley set in [0, 1)^2 (radical inverse in base 2).
glm::dvec2 hammersley(std::uint32_t i, std::uint32_t n);
// A GGX half vector about +Z for `xi` (tangent space).
glm::dvec3 ggx_half_vector(glm::dvec2 xi, double alpha);
double ggx_distribution(double n_dot_h, double alpha);
// Smith height-correlated visibility V = G / (4 n.l n.v).
double smith_visibility(double n_dot_v, double n_dot_l, double alpha);
// D V of the anisotropic GGX lobe (KHR_materials_anisotropy as
// shaders/include/materials/anisotropy.glsl has it): alpha mix(alpha, 1, strength^2) along
// the unit tangent t, alpha across it (b = n x t), Smith's height-correlated visibility
// with the two, n.h clamped to 0.001.
double anisotropic_ggx(double strength, double alpha, glm::dvec3 n, glm::dvec3 t, glm::dvec3 v,
                       glm::dvec3 l);
// A unit vector's orthonormal frame: the world direction of tangent-space `t` about `n`.
glm::dvec3 from_tangent_space(glm::dvec3 t, glm::dvec3 n);

// The split sum's second factor: integral of the specular BRDF (Fresnel replaced by
// f0 A + B) times n.l over the hemisphere, for n.v and roughness, by `samples` GGX
// samples. A + B <= 1.
glm::dvec2 brdf_integral(double n_dot_v, double roughness, std::uint32_t samples);

// The table of brdf_integral at n.v = i / (size - 1), roughness = j / (size - 1) (row j):
// its corners are exact end points. A lookup at (x, y) reads texel coordinates
// (x (size - 1) + 1/2) / size, as the shader does.
struct BrdfTable {
    std::uint32_t size = 0;
    std::vector<glm::vec2> values;  // size x size, row-major by roughness
    // Bilinear, as the GPU samples it.
    glm::dvec2 lookup(double n_dot_v, double roughness) const;
};
BrdfTable make_brdf_table(std::uint32_t size, std::uint32_t samples);

// Real spherical harmonics, bands 0..2, in the order (0,0) (1,-1) (1,0) (1,1) (2,-2)
// (2,-1) (2,0) (2,1) (2,2) for unit d = (x, y, z).
std::array<double, 9> sh_basis(glm::dvec3 d);
using ShCoefficients = std::array<glm::dvec3, 9>;  // radiance L_lm per colour channel
// The band window. A point light's band-limited irradiance, 1 + 2 w1 x + (5/8) w2 (3x^2 - 1)
// (x = cosine to the light, relative to its band-0 term), rings below zero opposite the
// light without a window (minimum -0.158 at x = -8/15); it stays >= 0 exactly when
// w1^2 <= (15 w2 / 8)(1 - 5 w2 / 8). Of the windows that keep it >= 0, (1, 0.86, 0.89) is
// the closest to the true clamped cosine (least squares over the sphere). Every
// environment is a positive sum of point lights, so its windowed irradiance is >= 0 too.
// The window is applied only as strongly as an environment needs (sh_window_strength): a
// smooth environment keeps its unwindowed (more accurate) irradiance.
inline constexpr std::array<double, 3> kShWindow = {1.0, 0.86, 0.89};
inline constexpr std::array<double, 3> kShNoWindow = {1.0, 1.0, 1.0};
// The window of strength t in [0, 1]: 1 - t (1 - kShWindow) per band.
std::array<double, 3> sh_window(double strength);
// The least strength (to 1/64) at which the irradiance's luminance is >= 0 in 2562
// directions spread over the sphere; 0 when the unwindowed irradiance already is.
double sh_window_strength(const ShCoefficients& c);
// The irradiance at normal n from the coefficients (with `window`).
glm::dvec3 sh_irradiance(const ShCoefficients& c, glm::dvec3 n,
                         const std::array<double, 3>& window = kShWindow);
// The coefficients the shader evaluates: E(n) = sum_i k_i basis_i(n), with A_l and the
// window folded in.
std::array<glm::vec4, 9> sh_irradiance_terms(const ShCoefficients& c,
                                             const std::array<double, 3>& window = kShWindow);

}  // namespace texel::math
