#include "scene/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace texel::scene {
namespace {

using glm::dvec3;

// The slab test against the box [lo, hi] for distances 0..t_max.
bool box_hit(const dvec3& lo, const dvec3& hi, const dvec3& o, const dvec3& inv, double t_max) {
    double t0 = 0.0, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
        double ta = (lo[a] - o[a]) * inv[a];
        double tb = (hi[a] - o[a]) * inv[a];
        if (ta > tb) {
            std::swap(ta, tb);
        }
        // NaN (0 * inf on a slab's plane) keeps the box: the comparisons below fail.
        t0 = ta > t0 ? ta : t0;
        t1 = tb < t1 ? tb : t1;
        if (t0 > t1) {
            return false;
        }
    }
    return true;
}

}  // namespace

TriangleBvh::TriangleBvh(std::vector<Corners> triangles) : m_triangles(std::move(triangles)) {
    m_order.resize(m_triangles.size());
    std::iota(m_order.begin(), m_order.end(), 0u);
    if (!m_triangles.empty()) {
        build(0, static_cast<std::uint32_t>(m_triangles.size()));
    }
}

bool TriangleBvh::intersect(const dvec3& o, const dvec3& d, RayHit& hit) const {
    if (m_nodes.empty()) {
        return false;
    }
    const dvec3 inv(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    bool found = false;
    while (top > 0) {
        const Node& node = m_nodes[stack[--top]];
        if (!box_hit(node.lo, node.hi, o, inv, hit.t)) {
            continue;
        }
        if (node.count > 0) {
            for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
                found = triangle_hit(m_order[k], o, d, hit) || found;
            }
        } else if (top + 2 <= 64) {
            stack[top++] = node.left;
            stack[top++] = node.right;
        }
    }
    return found;
}

// Moller-Trumbore; hits closer than a relative epsilon are the surface the ray leaves.
bool TriangleBvh::triangle_hit(std::uint32_t i, const dvec3& o, const dvec3& d, RayHit& hit) const {
    const Corners& p = m_triangles[i];
    const dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::fabs(det) < 1e-300) {
        return false;
    }
    const double inv_det = 1.0 / det;
    const dvec3 tv = o - p[0];
    const double b1 = glm::dot(tv, pv) * inv_det;
    // Negated tests: a NaN weight or distance (a corner at NaN) is no hit.
    if (!(b1 >= 0.0 && b1 <= 1.0)) {
        return false;
    }
    const dvec3 qv = glm::cross(tv, e1);
    const double b2 = glm::dot(d, qv) * inv_det;
    if (!(b2 >= 0.0 && b1 + b2 <= 1.0)) {
        return false;
    }
    const double dist = glm::dot(e2, qv) * inv_det;
    const double eps = 1e-9 * (1.0 + glm::length(o));
    if (!(dist > eps && dist < hit.t)) {
        return false;
    }
    hit.t = dist;
    hit.triangle = i;
    hit.b1 = b1;
    hit.b2 = b2;
    return true;
}

std::uint32_t TriangleBvh::build(std::uint32_t first, std::uint32_t count) {
    const auto index = static_cast<std::uint32_t>(m_nodes.size());
    m_nodes.push_back({});
    dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    dvec3 clo = lo, chi = hi;
    for (std::uint32_t k = first; k < first + count; ++k) {
        const Corners& p = m_triangles[m_order[k]];
        for (const dvec3& c : p) {
            lo = glm::min(lo, c);
            hi = glm::max(hi, c);
        }
        const dvec3 c = (p[0] + p[1] + p[2]) / 3.0;
        clo = glm::min(clo, c);
        chi = glm::max(chi, c);
    }
    m_nodes[index].lo = lo;
    m_nodes[index].hi = hi;
    if (count <= 4) {
        m_nodes[index].first = first;
        m_nodes[index].count = count;
        return index;
    }
    const dvec3 extent = chi - clo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    const std::uint32_t mid = first + count / 2;
    std::nth_element(m_order.begin() + first, m_order.begin() + mid,
                     m_order.begin() + first + count, [&](std::uint32_t a, std::uint32_t b) {
                         const Corners& ta = m_triangles[a];
                         const Corners& tb = m_triangles[b];
                         return ta[0][axis] + ta[1][axis] + ta[2][axis] <
                                tb[0][axis] + tb[1][axis] + tb[2][axis];
                     });
    const std::uint32_t left = build(first, mid - first);
    const std::uint32_t right = build(mid, first + count - mid);
    m_nodes[index].count = 0;
    m_nodes[index].left = left;
    m_nodes[index].right = right;
    return index;
}

}  // namespace texel::scene
