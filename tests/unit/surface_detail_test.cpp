// Bump mapping's perturbed normal against the true normal of the displaced surface (finite
// differences), the sign of the lecture's last term, the surface-gradient form, and the
// exact parallax hit against a closed form.

#include <gtest/gtest.h>

#include <cmath>

#include "image/height_to_normal.hpp"
#include "math/surface_detail.hpp"
#include "scene/displacement.hpp"
#include "scene/primitives.hpp"

namespace texel {
namespace {

// A cylinder of radius 2 about z, u the angle, v the height; displaced by
// d = 0.01 sin(3u) cos(2v) along its outward normal.
glm::dvec3 cylinder(double u, double v, double d) {
    const double r = 2.0 + d;
    return {r * std::cos(u), r * std::sin(u), v};
}
double height(double u, double v) {
    return 0.01 * std::sin(3.0 * u) * std::cos(2.0 * v);
}
glm::dvec3 displaced(double u, double v) {
    return cylinder(u, v, height(u, v));
}

TEST(SurfaceDetail, BumpNormalMatchesTheDisplacedSurface) {
    const double e = 1e-6;
    double worst = 0.0, worst_wrong_sign = 0.0;
    for (double u = 0.1; u < 6.2; u += 0.37) {
        for (double v = -1.0; v < 1.0; v += 0.29) {
            // The true normal: finite differences of the displaced surface.
            const glm::dvec3 du = (displaced(u + e, v) - displaced(u - e, v)) / (2.0 * e);
            const glm::dvec3 dv = (displaced(u, v + e) - displaced(u, v - e)) / (2.0 * e);
            const glm::dvec3 truth = glm::normalize(glm::cross(du, dv));
            // The formula from the undisplaced surface and the height's derivatives.
            const glm::dvec3 p_u = (cylinder(u + e, v, 0) - cylinder(u - e, v, 0)) / (2.0 * e);
            const glm::dvec3 p_v = (cylinder(u, v + e, 0) - cylinder(u, v - e, 0)) / (2.0 * e);
            const double d_u = (height(u + e, v) - height(u - e, v)) / (2.0 * e);
            const double d_v = (height(u, v + e) - height(u, v - e)) / (2.0 * e);
            const glm::dvec3 n = glm::normalize(math::bump_normal(p_u, p_v, d_u, d_v));
            worst = std::max(worst, std::acos(std::min(1.0, glm::dot(n, truth))));
            // The notes' version, + d_v (n x P_u):
            const glm::dvec3 nn = glm::normalize(glm::cross(p_u, p_v));
            const glm::dvec3 wrong = glm::normalize(
                glm::cross(p_u, p_v) + d_u * glm::cross(nn, p_v) + d_v * glm::cross(nn, p_u));
            worst_wrong_sign =
                std::max(worst_wrong_sign, std::acos(std::min(1.0, glm::dot(wrong, truth))));
            // The surface-gradient form is the same normal.
            const glm::dvec3 g =
                glm::normalize(math::bump_normal_surface_gradient(p_u, p_v, d_u, d_v));
            EXPECT_LT(glm::length(g - n), 1e-12);
        }
    }
    // First order in d: the dropped d * n_u term is 0.01 / 2 of the slope here (measured
    // 8.3e-5 rad); the wrong sign is off by twice the v slope (0.02 rad).
    EXPECT_LT(worst, 2e-4);
    EXPECT_GT(worst_wrong_sign, 0.01);
}

TEST(SurfaceDetail, MirroredParameterisationGivesTheSameNormal) {
    // u running the other way (a mirrored chart): P_u and d_u both flip and N = P_u x P_v
    // points the other way; the tilt the height gives is the same world direction.
    const glm::dvec3 p_u(1, 0, 0), p_v(0, 1, 0);
    const glm::dvec3 a = math::bump_normal_surface_gradient(p_u, p_v, 0.3, -0.2);
    const glm::dvec3 b = math::bump_normal_surface_gradient(-p_u, p_v, -0.3, -0.2);
    EXPECT_LT(glm::length(a - glm::dvec3(-0.3, 0.2, 1.0)), 1e-15);
    EXPECT_LT(glm::length(b - glm::dvec3(-0.3, 0.2, -1.0)), 1e-15);
    EXPECT_EQ(math::bump_normal({1, 0, 0}, {2, 0, 0}, 1, 1), glm::dvec3(0.0));
}

TEST(SurfaceDetail, ViewInTextureUsesTheDualBasis) {
    // A sheared chart: P_u = (1, 0, 0), P_v = (1, 1, 0): a view along +x moves u by 1 per
    // unit and v by 0.
    const glm::dvec3 v =
        math::view_in_texture({1, 0, 0}, {1, 1, 0}, glm::normalize(glm::dvec3(1, 0, 1)));
    EXPECT_NEAR(v.x, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(v.y, 0.0, 1e-15);
    EXPECT_NEAR(v.z, std::sqrt(0.5), 1e-15);
}

TEST(SurfaceDetail, ParallaxHitOfALinearRampIsClosedForm) {
    // h(u, v) = u on [0, 1]: depth below the top is s (1 - u). Entering at u0 with the view
    // tilted along +u by (a, 0, c): u(t) = u0 - a/c t; the hit solves t = s (1 - u(t)).
    const double s = 0.1, a = 0.6, c = 0.8, u0 = 0.5;
    const glm::dvec2 hit =
        math::parallax_hit([](glm::dvec2 uv) { return uv.x; }, {u0, 0.5}, {a, 0.0, c}, s);
    const double t = s * (1.0 - u0) / (1.0 - s * a / c);
    EXPECT_NEAR(hit.x, u0 - a / c * t, 1e-10);
    EXPECT_NEAR(hit.y, 0.5, 1e-15);
    // Scale 0: no offset; a view straight down: none either.
    EXPECT_EQ(math::parallax_hit([](glm::dvec2) { return 0.3; }, {0.2, 0.7}, {0.5, 0, 0.5}, 0.0),
              glm::dvec2(0.2, 0.7));
    EXPECT_EQ(math::parallax_hit([](glm::dvec2) { return 0.3; }, {0.2, 0.7}, {0, 0, 1}, 0.1),
              glm::dvec2(0.2, 0.7));
}

TEST(SurfaceDetail, EdgeFactorsAgreeOnBothSidesOfAnEdge) {
    // The same edge listed either way round gives the same factor, bit for bit, for
    // awkward coordinates too.
    const glm::vec2 pts[] = {
        {0.1f, 0.7f}, {255.9f, 3.3f}, {1e-3f, 1e4f}, {-17.25f, 0.001f}, {123.456f, 78.9f}};
    for (const glm::vec2& a : pts) {
        for (const glm::vec2& b : pts) {
            for (float px : {0.25f, 1.0f, 7.3f}) {
                EXPECT_EQ(math::tess_edge_factor(a, b, px, 64.0f),
                          math::tess_edge_factor(b, a, px, 64.0f));
            }
        }
    }
    EXPECT_EQ(math::tess_edge_factor({0, 0}, {0, 0}, 8.0f, 16.0f), 1.0f);
    EXPECT_EQ(math::tess_edge_factor({0, 0}, {1e6f, 0}, 8.0f, 16.0f), 16.0f);
    EXPECT_FLOAT_EQ(math::tess_edge_factor({0, 0}, {40, 0}, 8.0f, 16.0f), 5.0f);
}

TEST(SurfaceDetail, DisplacementWeightsVanishOnSeamsAndHardEdges) {
    // Every vertex of the cube is on a hard edge: neither displaced nor curved. The
    // sphere's seam column and poles are UV seams, its other vertices are not; the seams
    // keep their curve (the same normals on both sides).
    for (glm::vec2 w : scene::displacement_weights(scene::make_cube(1.0f))) {
        EXPECT_EQ(w, glm::vec2(0.0f));
    }
    const scene::Mesh sphere = scene::make_uv_sphere(1.0f, 16, 8);
    const std::vector<glm::vec2> w = scene::displacement_weights(sphere);
    std::size_t zero = 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const glm::vec2 uv = sphere.vertices[i].uv;
        const bool seam = uv.x == 0.0f || uv.x == 1.0f || uv.y == 0.0f || uv.y == 1.0f;
        EXPECT_EQ(w[i].x, seam ? 0.0f : 1.0f) << "vertex " << i << " uv " << uv.x << "," << uv.y;
        EXPECT_EQ(w[i].y, 1.0f) << "vertex " << i;
        zero += w[i].x == 0.0f;
    }
    EXPECT_GT(zero, 0u);
}

TEST(SurfaceDetail, HeightToNormalOfARampIsItsSlope) {
    // h = x / 8 across 8 texels (wrapping aside): dh/du = 1 per texture width. With scale
    // 0.5 the surface rises 0.5 over the width: n = (-0.5, 0, 1) normalised; +Y is 0 (no v
    // slope), encoded n * 0.5 + 0.5.
    image::Image ramp(8, 4, 1, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 4; ++y) {
        for (std::uint32_t x = 0; x < 8; ++x) {
            ramp.set(x, y, 0, x / 8.0f);
        }
    }
    const image::Image n = image::height_to_normal(ramp, 0.5f);
    const double len = std::sqrt(1.25);
    EXPECT_NEAR(n.get(3, 1, 0), -0.5 / len * 0.5 + 0.5, 1.0 / 255.0);
    EXPECT_NEAR(n.get(3, 1, 1), 0.5, 1.0 / 255.0);
    EXPECT_NEAR(n.get(3, 1, 2), 1.0 / len * 0.5 + 0.5, 1.0 / 255.0);
    // A v ramp (h growing down the image) tilts the normal towards +Y (up the image).
    image::Image down(4, 8, 1, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 8; ++y) {
        for (std::uint32_t x = 0; x < 4; ++x) {
            down.set(x, y, 0, y / 8.0f);
        }
    }
    EXPECT_GT(image::height_to_normal(down, 0.5f).get(1, 3, 1), 0.6f);
    // Scale 0: flat.
    EXPECT_NEAR(image::height_to_normal(ramp, 0.0f).get(3, 1, 2), 1.0, 1.0 / 255.0);
}

}  // namespace
}  // namespace texel
