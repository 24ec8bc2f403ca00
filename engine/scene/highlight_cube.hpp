#pragma once
// Highlights from a light cube map (the lecture's "specular highlights" use of cube maps):
// the specular lobes of every distant light baked into a cube indexed by the reflected view
// vector R, so that shading is one lookup instead of a loop over lights; with it a small
// Lambert irradiance cube indexed by the normal N for the diffuse term.
//
// The lobe as a function of R: for a light in direction L at angle theta from R, the half
// vector of the mirror configuration (L in the plane of N and V) makes angle theta / 2
// with N, so N.H = cos(theta / 2) = sqrt((1 + R.L) / 2):
//   Blinn-Phong exponent s:  f = (s + 8) / 8 * ((1 + R.L) / 2)^(s / 2)  (the normalised
//     lobe lit.frag evaluates per light), energy over the sphere (s + 8) / 8 * 8 pi / (s + 2);
//   GGX roughness r (alpha = r^2, r clamped to [0.045, 1] as pbr.glsl does):
//     f = D_GGX(sqrt((1 + R.L) / 2)), energy 4 (D integrates to 1 against N.H over the
//     half vectors, and d omega_L = 4 N.H d omega_H).
// The map is exact for lights in the plane of N and V and wrong out of it (real Blinn and
// GGX lobes stretch at grazing angles); the shader multiplies by N.L taken at the lobe's
// peak (N.L = N.R) and, for GGX, Fresnel and visibility at N.L = N.V. Lights are distant:
// a point or spot light becomes the direction and radiance it has at the scene's centre.
// One map holds one lobe (one exponent or roughness).
//
// Each texel stores the lobe at its centre direction, the light's texels scaled so that
// their sum weighted by solid angle is the lobe's exact energy; a lobe too narrow for the
// texels (its sampled energy under a quarter of the exact one: an exponent near infinity,
// roughness near 0) puts its energy into the four texels around L (bilinear weights,
// divided by each texel's solid angle), so highlights never vanish and never grow without
// bound as the lobe sharpens. Values are float: a sharp lobe in a 512^2 map reaches about
// 4e5 (beyond half floats). Baked on the CPU, face by face on up to six threads,
// deterministic (per-face sums in double, added in face order).

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

enum class LobeKind : std::uint8_t { BlinnPhong, Ggx };
struct HighlightLobe {
    LobeKind kind = LobeKind::BlinnPhong;
    float parameter = 32.0f;  // Blinn-Phong exponent, or GGX perceptual roughness
    bool operator==(const HighlightLobe&) const = default;
};
// The lobe a material's highlights use (Shading::BlinnPhong: its shininess; metallic-
// roughness: its roughness factor).
HighlightLobe material_lobe(const Material& m);

// The lobe's value for cos(angle between R and L), and its integral over the sphere.
double lobe_value(const HighlightLobe& lobe, double cos_theta);
double lobe_energy(const HighlightLobe& lobe);

struct DistantLight {
    glm::dvec3 direction{0.0, 1.0, 0.0};  // unit, towards the light
    glm::dvec3 radiance{0.0};             // colour * intensity, falloff and cone at the centre
};
// The scene's first kMaxLights lights as seen from `centre` (lights.glsl's falloff, range
// window and cone), skipping those that give nothing there.
std::vector<DistantLight> distant_lights(const std::vector<Light>& lights, glm::vec3 centre);

struct HighlightCube {
    // Faces in Vulkan's layer order, RGBA F32 (alpha 1), size^2 and diffuse_size^2.
    std::array<image::Image, 6> specular;
    std::array<image::Image, 6> diffuse;
    std::uint32_t splatted = 0;  // lights whose lobe was too narrow and was splatted
    double bake_ms = 0.0;
};
// size and diffuse_size at least 1.
HighlightCube bake_highlight_cube(const std::vector<DistantLight>& lights,
                                  const HighlightLobe& lobe, std::uint32_t size,
                                  std::uint32_t diffuse_size);

// The solid angle of texel (x, y) of a size^2 cube face.
double cube_texel_solid_angle(std::uint32_t x, std::uint32_t y, std::uint32_t size);

}  // namespace texel::scene
