#include "math/surface_detail.hpp"

#include <algorithm>
#include <cmath>

namespace texel::math {

glm::dvec3 bump_normal(glm::dvec3 p_u, glm::dvec3 p_v, double d_u, double d_v) {
    const glm::dvec3 big_n = glm::cross(p_u, p_v);
    const double len = glm::length(big_n);
    if (!(len > 0.0)) {
        return glm::dvec3(0.0);
    }
    const glm::dvec3 n = big_n / len;
    return big_n + d_u * glm::cross(n, p_v) - d_v * glm::cross(n, p_u);
}

glm::dvec3 bump_normal_surface_gradient(glm::dvec3 p_u, glm::dvec3 p_v, double d_u, double d_v) {
    const glm::dvec3 big_n = glm::cross(p_u, p_v);
    const double len = glm::length(big_n);
    if (!(len > 0.0)) {
        return glm::dvec3(0.0);
    }
    const glm::dvec3 n = big_n / len;
    const glm::dvec3 grad = (d_u * glm::cross(p_v, n) + d_v * glm::cross(n, p_u)) / len;
    return n - grad;
}

glm::dvec3 view_in_texture(glm::dvec3 p_u, glm::dvec3 p_v, glm::dvec3 v) {
    const glm::dvec3 big_n = glm::cross(p_u, p_v);
    const double len2 = glm::dot(big_n, big_n);
    if (!(len2 > 0.0)) {
        return {0.0, 0.0, 1.0};
    }
    // Dual basis: (P_v x N) . P_u = |N|^2, (N x P_u) . P_v = |N|^2.
    const double a = glm::dot(v, glm::cross(p_v, big_n)) / len2;
    const double b = glm::dot(v, glm::cross(big_n, p_u)) / len2;
    return {a, b, glm::dot(v, big_n) / std::sqrt(len2)};
}

glm::dvec2 parallax_hit(const std::function<double(glm::dvec2)>& height, glm::dvec2 uv,
                        glm::dvec3 view, double scale, int steps) {
    if (!(scale > 0.0)) {
        return uv;
    }
    const double vz = std::max(view.z, 1e-12);
    const glm::dvec2 per_depth = -glm::dvec2(view) / vz;
    auto below = [&](double t) { return t >= scale * (1.0 - height(uv + per_depth * t)); };
    double lo = 0.0;
    const double dt = scale / std::max(steps, 1);
    for (int i = 1; i <= steps; ++i) {
        const double t = dt * i;
        if (below(t)) {
            double hi = t;
            for (int k = 0; k < 60 && hi - lo > 1e-12; ++k) {
                const double mid = 0.5 * (lo + hi);
                (below(mid) ? hi : lo) = mid;
            }
            return uv + per_depth * hi;
        }
        lo = t;
    }
    return uv + per_depth * scale;
}

float tess_edge_factor(glm::vec2 a_px, glm::vec2 b_px, float pixels_per_segment, float max_level) {
    const float len = glm::distance(a_px, b_px);
    return std::clamp(len / std::max(pixels_per_segment, 0.25f), 1.0f, std::max(max_level, 1.0f));
}

}  // namespace texel::math
