#include "scene/tangents.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace texel::scene {
namespace {

glm::dvec3 perpendicular(const glm::dvec3& n) {
    // Cross with the axis least aligned with n: never (near) parallel, so never zero.
    const glm::dvec3 a = std::fabs(n.x) <= std::fabs(n.y) && std::fabs(n.x) <= std::fabs(n.z)
                             ? glm::dvec3(1, 0, 0)
                         : std::fabs(n.y) <= std::fabs(n.z) ? glm::dvec3(0, 1, 0)
                                                            : glm::dvec3(0, 0, 1);
    return glm::normalize(glm::cross(n, a));
}

double corner_angle(const glm::dvec3& at, const glm::dvec3& b, const glm::dvec3& c) {
    const glm::dvec3 u = b - at, v = c - at;
    const double lu = glm::length(u), lv = glm::length(v);
    if (!(lu > 0.0) || !(lv > 0.0)) {
        return 0.0;
    }
    return std::acos(std::clamp(glm::dot(u, v) / (lu * lv), -1.0, 1.0));
}

// The accumulated tangent made orthogonal to the vertex normal, with its handedness; a
// tangent that vanishes (or is not finite) falls back to any perpendicular, counted.
glm::vec4 vertex_tangent(glm::dvec3 normal, glm::dvec3 sum, int sign, TangentStats& stats) {
    const glm::dvec3 n = glm::length(normal) > 0.0 ? glm::normalize(normal) : glm::dvec3(0, 1, 0);
    glm::dvec3 t = sum - n * glm::dot(n, sum);
    double w = sign;
    if (!(glm::length(t) > 1e-12) || !std::isfinite(glm::length(t))) {
        t = perpendicular(n);
        w = 1.0;
        ++stats.fallback_vertices;
    } else {
        t = glm::normalize(t);
    }
    return glm::vec4(glm::vec3(t), static_cast<float>(w));
}

}  // namespace

Mesh generate_tangents(const Mesh& mesh, TangentStats* stats_out, int uv_set) {
    const bool second_set = uv_set == 1 && mesh.uv1.size() == mesh.vertices.size();
    auto uv_of = [&](std::uint32_t i) {
        return glm::dvec2(second_set ? mesh.uv1[i] : mesh.vertices[i].uv);
    };
    TangentStats stats;
    struct Accum {
        glm::dvec3 t{0.0};
        std::uint32_t out_index = 0;
    };
    // Per (original vertex, handedness) one output vertex.
    std::map<std::pair<std::uint32_t, int>, Accum> accum;
    std::vector<std::pair<std::uint32_t, int>> corner_keys(mesh.indices.size());

    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const std::uint32_t idx[3] = {mesh.indices[i], mesh.indices[i + 1], mesh.indices[i + 2]};
        const glm::dvec3 p0(mesh.vertices[idx[0]].position), p1(mesh.vertices[idx[1]].position),
            p2(mesh.vertices[idx[2]].position);
        const glm::dvec2 w0 = uv_of(idx[0]), w1 = uv_of(idx[1]), w2 = uv_of(idx[2]);
        const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
        const glm::dvec2 d1 = w1 - w0, d2 = w2 - w0;
        const double det = d1.x * d2.y - d2.x * d1.y;
        glm::dvec3 t(0.0), b(0.0);
        const double scale = std::max({glm::length(d1), glm::length(d2), 1e-30});
        const bool degenerate = !(std::fabs(det) > 1e-12 * scale * scale) || !std::isfinite(det);
        if (degenerate) {
            ++stats.degenerate_triangles;
        } else {
            t = (e1 * d2.y - e2 * d1.y) / det;
            b = (e2 * d1.x - e1 * d2.x) / det;
        }
        const glm::dvec3 face_n = glm::cross(e1, e2);
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 n(mesh.vertices[idx[k]].normal);
            // Handedness against the vertex normal; degenerate triangles join the +1 side.
            // glTF's t grows down the image while a normal map's +Y (green) points up it,
            // so the bitangent the map means is -dP/dt: w = +1 when cross(N, T) is -dP/dt.
            const int sign = degenerate ? 1 : (glm::dot(glm::cross(n, t), b) > 0.0 ? -1 : 1);
            const auto key = std::make_pair(idx[k], sign);
            corner_keys[i + k] = key;
            const glm::dvec3& at = k == 0 ? p0 : (k == 1 ? p1 : p2);
            const glm::dvec3& nb = k == 0 ? p1 : (k == 1 ? p2 : p0);
            const glm::dvec3& nc = k == 0 ? p2 : (k == 1 ? p0 : p1);
            const double weight = glm::length(face_n) > 0.0 ? corner_angle(at, nb, nc) : 0.0;
            accum[key].t += t * weight;
        }
    }

    Mesh out;
    out.name = mesh.name;
    // Vertices whose corners all agree keep one copy; seam vertices get one per side.
    std::map<std::uint32_t, int> sides;
    for (const auto& [key, a] : accum) {
        ++sides[key.first];
    }
    for (auto& [key, a] : accum) {
        a.out_index = static_cast<std::uint32_t>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[key.first]);
        if (mesh.uv1.size() == mesh.vertices.size()) {
            out.uv1.push_back(mesh.uv1[key.first]);
        }
        if (mesh.colors.size() == mesh.vertices.size()) {
            out.colors.push_back(mesh.colors[key.first]);
        }
        out.tangents.push_back(
            vertex_tangent(glm::dvec3(mesh.vertices[key.first].normal), a.t, key.second, stats));
    }
    for (const auto& [vertex, count] : sides) {
        stats.split_vertices += count - 1;
    }
    for (const auto& key : corner_keys) {
        out.indices.push_back(accum.at(key).out_index);
    }
    if (stats_out) {
        *stats_out = stats;
    }
    return out;
}

}  // namespace texel::scene
