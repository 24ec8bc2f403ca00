// Two-part mapping: parameterisations, the notes' formulas checked, every degenerate case.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <glm/gtc/constants.hpp>

#include "math/two_part_mapping.hpp"

namespace texel::math {
namespace {

const Frame kIdentity{};

TwoPartMapping sphere(ProjectionMethod m, double r = 1.0) {
    return {Intermediate::Sphere, m, kIdentity, {r, 0, 0}};
}
TwoPartMapping cylinder(ProjectionMethod m, double r = 1.0, double h = 2.0) {
    return {Intermediate::Cylinder, m, kIdentity, {r, h, 0}};
}
TwoPartMapping box(ProjectionMethod m) {
    return {Intermediate::Box, m, kIdentity, {1, 1, 1}};
}

void expect_finite(const MapResult& r) {
    EXPECT_TRUE(std::isfinite(r.uv.x) && std::isfinite(r.uv.y)) << r.uv.x << ", " << r.uv.y;
}

TEST(Parameterisation, CylinderRoundTripsAndCoversTheHeight) {
    for (double s = 0.0; s < 1.0; s += 0.0625) {
        for (double t = 0.0; t <= 1.0; t += 0.125) {
            const glm::dvec3 p = cylinder_point(2.0, 3.0, {s, t});
            const glm::dvec2 st = cylinder_uv(3.0, p);
            EXPECT_NEAR(st.x, s, 1e-12);
            EXPECT_NEAR(st.y, t, 1e-12);
        }
    }
    // z = t h: t = 1 is the top of the cylinder (the notes' z = t/h would give 1/h).
    EXPECT_DOUBLE_EQ(cylinder_point(1.0, 3.0, {0.0, 1.0}).z, 3.0);
}

TEST(Parameterisation, SphereRoundTripsAwayFromThePoles) {
    for (double s = 0.03125; s < 1.0; s += 0.0625) {
        for (double t = 0.0; t < 1.0; t += 0.0625) {
            const glm::dvec3 p = sphere_point(1.5, {s, t});
            EXPECT_NEAR(glm::length(p), 1.5, 1e-12);
            bool pole = true;
            const glm::dvec2 st = sphere_uv(1.5, p, &pole);
            EXPECT_FALSE(pole);
            EXPECT_NEAR(st.x, s, 1e-12);
            EXPECT_NEAR(st.y, t, 1e-12);
        }
    }
}

TEST(Parameterisation, SpherePolesAreFiniteWithTheAzimuthMarkedUndefined) {
    for (double x : {1.0, -1.0}) {
        bool pole = false;
        const glm::dvec2 st = sphere_uv(1.0, {x, 0.0, 0.0}, &pole);
        EXPECT_TRUE(pole);
        EXPECT_EQ(st.x, x > 0 ? 0.0 : 1.0);
        EXPECT_EQ(st.y, 0.0);
    }
    // Rounding may put |x| a hair above r: acos stays defined.
    EXPECT_EQ(sphere_uv(1.0, {1.0 + 1e-15, 0.0, 0.0}).x, 0.0);
}

TEST(Parameterisation, NotesTFormulaIsHalfTheCircleAndUndefinedAtYZero) {
    // The notes' t = (atan(z/y)/pi + 1)/2 gives azimuths phi and phi + pi the same t ...
    for (double phi : {0.3, 1.0, 2.0}) {
        const double y1 = std::cos(phi), z1 = std::sin(phi);
        EXPECT_NEAR(notes_sphere_t(y1, z1), notes_sphere_t(-y1, -z1), 1e-12);
        // ... while the quadrant-correct form tells them apart by exactly one half.
        const double a = sphere_uv(1.0, {0.0, y1, z1}).y;
        const double b = sphere_uv(1.0, {0.0, -y1, -z1}).y;
        EXPECT_NEAR(std::fabs(a - b), 0.5, 1e-12);
    }
    // ... reaches only [1/4, 3/4] ...
    double lo = 1.0, hi = 0.0;
    for (double phi = -3.1; phi < 3.1; phi += 0.01) {
        const double t = notes_sphere_t(std::cos(phi), std::sin(phi));
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    }
    EXPECT_GE(lo, 0.25 - 1e-9);
    EXPECT_LE(hi, 0.75 + 1e-9);
    // ... and is 0/0 on the axis, where ours is defined.
    EXPECT_TRUE(std::isnan(notes_sphere_t(0.0, 0.0)));
    EXPECT_EQ(sphere_uv(1.0, {1.0, 0.0, 0.0}).y, 0.0);
}

TEST(Parameterisation, SeamIsContinuousOnTheCircle) {
    // Just either side of the seam: t close to 0 and close to 1, the same place modulo 1.
    const double eps = 1e-9;
    const double before = sphere_uv(1.0, {0.0, std::cos(-eps), std::sin(-eps)}).y;
    const double after = sphere_uv(1.0, {0.0, std::cos(eps), std::sin(eps)}).y;
    EXPECT_GT(before, 0.999);
    EXPECT_LT(after, 0.001);
    EXPECT_NEAR(std::fmod(before - after + 1.5, 1.0) - 0.5, 0.0, 1e-8);
    EXPECT_LT(sphere_uv(1.0, {0.0, 1.0, -0.0}).y, 1.0);  // -0.0 wraps to 0, never to 1
    EXPECT_LT(cylinder_uv(1.0, {1.0, -1e-300, 0.0}).x, 1.0);
}

TEST(Box, FacesAndOrientation) {
    const glm::dvec3 h{1, 2, 3};
    EXPECT_EQ(box_face(h, {0.9, 1.0, 1.0}), 0);  // 0.9 / 1 dominates 1/2 and 1/3
    EXPECT_EQ(box_face(h, {-0.2, 0.1, -2.9}), 5);
    EXPECT_EQ(box_face(h, {0.0, -2.0, 0.0}), 3);
    // Face centres map to the middle of the texture.
    for (int f = 0; f < 6; ++f) {
        glm::dvec3 c(0.0);
        c[f / 2] = f % 2 ? -h[f / 2] : h[f / 2];
        const glm::dvec2 uv = box_face_uv(h, f, c);
        EXPECT_NEAR(uv.x, 0.5, 1e-12);
        EXPECT_NEAR(uv.y, 0.5, 1e-12);
    }
    // +z face seen from outside: +x is to the right (s grows), +y is up (t shrinks).
    EXPECT_GT(box_face_uv(h, 4, {0.5, 0, 3}).x, 0.5);
    EXPECT_LT(box_face_uv(h, 4, {0, 1, 3}).y, 0.5);
}

TEST(SphereMethods, IntermediateNormalAndCentroidCoincide) {
    const glm::dvec3 p{0.3, -0.2, 0.5};
    const MapResult a = sphere(ProjectionMethod::IntermediateNormal).map(p, {1, 0, 0});
    const MapResult b = sphere(ProjectionMethod::Centroid).map(p, {0, 1, 0});
    EXPECT_NEAR(a.uv.x, b.uv.x, 1e-15);
    EXPECT_NEAR(a.uv.y, b.uv.y, 1e-15);
}

TEST(SphereMethods, ObjectNormalFollowsTheNormalFromInside) {
    const auto m = sphere(ProjectionMethod::ObjectNormal, 2.0);
    // Inside, normal along +y: meets the sphere at (0.5, sqrt(4 - 0.25), 0).
    const MapResult r = m.map({0.5, 0.0, 0.0}, {0.0, 3.0, 0.0});
    EXPECT_EQ(r.status, MapStatus::Ok);
    const glm::dvec2 expect = sphere_uv(2.0, {0.5, std::sqrt(3.75), 0.0});
    EXPECT_NEAR(r.uv.x, expect.x, 1e-14);
    EXPECT_NEAR(r.uv.y, expect.y, 1e-14);
    // Inward normal from inside: the positive root is on the far side, still ahead.
    const MapResult in = m.map({0.5, 0.0, 0.0}, {0.0, -1.0, 0.0});
    EXPECT_EQ(in.status, MapStatus::Ok);
    EXPECT_NEAR(in.uv.y, sphere_uv(2.0, {0.5, -1.0, 0.0}).y, 1e-14);
}

TEST(SphereMethods, OutsideBehindAndMissedAreDefined) {
    const auto m = sphere(ProjectionMethod::ObjectNormal);
    // Outside, pointing at the sphere: the nearest (entry) hit.
    const MapResult toward = m.map({3.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
    EXPECT_EQ(toward.status, MapStatus::Ok);
    EXPECT_NEAR(toward.uv.x, 0.0, 1e-12);
    // Outside, pointing away: the nearest intersection behind.
    const MapResult away = m.map({3.0, 0.0, 0.0}, {1.0, 0.0, 0.0});
    EXPECT_EQ(away.status, MapStatus::Behind);
    EXPECT_NEAR(away.uv.x, 0.0, 1e-12);
    // A line that misses: its closest point, projected; continuous with the tangent line.
    const MapResult miss = m.map({0.0, 1.0 + 1e-9, -5.0}, {0.0, 0.0, 1.0});
    EXPECT_EQ(miss.status, MapStatus::Missed);
    const MapResult graze = m.map({0.0, 1.0 - 1e-9, -5.0}, {0.0, 0.0, 1.0});
    EXPECT_EQ(graze.status, MapStatus::Ok);
    EXPECT_NEAR(miss.uv.x, graze.uv.x, 1e-4);
    // t is periodic and this tangent point sits on its seam: compare on the circle.
    const double dt = std::fabs(miss.uv.y - graze.uv.y);
    EXPECT_NEAR(std::min(dt, 1.0 - dt), 0.0, 1e-4);
}

TEST(SphereMethods, CentreAndZeroNormalFallBack) {
    const MapResult centre = sphere(ProjectionMethod::Centroid).map({0, 0, 0}, {0, 0, 1});
    EXPECT_EQ(centre.status, MapStatus::FallbackMethod);
    EXPECT_NEAR(centre.uv.x, 0.5, 1e-12);  // along the normal (0,0,1): the equator
    const MapResult zero_n = sphere(ProjectionMethod::ObjectNormal).map({0.2, 0.1, 0}, {0, 0, 0});
    EXPECT_EQ(zero_n.status, MapStatus::FallbackMethod);
    expect_finite(zero_n);
    const MapResult nothing = sphere(ProjectionMethod::ObjectNormal).map({0, 0, 0}, {0, 0, 0});
    EXPECT_TRUE(nothing.periodic_undefined);
    expect_finite(nothing);
}

TEST(CylinderMethods, AxisAndParallelNormalsAreDefined) {
    const MapResult on_axis =
        cylinder(ProjectionMethod::IntermediateNormal).map({0, 0, 1}, {0, 0, 1});
    EXPECT_TRUE(on_axis.periodic_undefined);
    EXPECT_NEAR(on_axis.uv.y, 0.5, 1e-12);
    // Normal along the axis never meets the side: radial projection instead.
    const MapResult parallel = cylinder(ProjectionMethod::ObjectNormal).map({0.5, 0, 1}, {0, 0, 1});
    EXPECT_EQ(parallel.status, MapStatus::FallbackMethod);
    EXPECT_NEAR(parallel.uv.x, 0.0, 1e-12);
    // Centroid rays steeper than the cylinder's corner leave through a cap: t stays in [0, 1].
    const MapResult steep = cylinder(ProjectionMethod::Centroid).map({0.01, 0, 1.9}, {0, 0, 1});
    EXPECT_DOUBLE_EQ(steep.uv.y, 1.0);
    const MapResult centroid_axis =
        cylinder(ProjectionMethod::Centroid).map({0, 0, 0.2}, {1, 0, 0});
    EXPECT_TRUE(centroid_axis.periodic_undefined);
    EXPECT_DOUBLE_EQ(centroid_axis.uv.y, 0.0);
}

TEST(CylinderMethods, ObjectNormalHitsTheSide) {
    const auto m = cylinder(ProjectionMethod::ObjectNormal, 1.0, 2.0);
    const MapResult r = m.map({0, 0, 1}, {0, 1, 1});  // on the axis, 45 degrees up
    EXPECT_EQ(r.status, MapStatus::Ok);
    EXPECT_NEAR(r.uv.x, 0.25, 1e-12);
    EXPECT_NEAR(r.uv.y, 1.0, 1e-12);  // z = 1 + 1 = 2 = h
}

TEST(BoxMethods, SlabsFromInsideOutsideAndMisses) {
    const auto m = box(ProjectionMethod::ObjectNormal);
    const MapResult inside = m.map({0.5, 0.0, 0.0}, {0.0, 1.0, 0.0});
    EXPECT_EQ(inside.face, 2);
    EXPECT_EQ(inside.status, MapStatus::Ok);
    const MapResult entering = m.map({0.0, 0.0, 5.0}, {0.0, 0.0, -1.0});
    EXPECT_EQ(entering.face, 4);
    const MapResult behind = m.map({0.0, 0.0, 5.0}, {0.0, 0.0, 1.0});
    EXPECT_EQ(behind.status, MapStatus::Behind);
    EXPECT_EQ(behind.face, 4);
    const MapResult missed = m.map({0.0, 3.0, 5.0}, {0.0, 0.0, -1.0});
    EXPECT_EQ(missed.status, MapStatus::Missed);
    expect_finite(missed);
    // Orthographic and centroid agree with the dominant axis.
    EXPECT_EQ(box(ProjectionMethod::IntermediateNormal).map({0.1, -0.9, 0.2}, {}).face, 3);
    EXPECT_EQ(box(ProjectionMethod::Centroid).map({0.1, -0.9, 0.2}, {}).face, 3);
}

TEST(BoxMethods, MapOnFaceExtendsThePlane) {
    const auto m = box(ProjectionMethod::IntermediateNormal);
    // A point beyond the +x face's edge keeps going in s instead of jumping faces.
    const MapResult r = m.map_on_face({0.9, 0.0, -1.5}, {1, 0, 0}, 0);
    EXPECT_GT(r.uv.x, 1.0);
    const MapResult c = box(ProjectionMethod::Centroid).map_on_face({-0.5, 0.0, 0.0}, {1, 0, 0}, 0);
    EXPECT_EQ(c.status, MapStatus::FallbackMethod);  // on the other side of the centre
}

TEST(AllMappings, NothingProducesNanOrInf) {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<std::pair<glm::dvec3, glm::dvec3>> inputs = {
        {{0, 0, 0}, {0, 0, 0}},         {{nan, 0, 0}, {1, 0, 0}},
        {{1, 2, 3}, {nan, nan, nan}},   {{inf, 0, 0}, {0, 1, 0}},
        {{1e300, 1e300, 0}, {1, 1, 1}}, {{1e-300, 0, 0}, {1e-300, 0, 0}},
        {{0, 0, 1}, {0, 0, 1e-200}},    {{1, 0, 0}, {-1, 0, 0}},
    };
    for (int i = 0; i < 500; ++i) {
        inputs.push_back({{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}});
    }
    for (Intermediate im : {Intermediate::Cylinder, Intermediate::Sphere, Intermediate::Box}) {
        for (ProjectionMethod pm : {ProjectionMethod::IntermediateNormal,
                                    ProjectionMethod::ObjectNormal, ProjectionMethod::Centroid}) {
            const TwoPartMapping m(im, pm, kIdentity, {1.0, 2.0, 1.5});
            for (const auto& [p, n] : inputs) {
                const MapResult r = m.map(p, n);
                ASSERT_TRUE(std::isfinite(r.uv.x) && std::isfinite(r.uv.y))
                    << intermediate_name(im) << " " << projection_method_name(pm) << " p " << p.x
                    << "," << p.y << "," << p.z << " n " << n.x << "," << n.y << "," << n.z;
                if (im == Intermediate::Box) {
                    for (int f = 0; f < 6; ++f) {
                        const MapResult rf = m.map_on_face(p, n, f);
                        ASSERT_TRUE(std::isfinite(rf.uv.x) && std::isfinite(rf.uv.y));
                    }
                }
            }
        }
    }
}

TEST(Fitting, FramesPutTheSeamAtTheBack) {
    const auto sph =
        TwoPartMapping::fitted(Intermediate::Sphere, ProjectionMethod::Centroid, {-1, -1, -1},
                               {1, 1, 1}, std::sqrt(3.0), std::sqrt(2.0));
    // The top of the object is the pole (s = 0); the front (+z) is half way round (t = 0.5).
    EXPECT_NEAR(sph.map({0, 1, 0}, {0, 1, 0}).uv.x, 0.0, 1e-12);
    EXPECT_NEAR(sph.map({0, 0, 1}, {0, 0, 1}).uv.y, 0.5, 1e-12);
    const auto cyl =
        TwoPartMapping::fitted(Intermediate::Cylinder, ProjectionMethod::IntermediateNormal,
                               {-1, 0, -1}, {1, 4, 1}, 2.0, std::sqrt(2.0));
    EXPECT_NEAR(cyl.map({0, 4, 1}, {0, 0, 1}).uv.x, 0.5, 1e-12);
    EXPECT_NEAR(cyl.map({0, 4, 1}, {0, 0, 1}).uv.y, 1.0, 1e-12);
    EXPECT_EQ(cyl.periodic_coordinate().value(), 0);
    EXPECT_EQ(sph.periodic_coordinate().value(), 1);
}

TEST(Parsing, NamesRoundTrip) {
    for (Intermediate i : {Intermediate::Cylinder, Intermediate::Sphere, Intermediate::Box}) {
        EXPECT_EQ(*parse_intermediate(intermediate_name(i)), i);
    }
    for (ProjectionMethod m : {ProjectionMethod::IntermediateNormal, ProjectionMethod::ObjectNormal,
                               ProjectionMethod::Centroid}) {
        EXPECT_EQ(*parse_projection_method(projection_method_name(m)), m);
    }
    EXPECT_FALSE(parse_intermediate("torus").ok());
    EXPECT_FALSE(parse_projection_method("normal").ok());
}

}  // namespace
}  // namespace texel::math
