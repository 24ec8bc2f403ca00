#include "scene/uv_distortion.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace texel::scene {

void singular_values_2x2(double a, double b, double c, double d, double& s1, double& s2) {
    const double e = (a + d) * 0.5;
    const double f = (a - d) * 0.5;
    const double g = (c + b) * 0.5;
    const double h = (c - b) * 0.5;
    const double q = std::hypot(e, h);
    const double r = std::hypot(f, g);
    s1 = q + r;
    s2 = std::fabs(q - r);
}

double weighted_percentile(std::vector<std::pair<double, double>>& values, double q) {
    if (values.empty()) {
        return 1.0;
    }
    std::sort(values.begin(), values.end());
    double total = 0.0;
    for (const auto& v : values) {
        total += v.second;
    }
    double running = 0.0;
    for (const auto& v : values) {
        running += v.second;
        if (running >= q * total) {
            return v.first;
        }
    }
    return values.back().first;
}

namespace {

// A triangle's surface area, its texture map's singular values and the map's determinant
// (its orientation), the map J = d(uv)/d(surface) in the triangle's own plane.
struct Tri {
    double area3;
    double s1, s2;
    double det;
};

// Nothing for a triangle with no surface area (nothing to distort).
std::optional<Tri> triangle_map(const Vertex& v0, const Vertex& v1, const Vertex& v2) {
    const glm::dvec3 e1 = glm::dvec3(v1.position) - glm::dvec3(v0.position);
    const glm::dvec3 e2 = glm::dvec3(v2.position) - glm::dvec3(v0.position);
    const glm::dvec3 n = glm::cross(e1, e2);
    const double len1 = glm::length(e1);
    const double nlen = glm::length(n);
    if (!(len1 > 0.0) || !(nlen > 1e-14 * len1 * len1)) {
        return std::nullopt;
    }
    // Triangle in its own plane: e1 along x.
    const glm::dvec3 x = e1 / len1;
    const glm::dvec3 y = glm::cross(n / nlen, x);
    const double p11 = len1, p12 = glm::dot(e2, x),
                 p22 = glm::dot(e2, y);  // P = [[p11, p12], [0, p22]]
    const glm::dvec2 d1 = glm::dvec2(v1.uv) - glm::dvec2(v0.uv);
    const glm::dvec2 d2 = glm::dvec2(v2.uv) - glm::dvec2(v0.uv);
    // J = U P^-1 with U = [d1 d2] (columns), P^-1 = [[1/p11, -p12/(p11 p22)], [0, 1/p22]].
    const double j11 = d1.x / p11, j21 = d1.y / p11;
    const double j12 = (d2.x - j11 * p12) / p22, j22 = (d2.y - j21 * p12) / p22;
    Tri t{0.5 * nlen, 0, 0, d1.x * d2.y - d1.y * d2.x};
    singular_values_2x2(j11, j12, j21, j22, t.s1, t.s2);
    return t;
}

}  // namespace

UvDistortion measure_uv_distortion(const Mesh& mesh) {
    std::vector<Tri> tris;
    double area3_total = 0.0;
    double area_uv_total = 0.0;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const auto t =
            triangle_map(mesh.vertices[mesh.indices[i]], mesh.vertices[mesh.indices[i + 1]],
                         mesh.vertices[mesh.indices[i + 2]]);
        if (!t) {
            continue;
        }
        tris.push_back(*t);
        area3_total += t->area3;
        area_uv_total += 0.5 * std::fabs(t->det);
    }
    UvDistortion out;
    out.triangles = tris.size();
    if (tris.empty() || !(area_uv_total > 0.0)) {
        out.degenerate = tris.size();
        return out;
    }
    std::size_t positive = 0;
    for (const Tri& t : tris) {
        positive += t.det > 0.0;
    }
    const bool majority_positive = positive * 2 >= tris.size();
    const double scale = area_uv_total / area3_total;  // texture area per unit surface area
    double weight = 0.0, area_sum = 0.0, angle_sum = 0.0;
    std::vector<std::pair<double, double>> areas, angles;
    out.area_max = 1.0;
    out.angle_max = 1.0;
    for (const Tri& t : tris) {
        // Collapsed: one direction shrinks a million times more than the other, or the
        // triangle's texel density is a millionth of the mesh's. Float texture coordinates
        // (24-bit mantissa) cannot resolve finer, so such figures would be rounding noise.
        const double a = t.s1 * t.s2 / scale;
        if (!(t.s1 > 0.0) || !(t.s2 > 1e-6 * t.s1) || !(a > 1e-6)) {
            ++out.degenerate;
            continue;
        }
        out.flipped += (t.det > 0.0) != majority_positive;
        const double area = std::max(a, 1.0 / a);
        const double angle = t.s1 / t.s2;
        area_sum += area * t.area3;
        angle_sum += angle * t.area3;
        weight += t.area3;
        areas.emplace_back(area, t.area3);
        angles.emplace_back(angle, t.area3);
        out.area_max = std::max(out.area_max, area);
        out.angle_max = std::max(out.angle_max, angle);
    }
    if (weight > 0.0) {
        out.area_mean = area_sum / weight;
        out.angle_mean = angle_sum / weight;
    }
    out.area_median = weighted_percentile(areas, 0.5);
    out.area_p95 = weighted_percentile(areas, 0.95);
    out.angle_median = weighted_percentile(angles, 0.5);
    out.angle_p95 = weighted_percentile(angles, 0.95);
    return out;
}

}  // namespace texel::scene
