#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>

#include "scene/builtin_scenes.hpp"
#include "scene/primitives.hpp"

namespace texel::scene {
namespace {

// Sum over triangles of (b - a) x (c - a) . n_face_average: positive when every triangle
// winds counter-clockwise seen from the side its normals point to.
void expect_outward_ccw(const Mesh& m) {
    ASSERT_EQ(m.indices.size() % 3, 0u);
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
        const Vertex& a = m.vertices[m.indices[i]];
        const Vertex& b = m.vertices[m.indices[i + 1]];
        const Vertex& c = m.vertices[m.indices[i + 2]];
        const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
        const glm::vec3 n = a.normal + b.normal + c.normal;
        ASSERT_GT(glm::dot(face, n), 0.0f) << m.name << " triangle " << i / 3;
    }
}

void expect_finite_unit_normals(const Mesh& m) {
    for (const Vertex& v : m.vertices) {
        ASSERT_TRUE(std::isfinite(v.position.x) && std::isfinite(v.position.y) &&
                    std::isfinite(v.position.z));
        ASSERT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
        ASSERT_TRUE(v.uv.x >= 0.0f && v.uv.y >= 0.0f);
    }
}

TEST(Primitives, SphereIsClosedOutwardAndSeamDuplicated) {
    const Mesh m = make_uv_sphere(2.0f, 16, 8);
    EXPECT_EQ(m.vertices.size(), 17u * 9u);
    // Two triangles per quad, minus one per quad in the two pole rows.
    EXPECT_EQ(m.indices.size() / 3, 16u * 8u * 2u - 2u * 16u);
    expect_outward_ccw(m);
    expect_finite_unit_normals(m);
    for (const Vertex& v : m.vertices) {
        EXPECT_NEAR(glm::length(v.position), 2.0f, 1e-5f);
    }
    // Seam: the first and last vertex of a row share a position but not s.
    EXPECT_EQ(m.vertices[17 * 4].position, m.vertices[17 * 4 + 16].position);
    EXPECT_EQ(m.vertices[17 * 4].uv.x, 0.0f);
    EXPECT_EQ(m.vertices[17 * 4 + 16].uv.x, 1.0f);
    // No triangle spans more than one slice in s: nothing smears across the seam.
    for (std::size_t i = 0; i < m.indices.size(); i += 3) {
        float lo = 1.0f, hi = 0.0f;
        for (int k = 0; k < 3; ++k) {
            lo = std::min(lo, m.vertices[m.indices[i + k]].uv.x);
            hi = std::max(hi, m.vertices[m.indices[i + k]].uv.x);
        }
        EXPECT_LE(hi - lo, 1.0f / 16.0f + 1e-6f);
    }
}

TEST(Primitives, SphereTextureOriginIsTopLeft) {
    const Mesh m = make_uv_sphere(1.0f, 8, 4);
    EXPECT_EQ(m.vertices.front().uv.y, 0.0f);
    EXPECT_EQ(m.vertices.front().position.y, 1.0f);  // north pole at t = 0
    EXPECT_EQ(m.vertices.back().uv.y, 1.0f);
    EXPECT_EQ(m.vertices.back().position.y, -1.0f);
}

TEST(Primitives, CubeAndPlaneWindOutward) {
    const Mesh cube = make_cube(1.0f);
    EXPECT_EQ(cube.vertices.size(), 24u);
    EXPECT_EQ(cube.indices.size(), 36u);
    expect_outward_ccw(cube);
    expect_finite_unit_normals(cube);
    const Mesh plane = make_plane(4.0f, 2.0f);
    expect_outward_ccw(plane);
    EXPECT_EQ(plane.vertices[2].uv, glm::vec2(2.0f, 2.0f));
}

TEST(BuiltinScenes, AllNamesBuildAndUnknownNamesListTheKnownOnes) {
    for (const std::string& name : builtin_scene_names()) {
        auto s = make_builtin_scene(name);
        ASSERT_TRUE(s.ok()) << name;
        EXPECT_FALSE(s->instances.empty());
        EXPECT_GT(s->bounds().radius(), 0.0f);
    }
    auto bad = make_builtin_scene("teapot");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("builtin:teapot"), std::string::npos);
    EXPECT_NE(bad.error().message.find("builtin:sphere"), std::string::npos);
}

}  // namespace
}  // namespace texel::scene

namespace texel::scene {
namespace {

// Half the diagonal of a 1e19-unit box: squaring its extent overflowed float to infinity
// and the automatic camera framed nothing.
TEST(Bounds, RadiusStaysFiniteAt1e19Units) {
    const Bounds b{glm::vec3(-1e19f), glm::vec3(1e19f)};
    EXPECT_NEAR(b.radius() / 1e19f, std::sqrt(3.0f), 1e-5f);
    EXPECT_EQ(Bounds{}.radius(), 0.0f);
    const Bounds unit{glm::vec3(-1.0f), glm::vec3(1.0f)};
    EXPECT_NEAR(unit.radius(), std::sqrt(3.0f), 1e-6f);
}

}  // namespace
}  // namespace texel::scene
