// texel report materials (report/materials.hpp).
#include "report/materials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/file_io.hpp"
#include "image/environment_integrals.hpp"
#include "image/plot.hpp"
#include "math/ibl_math.hpp"
#include "render/gpu_lab.hpp"
#include "render/ibl.hpp"
#include "report/output.hpp"
#include "scene/material_modules.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"

namespace texel::report {
namespace {
namespace fs = std::filesystem;

using math::luminance;

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.5g", v);
    return buf;
}

double schlick(double f0, double f90, double cos_theta) {
    return f0 + (f90 - f0) * std::pow(1.0 - std::clamp(cos_theta, 0.0, 1.0), 5.0);
}

// A lobe: its reflectance (f0, at normal incidence, and f90) and how the shader weighs the
// prefiltered light for it at n.v with the split sum's (A, B).
struct Lobe {
    const char* name;
    const char* legend;  // the plot's
    glm::dvec3 f0;
    double f90;
    // true: prefiltered x F(n.v) (the clear coat); false: prefiltered x (f0 A + f90 B).
    bool fresnel_at_nv;
};
const Lobe kLobes[] = {
    {"clearcoat, prefiltered x F(n.v) (Khronos)", "coat, Khronos", glm::dvec3(0.04), 1.0, true},
    {"clearcoat, split sum (texel)", "coat, texel", glm::dvec3(0.04), 1.0, false},
    {"specular 0.5, colour (1, 0.5, 0.25)", "specular 0.5", 0.5 * glm::dvec3(0.04, 0.02, 0.01), 0.5,
     false},
    {"ior 3", "ior 3", glm::dvec3(0.25), 1.0, false},
};

struct LobeRun {
    render::GpuLab& lab;
    const render::GpuImage& map;
    const image::EnvironmentImage& sky_env;
    const std::vector<image::EnvironmentTexel>& sky;
    std::uint32_t face;
    const std::vector<glm::dvec3>& normals;
};

// The report's views at n.v (each normal tilted towards its tangent), the tangents, and
// the GPU map read at roughness r's level in the mirror direction of each view about
// lookup(n, v, t) (the normal, or a lobe's bent normal).
struct Probe {
    std::vector<glm::dvec3> views, tangents;
    std::vector<glm::vec4> got;
};
template <class Lookup>
Result<Probe> probe(LobeRun& run, double r, double nv, Lookup lookup) {
    const std::uint32_t levels = run.map.levels();
    std::vector<render::CubeProbePoint> points;
    Probe p;
    for (const glm::dvec3& n : run.normals) {
        const glm::dvec3 t = math::from_tangent_space({1.0, 0.0, 0.0}, n);
        const glm::dvec3 v = nv * n + std::sqrt(1.0 - nv * nv) * t;
        const glm::dvec3 about = lookup(n, v, t);
        p.views.push_back(v);
        p.tangents.push_back(t);
        points.push_back({glm::vec3(2.0 * glm::dot(about, v) * about - v),
                          render::prefilter_lod(static_cast<float>(r), levels)});
    }
    auto got = run.lab.sample_cube(run.map, points);
    TEXEL_TRY(got);
    p.got = std::move(*got);
    return p;
}

// One row per lobe at roughness r and n.v: the shader's weight of the GPU prefiltered map
// against the exact lobe. The exact lobe with Schlick from f0 to f90 is f90 times the one
// from f0 / f90 to 1 (the Fresnel term is linear in them), which the integrals compute.
Result<std::string> lobe_rows(LobeRun& run, double r, double nv, std::vector<double>& errors) {
    auto p = probe(run, r, nv, [](glm::dvec3 n, glm::dvec3, glm::dvec3) { return n; });
    TEXEL_TRY(p);
    const std::vector<glm::dvec3>& views = p->views;
    const std::vector<glm::vec4>& got = p->got;
    const glm::dvec2 ab = math::brdf_integral(nv, r, 4096);
    const bool sampled = image::specular_lobe_unresolved(2.0 / run.face, nv, r);
    std::ostringstream rows;
    for (const Lobe& lobe : kLobes) {
        double sq = 0.0, ref = 0.0;
        for (std::size_t i = 0; i < run.normals.size(); ++i) {
            const glm::dvec3& n = run.normals[i];
            const glm::dvec3 f0 = lobe.f0 / lobe.f90;
            const glm::dvec3 exact =
                lobe.f90 * (sampled
                                ? image::sampled_specular(run.sky_env, n, views[i], r, f0, 1u << 16)
                                : image::exact_specular(run.sky, n, views[i], r, f0));
            glm::dvec3 weight;
            for (int c = 0; c < 3; ++c) {
                weight[c] = lobe.fresnel_at_nv ? schlick(lobe.f0[c], lobe.f90, nv)
                                               : lobe.f0[c] * ab.x + lobe.f90 * ab.y;
            }
            const double want = luminance(exact);
            const double have = luminance(glm::dvec3(got[i]) * weight);
            sq += (have - want) * (have - want);
            ref += want;
        }
        const std::size_t n = run.normals.size();
        const double rel = ref > 0.0 ? std::sqrt(sq / n) / (ref / n) : std::sqrt(sq / n);
        errors.push_back(rel);
        rows << '"' << lobe.name << "\"," << num(r) << ',' << num(nv) << ','
             << (sampled ? "importance-sampled (65536)" : "texel sum") << ',' << num(ref / n) << ','
             << num(rel) << '\n';
    }
    return rows.str();
}

// The anisotropic lobe of a white metal (F = 1), strength 0.8 along the view's tangent
// direction: the GPU prefiltered map read about the bent normal times the split sum A + B,
// against the sum over the source texels of L D V n.l dOmega. Lobes narrower than about
// four texels across (roughness below 0.3) are not resolved by the texel sum: no row.
Result<std::string> anisotropy_row(LobeRun& run, double r, double nv, double& error) {
    constexpr double kStrength = 0.8;
    // The Khronos renderer's bent normal (materials/anisotropy.glsl).
    auto p = probe(run, r, nv, [r](glm::dvec3 n, glm::dvec3 v, glm::dvec3 t) {
        const glm::dvec3 b = glm::cross(n, t);
        const glm::dvec3 bent = glm::mix(glm::cross(glm::cross(b, v), b), n,
                                         std::pow(1.0 - kStrength * (1.0 - r), 4.0));
        return glm::length(bent) > 0.0 ? glm::normalize(bent) : n;
    });
    TEXEL_TRY(p);
    const glm::dvec2 ab = math::brdf_integral(nv, r, 4096);
    double sq = 0.0, ref = 0.0;
    for (std::size_t i = 0; i < run.normals.size(); ++i) {
        const glm::dvec3& n = run.normals[i];
        glm::dvec3 exact(0.0);
        for (const image::EnvironmentTexel& e : run.sky) {
            exact += e.radiance * e.solid_angle *
                     (math::anisotropic_ggx(kStrength, r * r, n, p->tangents[i], p->views[i],
                                            e.direction) *
                      std::max(glm::dot(n, e.direction), 0.0));
        }
        const double want = luminance(exact);
        const double have = luminance(glm::dvec3(p->got[i])) * (ab.x + ab.y);
        sq += (have - want) * (have - want);
        ref += want;
    }
    const std::size_t n = run.normals.size();
    error = ref > 0.0 ? std::sqrt(sq / n) / (ref / n) : std::sqrt(sq / n);
    std::ostringstream row;
    row << "\"anisotropy 0.8, bent normal (Khronos)\"," << num(r) << ',' << num(nv) << ",texel sum,"
        << num(ref / n) << ',' << num(error) << '\n';
    return row.str();
}

// The materials the cost table times: the plain one, then each module with factors and
// with textures (procedural, 64^2).
struct CostCase {
    const char* name;
    void (*apply)(scene::Material& m, int texture);
};
const CostCase kCostCases[] = {
    {"metallic-roughness", [](scene::Material&, int) {}},
    {"ior 1.33", [](scene::Material& m, int) { m.ior = 1.33f; }},
    {"specular factors",
     [](scene::Material& m, int) {
         m.specular_factor = 0.5f;
         m.specular_color = {1.0f, 0.5f, 0.25f};
     }},
    {"specular + 2 textures",
     [](scene::Material& m, int t) {
         m.specular_factor = 0.5f;
         m.specular_texture = m.specular_color_texture = t;
     }},
    {"clearcoat",
     [](scene::Material& m, int) {
         m.clearcoat = 1.0f;
         m.clearcoat_roughness = 0.1f;
     }},
    {"anisotropy", [](scene::Material& m, int) { m.anisotropy = 0.8f; }},
    {"anisotropy + texture",
     [](scene::Material& m, int t) {
         m.anisotropy = 0.8f;
         m.anisotropy_texture = t;
     }},
    {"clearcoat + 3 textures",
     [](scene::Material& m, int t) {
         m.clearcoat = 1.0f;
         m.clearcoat_roughness = 0.5f;
         m.clearcoat_texture = m.clearcoat_roughness_texture = m.clearcoat_normal_texture = t;
     }},
};

scene::Scene cost_scene(const CostCase& c, const scene::Environment& env) {
    scene::Scene s;
    s.name = "material module cost";
    s.meshes.push_back(scene::generate_tangents(scene::make_uv_sphere(0.45f, 48, 24)));
    scene::Texture t;
    t.name = "flat";
    t.pixels = image::Image(64, 64, 4, image::PixelType::U8);
    for (std::uint32_t y = 0; y < 64; ++y) {
        for (std::uint32_t x = 0; x < 64; ++x) {
            const float v[4] = {0.5f, 0.5f + 0.3f * ((x / 8 + y / 8) % 2), 1.0f, 1.0f};
            for (std::uint32_t k = 0; k < 4; ++k) {
                t.pixels.set(x, y, k, v[k]);
            }
        }
    }
    t.format = image::TexelFormat::Rgba8Unorm;
    s.textures.push_back(t);
    scene::Material m;
    m.shading = scene::Shading::MetallicRoughness;
    m.base_color = {0.7f, 0.2f, 0.1f, 1.0f};
    m.metallic = 0.0f;
    m.roughness = 0.6f;
    c.apply(m, 0);
    s.materials.push_back(m);
    for (int i = 0; i < 9; ++i) {
        s.instances.push_back(
            {0, 0,
             glm::translate(glm::mat4(1.0f), {(i % 3 - 1) * 1.0f, (i / 3 - 1) * 1.0f, 0.0f})});
    }
    s.environment = env;
    s.camera.pose = {{0.0f, 0.0f, 4.2f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    return s;
}

// Each case's scene-pass GPU time: the cases prepared once, then timed in interleaved
// rounds (the machine's drift falls on every case alike), the median of the rounds'
// medians; noisy when a round was.
Result<std::string> cost_csv(render::Renderer& renderer, const scene::Environment& env,
                             const Request& r, Progress& progress) {
    render::RenderSettings settings;
    settings.width = settings.height = r.quick ? 128 : 256;
    const std::size_t count = std::size(kCostCases);
    std::vector<scene::Scene> scenes;  // the prepared scenes refer to them
    std::vector<std::shared_ptr<render::PreparedScene>> prepared;
    for (const CostCase& c : kCostCases) {
        scenes.push_back(cost_scene(c, env));
    }
    for (const scene::Scene& s : scenes) {
        auto p = renderer.prepare(s);
        TEXEL_TRY(p);
        prepared.push_back(*p);
    }
    const std::uint32_t rounds = r.quick ? 1 : 5;
    std::vector<std::vector<double>> gpu(count);
    std::vector<bool> noisy(count, false);
    for (std::uint32_t round = 0; round < rounds; ++round) {
        progress.next("cost, round " + std::to_string(round + 1));
        for (std::size_t i = 0; i < count; ++i) {
            auto t = timed_render(renderer, *prepared[i], settings, r.quick ? 3 : 5);
            TEXEL_TRY(t);
            if (t->scene_gpu_ms) {
                gpu[i].push_back(*t->scene_gpu_ms);
            }
            noisy[i] = noisy[i] || t->noisy;
        }
    }
    auto median = [](std::vector<double> v) -> std::optional<double> {
        if (v.empty()) {
            return std::nullopt;
        }
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    };
    std::ostringstream csv;
    csv << "material,scene_gpu_ms,ratio_to_plain,rounds,time_noisy\n";
    const std::optional<double> plain = median(gpu[0]);
    for (std::size_t i = 0; i < count; ++i) {
        const std::optional<double> ms = median(gpu[i]);
        const std::optional<double> ratio =
            plain && ms ? std::optional<double>(*ms / *plain) : std::nullopt;
        csv << '"' << kCostCases[i].name << "\"," << csv_number(ms, 3) << ','
            << csv_number(ratio, 3) << ',' << rounds << ',' << (noisy[i] ? "yes" : "no") << '\n';
        std::printf("  %-24s scene pass %s ms (x%s)%s\n", kCostCases[i].name,
                    csv_number(ms, 3).c_str(), csv_number(ratio, 3).c_str(),
                    noisy[i] ? " (noisy)" : "");
    }
    return csv.str();
}

// Every lobe's rows, roughness 0 to 1 in steps of `step` tenths, and its plot (n.v = 1).
Result<std::string> lobes_csv(LobeRun& run, const Request& r, int step, Progress& progress,
                              image::PlotSpec& plot) {
    const std::vector<double> nvs =
        r.quick ? std::vector<double>{1.0, 0.3} : std::vector<double>{1.0, 0.6, 0.3, 0.1};
    std::ostringstream lobes;
    lobes << "lobe,roughness,n_dot_v,reference,reference_mean,relative_rmse\n";
    plot.title = "Material lobes under builtin:sky against the exact integral (n.v = 1)";
    plot.x_label = "roughness";
    plot.y_label = "relative RMS error";
    plot.series.resize(std::size(kLobes) + 1);
    plot.series.back().name = "anisotropy 0.8";
    set_series_color(plot.series.back(), std::size(kLobes));
    for (std::size_t i = 0; i < std::size(kLobes); ++i) {
        plot.series[i].name = kLobes[i].legend;
        set_series_color(plot.series[i], i);
    }
    for (int ri = 0; ri <= 10; ri += step) {
        const double rough = ri / 10.0;
        progress.next("lobes, roughness " + num(rough));
        for (double nv : nvs) {
            std::vector<double> errors;
            auto rows = lobe_rows(run, rough, nv, errors);
            TEXEL_TRY(rows);
            lobes << *rows;
            if (rough >= 0.3) {
                double error = 0.0;
                auto row = anisotropy_row(run, rough, nv, error);
                TEXEL_TRY(row);
                lobes << *row;
                errors.push_back(error);
            }
            for (std::size_t i = 0; nv == 1.0 && i < errors.size(); ++i) {
                plot.series[i].points.push_back({rough, errors[i], ""});
            }
        }
    }
    return lobes.str();
}

}  // namespace

int report_materials(const fs::path& dir, const Request& r) {
    auto session = open_report(dir, r.validate, r.device);
    if (!session) {
        return report_fail(session.error());
    }
    const std::uint32_t face = r.quick ? 16 : 64;
    auto sky_env = image::builtin_environment("sky", face);
    if (!sky_env) {
        return report_fail(sky_env.error());
    }
    const std::vector<image::EnvironmentTexel> sky = image::environment_texels(*sky_env);
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(*sky_env);
    render::GpuLab& lab = (*session)->lab();
    auto cube = lab.environment_cube(env);
    if (!cube) {
        return report_fail(cube.error());
    }
    const render::IblSettings defaults;
    const std::uint32_t levels = render::prefilter_levels(defaults.size);
    auto map = lab.prefiltered(*cube, defaults.size, levels, defaults.samples, 0.0f);
    if (!map) {
        return report_fail(map.error());
    }
    const std::vector<glm::dvec3> normals = math::sphere_points(r.quick ? 8 : 24);
    const int step = r.quick ? 5 : 1;
    Progress progress(static_cast<std::size_t>(10 / step + 1) + (r.quick ? 1 : 5), r.progress);
    LobeRun run{lab, *map, *sky_env, sky, face, normals};
    image::PlotSpec plot;
    auto lobes = lobes_csv(run, r, step, progress, plot);
    if (!lobes) {
        return report_fail(lobes.error());
    }
    auto cost = cost_csv(*(*session)->renderer, env, r, progress);
    if (!cost) {
        return report_fail(cost.error());
    }
    progress.end();
    if (auto w = write_report(dir, {{"materials_lobes.csv", *lobes}, {"materials_cost.csv", *cost}},
                              {{"materials.png", &plot}});
        !w) {
        return report_fail(w.error());
    }
    if (auto v = (*session)->check_validation(); !v) {
        return report_fail(v.error());
    }
    return 0;
}

}  // namespace texel::report
