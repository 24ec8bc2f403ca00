#pragma once
// A bounding-volume hierarchy over triangles, in double precision: the ray tracer's
// (scene/ray_trace.hpp) and the normal baker's (scene/normal_bake.hpp) one way to find the
// nearest surface along a ray. Built by median splits along the widest axis of the
// triangles' centroids, four triangles or fewer per leaf; hits are Moller-Trumbore.

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

namespace texel::scene {

struct RayHit {
    // The hit's distance along the ray (in units of the direction's length). Set it before
    // intersect to the farthest distance to look at; infinity looks at everything.
    double t = std::numeric_limits<double>::infinity();
    std::uint32_t triangle = 0;  // the index in the list the hierarchy was built from
    double b1 = 0.0, b2 = 0.0;   // barycentric weights of corners 1 and 2
};

class TriangleBvh {
public:
    using Corners = std::array<glm::dvec3, 3>;

    explicit TriangleBvh(std::vector<Corners> triangles);

    std::size_t size() const { return m_triangles.size(); }
    const Corners& corners(std::uint32_t i) const { return m_triangles[i]; }

    // The nearest hit closer than hit.t and farther than a relative epsilon (the surface a
    // ray leaves), from either side of a triangle; false when there is none (hit unchanged).
    bool intersect(const glm::dvec3& origin, const glm::dvec3& direction, RayHit& hit) const;

private:
    struct Node {
        glm::dvec3 lo, hi;
        std::uint32_t first, count;  // leaf: triangles [first, first + count); inner: count 0
        std::uint32_t left, right;
    };

    bool triangle_hit(std::uint32_t i, const glm::dvec3& o, const glm::dvec3& d, RayHit& hit) const;
    std::uint32_t build(std::uint32_t first, std::uint32_t count);

    std::vector<Corners> m_triangles;
    std::vector<std::uint32_t> m_order;
    std::vector<Node> m_nodes;
};

}  // namespace texel::scene
