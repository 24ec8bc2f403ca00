#include "scene/highlight_cube.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "math/environment_math.hpp"

namespace texel::scene {

namespace {

constexpr double kPi = 3.14159265358979323846;

// pbr.glsl's clamp of perceptual roughness.
double ggx_alpha(double roughness) {
    const double r = std::clamp(roughness, 0.045, 1.0);
    return r * r;
}

// The face's texel centre directions, unit.
std::vector<glm::dvec3> face_directions(std::uint32_t face, std::uint32_t size) {
    std::vector<glm::dvec3> dirs(static_cast<std::size_t>(size) * size);
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            const glm::dvec2 st((x + 0.5) / size, (y + 0.5) / size);
            dirs[static_cast<std::size_t>(y) * size + x] =
                glm::normalize(math::cube_direction(face, st));
        }
    }
    return dirs;
}

std::vector<double> face_solid_angles(std::uint32_t size) {
    std::vector<double> omega(static_cast<std::size_t>(size) * size);
    for (std::uint32_t y = 0; y < size; ++y) {
        for (std::uint32_t x = 0; x < size; ++x) {
            omega[static_cast<std::size_t>(y) * size + x] = cube_texel_solid_angle(x, y, size);
        }
    }
    return omega;
}

// Below this fraction of the peak the lobe is taken as 0 (saves the pow of texels far
// from the light; the energy left out is far below the rounding of the sums).
constexpr double kLobeCutoff = 1e-9;

// The cosine below which lobe_value(lobe, c) < kLobeCutoff * peak (-1: never).
double lobe_cutoff_cos(const HighlightLobe& lobe) {
    if (lobe.kind == LobeKind::BlinnPhong) {
        const double k = std::max(static_cast<double>(lobe.parameter), 0.0) * 0.5;
        if (k <= 0.0) {
            return -1.0;
        }
        return std::max(-1.0, 2.0 * std::exp(std::log(kLobeCutoff) / k) - 1.0);
    }
    return -1.0;  // GGX: heavy tails, cheap to evaluate everywhere
}

// Runs fn(face) for the six faces on up to six threads.
template <typename Fn>
void for_each_face(Fn&& fn) {
    parallel_for(6, [&fn](std::size_t f) { fn(static_cast<std::uint32_t>(f)); });
}

std::array<image::Image, 6> black_faces(std::uint32_t size) {
    std::array<image::Image, 6> faces;
    for (image::Image& f : faces) {
        f = image::Image(size, size, 4, image::PixelType::F32);
        for (std::uint32_t y = 0; y < size; ++y) {
            for (std::uint32_t x = 0; x < size; ++x) {
                f.set(x, y, 3, 1.0f);
            }
        }
    }
    return faces;
}

void add_rgb(image::Image& img, std::uint32_t x, std::uint32_t y, const glm::dvec3& v) {
    for (int c = 0; c < 3; ++c) {
        img.set(x, y, c, static_cast<float>(img.get(x, y, c) + v[c]));
    }
}

}  // namespace

HighlightLobe material_lobe(const Material& m) {
    if (m.shading == Shading::MetallicRoughness) {
        return {LobeKind::Ggx, m.roughness};
    }
    return {LobeKind::BlinnPhong, m.shininess};
}

double lobe_value(const HighlightLobe& lobe, double cos_theta) {
    const double half = std::clamp((1.0 + cos_theta) * 0.5, 0.0, 1.0);  // (N.H)^2
    if (lobe.kind == LobeKind::BlinnPhong) {
        const double s = std::max(static_cast<double>(lobe.parameter), 0.0);
        return (s + 8.0) / 8.0 * std::pow(half, s * 0.5);
    }
    const double a2 = ggx_alpha(lobe.parameter) * ggx_alpha(lobe.parameter);
    const double d = half * (a2 - 1.0) + 1.0;
    return a2 / (kPi * d * d);
}

double lobe_energy(const HighlightLobe& lobe) {
    if (lobe.kind == LobeKind::BlinnPhong) {
        const double s = std::max(static_cast<double>(lobe.parameter), 0.0);
        return (s + 8.0) * kPi / (s + 2.0);
    }
    return 4.0;
}

double cube_texel_solid_angle(std::uint32_t x, std::uint32_t y, std::uint32_t size) {
    // The solid angle of the face rectangle [-1, u] x [-1, v] at distance 1 differs from
    // that of a corner patch by atan2(u v, sqrt(u^2 + v^2 + 1)); a texel is the signed
    // sum over its four corners.
    auto area = [](double u, double v) {
        return std::atan2(u * v, std::sqrt(u * u + v * v + 1.0));
    };
    const double inv = 2.0 / size;
    const double u0 = x * inv - 1.0, u1 = (x + 1) * inv - 1.0;
    const double v0 = y * inv - 1.0, v1 = (y + 1) * inv - 1.0;
    return std::fabs(area(u0, v0) - area(u0, v1) - area(u1, v0) + area(u1, v1));
}

std::vector<DistantLight> distant_lights(const std::vector<Light>& lights, glm::vec3 centre) {
    std::vector<DistantLight> out;
    const std::size_t n = std::min(lights.size(), kMaxLights);
    for (std::size_t i = 0; i < n; ++i) {
        const Light& light = lights[i];
        DistantLight d;
        glm::dvec3 radiance = glm::dvec3(light.color) * static_cast<double>(light.intensity);
        if (light.type == LightType::Directional) {
            d.direction = glm::normalize(glm::dvec3(light.direction));
        } else {
            const glm::dvec3 to_light = glm::dvec3(light.position) - glm::dvec3(centre);
            const double dist2 = std::max(glm::dot(to_light, to_light), 1e-8);
            d.direction = to_light / std::sqrt(dist2);
            double attenuation = 1.0 / dist2;
            if (light.range > 0.0f) {
                const double r = dist2 / (static_cast<double>(light.range) * light.range);
                attenuation *= std::clamp(1.0 - r * r, 0.0, 1.0);
            }
            if (light.type == LightType::Spot) {
                // The cone as the frames carry it (render/view.cpp): outer within
                // (0, pi/2], inner below it.
                const double outer =
                    std::clamp(static_cast<double>(light.outer_cone), 1e-4, 1.5707963);
                const double inner = std::clamp(static_cast<double>(light.inner_cone), 0.0, outer);
                const double cos_outer = std::cos(outer);
                const double scale = 1.0 / std::max(std::cos(inner) - cos_outer, 1e-4);
                const double t =
                    std::clamp((glm::dot(glm::normalize(glm::dvec3(light.direction)), d.direction) -
                                cos_outer) *
                                   scale,
                               0.0, 1.0);
                attenuation *= t * t;
            }
            radiance *= attenuation;
        }
        radiance = glm::min(radiance, glm::dvec3(65504.0));
        if (!(glm::length(d.direction) > 0.5) || !(radiance.x + radiance.y + radiance.z > 0.0)) {
            continue;
        }
        d.radiance = radiance;
        out.push_back(d);
    }
    return out;
}

namespace {

// A light whose lobe the texels miss: its exact energy splatted bilinearly into the four
// texels about its direction (off the face's last texel centre the weight stays on the
// edge texel).
void splat_light(const DistantLight& light, double energy, std::uint32_t size,
                 const std::vector<double>& omega, std::array<image::Image, 6>& specular) {
    const math::CubeCoord cc = math::cube_coord(light.direction);
    const double u = cc.st.x * size - 0.5, v = cc.st.y * size - 0.5;
    const double fu = std::floor(u), fv = std::floor(v);
    const double wu = u - fu, wv = v - fv;
    for (int k = 0; k < 4; ++k) {
        const int dx = k & 1, dy = k >> 1;
        const double w = (dx ? wu : 1.0 - wu) * (dy ? wv : 1.0 - wv);
        // Off the face's last texel centre the weight stays on the edge texel.
        const auto x = static_cast<std::uint32_t>(
            std::clamp(static_cast<long long>(fu) + dx, 0ll, static_cast<long long>(size) - 1));
        const auto y = static_cast<std::uint32_t>(
            std::clamp(static_cast<long long>(fv) + dy, 0ll, static_cast<long long>(size) - 1));
        if (w > 0.0) {
            add_rgb(specular[cc.face], x, y,
                    light.radiance * (energy * w / omega[static_cast<std::size_t>(y) * size + x]));
        }
    }
}

// Lambert irradiance by the normal: smooth, sampled at the texel centres.
void bake_irradiance(const std::vector<DistantLight>& lights, std::uint32_t diffuse_size,
                     std::array<image::Image, 6>& diffuse) {
    for_each_face([&](std::uint32_t face) {
        const std::vector<glm::dvec3> dirs = face_directions(face, diffuse_size);
        for (std::uint32_t y = 0; y < diffuse_size; ++y) {
            for (std::uint32_t x = 0; x < diffuse_size; ++x) {
                const glm::dvec3& n = dirs[static_cast<std::size_t>(y) * diffuse_size + x];
                glm::dvec3 sum(0.0);
                for (const DistantLight& l : lights) {
                    sum += l.radiance * std::max(glm::dot(n, l.direction), 0.0);
                }
                add_rgb(diffuse[face], x, y, sum);
            }
        }
    });
}

}  // namespace

HighlightCube bake_highlight_cube(const std::vector<DistantLight>& lights,
                                  const HighlightLobe& lobe, std::uint32_t size,
                                  std::uint32_t diffuse_size) {
    Timer timer;
    size = std::max(size, 1u);
    diffuse_size = std::max(diffuse_size, 1u);
    HighlightCube cube;
    cube.specular = black_faces(size);
    cube.diffuse = black_faces(diffuse_size);
    const std::vector<double> omega = face_solid_angles(size);
    const double cutoff = lobe_cutoff_cos(lobe);
    const double energy = lobe_energy(lobe);

    // Pass 1: each light's sampled energy, per face.
    std::vector<std::array<double, 6>> sampled(lights.size(), std::array<double, 6>{});
    for_each_face([&](std::uint32_t face) {
        const std::vector<glm::dvec3> dirs = face_directions(face, size);
        for (std::size_t i = 0; i < lights.size(); ++i) {
            double sum = 0.0;
            for (std::size_t t = 0; t < dirs.size(); ++t) {
                const double c = glm::dot(dirs[t], lights[i].direction);
                if (c > cutoff) {
                    sum += lobe_value(lobe, c) * omega[t];
                }
            }
            sampled[i][face] = sum;
        }
    });
    // Each light's scale to its exact energy, or a splat where the texels miss the lobe.
    std::vector<double> scale(lights.size(), 0.0);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        double s = 0.0;
        for (double f : sampled[i]) {
            s += f;
        }
        if (s >= 0.25 * energy) {
            scale[i] = energy / s;
        }
    }
    // Pass 2: the scaled lobes.
    for_each_face([&](std::uint32_t face) {
        const std::vector<glm::dvec3> dirs = face_directions(face, size);
        image::Image& img = cube.specular[face];
        for (std::uint32_t y = 0; y < size; ++y) {
            for (std::uint32_t x = 0; x < size; ++x) {
                const glm::dvec3& d = dirs[static_cast<std::size_t>(y) * size + x];
                glm::dvec3 sum(0.0);
                for (std::size_t i = 0; i < lights.size(); ++i) {
                    const double c = glm::dot(d, lights[i].direction);
                    if (scale[i] > 0.0 && c > cutoff) {
                        sum += lights[i].radiance * (lobe_value(lobe, c) * scale[i]);
                    }
                }
                add_rgb(img, x, y, sum);
            }
        }
    });
    for (std::size_t i = 0; i < lights.size(); ++i) {
        if (scale[i] <= 0.0) {
            ++cube.splatted;
            splat_light(lights[i], energy, size, omega, cube.specular);
        }
    }
    bake_irradiance(lights, diffuse_size, cube.diffuse);
    cube.bake_ms = timer.elapsed_ms();
    return cube;
}

}  // namespace texel::scene
