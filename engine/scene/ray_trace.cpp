#include "scene/ray_trace.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <vector>

#include "core/parallel.hpp"
#include "core/timer.hpp"
#include "image/pyramid.hpp"
#include "math/environment_math.hpp"
#include "scene/bvh.hpp"

namespace texel::scene {
namespace {

using glm::dvec2;
using glm::dvec3;

struct Triangle {
    dvec3 p[3];
    dvec3 n[3];
    dvec2 uv[3];
    int material;
    bool mirrored;  // the instance's transform mirrors (winding reversed)
};

double wrap(double x, Wrap mode) {
    switch (mode) {
        case Wrap::Repeat:
            return x - std::floor(x);
        case Wrap::MirroredRepeat: {
            const double m = x - 2.0 * std::floor(x * 0.5);
            return m > 1.0 ? 2.0 - m : m;
        }
        default:
            return std::clamp(x, 0.0, 1.0);
    }
}

glm::dvec4 border_color(const Sampler& s) {
    switch (s.border) {
        case Border::OpaqueBlack:
            return {0.0, 0.0, 0.0, 1.0};
        case Border::OpaqueWhite:
            return {1.0, 1.0, 1.0, 1.0};
        case Border::Custom:
            return glm::dvec4(s.border_color);
        default:
            return glm::dvec4(0.0);
    }
}

// Bilinear at level 0, linear values (sRGB formats decoded per texel). Clamp to border
// reads the border colour for texels outside the image, as the GPU's sampler does.
dvec3 sample_image(const image::Image& img, image::TexelFormat format, const Sampler& sm, dvec2 uv,
                   double* alpha) {
    const bool srgb = image::is_srgb(format);
    const bool border_s = sm.wrap_s == Wrap::ClampToBorder;
    const bool border_t = sm.wrap_t == Wrap::ClampToBorder;
    // Far outside under clamp to border: every tap is the border (and the index stays in
    // range of a long long).
    if ((border_s && !(uv.x > -1.0 && uv.x < 2.0)) || (border_t && !(uv.y > -1.0 && uv.y < 2.0))) {
        const glm::dvec4 b = border_color(sm);
        if (alpha) {
            *alpha = b.a;
        }
        return dvec3(b);
    }
    const double u = (border_s ? uv.x : wrap(uv.x, sm.wrap_s)) * img.width() - 0.5;
    const double v = (border_t ? uv.y : wrap(uv.y, sm.wrap_t)) * img.height() - 0.5;
    const double fx = std::floor(u), fy = std::floor(v);
    const double ax = u - fx, ay = v - fy;
    const auto w = static_cast<long long>(img.width()), h = static_cast<long long>(img.height());
    // A texel index, or -1 for the border.
    auto address = [](long long i, long long n, Wrap mode) {
        if (mode == Wrap::Repeat) {
            return ((i % n) + n) % n;
        }
        if (mode == Wrap::ClampToBorder) {
            return i < 0 || i >= n ? -1ll : i;
        }
        return std::clamp(i, 0ll, n - 1);
    };
    const glm::dvec4 border = border_color(sm);
    dvec3 out(0.0);
    double a = 0.0;
    for (int j = 0; j < 2; ++j) {
        for (int i = 0; i < 2; ++i) {
            const double weight = (i ? ax : 1.0 - ax) * (j ? ay : 1.0 - ay);
            const long long x = address(static_cast<long long>(fx) + i, w, sm.wrap_s);
            const long long y = address(static_cast<long long>(fy) + j, h, sm.wrap_t);
            if (x < 0 || y < 0) {
                out += weight * dvec3(border);
                a += weight * border.a;
                continue;
            }
            const auto xi = static_cast<std::uint32_t>(x), yi = static_cast<std::uint32_t>(y);
            for (int c = 0; c < 3; ++c) {
                const float t = img.get(xi, yi, c);
                out[c] += weight * (srgb ? image::srgb_to_linear(t) : t);
            }
            a += weight * img.get(xi, yi, 3);
        }
    }
    if (alpha) {
        *alpha = a;
    }
    return out;
}

dvec3 sample_texture(const Texture& tex, dvec2 uv, double* alpha) {
    return sample_image(tex.pixels, tex.format, tex.sampler, uv, alpha);
}

class Tracer {
public:
    Tracer(const Scene& scene, const TraceOptions& options, const std::vector<Triangle>& tris,
           const TriangleBvh& bvh)
        : m_scene(scene), m_options(options), m_tris(tris), m_bvh(bvh) {
        const double a = glm::radians(-static_cast<double>(scene.environment.rotation_deg));
        m_turn = glm::dmat3(dvec3(std::cos(a), 0.0, -std::sin(a)), dvec3(0.0, 1.0, 0.0),
                            dvec3(std::sin(a), 0.0, std::cos(a)));
        // The slide is read with the renderer's sampler (its wrap mode and border).
        m_spot = scene.projector(ProjectorKind::Spot);
        m_omni = scene.projector(ProjectorKind::Omni);
        if (m_spot) {
            m_slide_sampler = m_spot->slide_sampler();
            m_slide_view_proj = glm::dmat4(m_spot->view_projection());
        }
    }

    // The projection lights at p (scene::Projector; shaders/include/projectors.glsl): the
    // slide's image at the point's projective coordinates (nothing behind its plane), and
    // the omni cube in the direction from the light; each over the squared distance. `shade`
    // takes (l, radiance).
    template <typename Shade>
    void projector_lights(const dvec3& p, Shade&& shade) const {
        if (m_spot) {
            const glm::dvec4 q = m_slide_view_proj * glm::dvec4(p, 1.0);
            if (q.w > 0.0) {
                const dvec3 to = dvec3(m_spot->position) - p;
                const double d2 = std::max(glm::dot(to, to), 1e-8);
                const dvec2 uv(0.5 * (q.x / q.w + 1.0), 0.5 * (q.y / q.w + 1.0));
                const dvec3 image =
                    sample_image(m_spot->image, m_spot->format, m_slide_sampler, uv, nullptr);
                const dvec3 rad =
                    glm::min(image * (static_cast<double>(m_spot->resolved_intensity()) / d2),
                             dvec3(image::kMaxHalfRadiance));
                shade(to / std::sqrt(d2), rad);
            }
        }
        if (m_omni && m_omni->cube) {
            const dvec3 from = p - dvec3(m_omni->position);
            const double len2 = glm::dot(from, from);
            const dvec3 d = len2 > 1e-16 ? from / std::sqrt(len2) : dvec3(1.0, 0.0, 0.0);
            const dvec3 color = m_omni->cube->lookup(d);
            const dvec3 rad = glm::min(
                color * (static_cast<double>(m_omni->resolved_intensity()) / std::max(len2, 1e-8)),
                dvec3(image::kMaxHalfRadiance));
            shade(-d, rad);
        }
    }

    dvec3 environment(const dvec3& d) const {
        const Environment& env = m_scene.environment;
        if (!env.image) {
            return dvec3(m_scene.background);
        }
        const dvec3 v =
            env.image->lookup(glm::normalize(m_turn * d)) * static_cast<double>(env.intensity);
        return glm::min(v, dvec3(image::kMaxHalfRadiance));
    }

    dvec3 radiance(const dvec3& o, const dvec3& d, std::uint32_t depth, bool primary,
                   std::atomic<std::uint64_t>& rays, bool* missed = nullptr) const {
        rays.fetch_add(1, std::memory_order_relaxed);
        RayHit hit;
        if (!m_bvh.intersect(o, d, hit)) {
            if (missed) {
                *missed = true;
            }
            if (primary && m_options.transparent_misses) {
                return dvec3(0.0);
            }
            return primary && !m_options.background_environment ? dvec3(m_scene.background)
                                                                : environment(d);
        }
        const Triangle& t = m_tris[hit.triangle];
        const double b0 = 1.0 - hit.b1 - hit.b2;
        const dvec3 p = o + hit.t * d;
        dvec3 n = b0 * t.n[0] + hit.b1 * t.n[1] + hit.b2 * t.n[2];
        const double len = glm::length(n);
        const dvec3 face = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]) * (t.mirrored ? -1.0 : 1.0);
        n = len > 0.0 ? n / len : glm::normalize(face);
        // The back of a surface turns the frame over, as gl_FrontFacing does.
        if (glm::dot(face, d) > 0.0) {
            n = -n;
        }
        const dvec2 uv = b0 * t.uv[0] + hit.b1 * t.uv[1] + hit.b2 * t.uv[2];
        const Material& m = m_scene.materials[t.material];
        dvec3 base(m.base_color);
        if (m.base_color_texture >= 0) {
            base *= sample_texture(m_scene.textures[m.base_color_texture], uv, nullptr);
        }
        if (m.unlit) {
            return glm::min(base, dvec3(image::kMaxHalfRadiance));
        }
        const dvec3 v = -d;
        dvec3 color = base * dvec3(m_scene.ambient);
        const double normalisation = (m.shininess + 8.0) / 8.0;
        auto shade = [&](const dvec3& l, const dvec3& rad) {
            const double ndl = std::max(glm::dot(n, l), 0.0);
            const dvec3 h = glm::normalize(l + v);
            const double spec =
                ndl > 0.0 ? normalisation * std::pow(std::max(glm::dot(n, h), 0.0), m.shininess)
                          : 0.0;
            color += base * rad * ndl + rad * static_cast<double>(m.specular) * spec * ndl;
        };
        for (std::size_t i = 0; i < std::min(m_scene.lights.size(), kMaxLights); ++i) {
            const Light& light = m_scene.lights[i];
            dvec3 l;
            dvec3 rad = dvec3(light.color) * static_cast<double>(light.intensity);
            if (light.type == LightType::Directional) {
                l = glm::normalize(dvec3(light.direction));
            } else {
                const dvec3 to = dvec3(light.position) - p;
                const double d2 = std::max(glm::dot(to, to), 1e-8);
                l = to / std::sqrt(d2);
                rad /= d2;
            }
            shade(l, rad);
        }
        projector_lights(p, shade);
        if (m.chrome > 0.0f) {
            const dvec3 r = math::reflect_about(d, n);
            const dvec3 mirrored = depth + 1 < m_options.max_depth
                                       ? radiance(p, r, depth + 1, false, rays)
                                       : environment(r);
            color = glm::mix(color, mirrored, std::clamp(static_cast<double>(m.chrome), 0.0, 1.0));
        }
        color += dvec3(m.emissive);
        return glm::clamp(color, 0.0, static_cast<double>(image::kMaxHalfRadiance));
    }

private:
    const Scene& m_scene;
    const TraceOptions& m_options;
    const std::vector<Triangle>& m_tris;
    const TriangleBvh& m_bvh;
    glm::dmat3 m_turn{1.0};
    const Projector* m_spot = nullptr;
    const Projector* m_omni = nullptr;
    Sampler m_slide_sampler;
    glm::dmat4 m_slide_view_proj{1.0};
};

}  // namespace

namespace {

// Every instance's triangles in world space (normals by the inverse transpose); refused for
// a material the reference does not shade.
Result<std::vector<Triangle>> world_triangles(const Scene& scene) {
    std::vector<Triangle> tris;
    for (const Instance& inst : scene.instances) {
        const Material& m = scene.materials[inst.material];
        if (m.shading == Shading::MetallicRoughness && !m.unlit) {
            return make_error(ErrorCode::Unsupported,
                              "scene " + scene.name + ": material \"" + m.name +
                                  "\" is metallic-roughness; the traced reference shades "
                                  "unlit, Blinn-Phong and mirror materials only");
        }
        const Mesh& mesh = scene.meshes[inst.mesh];
        const glm::dmat4 model(inst.transform);
        const glm::dmat3 normal = glm::transpose(glm::inverse(glm::dmat3(model)));
        const bool mirrored = glm::determinant(glm::dmat3(model)) < 0.0;
        for (std::size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
            Triangle t;
            for (int j = 0; j < 3; ++j) {
                const Vertex& v = mesh.vertices[mesh.indices[k + j]];
                t.p[j] = dvec3(model * glm::dvec4(dvec3(v.position), 1.0));
                t.n[j] = normal * dvec3(v.normal);
                t.uv[j] = dvec2(v.uv);
            }
            t.material = inst.material;
            t.mirrored = mirrored;
            tris.push_back(t);
        }
    }
    return tris;
}

}  // namespace

Result<image::Image> trace_reference(const Scene& scene, const Camera& camera,
                                     const TraceOptions& options, TraceStats* stats) {
    if (options.width == 0 || options.height == 0 || options.width > 16384 ||
        options.height > 16384) {
        return make_error(ErrorCode::InvalidArgument, "traced reference: size out of range");
    }
    Timer build_timer;
    auto tris = world_triangles(scene);
    TEXEL_TRY(tris);
    std::vector<TriangleBvh::Corners> corners;
    corners.reserve(tris->size());
    for (const Triangle& t : *tris) {
        corners.push_back({t.p[0], t.p[1], t.p[2]});
    }
    const TriangleBvh bvh(std::move(corners));
    const double build_ms = build_timer.elapsed_ms();

    Timer trace_timer;
    const double aspect = static_cast<double>(options.width) / options.height;
    const glm::dmat4 inv =
        glm::inverse(glm::dmat4(camera.projection_matrix(static_cast<float>(aspect))) *
                     glm::dmat4(math::view_matrix(camera.pose)));
    image::Image out(options.width, options.height, 4, image::PixelType::F32);
    Tracer tracer(scene, options, *tris, bvh);
    std::atomic<std::uint64_t> rays{0};
    const std::uint32_t n_samples = std::clamp(options.samples, 1u, 16u);
    parallel_for(
        options.height,
        [&](std::size_t row) {
            const auto y = static_cast<std::uint32_t>(row);
            for (std::uint32_t x = 0; x < options.width; ++x) {
                dvec3 c(0.0);
                std::uint32_t hits = 0;
                for (std::uint32_t j = 0; j < n_samples; ++j) {
                    for (std::uint32_t i = 0; i < n_samples; ++i) {
                        const dvec2 ndc((x + (i + 0.5) / n_samples) / options.width * 2.0 - 1.0,
                                        (y + (j + 0.5) / n_samples) / options.height * 2.0 - 1.0);
                        const glm::dvec4 a = inv * glm::dvec4(ndc, 0.0, 1.0);
                        const glm::dvec4 b = inv * glm::dvec4(ndc, 1.0, 1.0);
                        const dvec3 o = dvec3(a) / a.w;
                        const dvec3 d = glm::normalize(dvec3(b) / b.w - o);
                        bool missed = false;
                        c += tracer.radiance(o, d, 0, true, rays, &missed);
                        hits += missed ? 0 : 1;
                    }
                }
                const auto count = static_cast<double>(n_samples * n_samples);
                c /= count;
                for (int ch = 0; ch < 3; ++ch) {
                    out.set(x, y, ch, static_cast<float>(c[ch]));
                }
                out.set(x, y, 3,
                        options.transparent_misses ? static_cast<float>(hits / count) : 1.0f);
            }
        },
        options.threads);
    if (stats) {
        stats->rays = rays.load();
        stats->triangles = bvh.size();
        stats->build_ms = build_ms;
        stats->trace_ms = trace_timer.elapsed_ms();
    }
    return out;
}

}  // namespace texel::scene
