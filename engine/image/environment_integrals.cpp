#include "image/environment_integrals.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/parallel.hpp"
#include "math/environment_math.hpp"
#include "math/ibl_math.hpp"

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

// The angle a texel spans, roughly: the side of a square of its solid angle.
double texel_angle(const EnvironmentTexel& t) {
    return std::sqrt(t.solid_angle);
}

// Calls fn(direction, solid angle) for the texel itself or, when its lobe about `axis`
// (half vectors near `n` for GGX of `alpha`) is narrower than the texel and near it, for
// m x m sub-patches between its corners, each a 1/m^2 share of its solid angle.
template <typename Fn>
void patches(const EnvironmentTexel& t, glm::dvec3 n, glm::dvec3 v, double alpha, Fn fn) {
    const double size = texel_angle(t);
    const glm::dvec3 h = glm::normalize(t.direction + v);
    const double off = std::acos(std::clamp(glm::dot(h, n), -1.0, 1.0));
    // The lobe in l is 2 sqrt(v.h) times as wide as in h (d omega_l = 4 v.h d omega_h):
    // narrower still at grazing view.
    const double lobe = 2.0 * std::sqrt(std::max(glm::dot(v, h), 0.01)) * alpha;
    const int m = off < size + 6.0 * alpha
                      ? static_cast<int>(std::clamp(std::ceil(4.0 * size / lobe), 1.0, 64.0))
                      : 1;
    if (m == 1) {
        fn(t.direction, t.solid_angle);
        return;
    }
    const double share = t.solid_angle / (m * m);
    const glm::dvec3 c00(t.corners[0]), c10(t.corners[1]), c01(t.corners[2]), c11(t.corners[3]);
    for (int j = 0; j < m; ++j) {
        const double b = (j + 0.5) / m;
        for (int i = 0; i < m; ++i) {
            const double a = (i + 0.5) / m;
            const glm::dvec3 d = glm::mix(glm::mix(c00, c10, a), glm::mix(c01, c11, a), b);
            fn(glm::normalize(d), share);
        }
    }
}

}  // namespace

void for_each_texel(const EnvironmentImage& env, double rotation_deg, double intensity,
                    const std::function<void(const EnvironmentTexel&)>& fn, bool corners) {
    const double a = rotation_deg * kPi / 180.0;
    const double ca = std::cos(a), sa = std::sin(a);
    auto turn = [&](glm::dvec3 d) {
        d = glm::normalize(d);
        return glm::dvec3(ca * d.x + sa * d.z, d.y, -sa * d.x + ca * d.z);
    };
    EnvironmentTexel t;
    if (env.layout == EnvironmentLayout::Equirect) {
        const Image& img = env.equirect;
        const std::uint32_t w = img.width(), h = img.height();
        for (std::uint32_t y = 0; y < h; ++y) {
            const double z0 = std::cos(kPi * y / h), z1 = std::cos(kPi * (y + 1) / h);
            t.solid_angle = 2.0 * kPi / w * (z0 - z1);
            // The row's height at its solid-angle centroid (mean of z over the row), so sums
            // of functions linear in the height are exact.
            const double z = 0.5 * (z0 + z1);
            const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
            const double v0 = static_cast<double>(y) / h, v1 = static_cast<double>(y + 1) / h;
            for (std::uint32_t x = 0; x < w; ++x) {
                const double u0 = static_cast<double>(x) / w, u1 = static_cast<double>(x + 1) / w;
                const glm::dvec3 c = math::equirect_direction({0.5 * (u0 + u1), 0.5 * (v0 + v1)});
                const double horizontal = std::sqrt(c.x * c.x + c.z * c.z);
                const glm::dvec3 d = horizontal > 0.0 ? glm::dvec3(c.x / horizontal * ring, z,
                                                                   c.z / horizontal * ring)
                                                      : glm::dvec3(0.0, z > 0.0 ? 1.0 : -1.0, 0.0);
                t.direction = turn(d);
                t.radiance = pixel(img, x, y) * intensity;
                if (corners) {
                    t.corners = {glm::vec3(turn(math::equirect_direction({u0, v0}))),
                                 glm::vec3(turn(math::equirect_direction({u1, v0}))),
                                 glm::vec3(turn(math::equirect_direction({u0, v1}))),
                                 glm::vec3(turn(math::equirect_direction({u1, v1})))};
                }
                fn(t);
            }
        }
        return;
    }
    const std::uint32_t s = env.faces[0].width();
    for (std::uint32_t f = 0; f < 6; ++f) {
        for (std::uint32_t y = 0; y < s; ++y) {
            const double t0 = static_cast<double>(y) / s, t1 = static_cast<double>(y + 1) / s;
            for (std::uint32_t x = 0; x < s; ++x) {
                const double s0 = static_cast<double>(x) / s, s1 = static_cast<double>(x + 1) / s;
                const double x0 = 2.0 * s0 - 1.0, x1 = 2.0 * s1 - 1.0;
                const double y0 = 2.0 * t0 - 1.0, y1 = 2.0 * t1 - 1.0;
                t.solid_angle = corner_area(x0, y0) - corner_area(x0, y1) - corner_area(x1, y0) +
                                corner_area(x1, y1);
                t.direction = turn(math::cube_direction(f, {0.5 * (s0 + s1), 0.5 * (t0 + t1)}));
                t.radiance = pixel(env.faces[f], x, y) * intensity;
                if (corners) {
                    t.corners = {glm::vec3(turn(math::cube_direction(f, {s0, t0}))),
                                 glm::vec3(turn(math::cube_direction(f, {s1, t0}))),
                                 glm::vec3(turn(math::cube_direction(f, {s0, t1}))),
                                 glm::vec3(turn(math::cube_direction(f, {s1, t1})))};
                }
                fn(t);
            }
        }
    }
}

std::vector<EnvironmentTexel> environment_texels(const EnvironmentImage& env, double rotation_deg,
                                                 double intensity) {
    std::vector<EnvironmentTexel> texels;
    texels.reserve(env.source_texels());
    for_each_texel(env, rotation_deg, intensity,
                   [&](const EnvironmentTexel& t) { texels.push_back(t); });
    return texels;
}

ShProjection project_sh(const EnvironmentImage& env, double rotation_deg, double intensity) {
    ShProjection p;
    for_each_texel(
        env, rotation_deg, intensity,
        [&](const EnvironmentTexel& t) {
            const std::array<double, 9> y = math::sh_basis(t.direction);
            for (int i = 0; i < 9; ++i) {
                p.sh[i] += t.radiance * (y[i] * t.solid_angle);
            }
            p.mean += t.radiance * t.solid_angle;
        },
        false);
    p.mean /= 4.0 * kPi;
    return p;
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

namespace {

// A texel cut into k x k patches between its corners, each with the area it spans on the
// sphere, scaled so that they add up to the texel's exact solid angle: (direction, solid
// angle) per patch.
std::vector<std::pair<glm::dvec3, double>> texel_patches(const EnvironmentTexel& t,
                                                         std::uint32_t k) {
    const glm::dvec3 c00(t.corners[0]), c10(t.corners[1]), c01(t.corners[2]), c11(t.corners[3]);
    auto at = [&](double s, double u) {
        return glm::normalize((1.0 - u) * ((1.0 - s) * c00 + s * c10) +
                              u * ((1.0 - s) * c01 + s * c11));
    };
    std::vector<std::pair<glm::dvec3, double>> patches;
    double total = 0.0;
    for (std::uint32_t j = 0; j < k; ++j) {
        for (std::uint32_t i = 0; i < k; ++i) {
            const double s0 = static_cast<double>(i) / k, s1 = static_cast<double>(i + 1) / k;
            const double u0 = static_cast<double>(j) / k, u1 = static_cast<double>(j + 1) / k;
            const glm::dvec3 a = at(s0, u0), b = at(s1, u0), c = at(s0, u1), d = at(s1, u1);
            const double area = 0.5 * (glm::length(glm::cross(b - a, c - a)) +
                                       glm::length(glm::cross(b - d, c - d)));
            patches.emplace_back(at(0.5 * (s0 + s1), 0.5 * (u0 + u1)), area);
            total += area;
        }
    }
    for (auto& [d, area] : patches) {
        area = total > 0.0 ? area / total * t.solid_angle : t.solid_angle / (k * k);
    }
    return patches;
}

}  // namespace

std::array<Image, 6> irradiance_cube(const EnvironmentImage& env, double rotation_deg,
                                     double intensity, std::uint32_t size, std::uint32_t threads) {
    constexpr std::uint32_t kBinsU = 128, kBinsV = 64;
    struct Bin {
        glm::dvec3 power{0.0};      // sum L dOmega
        glm::dvec3 direction{0.0};  // sum d dOmega (lum L + tiny): the power's mean direction
    };
    std::vector<Bin> bins(kBinsU * kBinsV);
    auto add = [&](glm::dvec3 d, double omega, glm::dvec3 radiance) {
        const glm::dvec2 uv = math::equirect_uv(d);
        const auto bu = std::min(kBinsU - 1, static_cast<std::uint32_t>(uv.x * kBinsU));
        const auto bv = std::min(kBinsV - 1, static_cast<std::uint32_t>(uv.y * kBinsV));
        Bin& b = bins[bv * kBinsU + bu];
        b.power += radiance * omega;
        // A dark patch still places the bin (1e-30: an all-black bin's direction).
        b.direction += d * (omega * (math::luminance(radiance) + 1e-30));
    };
    // A texel larger than a bin (a 1x1 cube's 90-degree faces) is cut into k x k patches
    // between its corners, each with the area it spans on the sphere, scaled so that they
    // add up to the texel's exact solid angle: its power is kept, and spread as it lies.
    const double bin_omega = 4.0 * kPi / static_cast<double>(bins.size());
    for_each_texel(env, rotation_deg, intensity, [&](const EnvironmentTexel& t) {
        if (t.solid_angle <= 2.0 * bin_omega) {
            add(t.direction, t.solid_angle, t.radiance);
            return;
        }
        const auto k = static_cast<std::uint32_t>(std::ceil(std::sqrt(t.solid_angle / bin_omega)));
        for (const auto& [d, omega] : texel_patches(t, k)) {
            add(d, omega, t.radiance);
        }
    });
    struct Source {
        glm::dvec3 direction, power;
    };
    std::vector<Source> sources;
    for (const Bin& b : bins) {
        const double len = glm::length(b.direction);
        if (len > 0.0 && b.power != glm::dvec3(0.0)) {
            sources.push_back({b.direction / len, b.power});
        }
    }
    std::array<Image, 6> faces;
    for (Image& f : faces) {
        f = Image(size, size, 4, PixelType::F32);
    }
    parallel_for(
        std::size_t{6} * size,
        [&](std::size_t item) {
            const auto row = static_cast<std::uint32_t>(item);
            const std::uint32_t face = row / size, y = row % size;
            for (std::uint32_t x = 0; x < size; ++x) {
                const glm::dvec3 n = glm::normalize(
                    math::cube_direction(face, {(x + 0.5) / size, (y + 0.5) / size}));
                glm::dvec3 e(0.0);
                for (const Source& src : sources) {
                    const double c = glm::dot(n, src.direction);
                    if (c > 0.0) {
                        e += src.power * c;
                    }
                }
                for (int ch = 0; ch < 3; ++ch) {
                    faces[face].set(x, y, ch, static_cast<float>(e[ch]));
                }
                faces[face].set(x, y, 3, 1.0f);
            }
        },
        threads);
    return faces;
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

namespace {

// Sums `texels` weighted by the metallic-roughness BRDF: specular F D V with Fresnel
// from `f0`, plus the diffuse lobe (1 - F) `diffuse` / pi when `diffuse` is not zero.
glm::dvec3 brdf_sum(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n, glm::dvec3 v,
                    double roughness, glm::dvec3 f0, glm::dvec3 diffuse,
                    glm::dvec3 specular_scale = glm::dvec3(1.0)) {
    const double alpha = math::ggx_alpha(roughness);
    const double n_dot_v = std::max(glm::dot(n, v), 1e-4);
    const bool lambert = diffuse != glm::dvec3(0.0);
    glm::dvec3 sum(0.0);
    for (const EnvironmentTexel& t : texels) {
        if (glm::dot(n, t.direction) < -2.0 * texel_angle(t)) {
            continue;  // wholly below the surface
        }
        patches(t, n, v, alpha, [&](glm::dvec3 l, double omega) {
            const double n_dot_l = glm::dot(n, l);
            const glm::dvec3 hv = l + v;
            const double len = glm::length(hv);
            if (n_dot_l <= 0.0 || len <= 0.0) {
                return;
            }
            const glm::dvec3 h = hv / len;
            const double n_dot_h = std::clamp(glm::dot(n, h), 0.0, 1.0);
            const double v_dot_h = std::clamp(glm::dot(v, h), 0.0, 1.0);
            const glm::dvec3 f = f0 + (1.0 - f0) * std::pow(1.0 - v_dot_h, 5.0);
            const double dv = math::ggx_distribution(n_dot_h, alpha) *
                              math::smith_visibility(n_dot_v, std::max(n_dot_l, 1e-4), alpha);
            glm::dvec3 brdf = f * dv * specular_scale;
            if (lambert) {
                brdf += (1.0 - f) * diffuse / kPi;
            }
            sum += t.radiance * brdf * (n_dot_l * omega);
        });
    }
    return sum;
}

}  // namespace

glm::dvec3 exact_specular(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n, glm::dvec3 v,
                          double roughness, glm::dvec3 f0) {
    return brdf_sum(texels, n, v, roughness, f0, glm::dvec3(0.0));
}

glm::dvec3 exact_radiance(const std::vector<EnvironmentTexel>& texels, glm::dvec3 n, glm::dvec3 v,
                          glm::dvec3 base, double metallic, double roughness) {
    const double m = std::clamp(metallic, 0.0, 1.0);
    const glm::dvec3 f0 = glm::mix(glm::dvec3(0.04), base, m);
    // The energy single scattering loses, E_ms = 1 - (A + B), returned as the shader does.
    const glm::dvec2 ab =
        math::brdf_integral(std::clamp(glm::dot(n, v), 0.0, 1.0), roughness, 1024);
    const double e_ms = std::clamp(1.0 - (ab.x + ab.y), 0.0, 1.0);
    const glm::dvec3 f_avg = f0 + (1.0 - f0) / 21.0;
    const glm::dvec3 scale = 1.0 + e_ms * f_avg / (1.0 - f_avg * e_ms);
    return brdf_sum(texels, n, v, roughness, f0, base * (1.0 - m), scale);
}

bool specular_lobe_unresolved(double texel_angle, double n_dot_v, double roughness) {
    const double alpha = math::ggx_alpha(roughness);
    const double across = 2.0 * alpha * std::max(n_dot_v, 1e-4);
    return across < texel_angle / 64.0;
}

glm::dvec3 sampled_specular(const EnvironmentImage& env, glm::dvec3 n, glm::dvec3 v,
                            double roughness, glm::dvec3 f0, std::uint32_t samples) {
    const double alpha = math::ggx_alpha(roughness);
    const double n_dot_v = std::clamp(glm::dot(n, v), 1e-4, 1.0);
    auto nearest = [&](glm::dvec3 d) {
        if (env.layout == EnvironmentLayout::Equirect) {
            const glm::dvec2 uv = math::equirect_uv(d);
            const Image& img = env.equirect;
            const auto x =
                std::min(static_cast<std::uint32_t>(uv.x * img.width()), img.width() - 1);
            const auto y =
                std::min(static_cast<std::uint32_t>(uv.y * img.height()), img.height() - 1);
            return pixel(img, x, y);
        }
        const math::CubeCoord c = math::cube_coord(d);
        const Image& img = env.faces[c.face];
        const auto x = std::min(static_cast<std::uint32_t>(c.st.x * img.width()), img.width() - 1);
        const auto y =
            std::min(static_cast<std::uint32_t>(c.st.y * img.height()), img.height() - 1);
        return pixel(img, x, y);
    };
    glm::dvec3 sum(0.0);
    for (std::uint32_t i = 0; i < samples; ++i) {
        const glm::dvec3 h =
            math::from_tangent_space(math::ggx_half_vector(math::hammersley(i, samples), alpha), n);
        const double v_dot_h = glm::dot(v, h);
        const glm::dvec3 l = 2.0 * v_dot_h * h - v;
        const double n_dot_l = glm::dot(n, l);
        const double n_dot_h = glm::dot(n, h);
        if (n_dot_l <= 0.0 || v_dot_h <= 0.0 || n_dot_h <= 0.0) {
            continue;
        }
        const glm::dvec3 f = f0 + (1.0 - f0) * std::pow(1.0 - v_dot_h, 5.0);
        // f n.l / p(l), p = D n.h / (4 v.h).
        const double w =
            math::smith_visibility(n_dot_v, n_dot_l, alpha) * 4.0 * n_dot_l * v_dot_h / n_dot_h;
        sum += nearest(l) * f * w;
    }
    return sum / static_cast<double>(samples);
}

glm::dvec3 exact_prefiltered(const std::vector<EnvironmentTexel>& texels, glm::dvec3 r,
                             double roughness) {
    const double alpha = math::ggx_alpha(roughness);
    glm::dvec3 sum(0.0);
    double weight = 0.0;
    for (const EnvironmentTexel& t : texels) {
        if (glm::dot(r, t.direction) < -2.0 * texel_angle(t)) {
            continue;
        }
        patches(t, r, r, alpha, [&](glm::dvec3 l, double omega) {
            const double n_dot_l = glm::dot(r, l);
            if (n_dot_l <= 0.0) {
                return;
            }
            const glm::dvec3 h = glm::normalize(r + l);
            const double w = math::ggx_distribution(std::clamp(glm::dot(r, h), 0.0, 1.0), alpha) *
                             n_dot_l * omega;
            sum += t.radiance * w;
            weight += w;
        });
    }
    return weight > 0.0 ? sum / weight : glm::dvec3(0.0);
}

}  // namespace texel::image
