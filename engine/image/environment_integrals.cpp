#include "image/environment_integrals.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "math/environment_math.hpp"

namespace texel::image {
namespace {

constexpr double kPi = std::numbers::pi;

// The solid angle of the square from (0, 0) to (x, y) on the plane z = 1, signed.
double corner_area(double x, double y) {
    return std::atan2(x * y, std::sqrt(x * x + y * y + 1.0));
}

glm::dvec3 pixel(const Image& img, std::uint32_t x, std::uint32_t y) {
    return {img.get(x, y, 0), img.get(x, y, 1), img.get(x, y, 2)};
}

}  // namespace

std::vector<EnvironmentTexel> environment_texels(const EnvironmentImage& env, double rotation_deg,
                                                 double intensity) {
    const double a = rotation_deg * kPi / 180.0;
    const double ca = std::cos(a), sa = std::sin(a);
    auto turn = [&](glm::dvec3 d) {
        return glm::dvec3(ca * d.x + sa * d.z, d.y, -sa * d.x + ca * d.z);
    };
    std::vector<EnvironmentTexel> texels;
    if (env.layout == EnvironmentLayout::Equirect) {
        const Image& img = env.equirect;
        const std::uint32_t w = img.width(), h = img.height();
        texels.reserve(static_cast<std::size_t>(w) * h);
        for (std::uint32_t y = 0; y < h; ++y) {
            const double omega =
                2.0 * kPi / w * (std::cos(kPi * y / h) - std::cos(kPi * (y + 1) / h));
            for (std::uint32_t x = 0; x < w; ++x) {
                const glm::dvec3 d =
                    math::equirect_direction({(x + 0.5) / w, (y + 0.5) / static_cast<double>(h)});
                texels.push_back({turn(glm::normalize(d)), omega, pixel(img, x, y) * intensity});
            }
        }
        return texels;
    }
    const std::uint32_t s = env.faces[0].width();
    texels.reserve(static_cast<std::size_t>(s) * s * 6);
    for (std::uint32_t f = 0; f < 6; ++f) {
        for (std::uint32_t y = 0; y < s; ++y) {
            const double y0 = 2.0 * y / s - 1.0, y1 = 2.0 * (y + 1) / s - 1.0;
            for (std::uint32_t x = 0; x < s; ++x) {
                const double x0 = 2.0 * x / s - 1.0, x1 = 2.0 * (x + 1) / s - 1.0;
                const double omega = corner_area(x0, y0) - corner_area(x0, y1) -
                                     corner_area(x1, y0) + corner_area(x1, y1);
                const glm::dvec3 d =
                    math::cube_direction(f, {(x + 0.5) / s, (y + 0.5) / static_cast<double>(s)});
                texels.push_back(
                    {turn(glm::normalize(d)), omega, pixel(env.faces[f], x, y) * intensity});
            }
        }
    }
    return texels;
}

math::ShCoefficients project_sh(const std::vector<EnvironmentTexel>& texels) {
    math::ShCoefficients c{};
    for (const EnvironmentTexel& t : texels) {
        const std::array<double, 9> y = math::sh_basis(t.direction);
        for (int i = 0; i < 9; ++i) {
            c[i] += t.radiance * (y[i] * t.solid_angle);
        }
    }
    return c;
}

glm::dvec3 mean_radiance(const std::vector<EnvironmentTexel>& texels) {
    glm::dvec3 sum(0.0);
    for (const EnvironmentTexel& t : texels) {
        sum += t.radiance * t.solid_angle;
    }
    return sum / (4.0 * kPi);
}

glm::dvec3 exact_irradiance(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n) {
    glm::dvec3 sum(0.0);
    for (const EnvironmentTexel& t : texels) {
        const double c = glm::dot(n, t.direction);
        if (c > 0.0) {
            sum += t.radiance * (c * t.solid_angle);
        }
    }
    return sum;
}

glm::dvec3 exact_specular(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n,
                          glm::dvec3 v, double roughness, glm::dvec3 f0) {
    const double alpha = math::ggx_alpha(roughness);
    const double n_dot_v = std::max(glm::dot(n, v), 1e-4);
    glm::dvec3 sum(0.0);
    for (const EnvironmentTexel& t : texels) {
        const glm::dvec3& l = t.direction;
        const double n_dot_l = glm::dot(n, l);
        if (n_dot_l <= 0.0) {
            continue;
        }
        const glm::dvec3 hv = l + v;
        const double len = glm::length(hv);
        if (len <= 0.0) {
            continue;
        }
        const glm::dvec3 h = hv / len;
        const double n_dot_h = std::clamp(glm::dot(n, h), 0.0, 1.0);
        const double v_dot_h = std::clamp(glm::dot(v, h), 0.0, 1.0);
        const glm::dvec3 f = f0 + (1.0 - f0) * std::pow(1.0 - v_dot_h, 5.0);
        const double dv = math::ggx_distribution(n_dot_h, alpha) *
                          math::smith_visibility(n_dot_v, std::max(n_dot_l, 1e-4), alpha);
        sum += t.radiance * f * (dv * n_dot_l * t.solid_angle);
    }
    return sum;
}

glm::dvec3 exact_prefiltered(const std::vector<EnvironmentTexel>& texels, glm::dvec3 r,
                             double roughness) {
    const double alpha = math::ggx_alpha(roughness);
    glm::dvec3 sum(0.0);
    double weight = 0.0;
    for (const EnvironmentTexel& t : texels) {
        const double n_dot_l = glm::dot(r, t.direction);
        if (n_dot_l <= 0.0) {
            continue;
        }
        const glm::dvec3 h = glm::normalize(r + t.direction);
        const double w = math::ggx_distribution(std::clamp(glm::dot(r, h), 0.0, 1.0), alpha) *
                         n_dot_l * t.solid_angle;
        sum += t.radiance * w;
        weight += w;
    }
    return weight > 0.0 ? sum / weight : glm::dvec3(0.0);
}

}  // namespace texel::image
