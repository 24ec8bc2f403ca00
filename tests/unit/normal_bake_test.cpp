// scene::bake_normals (texel bake-normals): HIGH's normals in LOW's tangent frame as the
// renderer rebuilds it, padding past the islands, determinism, and every refusal.

#include <gtest/gtest.h>

#include <cmath>

#include "scene/bvh.hpp"
#include "scene/normal_bake.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"

namespace texel::scene {
namespace {

// A plane through (0, 0.05, 0) with unit normal `h`, 6 units wide: two triangles wound
// counter-clockwise seen from the side `h` points to, whose corners all carry `h`.
Mesh tilted_plane(const glm::vec3& h) {
    const glm::vec3 u = glm::normalize(
        glm::cross(h, glm::abs(h.z) < 0.9f ? glm::vec3(0, 0, 1) : glm::vec3(1, 0, 0)));
    const glm::vec3 w = glm::cross(u, h);
    const glm::vec3 c(0.0f, 0.05f, 0.0f);
    Mesh m;
    for (const glm::vec2 k :
         {glm::vec2(-3, -3), glm::vec2(3, -3), glm::vec2(3, 3), glm::vec2(-3, 3)}) {
        m.vertices.push_back({c + k.x * u + k.y * w, h, glm::vec2(0.0f)});
    }
    m.indices = {0, 2, 1, 0, 3, 2};
    return m;
}

glm::vec3 decoded(const image::Image& map, std::uint32_t x, std::uint32_t y) {
    return glm::vec3(map.get(x, y, 0), map.get(x, y, 1), map.get(x, y, 2)) * 2.0f - 1.0f;
}

// The quad's tangent frame: t = +x (s grows with x), n = +y, b = cross(n, t) = -z (t grows
// with z, so up the image is -z). A plane tilted towards +x reads (sin a, 0, cos a); one
// tilted towards -z (up the image) reads (0, sin a, cos a): green is up, as glTF says.
TEST(NormalBake, ATiltedPlaneBakesItsNormalInLowsFrame) {
    const Mesh low = generate_tangents(make_quad(2.0f, {0.0f, 0.0f}, {1.0f, 1.0f}));
    const float a = 0.3f;
    const struct {
        glm::vec3 h, expected;
    } cases[] = {{{std::sin(a), std::cos(a), 0.0f}, {std::sin(a), 0.0f, std::cos(a)}},
                 {{0.0f, std::cos(a), -std::sin(a)}, {0.0f, std::sin(a), std::cos(a)}}};
    for (const auto& c : cases) {
        BakeOptions options;
        options.size = 32;
        options.cage = 1.0;
        BakeStats stats;
        auto map = bake_normals(tilted_plane(c.h), low, options, &stats);
        ASSERT_TRUE(map.ok()) << map.error().message;
        EXPECT_EQ(stats.covered, 32u * 32u);
        EXPECT_EQ(stats.missed, 0u);
        for (std::uint32_t y = 0; y < 32; y += 5) {
            for (std::uint32_t x = 0; x < 32; x += 5) {
                const glm::vec3 n = decoded(*map, x, y);
                EXPECT_NEAR(n.x, c.expected.x, 1e-5) << x << "," << y;
                EXPECT_NEAR(n.y, c.expected.y, 1e-5) << x << "," << y;
                EXPECT_NEAR(n.z, c.expected.z, 1e-5) << x << "," << y;
            }
        }
    }
}

// An island in the middle of the map: `padding` rings around it take its value (the map is
// flat inside, so the padding must be too, exactly), and the texels beyond are (0, 0, 1).
TEST(NormalBake, PaddingFillsPastTheIslandAndTheRestIsFlat) {
    const Mesh low = generate_tangents(make_quad(2.0f, {0.25f, 0.25f}, {0.75f, 0.75f}));
    const float a = 0.4f;
    BakeOptions options;
    options.size = 64;
    options.cage = 2.0;
    options.padding = 4;
    BakeStats stats;
    auto map = bake_normals(tilted_plane({std::sin(a), std::cos(a), 0.0f}), low, options, &stats);
    ASSERT_TRUE(map.ok()) << map.error().message;
    // The quad's uv span [0.25, 0.75] holds the centres of texels 16..47.
    EXPECT_EQ(stats.covered, 32u * 32u);
    EXPECT_EQ(stats.padded, 40u * 40u - 32u * 32u);
    for (const std::uint32_t x : {12u, 14u, 30u, 51u}) {
        EXPECT_NEAR(decoded(*map, x, 30).x, std::sin(a), 1e-5) << x;
    }
    for (const std::uint32_t x : {0u, 11u, 52u, 63u}) {
        EXPECT_EQ(decoded(*map, x, 30), glm::vec3(0.0f, 0.0f, 1.0f)) << x;
    }
    options.padding = 0;
    map = bake_normals(tilted_plane({std::sin(a), std::cos(a), 0.0f}), low, options, &stats);
    ASSERT_TRUE(map.ok());
    EXPECT_EQ(stats.padded, 0u);
    EXPECT_EQ(decoded(*map, 15, 30), glm::vec3(0.0f, 0.0f, 1.0f));
}

// A fine sphere onto a coarse flat one: the decoded normals are unit length, lean from the
// face's normal by no more than the face's corners do from its centre, and the map is the
// same on one thread and on several.
TEST(NormalBake, ASphereOntoFlatFacesIsUnitAndTheSameOnAnyThreads) {
    Mesh low = make_triangle_atlas(make_icosphere(1.0f, 1), 0.04f);
    set_face_normals(low);
    const Mesh high = make_icosphere(1.0f, 4);
    BakeOptions options;
    options.size = 128;
    options.cage = 0.2;
    options.threads = 1;
    BakeStats stats;
    auto one = bake_normals(high, low, options, &stats);
    ASSERT_TRUE(one.ok()) << one.error().message;
    EXPECT_EQ(stats.missed, 0u);
    EXPECT_EQ(stats.high_triangles, 5120u);
    EXPECT_EQ(stats.low_triangles, 80u);
    options.threads = 2;
    auto two = bake_normals(high, low, options);
    ASSERT_TRUE(two.ok());
    EXPECT_TRUE(*one == *two);
    // The corners of the once-subdivided icosahedron's faces lie at most ~20 degrees from
    // their face's normal; the fine sphere's normals (5120 triangles) not much further.
    const float cos_bound = std::cos(glm::radians(24.0f));
    for (std::uint32_t y = 0; y < 128; ++y) {
        for (std::uint32_t x = 0; x < 128; ++x) {
            const glm::vec3 n = decoded(*one, x, y);
            ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
            EXPECT_NEAR(glm::length(n), 1.0f, 2e-3f);
            EXPECT_GE(n.z, cos_bound) << x << "," << y;
        }
    }
}

// Zero-area and NaN triangles in LOW and HIGH, HIGH without normals and LOW without usable
// tangents give finite maps; the flat texels are where no frame or no normal exists.
TEST(NormalBake, DegenerateTrianglesAndNormalsGiveFiniteMaps) {
    Mesh low = generate_tangents(make_quad(2.0f, {0.0f, 0.0f}, {1.0f, 1.0f}));
    const auto base = static_cast<std::uint32_t>(low.vertices.size());
    for (int k = 0; k < 3; ++k) {  // zero area in texture space and in space
        low.vertices.push_back({glm::vec3(0.5f), glm::vec3(0, 1, 0), glm::vec2(0.5f)});
        low.tangents.push_back(glm::vec4(1, 0, 0, 1));
    }
    low.indices.insert(low.indices.end(), {base, base + 1, base + 2});
    Mesh high = tilted_plane({0.0f, 1.0f, 0.0f});
    for (Vertex& v : high.vertices) {
        v.normal = glm::vec3(0.0f);  // face normals instead
    }
    high.vertices.push_back({glm::vec3(NAN), glm::vec3(NAN), glm::vec2(0.0f)});
    high.indices.insert(high.indices.end(), {0, 1, 4});
    BakeOptions options;
    options.size = 16;
    options.cage = 1.0;
    auto map = bake_normals(high, low, options);
    ASSERT_TRUE(map.ok()) << map.error().message;
    for (std::uint32_t y = 0; y < 16; ++y) {
        for (std::uint32_t x = 0; x < 16; ++x) {
            const glm::vec3 n = decoded(*map, x, y);
            EXPECT_NEAR(n.z, 1.0f, 1e-5) << x << "," << y;
        }
    }
}

TEST(NormalBake, RefusalsSayWhatIsWrong) {
    const Mesh low = generate_tangents(make_quad(2.0f, {0.0f, 0.0f}, {1.0f, 1.0f}));
    const Mesh high = tilted_plane({0.0f, 1.0f, 0.0f});
    auto message = [](const Result<image::Image>& r) {
        return r.ok() ? std::string("(no error)") : r.error().message;
    };
    BakeOptions o;
    o.size = 16;
    o.cage = 1.0;
    EXPECT_NE(message(bake_normals(Mesh{}, low, o)).find("HIGH has no triangles"),
              std::string::npos);
    EXPECT_NE(message(bake_normals(high, Mesh{}, o)).find("LOW has no triangles"),
              std::string::npos);
    Mesh flat_uv = low;
    for (Vertex& v : flat_uv.vertices) {
        v.uv = glm::vec2(0.3f);
    }
    EXPECT_NE(message(bake_normals(high, flat_uv, o)).find("no triangle of LOW covers a texel"),
              std::string::npos);
    BakeOptions uv1 = o;
    uv1.uv_set = 1;
    EXPECT_NE(message(bake_normals(high, low, uv1)).find("LOW has no TEXCOORD_1"),
              std::string::npos);
    BakeOptions tight = o;
    tight.cage = 0.01;  // HIGH lies 0.05 above
    const std::string m = message(bake_normals(high, low, tight));
    EXPECT_NE(m.find("256 of 256 texels of LOW find no surface of HIGH"), std::string::npos) << m;
    EXPECT_NE(m.find("the farthest is 0.05 away"), std::string::npos) << m;
    BakeOptions big = o;
    big.size = 16384;
    EXPECT_NE(message(bake_normals(high, low, big)).find("outside 16..8192"), std::string::npos);
    BakeOptions nan_cage = o;
    nan_cage.cage = NAN;
    EXPECT_NE(message(bake_normals(high, low, nan_cage)).find("cage"), std::string::npos);
}

// The hierarchy finds the nearest of stacked triangles from either side and honours the
// distance it is given.
TEST(NormalBake, TheHierarchyFindsTheNearestHitWithinReach) {
    std::vector<TriangleBvh::Corners> tris;
    for (int k = 0; k < 40; ++k) {
        const double z = 1.0 + 0.5 * k;
        tris.push_back({glm::dvec3(-1, -1, z), glm::dvec3(1, -1, z), glm::dvec3(0, 1, z)});
    }
    const TriangleBvh bvh(tris);
    RayHit hit;
    ASSERT_TRUE(bvh.intersect(glm::dvec3(0, 0, 21), glm::dvec3(0, 0, -1), hit));
    EXPECT_NEAR(hit.t, 0.5, 1e-12);  // the triangle at z = 20.5
    EXPECT_EQ(hit.triangle, 39u);
    RayHit short_reach;
    short_reach.t = 0.4;
    EXPECT_FALSE(bvh.intersect(glm::dvec3(0, 0, 21), glm::dvec3(0, 0, -1), short_reach));
    RayHit up;
    ASSERT_TRUE(bvh.intersect(glm::dvec3(0.1, 0.1, 0), glm::dvec3(0, 0, 1), up));
    EXPECT_EQ(up.triangle, 0u);
    EXPECT_NEAR(up.t, 1.0, 1e-12);
}

}  // namespace
}  // namespace texel::scene
