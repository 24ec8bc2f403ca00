#include "report/ibl.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/stats.hpp"
#include "core/timer.hpp"
#include "image/environment_image.hpp"
#include "image/environment_integrals.hpp"
#include "image/image_io.hpp"
#include "image/plot.hpp"
#include "math/environment_math.hpp"
#include "math/ibl_math.hpp"
#include "render/gpu_lab.hpp"
#include "render/ibl.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

namespace fs = std::filesystem;
using Texels = std::vector<image::EnvironmentTexel>;

int fail(const Error& e) {
    log::error(e.message);
    return kExitFailure;
}

using math::luminance;
using math::sphere_points;

// Relative RMS of `got` against `want` (luminance): sqrt(mean (g - w)^2) / mean w.
struct ErrorSum {
    double sq = 0.0, ref = 0.0;
    std::size_t n = 0;
    void add(double got, double want) {
        sq += (got - want) * (got - want);
        ref += want;
        ++n;
    }
    double relative() const { return n && ref > 0.0 ? std::sqrt(sq / n) / (ref / n) : 0.0; }
};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.5g", v);
    return buf;
}

// textureLod(prefiltered, direction, lod) for each point, as the shader reads it.
Result<std::vector<glm::dvec3>> probe(render::GpuLab& lab, const render::GpuImage& map,
                                      const std::vector<render::CubeProbePoint>& points) {
    auto v = lab.sample_cube(map, points);
    TEXEL_TRY(v);
    std::vector<glm::dvec3> out;
    for (const glm::vec4& x : *v) {
        out.emplace_back(x.r, x.g, x.b);
    }
    return out;
}

// The error of a prefiltered map against the exact lobe, at every level's roughness over
// `dirs` (levels above 0: level 0 is the mirror copy).
Result<double> map_error(render::GpuLab& lab, const render::GpuImage& map, const Texels& texels,
                         const std::vector<glm::dvec3>& dirs) {
    const std::uint32_t levels = map.levels();
    std::vector<render::CubeProbePoint> points;
    for (std::uint32_t level = 1; level < levels; ++level) {
        for (const glm::dvec3& d : dirs) {
            points.push_back({glm::vec3(d), static_cast<float>(level)});
        }
    }
    auto got = probe(lab, map, points);
    TEXEL_TRY(got);
    ErrorSum e;
    for (std::size_t i = 0; i < points.size(); ++i) {
        const double r =
            render::prefilter_level_roughness(static_cast<std::uint32_t>(points[i].lod), levels);
        e.add(luminance((*got)[i]),
              luminance(image::exact_prefiltered(texels, glm::dvec3(points[i].direction), r)));
    }
    return e.relative();
}

// An exactly convolved irradiance cube of side n (each texel centre's exact irradiance),
// read back bilinearly inside each face like a small GPU cube would be.
image::EnvironmentImage irradiance_cube(const Texels& texels, std::uint32_t n) {
    std::array<image::Image, 6> faces;
    for (std::uint32_t f = 0; f < 6; ++f) {
        faces[f] = image::Image(n, n, 4, image::PixelType::F32);
        for (std::uint32_t y = 0; y < n; ++y) {
            for (std::uint32_t x = 0; x < n; ++x) {
                const glm::dvec3 d =
                    glm::normalize(math::cube_direction(f, {(x + 0.5) / n, (y + 0.5) / n}));
                const glm::dvec3 e = image::exact_irradiance(texels, d);
                for (std::uint32_t c = 0; c < 3; ++c) {
                    faces[f].set(x, y, c, static_cast<float>(e[c]));
                }
                faces[f].set(x, y, 3, 1.0f);
            }
        }
    }
    return *image::environment_from_faces(faces, image::EnvironmentLayout::Faces, "irradiance");
}

}  // namespace

image::EnvironmentImage single_texel_sun(std::uint32_t width, float radiance) {
    image::Image img(width, width / 2, 4, image::PixelType::F32);
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            img.set(x, y, 3, 1.0f);
        }
    }
    for (std::uint32_t c = 0; c < 3 && radiance > 0.0f; ++c) {
        img.set(width * 3 / 8, width / 8, c, radiance);
    }
    return *image::environment_from_equirect(img, radiance > 0.0f ? "single-texel sun" : "black");
}

// A one-texel sun (single_texel_sun) as the reports read it: its texels and its cube.
struct SunEnvironment {
    Texels texels;
    render::GpuImage cube;
};
Result<SunEnvironment> sun_environment(render::GpuLab& lab, std::uint32_t width) {
    const image::EnvironmentImage sun = single_texel_sun(width, 60000.0f);
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(sun);
    auto cube = lab.environment_cube(env);
    TEXEL_TRY(cube);
    return SunEnvironment{image::environment_texels(sun), std::move(*cube)};
}

int report_ibl(const fs::path& dir, const IblReportOptions& o) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    auto session = session::Device::create({o.validate, o.device, false});
    if (!session) {
        return fail(session.error());
    }
    render::GpuLab& lab = (*session)->lab();

    const std::uint32_t face = o.quick ? 16 : 64;
    auto sky_env = image::builtin_environment("sky", face);
    if (!sky_env) {
        return fail(sky_env.error());
    }
    const Texels sky = image::environment_texels(*sky_env);
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(*sky_env);
    auto cube = lab.environment_cube(env);
    if (!cube) {
        return fail(cube.error());
    }
    const std::vector<glm::dvec3> normals = sphere_points(o.quick ? 8 : 24);
    const math::BrdfTable table =
        math::make_brdf_table(render::kBrdfTableSize, render::kBrdfTableSamples);

    const int roughness_step = o.quick ? 5 : 1;  // roughness in tenths, 0 to 10
    const std::vector<std::uint32_t> counts =
        o.quick ? std::vector<std::uint32_t>{16, 256}
                : std::vector<std::uint32_t>{16, 64, 256, 1024, 4096};
    const std::vector<std::uint32_t> sizes =
        o.quick ? std::vector<std::uint32_t>{32, 64} : std::vector<std::uint32_t>{32, 64, 128, 256};
    // The roughness rows, each sample count and size, the spacings on the sky and on a
    // lamp, the clamp, the irradiance.
    Progress progress(static_cast<std::size_t>(10 / roughness_step + 1) + counts.size() +
                          sizes.size() + 2 + 1 + 1,
                      o.progress);

    // 1. The split sum per roughness and n.v, at the defaults.
    const render::IblSettings defaults;
    const std::uint32_t levels = render::prefilter_levels(defaults.size);
    auto map = lab.prefiltered(*cube, defaults.size, levels, defaults.samples, 0.0f);
    if (!map) {
        return fail(map.error());
    }
    std::ostringstream rough_csv;
    rough_csv << "roughness,n_dot_v,reference,reference_mean,split_sum_own_error,texel_error,"
                 "level_interpolation_error,sampling_and_map_error,dominant\n";
    // The texel angle at a face centre; a lobe the texel sum cannot resolve is integrated by
    // importance sampling the same piecewise-constant environment instead.
    const double texel_angle = 2.0 / face;
    const std::vector<double> nvs = o.quick ? std::vector<double>{1.0, 0.3, 0.02}
                                            : std::vector<double>{1.0, 0.7, 0.4, 0.1, 0.02};
    for (int ri = 0; ri <= 10; ri += roughness_step) {
        const double r = ri / 10.0;
        progress.next("split sum, roughness " + num(r));
        for (double nv : nvs) {
            std::vector<render::CubeProbePoint> points;
            std::vector<glm::dvec3> views;
            for (const glm::dvec3& n : normals) {
                const glm::dvec3 t = math::from_tangent_space({1.0, 0.0, 0.0}, n);
                const glm::dvec3 v = nv * n + std::sqrt(1.0 - nv * nv) * t;
                views.push_back(v);
                points.push_back({glm::vec3(2.0 * glm::dot(n, v) * n - v),
                                  render::prefilter_lod(static_cast<float>(r), levels)});
            }
            auto got = probe(lab, *map, points);
            if (!got) {
                return fail(got.error());
            }
            const glm::dvec2 ab_table = table.lookup(nv, r);
            const glm::dvec2 ab_exact = math::brdf_integral(nv, r, 4096);
            // Between the two levels whose roughness brackets r, the map blends two lobes.
            const double at = render::prefilter_lod(static_cast<float>(r), levels);
            const auto below = static_cast<std::uint32_t>(std::min(std::floor(at), levels - 2.0));
            const double frac = at - below;
            const double r0 = render::prefilter_level_roughness(below, levels);
            const double r1 = render::prefilter_level_roughness(below + 1, levels);
            ErrorSum own, texel, sampling, blend;
            const bool sampled = image::specular_lobe_unresolved(texel_angle, nv, r);
            for (std::size_t i = 0; i < normals.size(); ++i) {
                const double ref = luminance(
                    sampled ? image::sampled_specular(*sky_env, normals[i], views[i], r,
                                                      glm::dvec3(1.0), 1u << 16)
                            : image::exact_specular(sky, normals[i], views[i], r, glm::dvec3(1.0)));
                const double ideal =
                    luminance(image::exact_prefiltered(sky, glm::dvec3(points[i].direction), r)) *
                    (ab_exact.x + ab_exact.y);
                const double ours = luminance((*got)[i]) * (ab_table.x + ab_table.y);
                const glm::dvec3 rr(points[i].direction);
                const double blended =
                    luminance(glm::mix(image::exact_prefiltered(sky, rr, r0),
                                       image::exact_prefiltered(sky, rr, r1), frac)) *
                    (ab_exact.x + ab_exact.y);
                blend.add(blended, ideal);
                own.add(ideal, ref);
                texel.add(ours, ref);
                sampling.add(ours, ideal);
            }
            rough_csv << num(r) << ',' << num(nv) << ','
                      << (sampled ? "importance-sampled (65536)" : "texel sum") << ','
                      << num(own.ref / own.n) << ',' << num(own.relative()) << ','
                      << num(texel.relative()) << ',' << num(blend.relative()) << ','
                      << num(sampling.relative()) << ','
                      << (own.relative() > sampling.relative() ? "split sum" : "sampling") << '\n';
        }
    }

    // 2. Sample counts and map sizes.
    std::ostringstream samples_csv;
    samples_csv << "size,samples,levels,prefilter_ms,prefilter_gpu_ms,error,runs,prefilter_ms_iqr,"
                   "noisy\n";
    image::PlotSpec plot;
    plot.title = "Prefiltered specular cube against the exact GGX lobe (builtin:sky)";
    plot.x_label = "prefilter time (ms, wall)";
    plot.y_label = "relative RMS error";
    plot.log_x = true;
    // The legend names the sweep that ran (--quick: smaller maps, fewer samples).
    const std::uint32_t sweep_size = o.quick ? 32 : 128;
    const std::uint32_t sweep_samples = o.quick ? 64 : 256;
    image::PlotSeries by_samples{
        "samples (" + std::to_string(sweep_size) + "^2)", {0.2f, 0.4f, 0.9f}, {}};
    image::PlotSeries by_size{
        "size (" + std::to_string(sweep_samples) + " samples)", {0.9f, 0.4f, 0.2f}, {}};
    auto sweep = [&](std::uint32_t size, std::uint32_t samples, image::PlotSeries& series,
                     const std::string& label) -> Status {
        const std::uint32_t lv = render::prefilter_levels(size);
        // The prefilter timed over several runs (one under --quick: then marked noisy, as
        // every figure of under three runs is).
        const std::uint32_t runs = o.quick ? 1 : 3;
        std::vector<double> wall, gpu_ms;
        std::optional<render::GpuImage> m;
        for (std::uint32_t run = 0; run < runs; ++run) {
            auto made = lab.prefiltered(*cube, size, lv, samples, 0.0f);
            TEXEL_TRY(made);
            const render::EnvironmentTiming t = lab.last_timing();
            wall.push_back(t.wall_ms);
            if (t.gpu_ms) {
                gpu_ms.push_back(*t.gpu_ms);
            }
            m = std::move(*made);
        }
        const Spread w = spread(wall);
        auto err = map_error(lab, *m, sky, normals);
        TEXEL_TRY(err);
        samples_csv << size << ',' << samples << ',' << lv << ',' << num(w.median) << ','
                    << (gpu_ms.size() == runs ? num(percentile(gpu_ms, 0.5)) : "") << ','
                    << num(*err) << ',' << runs << ',' << num(w.iqr) << ','
                    << (w.noisy() ? "yes" : "no") << '\n';
        series.points.push_back({w.median, *err, label, false, w.noisy()});
        return ok_status();
    };
    for (std::uint32_t n : counts) {
        progress.next(std::to_string(n) + " samples");
        if (auto s = sweep(sweep_size, n, by_samples, std::to_string(n)); !s) {
            return fail(s.error());
        }
    }
    for (std::uint32_t size : sizes) {
        progress.next(std::to_string(size) + "^2 map");
        if (auto s = sweep(size, sweep_samples, by_size, std::to_string(size)); !s) {
            return fail(s.error());
        }
    }
    plot.series = {by_samples, by_size};

    // 2b. How the levels spread over roughness: texel's (each level the narrowest lobe its
    // face resolves), Filament's quadratic and the Khronos renderer's linear spacing, each
    // read at its own lod for roughness r, against the exact lobe; on the sky and on a
    // one-texel lamp (a real HDR's small bright lights), there about the lamp.
    std::ostringstream levels_csv;
    levels_csv << "environment,spacing,roughness,lod,error\n";
    {
        auto lamp = sun_environment(lab, o.quick ? 128 : 512);
        if (!lamp) {
            return fail(lamp.error());
        }
        const Texels& lamp_texels = lamp->texels;
        glm::dvec3 lamp_dir(0.0, 1.0, 0.0);
        double brightest = 0.0;
        for (const image::EnvironmentTexel& t : lamp_texels) {
            if (luminance(t.radiance) > brightest) {
                brightest = luminance(t.radiance);
                lamp_dir = t.direction;
            }
        }
        const struct {
            const char* name;
            render::RoughnessLevels spacing;
        } spacings[] = {{"texel (resolved)", render::RoughnessLevels::Resolved},
                        {"Filament (quadratic)", render::RoughnessLevels::Quadratic},
                        {"Khronos (linear)", render::RoughnessLevels::Linear}};
        const std::uint32_t lv = render::prefilter_levels(defaults.size);
        for (int which = 0; which < 2; ++which) {
            const bool on_lamp = which == 1;
            progress.next(on_lamp ? "level spacing, lamp" : "level spacing, sky");
            for (const auto& sp : spacings) {
                auto m = lab.prefiltered(on_lamp ? lamp->cube : *cube, defaults.size, lv,
                                         defaults.samples, 0.0f, sp.spacing);
                if (!m) {
                    return fail(m.error());
                }
                for (int ri = 1; ri <= 20; ri += o.quick ? 5 : 1) {
                    const double r = ri / 20.0;
                    const float lod = render::prefilter_lod(static_cast<float>(r), lv, sp.spacing);
                    std::vector<glm::dvec3> dirs;
                    if (on_lamp) {
                        // A grid about the lamp three lobe widths across (2 alpha in the
                        // reflected direction, at least a few source texels).
                        const double width = 3.0 * std::max(2.0 * math::ggx_alpha(r), 0.02);
                        const int n = o.quick ? 5 : 11;
                        for (int i = 0; i < n; ++i) {
                            for (int j = 0; j < n; ++j) {
                                const glm::dvec3 t(width * (2.0 * i / (n - 1) - 1.0),
                                                   width * (2.0 * j / (n - 1) - 1.0), 1.0);
                                dirs.push_back(
                                    math::from_tangent_space(glm::normalize(t), lamp_dir));
                            }
                        }
                    } else {
                        dirs = normals;
                    }
                    std::vector<render::CubeProbePoint> points;
                    for (const glm::dvec3& d : dirs) {
                        points.push_back({glm::vec3(d), lod});
                    }
                    auto got = probe(lab, *m, points);
                    if (!got) {
                        return fail(got.error());
                    }
                    ErrorSum e;
                    for (std::size_t i = 0; i < dirs.size(); ++i) {
                        e.add(luminance((*got)[i]), luminance(image::exact_prefiltered(
                                                        on_lamp ? lamp_texels : sky, dirs[i], r)));
                    }
                    levels_csv << (on_lamp ? "one-texel lamp" : "sky") << ',' << sp.name << ','
                               << num(r) << ',' << num(lod) << ',' << num(e.relative()) << '\n';
                }
            }
        }
    }

    // 3. The firefly clamp on a single-texel sun.
    std::ostringstream clamp_csv;
    clamp_csv << "clamp_x_mean,clamp_luminance,level,roughness,removed_fraction,error\n";
    progress.next("firefly clamp");
    {
        auto sun = sun_environment(lab, o.quick ? 64 : 256);
        if (!sun) {
            return fail(sun.error());
        }
        const Texels& sun_texels = sun->texels;
        const double mean = luminance(image::mean_radiance(sun_texels));
        const std::uint32_t size = o.quick ? 16 : 64;
        const std::uint32_t lv = render::prefilter_levels(size);
        for (double k : {0.0, 1024.0, 64.0, 16.0}) {
            auto m = lab.prefiltered(sun->cube, size, lv, defaults.samples,
                                     static_cast<float>(k * mean));
            if (!m) {
                return fail(m.error());
            }
            auto pixels = lab.download_levels(*m, image::TexelFormat::Rgba16Float);
            if (!pixels) {
                return fail(pixels.error());
            }
            render::IblData data;
            data.size = size;
            data.levels = lv;
            data.prefiltered = std::move(*pixels);
            const std::vector<double> lost = render::clamp_losses(data);
            for (std::uint32_t level = 1; level < lv; ++level) {
                std::vector<render::CubeProbePoint> points;
                for (const glm::dvec3& d : normals) {
                    points.push_back({glm::vec3(d), static_cast<float>(level)});
                }
                auto got = probe(lab, *m, points);
                if (!got) {
                    return fail(got.error());
                }
                ErrorSum e;
                const double r = render::prefilter_level_roughness(level, lv);
                for (std::size_t i = 0; i < normals.size(); ++i) {
                    e.add(luminance((*got)[i]),
                          luminance(image::exact_prefiltered(sun_texels, normals[i], r)));
                }
                clamp_csv << (k > 0.0 ? num(k) : "none") << ',' << num(k * mean) << ',' << level
                          << ',' << num(r) << ',' << num(lost[level]) << ',' << num(e.relative())
                          << '\n';
            }
        }
    }

    // 4. Irradiance: SH and the rendered irradiance cube against exact sums.
    std::ostringstream diffuse_csv;
    diffuse_csv << "environment,method,error,most_negative_relative,cpu_ms\n";
    progress.next("irradiance");
    {
        auto studio = image::builtin_environment("studio", face);
        if (!studio) {
            return fail(studio.error());
        }
        const std::vector<std::pair<std::string, image::EnvironmentImage>> envs = {
            {"sky", *sky_env},
            {"studio", *studio},
            {"single sun", single_texel_sun(o.quick ? 64 : 128, 60000.0f)}};
        const std::vector<glm::dvec3> dirs = sphere_points(o.quick ? 32 : 256);
        for (const auto& entry : envs) {
            const std::string& name = entry.first;  // captured below: no structured binding
            const auto& e = entry.second;
            const Texels texels = image::environment_texels(e);
            std::vector<double> ref;
            double peak = 0.0;
            for (const glm::dvec3& d : dirs) {
                ref.push_back(luminance(image::exact_irradiance(texels, d)));
                peak = std::max(peak, ref.back());
            }
            Timer timer;
            const math::ShCoefficients sh = image::project_sh(texels);
            const double sh_ms = timer.elapsed_ms();
            auto row = [&](const std::string& method, auto eval, double ms) {
                ErrorSum err;
                double lowest = 0.0;
                for (std::size_t i = 0; i < dirs.size(); ++i) {
                    const double v = eval(dirs[i]);
                    err.add(v, ref[i]);
                    lowest = std::min(lowest, v);
                }
                diffuse_csv << name << ',' << method << ',' << num(err.relative()) << ','
                            << num(peak > 0.0 ? lowest / peak : 0.0) << ',' << num(ms) << '\n';
            };
            const double strength = math::sh_window_strength(sh);
            const std::array<double, 3> adaptive = math::sh_window(strength);
            row(
                "sh9 adaptive window (strength " + num(strength) + ")",
                [&](glm::dvec3 d) { return luminance(math::sh_irradiance(sh, d, adaptive)); },
                sh_ms);
            row(
                "sh9 full window",
                [&](glm::dvec3 d) { return luminance(math::sh_irradiance(sh, d)); }, sh_ms);
            row(
                "sh9 unwindowed",
                [&](glm::dvec3 d) {
                    return luminance(math::sh_irradiance(sh, d, math::kShNoWindow));
                },
                sh_ms);
            {
                // What the renderer uses (render::kIrradianceSize): the Khronos sample
                // renderer's kind of term, a Lambertian-convolved cube; SH9 above is what
                // texel used before, and rings under a key light.
                timer.reset();
                auto rendered = image::environment_from_faces(
                    image::irradiance_cube(e, 0.0, 1.0, render::kIrradianceSize, 1),
                    image::EnvironmentLayout::Faces, "irradiance");
                const double ms = timer.elapsed_ms();
                if (!rendered) {
                    return fail(rendered.error());
                }
                row(
                    "rendered cube " + std::to_string(render::kIrradianceSize) +
                        "^2 (128x64 bins: exact cosine sums)",
                    [&](glm::dvec3 d) { return luminance(rendered->lookup(d)); }, ms);
            }
            for (std::uint32_t n : {8u, 16u}) {
                timer.reset();
                const image::EnvironmentImage c = irradiance_cube(texels, n);
                const double ms = timer.elapsed_ms();
                row(
                    "cube " + std::to_string(n) + "^2",
                    [&](glm::dvec3 d) { return luminance(c.lookup(d)); }, ms);
            }
        }
    }

    progress.end();
    auto png = image::scatter_plot(plot);
    if (!png) {
        return fail(png.error());
    }
    const std::pair<const char*, std::string> files[] = {{"ibl_roughness.csv", rough_csv.str()},
                                                         {"ibl_samples.csv", samples_csv.str()},
                                                         {"ibl_clamp.csv", clamp_csv.str()},
                                                         {"ibl_diffuse.csv", diffuse_csv.str()},
                                                         {"ibl_levels.csv", levels_csv.str()}};
    for (const auto& [name, text] : files) {
        if (auto w = write_file_atomic(dir / name, text); !w) {
            return fail(w.error());
        }
        std::printf("wrote %s\n", (dir / name).c_str());
    }
    if (auto w = image::save_image(dir / "ibl.png", *png); !w) {
        return fail(w.error());
    }
    if (auto v = (*session)->check_validation(); !v) {
        return fail(v.error());
    }
    return kExitOk;
}

}  // namespace texel::report
