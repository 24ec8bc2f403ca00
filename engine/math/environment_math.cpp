#include "math/environment_math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace texel::math {

CubeCoord cube_coord(glm::dvec3 d) {
    const glm::dvec3 a = glm::abs(d);
    CubeCoord c;
    double ma = 0.0, sc = 0.0, tc = 0.0;
    if (a.x >= a.y && a.x >= a.z) {
        c.face = d.x >= 0.0 ? 0 : 1;
        ma = a.x;
        sc = d.x >= 0.0 ? -d.z : d.z;
        tc = -d.y;
    } else if (a.y >= a.z) {
        c.face = d.y >= 0.0 ? 2 : 3;
        ma = a.y;
        sc = d.x;
        tc = d.y >= 0.0 ? d.z : -d.z;
    } else {
        c.face = d.z >= 0.0 ? 4 : 5;
        ma = a.z;
        sc = d.z >= 0.0 ? d.x : -d.x;
        tc = -d.y;
    }
    if (!(ma > 0.0)) {
        return CubeCoord{};
    }
    c.st = glm::clamp(glm::dvec2(sc / ma + 1.0, tc / ma + 1.0) * 0.5, 0.0, 1.0);
    return c;
}

glm::dvec3 cube_direction(std::uint32_t face, glm::dvec2 st) {
    const double sc = 2.0 * st.x - 1.0;
    const double tc = 2.0 * st.y - 1.0;
    switch (face) {
        case 0:
            return {1.0, -tc, -sc};
        case 1:
            return {-1.0, -tc, sc};
        case 2:
            return {sc, 1.0, tc};
        case 3:
            return {sc, -1.0, -tc};
        case 4:
            return {sc, -tc, 1.0};
        default:
            return {-sc, -tc, -1.0};
    }
}

glm::dvec2 equirect_uv(glm::dvec3 d) {
    const double horizontal = std::hypot(d.x, d.z);
    const double u =
        horizontal > 0.0 ? 0.5 + std::atan2(-d.x, d.z) / (2.0 * std::numbers::pi) : 0.5;
    // atan2 of the horizontal and vertical parts keeps full precision near the poles,
    // where acos(y) loses half the digits.
    const double v = std::atan2(horizontal, d.y) / std::numbers::pi;
    return {u, std::clamp(v, 0.0, 1.0)};
}

glm::dvec3 equirect_direction(glm::dvec2 uv) {
    const double phi = (uv.x - 0.5) * 2.0 * std::numbers::pi;
    const double theta = uv.y * std::numbers::pi;
    const double s = std::sin(theta);
    return {-s * std::sin(phi), std::cos(theta), s * std::cos(phi)};
}

glm::dvec2 sphere_map_st(glm::dvec3 r) {
    const double m = 2.0 * std::sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
    if (!(m > 0.0)) {
        return {1.0, 0.5};  // r = (0, 0, -1): every rim point is this direction
    }
    return {r.x / m + 0.5, r.y / m + 0.5};
}

glm::dvec3 sphere_map_direction(glm::dvec2 st) {
    // The mirror ball's normal at the disc point, then the view vector (0, 0, 1) reflected.
    glm::dvec2 p = (st - 0.5) * 2.0;
    const double len2 = glm::dot(p, p);
    if (len2 > 1.0) {
        p /= std::sqrt(len2);
    }
    const glm::dvec3 n(p, std::sqrt(std::max(0.0, 1.0 - glm::dot(p, p))));
    return {2.0 * n.z * n.x, 2.0 * n.z * n.y, 2.0 * n.z * n.z - 1.0};
}

ParaboloidCoord paraboloid_coord(glm::dvec3 d) {
    ParaboloidCoord c;
    if (d.z >= 0.0) {
        c.layer = 0;
        c.st = glm::dvec2(d.x, d.y) / (1.0 + d.z) * 0.5 + 0.5;
    } else {
        c.layer = 1;
        c.st = glm::dvec2(d.x, d.y) / (1.0 - d.z) * 0.5 + 0.5;
    }
    return c;
}

glm::dvec3 paraboloid_direction(std::uint32_t layer, glm::dvec2 st) {
    const glm::dvec2 p = (st - 0.5) * 2.0;
    const double r2 = glm::dot(p, p);
    const double z = (1.0 - r2) / (1.0 + r2);
    const glm::dvec2 xy = 2.0 * p / (1.0 + r2);
    return {xy.x, xy.y, layer == 0 ? z : -z};
}

glm::dvec3 box_parallax(glm::dvec3 p, glm::dvec3 r, glm::dvec3 lo, glm::dvec3 hi,
                        glm::dvec3 capture) {
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z)) {
        return r;
    }
    p = glm::clamp(p, lo, hi);
    double t = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        if (r[i] > 0.0) {
            t = std::min(t, (hi[i] - p[i]) / r[i]);
        } else if (r[i] < 0.0) {
            t = std::min(t, (lo[i] - p[i]) / r[i]);
        }
    }
    if (!std::isfinite(t)) {
        return r;
    }
    const glm::dvec3 d = p + t * r - capture;
    const double len = glm::length(d);
    return len > 0.0 ? d / len : r;
}

}  // namespace texel::math
