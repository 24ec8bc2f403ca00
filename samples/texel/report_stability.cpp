#include "texel/report_stability.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "common/render_session.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/image_io.hpp"
#include "image/mip.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "math/quadratic.hpp"
#include "math/two_part_mapping.hpp"
#include "render/renderer.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "texel/cli_options.hpp"
#include "texel/report_output.hpp"
#include "vk/texture.hpp"

namespace texel::cli {
namespace {
namespace fs = std::filesystem;

using Measure = Result<StabilityMeasure>;

// |x - ref| in units of float's spacing at ref.
double ulps(float x, long double ref) {
    const auto r = static_cast<float>(ref);
    const float ulp =
        std::nextafter(std::fabs(r), std::numeric_limits<float>::infinity()) - std::fabs(r);
    return static_cast<double>(std::fabs(static_cast<long double>(x) - ref) /
                               static_cast<long double>(ulp));
}

// The exact roots of a x^2 + b x + c with the float coefficients, in long double.
std::pair<long double, long double> exact_roots(float a, float b, float c) {
    const long double la = a, lb = b, lc = c;
    if (la == 0.0L) {
        return {-lc / lb, -lc / lb};
    }
    const long double d = std::sqrt(lb * lb - 4.0L * la * lc);
    const long double q = -0.5L * (lb + (lb >= 0.0L ? d : -d));
    long double r0 = q / la, r1 = lc / q;
    if (r0 > r1) {
        std::swap(r0, r1);
    }
    return {r0, r1};
}

std::uint64_t count_nonfinite(std::initializer_list<double> values) {
    std::uint64_t n = 0;
    for (double v : values) {
        n += !std::isfinite(v);
    }
    return n;
}

// Worst ulp error of the stable float solver's roots; the naive formula's beside it.
Measure quadratic_case(float a, float b, float c) {
    const auto roots = math::solve_quadratic(a, b, c);
    const auto naive = math::solve_quadratic_naive(a, b, c);
    const auto [e0, e1] = exact_roots(a, b, c);
    StabilityMeasure m;
    if (roots.count == 0) {
        return make_error(ErrorCode::InvalidArgument, "no roots where two exist");
    }
    m.value = std::max(ulps(roots.x0, e0), roots.count == 2 ? ulps(roots.x1, e1) : 0.0);
    m.nonfinite = count_nonfinite({roots.x0, roots.x1});
    const double naive_err =
        naive.count ? std::max(ulps(naive.x0, e0), naive.count == 2 ? ulps(naive.x1, e1) : 0.0)
                    : std::numeric_limits<double>::infinity();
    char d[128];
    std::snprintf(d, sizeof d, "naive formula: %.3g ulps", naive_err);
    m.detail = d;
    return m;
}

// Distance of a texture coordinate outside [0, 1] (0 inside), NaN counted apart.
double outside_unit(glm::dvec2 uv) {
    double d = 0.0;
    for (int i = 0; i < 2; ++i) {
        d = std::max(d, std::max(-uv[i], uv[i] - 1.0));
    }
    return d;
}

StabilityMeasure uv_measure(const math::MapResult& r) {
    StabilityMeasure m;
    m.nonfinite = count_nonfinite({r.uv.x, r.uv.y});
    m.value = m.nonfinite ? 0.0 : outside_unit(r.uv);
    m.detail = std::string("status ") + math::map_status_name(r.status);
    return m;
}

Measure sphere_mapping(const glm::dvec3& p, const glm::dvec3& n, math::ProjectionMethod method) {
    const math::TwoPartMapping map(math::Intermediate::Sphere, method, math::Frame{},
                                   glm::dvec3(1.0));
    return uv_measure(map.map(p, n));
}

Measure box_mapping(const glm::dvec3& p, const glm::dvec3& n) {
    const math::TwoPartMapping map(math::Intermediate::Box, math::ProjectionMethod::ObjectNormal,
                                   math::Frame{}, glm::dvec3(1.0));
    return uv_measure(map.map(p, n));
}

// Tangents of a one-triangle mesh: worst |length - 1| and |dot(T, N)|, and 1 where a
// handedness differs from `handedness` (0: not checked).
Measure tangent_case(const std::array<glm::vec3, 3>& p, const std::array<glm::vec2, 3>& uv,
                     glm::vec3 normal, float handedness = 0.0f) {
    scene::Mesh mesh;
    for (int i = 0; i < 3; ++i) {
        mesh.vertices.push_back({p[i], normal, uv[i]});
        mesh.indices.push_back(static_cast<std::uint32_t>(i));
    }
    scene::TangentStats stats;
    const scene::Mesh out = scene::generate_tangents(mesh, &stats);
    StabilityMeasure m;
    for (std::size_t i = 0; i < out.tangents.size(); ++i) {
        const glm::vec4 t = out.tangents[i];
        m.nonfinite += count_nonfinite({t.x, t.y, t.z, t.w});
        const glm::vec3 n = out.vertices[i].normal;
        const float nl = glm::length(n);
        const double orth = nl > 0.0f ? std::fabs(glm::dot(glm::vec3(t), n / nl)) : 0.0;
        m.value = std::max({m.value, std::fabs(glm::length(glm::vec3(t)) - 1.0), orth});
        if (handedness != 0.0f && t.w != handedness) {
            m.value = std::max(m.value, 1.0);
        }
    }
    m.detail = std::to_string(stats.degenerate_triangles) + " degenerate, " +
               std::to_string(stats.fallback_vertices) + " fallback";
    return m;
}

}  // namespace

void scan_image(const image::Image& img, StabilityMeasure& m, double* max_value) {
    double hi = 0.0;
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            for (std::uint32_t c = 0; c < img.channels(); ++c) {
                const double v = img.get(x, y, c);
                if (!std::isfinite(v)) {
                    ++m.nonfinite;
                } else if (c < 3) {
                    hi = std::max(hi, v);
                }
            }
        }
    }
    if (max_value) {
        *max_value = hi;
    }
}

namespace {

scene::Scene sphere_scene(const scene::Material& material, const scene::Light& light) {
    scene::Scene s;
    s.name = "stability sphere";
    s.meshes.push_back(scene::make_uv_sphere(1.0f, 48, 24));
    s.materials.push_back(material);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.lights = {light};
    s.camera.pose = math::orbit(glm::vec3(0.0f), 0.0f, 0.0f, 3.0f);
    return s;
}

render::RenderSettings small_settings(std::uint32_t size = 48) {
    render::RenderSettings r;
    r.width = r.height = size;
    return r;
}

// The shader's direct metallic-roughness term (shaders/include/pbr.glsl) in double: the
// expected value the shading cases hold the GPU to.
glm::dvec3 cpu_metallic_roughness(glm::dvec3 base, double metallic, double roughness, glm::dvec3 n,
                                  glm::dvec3 v, glm::dvec3 l, glm::dvec3 light) {
    const double perceptual = std::clamp(roughness, 0.045, 1.0);
    const double alpha = perceptual * perceptual, a2 = alpha * alpha;
    metallic = std::clamp(metallic, 0.0, 1.0);
    glm::dvec3 h = l + v;
    h = glm::length(h) > 0.0 ? glm::normalize(h) : n;
    const double ndl = std::clamp(glm::dot(n, l), 0.0, 1.0);
    const double ndv = std::max(glm::dot(n, v), 1e-4);
    const double ndh = std::clamp(glm::dot(n, h), 0.0, 1.0);
    const double vdh = std::clamp(glm::dot(v, h), 0.0, 1.0);
    const glm::dvec3 f0 = glm::mix(glm::dvec3(0.04), base, metallic);
    const glm::dvec3 f = f0 + (1.0 - f0) * std::pow(1.0 - vdh, 5.0);
    const double d = ndh * ndh * (a2 - 1.0) + 1.0;
    const double dist = a2 / (3.14159265358979 * d * d);
    const double nl = std::max(ndl, 1e-4);
    const double gv = nl * std::sqrt(ndv * ndv * (1.0 - a2) + a2);
    const double gl = ndv * std::sqrt(nl * nl * (1.0 - a2) + a2);
    const double vis = 0.5 / std::max(gv + gl, 1e-8);
    const glm::dvec3 diffuse = (1.0 - f) * (1.0 - metallic) * base / 3.14159265358979;
    return (diffuse + f * dist * vis) * light * ndl;
}

struct QuadShading {
    float roughness = 0.5f, metallic = 0.0f;
    glm::vec3 base{0.8f, 0.6f, 0.4f};
    glm::vec3 emissive{0.0f};
    scene::Light light;
};

// A metallic-roughness quad (y = 0, normal +y) filling an orthographic view from 3 above,
// one light, image-based lighting off (the constant ambient term): every pixel against
// the shader's model evaluated in double at the pixel centre's world point (V = eye -
// point, as the shader has it), the light's radiance and the result clamped to 65504 as
// the shader clamps them. Value: the largest relative error; the detail gives the expected
// and measured value at the centre.
Measure shaded_quad_case(StabilityEnv& env, const QuadShading& q) {
    auto session = env.session();
    TEXEL_TRY(session);
    constexpr std::uint32_t kSize = 32;
    scene::Scene s;
    s.name = "stability shaded quad";
    s.meshes.push_back(scene::make_quad(4.0f, {0, 0}, {1, 1}));
    scene::Material m;
    m.shading = scene::Shading::MetallicRoughness;
    m.roughness = q.roughness;
    m.metallic = q.metallic;
    m.base_color = glm::vec4(q.base, 1.0f);
    m.emissive = q.emissive;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.lights = {q.light};
    s.ambient = glm::vec3(0.03f);
    s.camera.pose = {{0.0f, 3.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    s.camera.projection = scene::Projection::Orthographic;
    s.camera.ortho_ymag = 1.0f;
    render::RenderSettings settings = small_settings(kSize);
    settings.ibl.enabled = false;
    settings.tonemap = render::Tonemap::None;
    auto r = (*session)->renderer->render(s, settings);
    TEXEL_TRY(r);
    StabilityMeasure out;
    scan_image(r->hdr, out);
    const glm::dvec3 base(q.base), n(0.0, 1.0, 0.0), eye(s.camera.pose.eye);
    const double metallic = q.metallic;
    const glm::dvec3 ambient = glm::dvec3(s.ambient) * (base * (1.0 - metallic) +
                                                        glm::mix(glm::dvec3(0.04), base, metallic));
    double centre_expected = 0.0, centre_measured = 0.0;
    for (std::uint32_t y = 0; y < kSize; ++y) {
        for (std::uint32_t x = 0; x < kSize; ++x) {
            // Image right is +x, image up is -z.
            const glm::dvec3 p(-1.0 + 2.0 * (x + 0.5) / kSize, 0.0, -1.0 + 2.0 * (y + 0.5) / kSize);
            const glm::dvec3 v = glm::normalize(eye - p);
            glm::dvec3 l, radiance;
            if (q.light.type == scene::LightType::Directional) {
                l = glm::normalize(glm::dvec3(q.light.direction));
                radiance = glm::dvec3(q.light.color) * static_cast<double>(q.light.intensity);
            } else {
                const glm::dvec3 to = glm::dvec3(q.light.position) - p;
                const double d2 = std::max(glm::dot(to, to), 1e-8);
                l = to / std::sqrt(d2);
                radiance = glm::dvec3(q.light.color) * static_cast<double>(q.light.intensity) / d2;
            }
            radiance = glm::min(radiance, glm::dvec3(65504.0));
            glm::dvec3 want =
                ambient + cpu_metallic_roughness(base, metallic, q.roughness, n, v, l, radiance) +
                glm::dvec3(q.emissive);
            want = glm::min(want, glm::dvec3(65504.0));
            for (int c = 0; c < 3; ++c) {
                const double got = r->hdr.get(x, y, static_cast<std::uint32_t>(c));
                out.value = std::max(out.value, std::fabs(got - want[c]) / std::max(want[c], 1e-3));
                if (x == kSize / 2 && y == kSize / 2 && c == 0) {
                    centre_expected = want[c];
                    centre_measured = got;
                }
            }
        }
    }
    char d[160];
    std::snprintf(d, sizeof d, "at the centre, red: expected %.6g, measured %.6g", centre_expected,
                  centre_measured);
    out.detail = d;
    return out;
}

// A unlit quad filling the view: its one colour after each tonemap, against `expected`
// (display value 0..1), in 1/255 steps.
Measure tonemap_case(StabilityEnv& env, float linear, float expected) {
    scene::Scene s;
    s.name = "stability tonemap";
    s.meshes.push_back(scene::make_quad(4.0f, {0, 0}, {1, 1}));
    scene::Material m;
    m.unlit = true;
    m.base_color = glm::vec4(linear, linear, linear, 1.0f);
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.camera.pose = {{0.0f, 3.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}};
    StabilityMeasure out;
    for (render::Tonemap t :
         {render::Tonemap::None, render::Tonemap::Aces, render::Tonemap::PbrNeutral}) {
        render::RenderSettings settings = small_settings(16);
        settings.tonemap = t;
        auto session = env.session();
        TEXEL_TRY(session);
        auto r = (*session)->renderer->render(s, settings);
        TEXEL_TRY(r);
        scan_image(r->hdr, out);
        const double shown = r->ldr.get(8, 8, 0);
        // ACES's fit saturates at 2.51 / 2.43 before the clamp: 1.0 either way.
        out.value = std::max(out.value, std::fabs(shown - expected) * 255.0);
        out.detail += std::string(out.detail.empty() ? "" : ", ") + render::tonemap_name(t) + " " +
                      std::to_string(static_cast<int>(std::lround(shown * 255.0)));
    }
    return out;
}

// A texture of w x h through upload and the mip chain: |levels - expected| (0 when every
// level is there), NaN/Inf in the last level counted.
Measure texture_case(StabilityEnv& env, std::uint32_t w, std::uint32_t h, float value,
                     image::TexelFormat format) {
    auto session = env.session();
    TEXEL_TRY(session);
    vk::Context& ctx = *(*session)->context;
    image::Image pixels(w, h, 4, image::texel_pixel_type(format));
    for (std::uint32_t y = 0; y < h; ++y) {
        for (std::uint32_t x = 0; x < w; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                pixels.set(x, y, c, c == 3 ? 1.0f : value * static_cast<float>((x + y) % 2));
            }
        }
    }
    auto tex = vk::upload_texture(ctx, pixels, format, true, "stability texture");
    TEXEL_TRY(tex);
    const std::uint32_t levels = tex->image.desc().mip_levels;
    auto last = vk::download_level(ctx, *tex, format, levels - 1);
    TEXEL_TRY(last);
    StabilityMeasure m;
    double hi = 0.0;
    scan_image(*last, m, &hi);
    m.value =
        std::fabs(static_cast<double>(levels) - static_cast<double>(image::mip_level_count(w, h)));
    char d[160];
    std::snprintf(d, sizeof d, "%u levels, %s mips, last level max %.6g", levels,
                  vk::mip_path_name(tex->mip_path), hi);
    m.detail = d;
    return m;
}

// An EXR of 1e6 / 0 texels through load_texture (its format choice) and the mip chain.
Measure above_fp16_case(StabilityEnv& env) {
    image::Image img(64, 64, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            for (std::uint32_t c = 0; c < 4; ++c) {
                img.set(x, y, c, c == 3 ? 1.0f : ((x + y) % 2 ? 1e6f : 0.0f));
            }
        }
    }
    std::error_code ec;
    fs::create_directories(env.scratch(), ec);
    const fs::path file = env.scratch() / "above_fp16.exr";
    TEXEL_TRY(image::save_image(file, img));
    auto loaded = image::load_texture(file, image::TextureUsage::Hdr, 16384);
    TEXEL_TRY(loaded);
    auto session = env.session();
    TEXEL_TRY(session);
    vk::Context& ctx = *(*session)->context;
    auto tex = vk::upload_texture(ctx, loaded->pixels, loaded->format, true, "above fp16");
    TEXEL_TRY(tex);
    auto last = vk::download_level(ctx, *tex, loaded->format, tex->image.desc().mip_levels - 1);
    TEXEL_TRY(last);
    StabilityMeasure m;
    double hi = 0.0;
    scan_image(*last, m, &hi);
    m.value = std::fabs(hi - 5e5) / 5e5;
    m.detail = std::string("stored as ") + image::texel_format_name(loaded->format) + ", " +
               vk::mip_path_name(tex->mip_path) + " mips";
    return m;
}

// An EXR with one bad texel: value 0 when load_texture refuses it naming the pixel.
Measure bad_texel_case(StabilityEnv& env, float bad) {
    image::Image img(4, 4, 4, image::PixelType::F32);
    for (std::uint32_t i = 0; i < 16; ++i) {
        for (std::uint32_t c = 0; c < 4; ++c) {
            img.set(i % 4, i / 4, c, 0.5f);
        }
    }
    img.set(2, 1, 0, bad);
    std::error_code ec;
    fs::create_directories(env.scratch(), ec);
    const fs::path file = env.scratch() / (std::isnan(bad) ? "nan_texel.exr" : "inf_texel.exr");
    TEXEL_TRY(image::save_image(file, img));
    auto loaded = image::load_texture(file, image::TextureUsage::Hdr, 16384);
    StabilityMeasure m;
    if (loaded) {
        m.value = 1.0;
        m.detail = "accepted";
        return m;
    }
    const bool named = loaded.error().message.find("pixel (2, 1)") != std::string::npos;
    m.value = named ? 0.0 : 1.0;
    m.detail = "refused: " + loaded.error().message.substr(loaded.error().message.rfind(':') + 1);
    return m;
}

// An unlit plane with a 0/1 checker (8-texel squares) seen from 1 above, 89.9 degrees
// from its normal. Expected: every value within [0, 1] (filtering is a convex
// combination), and in the upper half of the plane's rows, where a pixel's footprint
// spans dozens of squares along the view, the texture's mean 0.5. Value: the larger of
// the mean |v - 0.5| there and the largest step outside [0, 1].
Measure grazing_case(StabilityEnv& env, const char* filter) {
    scene::Scene s;
    s.name = "stability grazing";
    s.meshes.push_back(scene::make_plane(100.0f, 200.0f));
    scene::Texture t{"checker", image::Image(64, 64, 4, image::PixelType::U8),
                     image::TexelFormat::Rgba8Srgb};
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const float v = ((x / 8 + y / 8) % 2) ? 1.0f : 0.0f;
            for (std::uint32_t c = 0; c < 3; ++c) {
                t.pixels.set(x, y, c, v);
            }
            t.pixels.set(x, y, 3, 1.0f);
        }
    }
    t.sampler = *scene::find_render_filter(filter);
    s.textures.push_back(t);
    scene::Material m;
    m.unlit = true;
    m.base_color_texture = 0;
    s.materials.push_back(m);
    s.instances.push_back({0, 0, glm::mat4(1.0f)});
    s.background = glm::vec4(0.25f, 0.25f, 0.25f, 0.0f);  // alpha 0 tells the sky apart
    const float angle = glm::radians(89.9f);
    s.camera.pose.eye = {0.0f, 1.0f, 0.0f};
    s.camera.pose.target = s.camera.pose.eye + glm::vec3(0.0f, -std::cos(angle), -std::sin(angle));
    auto session = env.session();
    TEXEL_TRY(session);
    render::RenderSettings settings = small_settings(64);
    settings.tonemap = render::Tonemap::None;
    auto r = (*session)->renderer->render(s, settings);
    TEXEL_TRY(r);
    StabilityMeasure out;
    scan_image(r->hdr, out);
    const image::Image& img = r->hdr;
    // The plane's rows: from the first covered one (just below the horizon) down.
    std::uint32_t first = img.height();
    for (std::uint32_t y = 0; y < img.height() && first == img.height(); ++y) {
        if (img.get(img.width() / 2, y, 3) > 0.5f) {
            first = y;
        }
    }
    const std::uint32_t far_end = first + (img.height() - first) / 2;
    double far_sum = 0.0, far_n = 0.0, outside = 0.0;
    for (std::uint32_t y = first; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double v = img.get(x, y, c);
                outside = std::max({outside, -v, v - 1.0});
                if (y < far_end) {
                    far_sum += std::fabs(v - 0.5);
                    far_n += 1.0;
                }
            }
        }
    }
    const double far_dev = far_n > 0.0 ? far_sum / far_n : 1.0;
    out.value = std::max(far_dev, outside);
    char d[160];
    std::snprintf(d, sizeof d, "rows %u-%u: mean |v - 0.5| %.4f; largest step outside [0, 1] %.3g",
                  first, far_end, far_dev, outside);
    out.detail = d;
    return out;
}

// A sphere of radius `scale` framed by the automatic camera against the unit sphere:
// mean absolute difference in 1/255 steps (depth and coordinate precision at that scale).
Measure scale_case(StabilityEnv& env, float scale) {
    auto session = env.session();
    TEXEL_TRY(session);
    auto picture = [&](float k) -> Result<image::Image> {
        scene::Material m;
        scene::Light light;
        scene::Scene s = sphere_scene(m, light);
        s.instances[0].transform = glm::scale(glm::mat4(1.0f), glm::vec3(k));
        s.camera = scene::frame_scene(s, scene::AutoCamera{}, 1.0f);
        auto r = (*session)->renderer->render(s, small_settings(64));
        TEXEL_TRY(r);
        return r->ldr;
    };
    auto unit = picture(1.0f);
    TEXEL_TRY(unit);
    auto scaled = picture(scale);
    TEXEL_TRY(scaled);
    StabilityMeasure m;
    scan_image(*scaled, m);
    double sum = 0.0, worst = 0.0;
    for (std::uint32_t y = 0; y < unit->height(); ++y) {
        for (std::uint32_t x = 0; x < unit->width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = std::fabs(unit->get(x, y, c) - scaled->get(x, y, c)) * 255.0;
                sum += d;
                worst = std::max(worst, d);
            }
        }
    }
    m.value = sum / (3.0 * unit->width() * unit->height());
    m.detail = "largest difference " + std::to_string(static_cast<int>(worst)) + "/255";
    return m;
}

scene::Light directional(glm::vec3 towards, float intensity = 3.0f) {
    scene::Light l;
    l.direction = towards;
    l.intensity = intensity;
    return l;
}

std::vector<StabilityCase> make_cases() {
    using math::ProjectionMethod;
    const char* kUlp = "float ulps";
    const std::string kUlpWhy = "the stable form is correctly rounded (<= 0.5 ulp measured); 1 ulp";
    const char* kRel = "largest relative error against the expected value";
    const char* kGrazing = "far rows' mean |v - 0.5|, or a step outside [0, 1]";
    const std::string kGrazingWhy =
        "expected 0.5 (the checker's mean) where footprints span many squares, and no value "
        "outside the texels' [0, 1]; a box average of k squares is within 1 / (2k) of the "
        "mean, and k > 10 in those rows";
    std::vector<StabilityCase> c = {
        {"quadratic/large-b", "b = 1e8 >> a = c = 1: the small root by cancellation", kUlp, 1.0,
         kUlpWhy, [](StabilityEnv&) { return quadratic_case(1.0f, 1e8f, 1.0f); }},
        {"quadratic/near-tangent", "discriminant ~ 0 (b^2 and 4ac cancel): a near-tangent ray",
         kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(1.0f, 2.0f, 1.0f - 0x1p-20f); }},
        {"quadratic/tiny-a", "a = 1e-30: almost linear", kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(1e-30f, 1.0f, -1.0f); }},
        {"quadratic/b-zero", "b = 0: symmetric roots", kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(1.0f, 0.0f, -2.0f); }},
        {"quadratic/a-zero", "a = 0: the linear root", kUlp, 1.0, kUlpWhy,
         [](StabilityEnv&) { return quadratic_case(0.0f, 3.0f, -1.0f); }},
        {"quadratic/huge-coefficients", "a = 1e30, b = 1e38, c = 1e30: products overflow float",
         kUlp, 1.0, kUlpWhy, [](StabilityEnv&) { return quadratic_case(1e30f, 1e38f, 1e30f); }},
        {"quadratic/c-zero", "c = 0: a root exactly at 0 (a ray starting on the surface)", kUlp,
         1.0, kUlpWhy, [](StabilityEnv&) { return quadratic_case(1.0f, -3.0f, 0.0f); }},
        {"quadratic/tiny-c", "c = 1e-30: a root of 1e-30 beside one of 1 (no cancellation to 0)",
         kUlp, 1.0, kUlpWhy, [](StabilityEnv&) { return quadratic_case(1.0f, 1.0f, 1e-30f); }},
        {"mapping/box-edge", "a point exactly on the box intermediate's edge (two faces tie)",
         "outside [0,1]", 0.0, "either face's coordinates are inside the texture",
         [](StabilityEnv&) {
             return box_mapping({1.0, 1.0, 0.3}, {1.0, 1.0, 0.0});
         }},
        {"mapping/box-corner", "a point exactly on the box's corner (three faces tie)",
         "outside [0,1]", 0.0, "any of the three faces' coordinates are inside the texture",
         [](StabilityEnv&) {
             return box_mapping({1.0, 1.0, 1.0}, {1.0, 1.0, 1.0});
         }},
        {"mapping/sphere-pole", "a vertex on the sphere's pole (the periodic coordinate undefined)",
         "outside [0,1]", 0.0, "coordinates stay in the texture",
         [](StabilityEnv&) {
             return sphere_mapping({0.0, 1.0, 0.0}, {0.0, 1.0, 0.0},
                                   ProjectionMethod::IntermediateNormal);
         }},
        {"mapping/sphere-seam", "1e-12 either side of the seam (local +y, where t wraps)",
         "distance to an edge", 1e-9,
         "the seam maps to t = 0 or 1 within the angle (1e-12 rad) times 1/(2 pi), plus rounding",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             for (double e : {1e-12, -1e-12}) {
                 bool pole = false;
                 const glm::dvec2 uv = math::sphere_uv(1.0, {0.0, std::cos(e), std::sin(e)}, &pole);
                 m.nonfinite += count_nonfinite({uv.x, uv.y});
                 m.value = std::max(m.value, std::min(uv.y, 1.0 - uv.y));
             }
             return m;
         }},
        {"mapping/notes-atan-at-y0", "the notes' t = (atan(z/y)/pi + 1)/2 at y = 0 (z/y infinite)",
         "|t - 0.75|", 1e-12, "atan(+inf) = pi/2 exactly: t = 0.75",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             const double t = math::notes_sphere_t(0.0, 1.0);
             m.nonfinite = count_nonfinite({t});
             m.value = std::fabs(t - 0.75);
             return m;
         }},
        {"mapping/cylinder-axis", "a point on the cylinder's axis (s undefined)", "|t - 0.5|",
         1e-12, "the axis point at mid-height has t = 0.5 exactly",
         [](StabilityEnv&) -> Measure {
             StabilityMeasure m;
             bool axis = false;
             const glm::dvec2 uv = math::cylinder_uv(2.0, {0.0, 0.0, 1.0}, &axis);
             m.nonfinite = count_nonfinite({uv.x, uv.y});
             m.value = std::fabs(uv.y - 0.5);
             m.detail = axis ? "on axis: s set to 0" : "not reported on the axis";
             return m;
         }},
        {"mapping/centre-vertex", "a vertex at the intermediate's centre (centroid method)",
         "outside [0,1]", 0.0, "falls back to another method, stays in the texture",
         [](StabilityEnv&) {
             return sphere_mapping({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, ProjectionMethod::Centroid);
         }},
        {"mapping/inward-normal", "object normal pointing inward (object-normal method)",
         "outside [0,1]", 0.0, "the intersection behind is used, inside the texture",
         [](StabilityEnv&) {
             return sphere_mapping({0.5, 0.0, 0.0}, {-1.0, 0.0, 0.0},
                                   ProjectionMethod::ObjectNormal);
         }},
        {"mapping/outside-vertex", "a vertex ten radii outside the sphere", "outside [0,1]", 0.0,
         "projected back onto the sphere",
         [](StabilityEnv&) {
             return sphere_mapping({10.0, 3.0, 0.0}, {1.0, 0.0, 0.0},
                                   ProjectionMethod::ObjectNormal);
         }},
        {"mapping/zero-normal", "a zero-length normal (object-normal method)", "outside [0,1]", 0.0,
         "falls back to the centroid method",
         [](StabilityEnv&) {
             return sphere_mapping({0.3, 0.2, 0.1}, {0.0, 0.0, 0.0},
                                   ProjectionMethod::ObjectNormal);
         }},
        {"tangents/zero-area", "a triangle with three equal positions", "|len-1|, |T.N|", 1e-5,
         "unit and orthogonal to float precision (about 10 ulps)",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(1), glm::vec3(1), glm::vec3(1)},
                                 {glm::vec2(0), glm::vec2(1, 0), glm::vec2(0, 1)}, {0, 0, 1});
         }},
        {"tangents/degenerate-uv", "three equal texture coordinates", "|len-1|, |T.N|", 1e-5,
         "unit and orthogonal to float precision",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(0.5f), glm::vec2(0.5f), glm::vec2(0.5f)}, {0, 0, 1});
         }},
        {"tangents/mirrored-uv", "texture coordinates mirrored in s",
         "|len-1|, |T.N|; 1 if w is not the unmirrored one's negation", 1e-5,
         "unit and orthogonal to float precision; mirroring flips the handedness (the "
         "unmirrored layout has w = -1 here: glTF's t grows down the image)",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(1, 0), glm::vec2(0, 0), glm::vec2(1, 1)}, {0, 0, 1},
                                 1.0f);
         }},
        {"tangents/unmirrored-uv", "the same triangle with s not mirrored",
         "|len-1|, |T.N|; 1 if w != -1", 1e-5, "the reference handedness for the mirrored case",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1)}, {0, 0, 1},
                                 -1.0f);
         }},
        {"tangents/zero-normal", "a zero-length vertex normal", "|len-1|", 1e-5,
         "unit tangent to float precision",
         [](StabilityEnv&) {
             return tangent_case({glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)},
                                 {glm::vec2(0), glm::vec2(1, 0), glm::vec2(0, 1)}, {0, 0, 0});
         }},
        {"ggx/roughness-0",
         "GGX at roughness 0 (clamped to 0.045, alpha 0.002), light along the normal: the "
         "highlight at N = H is D = 1 / (pi alpha^2) ~ 78000 times the rest",
         kRel, 0.02,
         "expected: the shader's BRDF in double at each pixel; fp16 rounds to 2^-11, and float "
         "cancels in (N.H)^2 (alpha^2 - 1) + 1 with N.H within 4e-5 of 1 (up to about 1 % of D "
         "there; measured 0.4 %)",
         [](StabilityEnv& e) {
             QuadShading q;
             q.roughness = 0.0f;
             q.metallic = 1.0f;
             q.light = directional({0, 1, 0}, 1.0f);
             return shaded_quad_case(e, q);
         }},
        {"ggx/roughness-1", "GGX at roughness 1, light 89.4 degrees from the normal (N.L = 0.01)",
         kRel, 0.002,
         "expected: the BRDF in double; a smooth lobe, so only fp16's 2^-11 rounding and float "
         "arithmetic remain",
         [](StabilityEnv& e) {
             QuadShading q;
             q.roughness = 1.0f;
             q.light = directional({1, 0.01f, 0}, 3.0f);
             return shaded_quad_case(e, q);
         }},
        {"light/on-surface",
         "a point light lying in the lit plane (N.L = 0 at every other point, distance 0 at "
         "its own)",
         kRel, 0.002,
         "expected: the ambient term alone (the light is edge-on to every point; its own "
         "point sits between pixel centres, and 1 / d^2 is kept finite)",
         [](StabilityEnv& e) {
             QuadShading q;
             q.light.type = scene::LightType::Point;
             q.light.position = {0.0f, 0.0f, 0.0f};
             q.light.intensity = 10.0f;
             return shaded_quad_case(e, q);
         }},
        {"light/1e30-intensity", "a directional light of intensity 1e30, along the normal", kRel,
         0.002,
         "expected: the light's radiance clamped to 65504 (lights.glsl) times the BRDF: about "
         "10000, not 65504 and never Inf; fp16 rounding",
         [](StabilityEnv& e) {
             QuadShading q;
             q.light = directional({0, 1, 0}, 1e30f);
             return shaded_quad_case(e, q);
         }},
        {"emission/1e6", "emission 1e6 (above the fp16 maximum)", kRel, 0.0,
         "expected: 65504 exactly, the clamp before the RGBA16F target (min is exact)",
         [](StabilityEnv& e) {
             QuadShading q;
             q.emissive = glm::vec3(1e6f);
             return shaded_quad_case(e, q);
         }},
        {"texture/1x1", "a 1x1 texture: one level", "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 1, 1, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/1xN", "a 1x256 texture", "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 1, 256, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/Nx1", "a 256x1 texture", "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 256, 1, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/2x1", "a 2x1 texture (two levels, the last 1x1)", "missing levels", 0.0,
         "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 2, 1, 1.0f, image::TexelFormat::Rgba8Srgb);
         }},
        {"texture/max-dimension",
         "16384x4 (lavapipe's maxImageDimension2D wide; 16384^2 would "
         "need 1 GiB)",
         "missing levels", 0.0, "the chain is complete",
         [](StabilityEnv& e) {
             return texture_case(e, 16384, 4, 1.0f, image::TexelFormat::Rgba8Unorm);
         }},
        {"texture/above-fp16",
         "HDR texels of 1e6 (above fp16's 65504) read from an EXR and "
         "through the mip chain",
         "relative error of the 1x1 level", 1e-6,
         "load_texture keeps such images in RGBA32F (never clamped to fp16): the average of "
         "1e6 and 0 is 5e5 to float rounding",
         [](StabilityEnv& e) { return above_fp16_case(e); }},
        {"texture/nan-input", "a NaN texel in an EXR", "accepted (1) / refused (0)", 0.0,
         "refused, naming the file and the pixel",
         [](StabilityEnv& e) {
             return bad_texel_case(e, std::numeric_limits<float>::quiet_NaN());
         }},
        {"texture/inf-input", "an infinite texel in an EXR", "accepted (1) / refused (0)", 0.0,
         "refused, naming the file and the pixel",
         [](StabilityEnv& e) { return bad_texel_case(e, std::numeric_limits<float>::infinity()); }},
        {"plane/grazing-trilinear", "a plane at 89.9 degrees, trilinear", kGrazing, 0.05,
         kGrazingWhy, [](StabilityEnv& e) { return grazing_case(e, "linear-mipmap-linear"); }},
        {"plane/grazing-aniso-16", "a plane at 89.9 degrees, anisotropy 16", kGrazing, 0.05,
         kGrazingWhy, [](StabilityEnv& e) { return grazing_case(e, "aniso-16"); }},
        {"plane/grazing-footprint-8", "a plane at 89.9 degrees, the shader's footprint filter",
         kGrazing, 0.05, kGrazingWhy,
         [](StabilityEnv& e) { return grazing_case(e, "footprint-8"); }},
        {"plane/grazing-ripmap", "a plane at 89.9 degrees, rip-map", kGrazing, 0.05, kGrazingWhy,
         [](StabilityEnv& e) { return grazing_case(e, "ripmap"); }},
        {"scale/1e6-units", "a sphere of radius 1e6 framed by the automatic camera",
         "mean |diff| in 1/255", 0.5,
         "the camera's near/far follow the scene: the picture matches the unit sphere's",
         [](StabilityEnv& e) { return scale_case(e, 1e6f); }},
        {"scale/1e-6-units", "a sphere of radius 1e-6 framed by the automatic camera",
         "mean |diff| in 1/255", 0.5, "as above, at the small end",
         [](StabilityEnv& e) { return scale_case(e, 1e-6f); }},
        {"tonemap/zero", "tonemapping 0", "1/255 steps", 0.5, "black is 0 in every tonemap",
         [](StabilityEnv& e) { return tonemap_case(e, 0.0f, 0.0f); }},
        {"tonemap/denormal", "tonemapping a float denormal (1e-40)", "1/255 steps", 0.5,
         "below one code value: 0", [](StabilityEnv& e) { return tonemap_case(e, 1e-40f, 0.0f); }},
        {"tonemap/negative", "tonemapping -1 (an unlit colour below zero)", "1/255 steps", 0.5,
         "expected 0: negative light is clamped to black, never wrapped or NaN",
         [](StabilityEnv& e) { return tonemap_case(e, -1.0f, 0.0f); }},
        {"tonemap/65504", "tonemapping fp16's maximum", "1/255 steps", 0.5, "saturates to white",
         [](StabilityEnv& e) { return tonemap_case(e, 65504.0f, 1.0f); }},
        {"tonemap/inf", "tonemapping +Inf (a material colour of infinity)", "1/255 steps", 0.5,
         "clamped to 65504 before the target: white, never NaN",
         [](StabilityEnv& e) {
             return tonemap_case(e, std::numeric_limits<float>::infinity(), 1.0f);
         }},
    };
    for (StabilityCase& e : environment_stability_cases()) {
        c.push_back(std::move(e));
    }
    for (StabilityCase& e : surface_stability_cases()) {
        c.push_back(std::move(e));
    }
    for (StabilityCase& e : ibl_stability_cases()) {
        c.push_back(std::move(e));
    }
    for (StabilityCase& e : highlight_stability_cases()) {
        c.push_back(std::move(e));
    }
    for (StabilityCase& e : extreme_stability_cases()) {
        c.push_back(std::move(e));
    }
    return c;
}

}  // namespace

StabilityEnv::StabilityEnv(bool validate, std::string device, fs::path scratch)
    : m_validate(validate), m_device(std::move(device)), m_scratch(std::move(scratch)) {}

StabilityEnv::~StabilityEnv() = default;

Result<samples::RenderSession*> StabilityEnv::session() {
    if (!m_session) {
        auto s = samples::RenderSession::create({m_validate, m_device, false});
        TEXEL_TRY(s);
        m_session = std::move(*s);
    }
    return m_session.get();
}

// Each case's expected value, in words (stability.csv's `expected` column), in one table.
const std::map<std::string, std::string>& expected_values() {
    static const std::map<std::string, std::string> table = {
        {"quadratic/large-b", "the roots in long double (-1e-8, -1e8)"},
        {"quadratic/near-tangent", "the roots in long double (about -1 -+ 2^-10)"},
        {"quadratic/tiny-a", "the roots in long double (1, -1e30)"},
        {"quadratic/b-zero", "the roots in long double (-+sqrt 2)"},
        {"quadratic/a-zero", "the linear root 1/3 in long double"},
        {"quadratic/huge-coefficients", "the roots in long double (-1e-8, -1e8)"},
        {"quadratic/c-zero", "0 and 3 exactly"},
        {"quadratic/tiny-c", "-1e-30 and -1 in long double"},
        {"mapping/box-edge", "texture coordinates inside [0, 1]"},
        {"mapping/box-corner", "texture coordinates inside [0, 1]"},
        {"mapping/sphere-pole", "texture coordinates inside [0, 1]"},
        {"mapping/sphere-seam", "t = 0 or 1 (the seam)"},
        {"mapping/notes-atan-at-y0", "t = 0.75 exactly"},
        {"mapping/cylinder-axis", "t = 0.5 exactly"},
        {"mapping/centre-vertex", "texture coordinates inside [0, 1] (another method's)"},
        {"mapping/inward-normal", "texture coordinates inside [0, 1]"},
        {"mapping/outside-vertex", "texture coordinates inside [0, 1]"},
        {"mapping/zero-normal", "texture coordinates inside [0, 1] (the centroid method's)"},
        {"tangents/zero-area", "a unit tangent orthogonal to N"},
        {"tangents/degenerate-uv", "a unit tangent orthogonal to N"},
        {"tangents/mirrored-uv", "a unit tangent orthogonal to N, w = +1"},
        {"tangents/unmirrored-uv", "a unit tangent orthogonal to N, w = -1"},
        {"tangents/zero-normal", "a unit tangent"},
        {"ggx/roughness-0", "the BRDF in double per pixel (red 76.72 at the centre)"},
        {"ggx/roughness-1", "the BRDF in double per pixel (red 0.0327 at the centre)"},
        {"light/on-surface", "the ambient term alone (red 0.0252)"},
        {"light/1e30-intensity", "65504-clamped radiance times the BRDF (red 19344)"},
        {"emission/1e6", "65504 exactly"},
        {"texture/1x1", "1 level"},
        {"texture/1xN", "9 levels"},
        {"texture/Nx1", "9 levels"},
        {"texture/2x1", "2 levels"},
        {"texture/max-dimension", "15 levels"},
        {"texture/above-fp16", "5e5 in the 1x1 level"},
        {"texture/nan-input", "refused, naming pixel (2, 1)"},
        {"texture/inf-input", "refused, naming pixel (2, 1)"},
        {"plane/grazing-trilinear", "0.5 in the far rows; all values in [0, 1]"},
        {"plane/grazing-aniso-16", "0.5 in the far rows; all values in [0, 1]"},
        {"plane/grazing-footprint-8", "0.5 in the far rows; all values in [0, 1]"},
        {"plane/grazing-ripmap", "0.5 in the far rows; all values in [0, 1]"},
        {"scale/1e6-units", "the unit sphere's picture"},
        {"scale/1e-6-units", "the unit sphere's picture"},
        {"tonemap/zero", "0 in every tonemap"},
        {"tonemap/denormal", "0 in every tonemap"},
        {"tonemap/negative", "0 in every tonemap"},
        {"tonemap/65504", "255 in every tonemap"},
        {"tonemap/inf", "255 in every tonemap"},
        {"environment/axis-reflections", "the environment's value at the axis, edge or corner"},
        {"environment/sphere-map-rim", "the direction (0, 0, -1)"},
        {"environment/grazing-reflection", "|r| = 1"},
        {"environment/one-texel-face", "at most 0.2 (the brightest face)"},
        {"environment/60000-texel", "at most 60000 (the brightest texel)"},
        {"surface/grazing-89.9", "flat's mean; at most the shading limit"},
        {"surface/parallax-depth-grazing-89.9", "at most the shading limit"},
        {"surface/height-scale-0", "flat's picture"},
        {"surface/height-scale-1e4", "at most the shading limit"},
        {"surface/one-step", "flat's mean; at most the shading limit"},
        {"surface/1x1-height", "flat's picture (bump)"},
        {"surface/tess-level-64", "level 16's mean"},
        {"surface/degenerate-uv", "flat's picture"},
        {"ibl/roughness-0", "the exact lobe (a delta) over 64 directions"},
        {"ibl/roughness-1", "the exact lobe over 64 directions"},
        {"ibl/n-dot-v-0", "A + B at most 1"},
        {"ibl/single-texel-sun-60000", "the exact lobe over 64 directions"},
        {"ibl/prefilter-above-fp16", "the exact lobe of the unclamped source"},
        {"ibl/black-environment", "0 exactly"},
        {"ibl/1x1-environment", "0.5 (the furnace)"},
        {"highlights/exponent-infinite", "the light's energy (a delta lobe)"},
        {"highlights/roughness-0", "the light's energy (a delta lobe)"},
        {"highlights/light-on-cube-edge", "the direct peak"},
        {"highlights/light-on-cube-corner", "the direct peak"},
        {"highlights/zero-lights", "the direct render, bit for bit"},
        {"projector/surface-in-projector-plane", "the ray-traced projection"},
        {"projector/omni-on-wall", "the ray-traced projection"},
        {"bc6h/unsigned-max", "65504 (half 0x7BFF)"},
        {"bc6h/signed-max", "65504 (half 0x7BFF)"},
        {"bc6h/signed-min", "-65504 (half 0xFBFF)"},
        {"bc6h/unsigned-zero", "0"},
        {"bc6h/reserved-mode", "0"},
        {"bc1/white-and-transparent", "(255, 255, 255, 255) and (0, 0, 0, 0)"},
        {"bc4/extremes", "(255, 0, 0, 255) and (0, 0, 0, 255)"},
        {"bc5/extremes", "(255, 255, 0, 255) and (0, 255, 0, 255)"},
        {"bc7/solid-extremes", "the input colours exactly"},
        {"levels/zero-area-triangle", "the quad's level alone (2)"},
        {"levels/zero-uv-area", "level 0"},
        {"levels/edge-on-triangle", "the quad's level alone (2)"},
        {"levels/behind-the-eye", "the quad's level alone (2)"},
        {"camera/inside-cube", "the background exactly"},
        {"camera/inside-sphere", "the background exactly"},
        {"camera/eye-on-surface", "the background exactly"},
    };
    return table;
}

const std::vector<StabilityCase>& stability_cases() {
    static const std::vector<StabilityCase> cases = [] {
        std::vector<StabilityCase> c = make_cases();
        for (StabilityCase& one : c) {
            const auto it = expected_values().find(one.name);
            one.expected = it == expected_values().end() ? std::string() : it->second;
        }
        return c;
    }();
    return cases;
}

bool StabilityOutcome::passed() const {
    return error.empty() && m.nonfinite == 0 && m.value <= c->bound;
}

StabilityOutcome run_stability_case(const StabilityCase& c, StabilityEnv& env) {
    StabilityOutcome o;
    o.c = &c;
    auto m = c.run(env);
    if (!m) {
        o.error = m.error().message;
    } else {
        o.m = *m;
    }
    return o;
}

int report_stability(const fs::path& dir, const StabilityReportOptions& options) {
    StabilityEnv env(options.validate, options.device, dir / "scratch");
    std::ostringstream csv;
    csv << "case,stresses,expected,value,bound,unit,nonfinite,passed,why,detail\n";
    const auto& cases = stability_cases();
    std::size_t failed = 0;
    std::printf("%-30s %12s %10s %6s %s\n", "case", "value", "bound", "NaN", "result");
    // The plot: each case's value as a fraction of its bound (1 is the bound; a case that
    // failed or could not run sits above it), one series per family ("quadratic/...").
    image::PlotSpec plot;
    plot.title = "Stiff and extreme cases: value / bound (a failure is drawn above 1)";
    plot.x_label = "case number (stability.csv's order)";
    plot.y_label = "value / bound";
    auto family_series = [&](const std::string& name) -> image::PlotSeries& {
        const std::string family = name.substr(0, name.find('/'));
        for (image::PlotSeries& s : plot.series) {
            if (s.name == family) {
                return s;
            }
        }
        plot.series.emplace_back();
        plot.series.back().name = family;
        set_series_color(plot.series.back(), plot.series.size() - 1);
        return plot.series.back();
    };
    Progress progress(cases.size(), options.progress);
    for (std::size_t i = 0; i < cases.size(); ++i) {
        progress.begin(i, cases[i].name);
        const StabilityOutcome o = run_stability_case(cases[i], env);
        const bool ok = o.passed();
        failed += !ok;
        auto quoted = [](std::string s) {
            for (char& ch : s) {
                ch = ch == '"' ? '\'' : ch;
            }
            return "\"" + s + "\"";
        };
        char value[64], bound[64];
        std::snprintf(value, sizeof value, "%.6g", o.m.value);
        std::snprintf(bound, sizeof bound, "%.6g", cases[i].bound);
        csv << cases[i].name << "," << quoted(cases[i].stresses) << "," << quoted(cases[i].expected)
            << "," << value << "," << bound << "," << quoted(cases[i].unit) << "," << o.m.nonfinite
            << "," << (ok ? "yes" : "no") << "," << quoted(cases[i].why) << ","
            << quoted(o.error.empty() ? o.m.detail : "error: " + o.error) << "\n";
        std::printf("%-30s %12s %10s %6llu %s %s\n", cases[i].name.c_str(), value, bound,
                    static_cast<unsigned long long>(o.m.nonfinite), ok ? "pass" : "FAIL",
                    o.error.empty() ? o.m.detail.c_str() : o.error.c_str());
        // Used fraction of the bound; a bound of 0 is met only by 0. Labels for the cases
        // closest to their bound (and the failures).
        const double limit = cases[i].bound;
        double used = limit > 0.0 ? o.m.value / limit : (o.m.value > 0.0 ? 2.0 : 0.0);
        used = ok ? std::min(used, 1.0) : std::max(std::min(used, 2.0), 1.2);
        image::PlotPoint point{static_cast<double>(i + 1), used,
                               used > 0.5 ? cases[i].name : std::string(), !ok, false};
        family_series(cases[i].name).points.push_back(point);
        progress.end();
    }
    if (auto* s = env.session().ok() ? *env.session() : nullptr) {
        if (auto v = s->check_validation(); !v) {
            log::error(v.error().message);
            return kExitFailure;
        }
    }
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (auto w = write_report(dir, {{"stability.csv", csv.str()}}, {{"stability.png", &plot}});
        !w) {
        log::error(w.error().message);
        return kExitFailure;
    }
    std::printf("%zu cases, %zu failed; wrote %s\n", cases.size(), failed,
                (dir / "stability.csv").c_str());
    return failed ? kExitFailure : kExitOk;
}

}  // namespace texel::cli
