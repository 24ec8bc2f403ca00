#include <gtest/gtest.h>

#include <cmath>

#include "scene/primitives.hpp"
#include "scene/tangents.hpp"

namespace texel::scene {
namespace {

void expect_unit_and_orthogonal(const Mesh& m) {
    ASSERT_EQ(m.tangents.size(), m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        const glm::vec3 t(m.tangents[i]);
        ASSERT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z)) << i;
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f) << i;
        EXPECT_NEAR(glm::dot(t, m.vertices[i].normal), 0.0f, 1e-5f) << i;
        EXPECT_TRUE(m.tangents[i].w == 1.0f || m.tangents[i].w == -1.0f);
    }
}

// Two quads side by side in the xy-plane facing +z; the right one's s runs backwards
// (a mirrored texture, as on a symmetric model).
Mesh mirrored_pair() {
    Mesh m;
    const glm::vec3 n{0, 0, 1};
    m.vertices = {{{0, 0, 0}, n, {0, 1}}, {{1, 0, 0}, n, {1, 1}}, {{1, 1, 0}, n, {1, 0}},
                  {{0, 1, 0}, n, {0, 0}}, {{2, 0, 0}, n, {0, 1}}, {{2, 1, 0}, n, {0, 0}}};
    // Left quad 0-1-2-3, right quad 1-4-5-2 (shares the edge 1-2).
    m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    return m;
}

TEST(Tangents, PlaneFollowsTheSDirection) {
    const Mesh m = generate_tangents(make_plane(2.0f, 1.0f));
    expect_unit_and_orthogonal(m);
    for (const glm::vec4& t : m.tangents) {
        // make_plane: s grows along +x; t grows along +z while the normal is +y.
        EXPECT_NEAR(t.x, 1.0f, 1e-6f);
        EXPECT_EQ(t.w, m.tangents.front().w);
    }
}

// A quad as glTF lays it out (s right, t down the image, normal +z): T = +x and w = +1,
// so the shader's bitangent cross(N, T) * w = +y is the image's up, where a normal map's
// green channel points.
TEST(Tangents, GltfQuadIsRightHandedWithTheBitangentUpTheImage) {
    Mesh m;
    const glm::vec3 n{0, 0, 1};
    m.vertices = {{{0, 1, 0}, n, {0, 0}},
                  {{0, 0, 0}, n, {0, 1}},
                  {{1, 0, 0}, n, {1, 1}},
                  {{1, 1, 0}, n, {1, 0}}};
    m.indices = {0, 1, 2, 0, 2, 3};
    const Mesh out = generate_tangents(m);
    for (const glm::vec4& t : out.tangents) {
        EXPECT_NEAR(t.x, 1.0f, 1e-6f);
        EXPECT_EQ(t.w, 1.0f);
        EXPECT_NEAR((glm::cross(n, glm::vec3(t)) * t.w).y, 1.0f, 1e-6f);
    }
}

TEST(Tangents, MirroredQuadSplitsTheSeamAndFlipsHandedness) {
    TangentStats stats;
    const Mesh m = generate_tangents(mirrored_pair(), &stats);
    expect_unit_and_orthogonal(m);
    EXPECT_EQ(stats.split_vertices, 2u) << "the two shared seam vertices";
    EXPECT_EQ(m.vertices.size(), 8u);
    int left = 0, right = 0;
    for (std::size_t t = 0; t < m.indices.size(); t += 3) {
        const glm::vec4 a = m.tangents[m.indices[t]];
        for (int k = 1; k < 3; ++k) {
            EXPECT_EQ(m.tangents[m.indices[t + k]], a) << "one tangent per side";
        }
        const bool is_right = t >= 6;
        EXPECT_NEAR(a.x, is_right ? -1.0f : 1.0f, 1e-6f);
        EXPECT_EQ(a.w, is_right ? -m.tangents[m.indices[0]].w : m.tangents[m.indices[0]].w);
        (is_right ? right : left)++;
    }
    EXPECT_EQ(left, 2);
    EXPECT_EQ(right, 2);
}

TEST(Tangents, DegenerateUvsFallBackWithoutNan) {
    Mesh m = mirrored_pair();
    for (Vertex& v : m.vertices) {
        v.uv = {0.5f, 0.5f};
    }
    m.vertices.push_back({{5, 5, 5}, {0, 0, 1}, {0, 0}});  // and a zero-area triangle
    m.indices.insert(m.indices.end(), {6, 6, 6});
    TangentStats stats;
    const Mesh t = generate_tangents(m, &stats);
    expect_unit_and_orthogonal(t);
    EXPECT_EQ(stats.degenerate_triangles, 5u);
    EXPECT_EQ(stats.fallback_vertices, t.vertices.size());
}

TEST(Tangents, SphereMatchesTheAnalyticTangent) {
    // make_uv_sphere: s grows with the longitude phi, P = (sin th sin phi, cos th, sin th cos phi),
    // so dP/ds points along (cos phi, 0, -sin phi) everywhere off the poles.
    const Mesh m = generate_tangents(make_uv_sphere(1.0f, 64, 32));
    expect_unit_and_orthogonal(m);
    // Seam vertices (s = 0 and s = 1 are separate vertices, as in MikkTSpace, which does not
    // weld across different texture coordinates) only see triangles on one side, so their
    // tangent leans by up to half a slice (pi / 64 ~ 0.049).
    double worst = 0.0, worst_seam = 0.0;
    for (std::size_t i = 0; i < m.vertices.size(); ++i) {
        const glm::vec3 p = m.vertices[i].position;
        if (std::fabs(p.y) > 0.95f) {
            continue;  // near the poles the direction of s is ill-defined
        }
        const double phi = std::atan2(p.x, p.z);
        const glm::dvec3 want(std::cos(phi), 0.0, -std::sin(phi));
        const double d = glm::length(glm::dvec3(glm::vec3(m.tangents[i])) - want);
        const bool seam = m.vertices[i].uv.x == 0.0f || m.vertices[i].uv.x == 1.0f;
        (seam ? worst_seam : worst) = std::max(seam ? worst_seam : worst, d);
        EXPECT_EQ(m.tangents[i].w, m.tangents.front().w);
    }
    std::printf(
        "[tangents] sphere: worst deviation from the analytic tangent %.5f (seam vertices %.4f)\n",
        worst, worst_seam);
    EXPECT_LT(worst, 2e-3);  // measured 0.0012, at the rows next to |y| = 0.95
    EXPECT_LT(worst_seam, 0.05);
}

}  // namespace
}  // namespace texel::scene
