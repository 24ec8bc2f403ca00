#include <gtest/gtest.h>

#include <cmath>

#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "scene/uv_distortion.hpp"
#include "scene/uv_generation.hpp"

namespace texel::scene {
namespace {

using math::Intermediate;
using math::ProjectionMethod;

constexpr Intermediate kIntermediates[] = {Intermediate::Cylinder, Intermediate::Sphere,
                                           Intermediate::Box};
constexpr ProjectionMethod kMethods[] = {ProjectionMethod::IntermediateNormal,
                                         ProjectionMethod::ObjectNormal,
                                         ProjectionMethod::Centroid};

double span(const Mesh& m, std::size_t tri, int c) {
    double lo = 1e30, hi = -1e30;
    for (int k = 0; k < 3; ++k) {
        const double v = m.vertices[m.indices[tri * 3 + k]].uv[c];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    return hi - lo;
}

TEST(UvGeneration, SphereMappingOfASphereHasNoSmearedTriangles) {
    const Mesh sphere = make_uv_sphere(1.0f, 32, 16);
    UvGenerationStats stats;
    const Mesh m = generate_uvs(sphere, Intermediate::Sphere, ProjectionMethod::Centroid, &stats);
    ASSERT_EQ(m.indices.size(), sphere.indices.size());
    EXPECT_GT(stats.seam_triangles, 0u) << "the sphere has a seam column to unwrap";
    EXPECT_GT(stats.pole_triangles, 0u) << "and pole vertices with an undefined azimuth";
    EXPECT_GT(m.vertices.size(), sphere.vertices.size());
    // Every triangle spans a small part of the texture in both coordinates.
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
        ASSERT_LT(span(m, t, 0), 0.1) << "triangle " << t;
        ASSERT_LT(span(m, t, 1), 0.1) << "triangle " << t;
    }
    // Positions and normals are carried over unchanged.
    for (std::size_t i = 0; i < m.indices.size(); ++i) {
        EXPECT_EQ(m.vertices[m.indices[i]].position, sphere.vertices[sphere.indices[i]].position);
    }
}

TEST(UvGeneration, WithoutTheFixesTheSeamWouldSmear) {
    // The same per-vertex values taken as they are: some triangle spans nearly the whole
    // texture. This is what the unwrapping repairs.
    const Mesh sphere = make_uv_sphere(1.0f, 32, 16);
    const math::TwoPartMapping mapping =
        fit_mapping(sphere, Intermediate::Cylinder, ProjectionMethod::Centroid);
    double worst = 0.0;
    for (std::size_t i = 0; i < sphere.indices.size(); i += 3) {
        double lo = 1, hi = 0;
        for (int k = 0; k < 3; ++k) {
            const Vertex& v = sphere.vertices[sphere.indices[i + k]];
            const double s = mapping.map(glm::dvec3(v.position), glm::dvec3(v.normal)).uv.x;
            lo = std::min(lo, s);
            hi = std::max(hi, s);
        }
        worst = std::max(worst, hi - lo);
    }
    EXPECT_GT(worst, 0.9);
    const Mesh fixed = generate_uvs(sphere, Intermediate::Cylinder, ProjectionMethod::Centroid);
    for (std::size_t t = 0; t < fixed.indices.size() / 3; ++t) {
        ASSERT_LT(span(fixed, t, 0), 0.1) << "triangle " << t;
    }
}

TEST(UvGeneration, BoxKeepsEachTriangleOnOneFace) {
    const Mesh sphere = make_uv_sphere(1.0f, 24, 12);
    UvGenerationStats stats;
    const Mesh m =
        generate_uvs(sphere, Intermediate::Box, ProjectionMethod::IntermediateNormal, &stats);
    EXPECT_GT(stats.face_triangles, 0u);
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
        ASSERT_LT(span(m, t, 0), 0.5) << "triangle " << t;
        ASSERT_LT(span(m, t, 1), 0.5) << "triangle " << t;
    }
}

TEST(UvGeneration, EveryCombinationOnEveryObjectIsFinite) {
    for (const Mesh& object : {make_uv_sphere(1.0f, 24, 12), make_cube(1.5f),
                               make_torus(1.0f, 0.4f, 32, 16), make_blob(48, 24)}) {
        for (Intermediate im : kIntermediates) {
            for (ProjectionMethod pm : kMethods) {
                const Mesh m = generate_uvs(object, im, pm);
                for (const Vertex& v : m.vertices) {
                    ASSERT_TRUE(std::isfinite(v.uv.x) && std::isfinite(v.uv.y))
                        << object.name << " " << math::intermediate_name(im) << " "
                        << math::projection_method_name(pm);
                }
                const UvDistortion d = measure_uv_distortion(m);
                EXPECT_TRUE(std::isfinite(d.area_mean) && std::isfinite(d.angle_max));
            }
        }
    }
}

TEST(UvDistortion, SingularValuesOfKnownMatrices) {
    double s1, s2;
    singular_values_2x2(3, 0, 0, 2, s1, s2);
    EXPECT_NEAR(s1, 3, 1e-12);
    EXPECT_NEAR(s2, 2, 1e-12);
    singular_values_2x2(0, -2, 5, 0, s1, s2);  // rotation-scaled
    EXPECT_NEAR(s1, 5, 1e-12);
    EXPECT_NEAR(s2, 2, 1e-12);
    singular_values_2x2(1, 1, 1, 1, s1, s2);  // rank 1
    EXPECT_NEAR(s1, 2, 1e-12);
    EXPECT_NEAR(s2, 0, 1e-12);
}

TEST(UvDistortion, UndistortedPlaneAndStretchedPlane) {
    Mesh plane = make_plane(2.0f, 1.0f);
    UvDistortion d = measure_uv_distortion(plane);
    EXPECT_EQ(d.triangles, 2u);
    EXPECT_NEAR(d.area_max, 1.0, 1e-6);
    EXPECT_NEAR(d.angle_max, 1.0, 1e-6);
    // Stretch s by 3 on one triangle only: area and angle distortion appear.
    plane.vertices[2].uv.x *= 3.0f;
    d = measure_uv_distortion(plane);
    EXPECT_GT(d.angle_max, 2.0);
    EXPECT_GT(d.area_max, 1.2);
}

TEST(UvDistortion, CollapsedUvsAreCountedNotInfinite) {
    Mesh plane = make_plane(2.0f, 1.0f);
    for (Vertex& v : plane.vertices) {
        v.uv = {0.5f, 0.5f};
    }
    const UvDistortion d = measure_uv_distortion(plane);
    EXPECT_EQ(d.degenerate, 2u);
    EXPECT_TRUE(std::isfinite(d.area_max));
}

TEST(UvDistortion, SphereOnSphereIsConformalOnlyAtTheEquator) {
    // Latitude/longitude mapping: texel density grows toward the poles; at the equator the
    // map is nearly conformal after aspect correction, so the mean angle distortion stays
    // moderate while the maximum (at the poles) is large.
    const Mesh m = generate_uvs(make_uv_sphere(1.0f, 48, 24), Intermediate::Sphere,
                                ProjectionMethod::Centroid);
    const UvDistortion d = measure_uv_distortion(m);
    EXPECT_GT(d.angle_max, d.angle_mean);
    EXPECT_GT(d.area_max, 2.0);
    EXPECT_EQ(d.degenerate, 0u);
}

TEST(Primitives, TorusAndBlobAreClosedAndOutward) {
    for (const Mesh& m : {make_torus(1.0f, 0.4f, 24, 12), make_blob(32, 16)}) {
        ASSERT_EQ(m.indices.size() % 3, 0u);
        double volume = 0.0;  // divergence theorem: positive for outward winding
        for (std::size_t i = 0; i < m.indices.size(); i += 3) {
            const glm::dvec3 a(m.vertices[m.indices[i]].position);
            const glm::dvec3 b(m.vertices[m.indices[i + 1]].position);
            const glm::dvec3 c(m.vertices[m.indices[i + 2]].position);
            volume += glm::dot(a, glm::cross(b, c)) / 6.0;
            const glm::dvec3 face = glm::cross(b - a, c - a);
            const glm::dvec3 n = glm::dvec3(m.vertices[m.indices[i]].normal);
            EXPECT_GE(glm::dot(face, n), -1e-9) << m.name << " triangle " << i / 3;
        }
        EXPECT_GT(volume, 0.0) << m.name;
    }
    // The torus volume is 2 pi^2 R r^2 (a polygonal one slightly less).
    const Mesh t = make_torus(1.0f, 0.4f, 128, 64);
    double v = 0.0;
    for (std::size_t i = 0; i < t.indices.size(); i += 3) {
        v += glm::dot(glm::dvec3(t.vertices[t.indices[i]].position),
                      glm::cross(glm::dvec3(t.vertices[t.indices[i + 1]].position),
                                 glm::dvec3(t.vertices[t.indices[i + 2]].position))) /
             6.0;
    }
    EXPECT_NEAR(v, 2.0 * M_PI * M_PI * 0.16, 0.01);
}

}  // namespace
}  // namespace texel::scene

namespace texel::scene {
namespace {

TEST(UvDistortion, WeightedPercentiles) {
    // Half the weight at 1, a quarter at 2, a quarter at 100.
    std::vector<std::pair<double, double>> v = {{100.0, 1.0}, {1.0, 2.0}, {2.0, 1.0}};
    EXPECT_EQ(weighted_percentile(v, 0.5), 1.0);
    EXPECT_EQ(weighted_percentile(v, 0.6), 2.0);
    EXPECT_EQ(weighted_percentile(v, 0.95), 100.0);
    std::vector<std::pair<double, double>> empty;
    EXPECT_EQ(weighted_percentile(empty, 0.5), 1.0);
}

TEST(UvDistortion, OneSliverMovesTheMaxNotTheMedian) {
    // A unit quad of two triangles mapped 1:1, plus a sliver triangle whose UVs stretch
    // 1000x along one direction.
    Mesh m;
    m.vertices = {{{0, 0, 0}, {0, 0, 1}, {0, 0}},        {{1, 0, 0}, {0, 0, 1}, {1, 0}},
                  {{1, 1, 0}, {0, 0, 1}, {1, 1}},        {{0, 1, 0}, {0, 0, 1}, {0, 1}},
                  {{2, 0, 0}, {0, 0, 1}, {2, 0}},        {{2.01f, 0, 0}, {0, 0, 1}, {12, 0}},
                  {{2, 0.01f, 0}, {0, 0, 1}, {2, 0.01f}}};
    m.indices = {0, 1, 2, 0, 2, 3, 4, 5, 6};
    const UvDistortion d = measure_uv_distortion(m);
    EXPECT_GT(d.angle_max, 500.0);
    EXPECT_NEAR(d.angle_median, 1.0, 1e-6);
    EXPECT_NEAR(d.angle_p95, 1.0, 1e-6);
}

}  // namespace
}  // namespace texel::scene

namespace texel::scene {
namespace {

// Two-part mapping met normal-mapped glTF models ("needs one tangent per vertex"): the
// duplicates a fix makes carry every optional stream of their vertex, and a mesh whose
// material reads its normal map on TEXCOORD_0 gets tangents of the new coordinates.
TEST(UvGeneration, OptionalStreamsFollowTheDuplicatesAndTangentsTheNewCoordinates) {
    Mesh sphere = generate_tangents(make_uv_sphere(1.0f, 12, 6));
    for (std::size_t i = 0; i < sphere.vertices.size(); ++i) {
        sphere.uv1.emplace_back(static_cast<float>(i), 0.5f);
        sphere.colors.emplace_back(0.25f, 0.5f, static_cast<float>(i), 1.0f);
    }
    UvGenerationStats stats;
    const Mesh mapped = generate_uvs(sphere, math::Intermediate::Box,
                                     math::ProjectionMethod::IntermediateNormal, &stats);
    EXPECT_GT(stats.added_vertices, 0u);
    ASSERT_EQ(mapped.uv1.size(), mapped.vertices.size());
    ASSERT_EQ(mapped.colors.size(), mapped.vertices.size());
    ASSERT_EQ(mapped.tangents.size(), mapped.vertices.size());
    for (std::size_t i = 0; i < mapped.vertices.size(); ++i) {
        // Each vertex kept its original's streams: its index rides in uv1.x and colour.b.
        const auto original = static_cast<std::size_t>(mapped.uv1[i].x);
        ASSERT_LT(original, sphere.vertices.size());
        EXPECT_EQ(mapped.colors[i].b, static_cast<float>(original));
        EXPECT_EQ(mapped.vertices[i].position, sphere.vertices[original].position);
        EXPECT_EQ(mapped.tangents[i], sphere.tangents[original]);
    }
    Scene scene;
    scene.meshes.push_back(sphere);
    Material m;
    m.normal_texture = 0;
    scene.materials.push_back(m);
    scene.instances.push_back({0, 0, glm::mat4(1.0f)});
    apply_uv_mapping(scene, math::Intermediate::Box, math::ProjectionMethod::IntermediateNormal);
    const Mesh& out = scene.meshes[0];
    ASSERT_EQ(out.tangents.size(), out.vertices.size());
    EXPECT_EQ(out.tangents, generate_tangents(mapped).tangents);
}

}  // namespace
}  // namespace texel::scene
