#include "scene/uv_distortion.hpp"

#include "math/two_part_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

namespace {

// A triangle's figures: its area distortion before folding (density over the mesh's), its
// angle distortion, its surface area.
struct Sample {
    double area, angle, area3;
};

// Area-weighted means, maxima and percentiles of the samples.
void summarize(const std::vector<Sample>& samples, UvDistortion& out) {
    double weight = 0.0, area_sum = 0.0, angle_sum = 0.0;
    std::vector<std::pair<double, double>> areas, angles;
    out.area_max = 1.0;
    out.angle_max = 1.0;
    for (const Sample& t : samples) {
        const double area = std::max(t.area, 1.0 / t.area);
        area_sum += area * t.area3;
        angle_sum += t.angle * t.area3;
        weight += t.area3;
        areas.emplace_back(area, t.area3);
        angles.emplace_back(t.angle, t.area3);
        out.area_max = std::max(out.area_max, area);
        out.angle_max = std::max(out.angle_max, t.angle);
    }
    if (weight > 0.0) {
        out.area_mean = area_sum / weight;
        out.angle_mean = angle_sum / weight;
    }
    out.area_median = weighted_percentile(areas, 0.5);
    out.area_p95 = weighted_percentile(areas, 0.95);
    out.angle_median = weighted_percentile(angles, 0.5);
    out.angle_p95 = weighted_percentile(angles, 0.95);
}

// Collapsed: one direction shrinks a million times more than the other, or the triangle's
// texel density is a millionth of the mesh's. Float texture coordinates (24-bit mantissa)
// cannot resolve finer, so such figures would be rounding noise.
bool collapsed(const Tri& t, double density) {
    return !(t.s1 > 0.0) || !(t.s2 > 1e-6 * t.s1) || !(density > 1e-6);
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
    std::vector<Sample> samples;
    for (const Tri& t : tris) {
        const double a = t.s1 * t.s2 / scale;
        if (collapsed(t, a)) {
            ++out.degenerate;
            continue;
        }
        out.flipped += (t.det > 0.0) != majority_positive;
        samples.push_back({a, t.s1 / t.s2, t.area3});
    }
    summarize(samples, out);
    return out;
}

namespace {

// One triangle under blended box mapping: each projection's map and weight.
struct Blend {
    Tri map[3];
    double weight[3];
    double area3;
};

std::optional<Blend> triplanar_blend(Vertex v[3], const glm::dvec3& centre, const glm::dvec3& half,
                                     float sharpness) {
    const glm::dvec3 n = glm::cross(glm::dvec3(v[1].position - v[0].position),
                                    glm::dvec3(v[2].position - v[0].position));
    const double len = glm::length(n);
    if (!(len > 0.0)) {
        return std::nullopt;
    }
    Blend b{};
    b.area3 = 0.5 * len;
    double sum = 0.0;
    for (int a = 0; a < 3; ++a) {
        const math::BoxFace face = math::box_face_axes(2 * a + (n[a] < 0.0 ? 1 : 0));
        for (int k = 0; k < 3; ++k) {
            const glm::dvec3 q = (glm::dvec3(v[k].position) - centre) / half;
            v[k].uv = glm::vec2((glm::dot(q, face.right) + 1.0) * 0.5,
                                (glm::dot(q, face.down) + 1.0) * 0.5);
        }
        const auto t = triangle_map(v[0], v[1], v[2]);
        b.weight[a] = t ? std::pow(std::fabs(n[a] / len), static_cast<double>(sharpness)) : 0.0;
        if (t) {
            b.map[a] = *t;
        }
        sum += b.weight[a];
    }
    if (!(sum > 0.0)) {
        return std::nullopt;
    }
    for (double& w : b.weight) {
        w /= sum;
    }
    return b;
}

}  // namespace

UvDistortion measure_triplanar_distortion(const Mesh& mesh, float sharpness) {
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const Vertex& v : mesh.vertices) {
        lo = glm::min(lo, glm::dvec3(v.position));
        hi = glm::max(hi, glm::dvec3(v.position));
    }
    const glm::dvec3 centre = (lo + hi) * 0.5, half = glm::max((hi - lo) * 0.5, glm::dvec3(1e-6));
    std::vector<Blend> blends;
    double area3_total = 0.0, area_uv_total = 0.0;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        Vertex v[3] = {mesh.vertices[mesh.indices[i]], mesh.vertices[mesh.indices[i + 1]],
                       mesh.vertices[mesh.indices[i + 2]]};
        const auto b = triplanar_blend(v, centre, half, sharpness);
        if (!b) {
            continue;
        }
        area3_total += b->area3;
        for (int a = 0; a < 3; ++a) {
            area_uv_total += b->weight[a] * 0.5 * std::fabs(b->map[a].det);
        }
        blends.push_back(*b);
    }
    UvDistortion out;
    out.triangles = blends.size();
    if (blends.empty() || !(area_uv_total > 0.0)) {
        out.degenerate = blends.size();
        return out;
    }
    const double scale = area_uv_total / area3_total;
    std::vector<Sample> samples;
    for (const Blend& b : blends) {
        // The blend's figures: each projection's, weighted; a collapsed projection (seen
        // edge-on) drops out and the others' weights grow to fill its share.
        double area = 0.0, angle = 0.0, weight = 0.0;
        for (int a = 0; a < 3; ++a) {
            const Tri& t = b.map[a];
            const double density = t.s1 * t.s2 / scale;
            if (b.weight[a] <= 0.0 || collapsed(t, density)) {
                continue;
            }
            area += b.weight[a] * density;
            angle += b.weight[a] * t.s1 / t.s2;
            weight += b.weight[a];
        }
        if (!(weight > 0.0)) {
            ++out.degenerate;
            continue;
        }
        samples.push_back({area / weight, angle / weight, b.area3});
    }
    summarize(samples, out);
    return out;
}

}  // namespace texel::scene
