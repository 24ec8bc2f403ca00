#include "math/ibl_math.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/parallel.hpp"

namespace texel::math {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr std::array<double, 3> kBandKernel = {kPi, 2.0 * kPi / 3.0, kPi / 4.0};
constexpr int kBandOf[9] = {0, 1, 1, 1, 2, 2, 2, 2, 2};

}  // namespace

std::vector<glm::dvec3> sphere_points(std::uint32_t n) {
    std::vector<glm::dvec3> p;
    p.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) {
        const double z = 1.0 - (i + 0.5) * 2.0 / n;
        const double phi = i * 2.399963229728653;  // the golden angle
        const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
        p.emplace_back(s * std::cos(phi), z, s * std::sin(phi));
    }
    return p;
}

double ggx_alpha(double roughness) {
    const double r = std::clamp(roughness, kMinRoughness, 1.0);
    return r * r;
}

glm::dvec2 hammersley(std::uint32_t i, std::uint32_t n) {
    std::uint32_t bits = i;
    bits = (bits << 16u) | (bits >> 16u);
    bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
    bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
    bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
    bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
    return {(static_cast<double>(i) + 0.5) / n, static_cast<double>(bits) * 0x1p-32};
}

glm::dvec3 ggx_half_vector(glm::dvec2 xi, double alpha) {
    const double phi = 2.0 * kPi * xi.y;
    const double cos2 = (1.0 - xi.x) / (1.0 + (alpha * alpha - 1.0) * xi.x);
    const double cos_theta = std::sqrt(std::clamp(cos2, 0.0, 1.0));
    const double sin_theta = std::sqrt(std::max(0.0, 1.0 - cos_theta * cos_theta));
    return {sin_theta * std::cos(phi), sin_theta * std::sin(phi), cos_theta};
}

double ggx_distribution(double n_dot_h, double alpha) {
    const double a2 = alpha * alpha;
    const double d = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

double smith_visibility(double n_dot_v, double n_dot_l, double alpha) {
    const double a2 = alpha * alpha;
    const double gv = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0 - a2) + a2);
    const double gl = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0 - a2) + a2);
    return 0.5 / std::max(gv + gl, 1e-12);
}

double anisotropic_ggx(double strength, double alpha, glm::dvec3 n, glm::dvec3 t, glm::dvec3 v,
                       glm::dvec3 l) {
    const double at = alpha + (1.0 - alpha) * strength * strength;
    const double ab = std::clamp(alpha, 0.001, 1.0);
    const glm::dvec3 b = glm::cross(n, t);
    glm::dvec3 h = l + v;
    h = glm::length(h) > 0.0 ? glm::normalize(h) : n;
    const double ndl = std::clamp(glm::dot(n, l), 0.0, 1.0);
    const double ndv = std::max(glm::dot(n, v), 1e-4);
    const double ndh = std::clamp(glm::dot(n, h), 0.001, 1.0);
    const double a2 = at * ab;
    const glm::dvec3 f(ab * glm::dot(t, h), at * glm::dot(b, h), a2 * ndh);
    const double w2 = a2 / glm::dot(f, f);
    const double d = a2 * w2 * w2 / kPi;
    const double gv = ndl * glm::length(glm::dvec3(at * glm::dot(t, v), ab * glm::dot(b, v), ndv));
    const double gl = ndv * glm::length(glm::dvec3(at * glm::dot(t, l), ab * glm::dot(b, l),
                                                   std::max(ndl, 1e-4)));
    return d * std::clamp(0.5 / std::max(gv + gl, 1e-8), 0.0, 1.0);
}

glm::dvec3 from_tangent_space(glm::dvec3 t, glm::dvec3 n) {
    const glm::dvec3 up =
        std::abs(n.z) < 0.999 ? glm::dvec3(0.0, 0.0, 1.0) : glm::dvec3(1.0, 0.0, 0.0);
    const glm::dvec3 tx = glm::normalize(glm::cross(up, n));
    const glm::dvec3 ty = glm::cross(n, tx);
    return tx * t.x + ty * t.y + n * t.z;
}

glm::dvec2 brdf_integral(double n_dot_v, double roughness, std::uint32_t samples) {
    const double nv = std::clamp(n_dot_v, 1e-4, 1.0);
    const double alpha = ggx_alpha(roughness);
    const glm::dvec3 v(std::sqrt(1.0 - nv * nv), 0.0, nv);
    glm::dvec2 sum(0.0);
    for (std::uint32_t i = 0; i < samples; ++i) {
        const glm::dvec3 h = ggx_half_vector(hammersley(i, samples), alpha);
        const double v_dot_h = glm::dot(v, h);
        const glm::dvec3 l = 2.0 * v_dot_h * h - v;
        if (l.z <= 0.0 || v_dot_h <= 0.0) {
            continue;
        }
        // f n.l / p(l) with f = F D V and p = D n.h / (4 v.h).
        const double weight = smith_visibility(nv, l.z, alpha) * 4.0 * l.z * v_dot_h / h.z;
        const double fc = std::pow(1.0 - v_dot_h, 5.0);
        sum += glm::dvec2((1.0 - fc) * weight, fc * weight);
    }
    sum /= static_cast<double>(samples);
    // Single scattering never returns more than arrives; at grazing n.v the estimate can
    // (few samples reflect above the horizon, with large weights): scaled back to 1.
    const double total = sum.x + sum.y;
    return total > 1.0 ? sum / total : sum;
}

BrdfTable make_brdf_table(std::uint32_t size, std::uint32_t samples) {
    BrdfTable t;
    t.size = std::max(size, 2u);
    t.values.resize(static_cast<std::size_t>(t.size) * t.size);
    // Rows on every core; each entry is computed alone, so the table is the same however
    // the rows are shared out.
    parallel_for(
        t.size,
        [&t, samples](std::size_t j) {
            for (std::uint32_t i = 0; i < t.size; ++i) {
                const glm::dvec2 ab = brdf_integral(static_cast<double>(i) / (t.size - 1),
                                                    static_cast<double>(j) / (t.size - 1), samples);
                t.values[j * t.size + i] = glm::vec2(ab);
            }
        },
        std::min<std::size_t>(hardware_threads(), 16));
    return t;
}

glm::dvec2 BrdfTable::lookup(double n_dot_v, double roughness) const {
    const double x = std::clamp(n_dot_v, 0.0, 1.0) * (size - 1);
    const double y = std::clamp(roughness, 0.0, 1.0) * (size - 1);
    const auto i = std::min(static_cast<std::uint32_t>(x), size - 2);
    const auto j = std::min(static_cast<std::uint32_t>(y), size - 2);
    const double fx = x - i, fy = y - j;
    auto at = [&](std::uint32_t a, std::uint32_t b) {
        return glm::dvec2(values[static_cast<std::size_t>(b) * size + a]);
    };
    return glm::mix(glm::mix(at(i, j), at(i + 1, j), fx),
                    glm::mix(at(i, j + 1), at(i + 1, j + 1), fx), fy);
}

std::array<double, 9> sh_basis(glm::dvec3 d) {
    const double x = d.x, y = d.y, z = d.z;
    return {0.282094791773878,
            0.488602511902920 * y,
            0.488602511902920 * z,
            0.488602511902920 * x,
            1.092548430592079 * x * y,
            1.092548430592079 * y * z,
            0.315391565252520 * (3.0 * z * z - 1.0),
            1.092548430592079 * x * z,
            0.546274215296040 * (x * x - y * y)};
}

glm::dvec3 sh_irradiance(const ShCoefficients& c, glm::dvec3 n,
                         const std::array<double, 3>& window) {
    const std::array<double, 9> y = sh_basis(n);
    glm::dvec3 e(0.0);
    for (int i = 0; i < 9; ++i) {
        const int band = kBandOf[i];
        e += c[i] * (kBandKernel[band] * window[band] * y[i]);
    }
    return e;
}

std::array<double, 3> sh_window(double strength) {
    const double t = std::clamp(strength, 0.0, 1.0);
    return {1.0, 1.0 - t * (1.0 - kShWindow[1]), 1.0 - t * (1.0 - kShWindow[2])};
}

double sh_window_strength(const ShCoefficients& c) {
    const std::vector<glm::dvec3> dirs = sphere_points(2562);
    auto rings = [&](double t) {
        const std::array<double, 3> w = sh_window(t);
        for (const glm::dvec3& d : dirs) {
            if (luminance(sh_irradiance(c, d, w)) < 0.0) {
                return true;
            }
        }
        return false;
    };
    if (!rings(0.0)) {
        return 0.0;
    }
    double lo = 0.0, hi = 1.0;
    while (hi - lo > 1.0 / 64.0) {
        const double mid = 0.5 * (lo + hi);
        (rings(mid) ? lo : hi) = mid;
    }
    return hi;
}

std::array<glm::vec4, 9> sh_irradiance_terms(const ShCoefficients& c,
                                             const std::array<double, 3>& window) {
    std::array<glm::vec4, 9> k{};
    for (int i = 0; i < 9; ++i) {
        const int band = kBandOf[i];
        k[i] = glm::vec4(glm::vec3(c[i] * (kBandKernel[band] * window[band])), 0.0f);
    }
    return k;
}

}  // namespace texel::math
