#include "scene/displacement.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

namespace texel::scene {

std::vector<glm::vec2> displacement_weights(const Mesh& mesh) {
    // Positions compared bit for bit: duplicates made for seams copy the position exactly.
    using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;
    auto key = [](const glm::vec3& p) {
        std::uint32_t b[3];
        std::memcpy(b, &p, sizeof b);
        return Key{b[0], b[1], b[2]};
    };
    // Per position: its first vertex, and whether any vertex there differs from it in
    // coordinates or normal exactly (a seam: x), or in normal beyond the tolerance (y).
    struct Place {
        std::size_t first;
        bool seam = false, hard = false;
    };
    std::map<Key, Place> places;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Vertex& v = mesh.vertices[i];
        const auto [it, inserted] = places.try_emplace(key(v.position), Place{i});
        if (inserted) {
            continue;
        }
        const Vertex& o = mesh.vertices[it->second.first];
        it->second.seam = it->second.seam || o.uv != v.uv || o.normal != v.normal;
        it->second.hard = it->second.hard || glm::length(o.normal - v.normal) > 1e-4f;
    }
    std::vector<glm::vec2> w(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Place& place = places.at(key(mesh.vertices[i].position));
        w[i] = glm::vec2(place.seam ? 0.0f : 1.0f, place.hard ? 0.0f : 1.0f);
    }
    return w;
}

double height_bilinear(const image::Image& h, glm::dvec2 uv) {
    const double x = uv.x * h.width() - 0.5, y = uv.y * h.height() - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    auto at = [&](long long i, long long j) {
        const long long w = h.width(), hh = h.height();
        return static_cast<double>(h.get(static_cast<std::uint32_t>((i % w + w) % w),
                                         static_cast<std::uint32_t>((j % hh + hh) % hh), 0));
    };
    const auto i = static_cast<long long>(fx), j = static_cast<long long>(fy);
    const double ax = x - fx, ay = y - fy;
    return (1 - ax) * (1 - ay) * at(i, j) + ax * (1 - ay) * at(i + 1, j) +
           (1 - ax) * ay * at(i, j + 1) + ax * ay * at(i + 1, j + 1);
}

Mesh displaced_quad(const image::Image& height, float scale, std::uint32_t n, bool displace) {
    Mesh m;
    m.name = "displaced quad";
    auto field = [&](double u, double v) {
        return glm::dvec3(-1.0 + 2.0 * u, scale * (height_bilinear(height, {u, v}) - 1.0),
                          -1.0 + 2.0 * v);
    };
    auto pos = [&](double u, double v) {
        return displace ? field(u, v) : glm::dvec3(-1.0 + 2.0 * u, 0.0, -1.0 + 2.0 * v);
    };
    const double e = 0.25 / height.width();
    for (std::uint32_t j = 0; j < n; ++j) {
        for (std::uint32_t i = 0; i < n; ++i) {
            const double u = static_cast<double>(i) / (n - 1), v = static_cast<double>(j) / (n - 1);
            const glm::dvec3 du = field(u + e, v) - field(u - e, v);
            const glm::dvec3 dv = field(u, v + e) - field(u, v - e);
            m.vertices.push_back({glm::vec3(pos(u, v)),
                                  glm::vec3(glm::normalize(glm::cross(dv, du))),
                                  glm::vec2(static_cast<float>(u), static_cast<float>(v))});
        }
    }
    for (std::uint32_t j = 0; j + 1 < n; ++j) {
        for (std::uint32_t i = 0; i + 1 < n; ++i) {
            const std::uint32_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
            m.indices.insert(m.indices.end(), {a, c, b, b, c, d});
        }
    }
    return m;
}

}  // namespace texel::scene
