// The light cube map's bake (scene/highlight_cube.hpp): lobes and their energies, texel
// solid angles, energy kept at every size and sharpness, lights on face edges and
// corners, no lights, distant lights from point and spot lights.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "math/environment_math.hpp"
#include "scene/highlight_cube.hpp"

namespace texel::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The sum over the cube of value x solid angle, per channel 0.
double cube_energy(const std::array<image::Image, 6>& faces) {
    const std::uint32_t size = faces[0].width();
    double sum = 0.0;
    for (const image::Image& f : faces) {
        for (std::uint32_t y = 0; y < size; ++y) {
            for (std::uint32_t x = 0; x < size; ++x) {
                EXPECT_TRUE(std::isfinite(f.get(x, y, 0)));
                sum += f.get(x, y, 0) * cube_texel_solid_angle(x, y, size);
            }
        }
    }
    return sum;
}

TEST(HighlightCube, TexelSolidAnglesCoverTheSphere) {
    for (std::uint32_t size : {1u, 7u, 64u}) {
        double sum = 0.0;
        for (std::uint32_t y = 0; y < size; ++y) {
            for (std::uint32_t x = 0; x < size; ++x) {
                sum += cube_texel_solid_angle(x, y, size);
            }
        }
        EXPECT_NEAR(sum * 6.0, 4.0 * kPi, 1e-9) << size;
    }
}

TEST(HighlightCube, LobeEnergiesAreTheIntegralsOfTheLobes) {
    const HighlightLobe lobes[] = {{LobeKind::BlinnPhong, 1.0f},   {LobeKind::BlinnPhong, 32.0f},
                                   {LobeKind::BlinnPhong, 500.0f}, {LobeKind::Ggx, 0.2f},
                                   {LobeKind::Ggx, 0.5f},          {LobeKind::Ggx, 1.0f}};
    for (const HighlightLobe& lobe : lobes) {
        // 2 pi * integral over cos theta, by Simpson's rule on a fine grid (the lobes are
        // smooth in cos theta; the sharpest needs many points near 1).
        const int n = 200000;
        double sum = 0.0;
        for (int i = 0; i <= n; ++i) {
            const double mu = -1.0 + 2.0 * i / n;
            const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            sum += w * lobe_value(lobe, mu);
        }
        const double integral = 2.0 * kPi * sum * (2.0 / n) / 3.0;
        EXPECT_NEAR(integral, lobe_energy(lobe), 1e-4 * lobe_energy(lobe))
            << static_cast<int>(lobe.kind) << " " << lobe.parameter;
    }
}

TEST(HighlightCube, EveryLightKeepsItsEnergyAtEverySizeAndSharpness) {
    // Face centre, a face edge, a cube corner, and a direction in general position.
    const glm::dvec3 dirs[] = {{0, 0, 1},
                               glm::normalize(glm::dvec3(1, 1, 0)),
                               glm::normalize(glm::dvec3(1, 1, 1)),
                               glm::normalize(glm::dvec3(-0.3, 0.5, 0.8))};
    const HighlightLobe lobes[] = {{LobeKind::BlinnPhong, 8.0f},
                                   {LobeKind::BlinnPhong, 256.0f},
                                   {LobeKind::BlinnPhong, 1e7f},  // exponent -> infinity
                                   {LobeKind::Ggx, 0.6f},
                                   {LobeKind::Ggx, 0.0f}};  // roughness 0 (clamped to 0.045)
    for (std::uint32_t size : {4u, 16u, 64u}) {
        for (const HighlightLobe& lobe : lobes) {
            for (const glm::dvec3& d : dirs) {
                const HighlightCube c = bake_highlight_cube({{d, glm::dvec3(1.0)}}, lobe, size, 8);
                const double e = cube_energy(c.specular);
                EXPECT_NEAR(e, lobe_energy(lobe), 1e-4 * lobe_energy(lobe))
                    << "size " << size << " lobe " << lobe.parameter << " dir " << d.x << "," << d.y
                    << "," << d.z;
                // The brightest texel is on the face the light's direction selects.
                const math::CubeCoord cc = math::cube_coord(d);
                float best = -1.0f;
                std::uint32_t best_face = 9;
                for (std::uint32_t f = 0; f < 6; ++f) {
                    for (std::uint32_t y = 0; y < size; ++y) {
                        for (std::uint32_t x = 0; x < size; ++x) {
                            if (c.specular[f].get(x, y, 0) > best) {
                                best = c.specular[f].get(x, y, 0);
                                best_face = f;
                            }
                        }
                    }
                }
                // Lights on an edge or corner are shared by faces; only in general
                // position does the face have to match.
                if (d.z > 0.7 && d.x < 0.0) {
                    EXPECT_EQ(best_face, cc.face);
                }
                EXPECT_TRUE(std::isfinite(best));
            }
        }
    }
}

TEST(HighlightCube, SharpLobesAreSplattedInsteadOfLost) {
    const glm::dvec3 d = glm::normalize(glm::dvec3(0.2, 0.1, 1.0));
    const HighlightCube sharp =
        bake_highlight_cube({{d, glm::dvec3(1.0)}}, {LobeKind::BlinnPhong, 1e6f}, 16, 4);
    EXPECT_EQ(sharp.splatted, 1u);
    const HighlightCube wide =
        bake_highlight_cube({{d, glm::dvec3(1.0)}}, {LobeKind::BlinnPhong, 16.0f}, 16, 4);
    EXPECT_EQ(wide.splatted, 0u);
}

TEST(HighlightCube, NoLightsBakeBlackMaps) {
    const HighlightCube c = bake_highlight_cube({}, {LobeKind::Ggx, 0.3f}, 8, 4);
    for (std::uint32_t f = 0; f < 6; ++f) {
        for (std::uint32_t y = 0; y < 8; ++y) {
            for (std::uint32_t x = 0; x < 8; ++x) {
                EXPECT_EQ(c.specular[f].get(x, y, 0), 0.0f);
            }
        }
        EXPECT_EQ(c.diffuse[f].get(1, 1, 2), 0.0f);
    }
}

TEST(HighlightCube, IrradianceIsLambertOfEveryLight) {
    const std::vector<DistantLight> lights = {
        {{0, 0, 1}, glm::dvec3(2.0)}, {glm::normalize(glm::dvec3(1, 0, 1)), glm::dvec3(1.0)}};
    const HighlightCube c = bake_highlight_cube(lights, {LobeKind::BlinnPhong, 8.0f}, 4, 16);
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            const glm::dvec3 n =
                glm::normalize(math::cube_direction(4, {(x + 0.5) / 16, (y + 0.5) / 16}));
            double expected = 0.0;
            for (const DistantLight& l : lights) {
                expected += l.radiance.x * std::max(glm::dot(n, l.direction), 0.0);
            }
            EXPECT_NEAR(c.diffuse[4].get(x, y, 0), expected, 1e-5);
        }
    }
}

TEST(HighlightCube, BakesAreBitIdentical) {
    std::vector<DistantLight> lights;
    for (int i = 0; i < 16; ++i) {
        lights.push_back({glm::normalize(glm::dvec3(std::sin(i * 1.7), std::cos(i * 0.9),
                                                    std::sin(i * 0.4 + 1))),
                          glm::dvec3(0.1 * i, 0.2, 0.3)});
    }
    const HighlightCube a = bake_highlight_cube(lights, {LobeKind::BlinnPhong, 40.0f}, 32, 8);
    const HighlightCube b = bake_highlight_cube(lights, {LobeKind::BlinnPhong, 40.0f}, 32, 8);
    for (std::uint32_t f = 0; f < 6; ++f) {
        EXPECT_EQ(
            std::memcmp(a.specular[f].data(), b.specular[f].data(), a.specular[f].size_bytes()), 0);
    }
}

TEST(HighlightCube, PointAndSpotLightsBecomeTheirLightAtTheCentre) {
    Light point;
    point.type = LightType::Point;
    point.position = {0.0f, 2.0f, 0.0f};
    point.intensity = 8.0f;
    Light spot = point;
    spot.type = LightType::Spot;
    spot.direction = {0.0f, 1.0f, 0.0f};  // towards the light: aimed straight down at the centre
    Light aside = spot;
    aside.direction = {1.0f, 0.0f, 0.0f};  // aimed away: the centre is outside its cone
    Light directional;
    directional.direction = {0.0f, 0.0f, 2.0f};
    const std::vector<DistantLight> d =
        distant_lights({point, spot, aside, directional}, glm::vec3(0.0f));
    ASSERT_EQ(d.size(), 3u);
    EXPECT_NEAR(d[0].radiance.x, 2.0, 1e-9);  // 8 / 2^2
    EXPECT_NEAR(d[0].direction.y, 1.0, 1e-9);
    EXPECT_NEAR(d[1].radiance.x, 2.0, 1e-9);
    EXPECT_NEAR(d[2].direction.z, 1.0, 1e-9);
}

}  // namespace
}  // namespace texel::scene
