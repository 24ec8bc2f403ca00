#include "report/ibl.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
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
#include "report/output.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace {

namespace fs = std::filesystem;
using Texels = std::vector<image::EnvironmentTexel>;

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

namespace {

// What every part of the IBL report reads: the lab, the options, the sky and its cube.
struct IblRun {
    render::GpuLab& lab;
    const IblReportOptions& o;
    Progress& progress;
    std::uint32_t face;  // the sky's face size
    const image::EnvironmentImage& sky_env;
    const Texels& sky;             // its texels
    const render::GpuImage& cube;  // its GPU cube
    const std::vector<glm::dvec3>& normals;
    render::IblSettings defaults;
};

int roughness_step(const IblReportOptions& o) {
    return o.quick ? 5 : 1;
}  // tenths, 0 to 10
std::vector<std::uint32_t> sample_counts(const IblReportOptions& o) {
    return o.quick ? std::vector<std::uint32_t>{16, 256}
                   : std::vector<std::uint32_t>{16, 64, 256, 1024, 4096};
}
std::vector<std::uint32_t> map_sizes(const IblReportOptions& o) {
    return o.quick ? std::vector<std::uint32_t>{32, 64}
                   : std::vector<std::uint32_t>{32, 64, 128, 256};
}

// One row of the split-sum table: roughness r seen at n.v over the report's normals.
Result<std::string> split_sum_row(IblRun& run, const render::GpuImage& map,
                                  const math::BrdfTable& table, double r, double nv) {
    const std::uint32_t levels = map.levels();
    std::vector<render::CubeProbePoint> points;
    std::vector<glm::dvec3> views;
    for (const glm::dvec3& n : run.normals) {
        const glm::dvec3 t = math::from_tangent_space({1.0, 0.0, 0.0}, n);
        const glm::dvec3 v = nv * n + std::sqrt(1.0 - nv * nv) * t;
        views.push_back(v);
        points.push_back({glm::vec3(2.0 * glm::dot(n, v) * n - v),
                          render::prefilter_lod(static_cast<float>(r), levels)});
    }
    auto got = probe(run.lab, map, points);
    TEXEL_TRY(got);
    const glm::dvec2 ab_table = table.lookup(nv, r);
    const glm::dvec2 ab_exact = math::brdf_integral(nv, r, 4096);
    // Between the two levels whose roughness brackets r, the map blends two lobes.
    const double at = render::prefilter_lod(static_cast<float>(r), levels);
    const auto below = static_cast<std::uint32_t>(std::min(std::floor(at), levels - 2.0));
    const double frac = at - below;
    const double r0 = render::prefilter_level_roughness(below, levels);
    const double r1 = render::prefilter_level_roughness(below + 1, levels);
    // The texel angle at a face centre; a lobe the texel sum cannot resolve is integrated by
    // importance sampling the same piecewise-constant environment instead.
    const double texel_angle = 2.0 / run.face;
    ErrorSum own, texel, sampling, blend;
    const bool sampled = image::specular_lobe_unresolved(texel_angle, nv, r);
    for (std::size_t i = 0; i < run.normals.size(); ++i) {
        const glm::dvec3& n = run.normals[i];
        const double ref =
            luminance(sampled ? image::sampled_specular(run.sky_env, n, views[i], r,
                                                        glm::dvec3(1.0), 1u << 16)
                              : image::exact_specular(run.sky, n, views[i], r, glm::dvec3(1.0)));
        const glm::dvec3 rr(points[i].direction);
        const double ideal =
            luminance(image::exact_prefiltered(run.sky, rr, r)) * (ab_exact.x + ab_exact.y);
        const double ours = luminance((*got)[i]) * (ab_table.x + ab_table.y);
        const double blended =
            luminance(glm::mix(image::exact_prefiltered(run.sky, rr, r0),
                               image::exact_prefiltered(run.sky, rr, r1), frac)) *
            (ab_exact.x + ab_exact.y);
        blend.add(blended, ideal);
        own.add(ideal, ref);
        texel.add(ours, ref);
        sampling.add(ours, ideal);
    }
    std::ostringstream row;
    row << num(r) << ',' << num(nv) << ',' << (sampled ? "importance-sampled (65536)" : "texel sum")
        << ',' << num(own.ref / own.n) << ',' << num(own.relative()) << ',' << num(texel.relative())
        << ',' << num(blend.relative()) << ',' << num(sampling.relative()) << ','
        << (own.relative() > sampling.relative() ? "split sum" : "sampling") << '\n';
    return row.str();
}

// 1. The split sum per roughness and n.v, at the defaults.
Result<std::string> split_sum_csv(IblRun& run) {
    const std::uint32_t levels = render::prefilter_levels(run.defaults.size);
    auto map = run.lab.prefiltered(run.cube, run.defaults.size, levels, run.defaults.samples, 0.0f);
    TEXEL_TRY(map);
    const math::BrdfTable table =
        math::make_brdf_table(render::kBrdfTableSize, render::kBrdfTableSamples);
    std::ostringstream csv;
    csv << "roughness,n_dot_v,reference,reference_mean,split_sum_own_error,texel_error,"
           "level_interpolation_error,sampling_and_map_error,dominant\n";
    const std::vector<double> nvs = run.o.quick ? std::vector<double>{1.0, 0.3, 0.02}
                                                : std::vector<double>{1.0, 0.7, 0.4, 0.1, 0.02};
    for (int ri = 0; ri <= 10; ri += roughness_step(run.o)) {
        const double r = ri / 10.0;
        run.progress.next("split sum, roughness " + num(r));
        for (double nv : nvs) {
            auto row = split_sum_row(run, *map, table, r, nv);
            TEXEL_TRY(row);
            csv << *row;
        }
    }
    return csv.str();
}

// One prefilter of the sky at `size` with `samples`, timed over several runs (one under
// --quick: then marked noisy, as every figure of under three runs is): its CSV row and
// its point on `series`.
Result<std::string> sweep_row(IblRun& run, std::uint32_t size, std::uint32_t samples,
                              image::PlotSeries& series, const std::string& label) {
    const std::uint32_t lv = render::prefilter_levels(size);
    const std::uint32_t runs = run.o.quick ? 1 : 3;
    std::vector<double> wall, gpu_ms;
    std::optional<render::GpuImage> m;
    for (std::uint32_t k = 0; k < runs; ++k) {
        auto made = run.lab.prefiltered(run.cube, size, lv, samples, 0.0f);
        TEXEL_TRY(made);
        const render::EnvironmentTiming t = run.lab.last_timing();
        wall.push_back(t.wall_ms);
        if (t.gpu_ms) {
            gpu_ms.push_back(*t.gpu_ms);
        }
        m = std::move(*made);
    }
    const Spread w = spread(wall);
    auto err = map_error(run.lab, *m, run.sky, run.normals);
    TEXEL_TRY(err);
    std::ostringstream row;
    row << size << ',' << samples << ',' << lv << ',' << num(w.median) << ','
        << (gpu_ms.size() == runs ? num(percentile(gpu_ms, 0.5)) : "") << ',' << num(*err) << ','
        << runs << ',' << num(w.iqr) << ',' << (w.noisy() ? "yes" : "no") << '\n';
    series.points.push_back({w.median, *err, label, false, w.noisy()});
    return row.str();
}

// 2. Sample counts and map sizes: the CSV, and the plot of error against time.
Result<std::string> sweep_csv(IblRun& run, image::PlotSpec& plot) {
    std::ostringstream csv;
    csv << "size,samples,levels,prefilter_ms,prefilter_gpu_ms,error,runs,prefilter_ms_iqr,"
           "noisy\n";
    plot.title = "Prefiltered specular cube against the exact GGX lobe (builtin:sky)";
    plot.x_label = "prefilter time (ms, wall)";
    plot.y_label = "relative RMS error";
    plot.log_x = true;
    // The legend names the sweep that ran (--quick: smaller maps, fewer samples).
    const std::uint32_t sweep_size = run.o.quick ? 32 : 128;
    const std::uint32_t sweep_samples = run.o.quick ? 64 : 256;
    image::PlotSeries by_samples{
        "samples (" + std::to_string(sweep_size) + "^2)", {0.2f, 0.4f, 0.9f}, {}};
    image::PlotSeries by_size{
        "size (" + std::to_string(sweep_samples) + " samples)", {0.9f, 0.4f, 0.2f}, {}};
    for (std::uint32_t n : sample_counts(run.o)) {
        run.progress.next(std::to_string(n) + " samples");
        auto row = sweep_row(run, sweep_size, n, by_samples, std::to_string(n));
        TEXEL_TRY(row);
        csv << *row;
    }
    for (std::uint32_t size : map_sizes(run.o)) {
        run.progress.next(std::to_string(size) + "^2 map");
        auto row = sweep_row(run, size, sweep_samples, by_size, std::to_string(size));
        TEXEL_TRY(row);
        csv << *row;
    }
    plot.series = {by_samples, by_size};
    return csv.str();
}

// A grid about `lamp_dir` three lobe widths across (2 alpha in the reflected direction, at
// least a few source texels), n x n directions.
std::vector<glm::dvec3> directions_about(glm::dvec3 lamp_dir, double r, int n) {
    const double width = 3.0 * std::max(2.0 * math::ggx_alpha(r), 0.02);
    std::vector<glm::dvec3> dirs;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const glm::dvec3 t(width * (2.0 * i / (n - 1) - 1.0), width * (2.0 * j / (n - 1) - 1.0),
                               1.0);
            dirs.push_back(math::from_tangent_space(glm::normalize(t), lamp_dir));
        }
    }
    return dirs;
}

// The brightest texel's direction.
glm::dvec3 brightest_direction(const Texels& texels) {
    glm::dvec3 dir(0.0, 1.0, 0.0);
    double brightest = 0.0;
    for (const image::EnvironmentTexel& t : texels) {
        if (luminance(t.radiance) > brightest) {
            brightest = luminance(t.radiance);
            dir = t.direction;
        }
    }
    return dir;
}

// 2b. How the levels spread over roughness: texel's (each level the narrowest lobe its
// face resolves), Filament's quadratic and the Khronos renderer's linear spacing, each
// read at its own lod for roughness r, against the exact lobe; on the sky and on a
// one-texel lamp (a real HDR's small bright lights), there about the lamp.
Result<std::string> level_spacing_csv(IblRun& run) {
    std::ostringstream csv;
    csv << "environment,spacing,roughness,lod,error\n";
    auto lamp = sun_environment(run.lab, run.o.quick ? 128 : 512);
    TEXEL_TRY(lamp);
    const glm::dvec3 lamp_dir = brightest_direction(lamp->texels);
    const struct {
        const char* name;
        render::RoughnessLevels spacing;
    } spacings[] = {{"texel (resolved)", render::RoughnessLevels::Resolved},
                    {"Filament (quadratic)", render::RoughnessLevels::Quadratic},
                    {"Khronos (linear)", render::RoughnessLevels::Linear}};
    const std::uint32_t lv = render::prefilter_levels(run.defaults.size);
    for (const bool on_lamp : {false, true}) {
        run.progress.next(on_lamp ? "level spacing, lamp" : "level spacing, sky");
        const Texels& texels = on_lamp ? lamp->texels : run.sky;
        for (const auto& sp : spacings) {
            auto m = run.lab.prefiltered(on_lamp ? lamp->cube : run.cube, run.defaults.size, lv,
                                         run.defaults.samples, 0.0f, sp.spacing);
            TEXEL_TRY(m);
            for (int ri = 1; ri <= 20; ri += run.o.quick ? 5 : 1) {
                const double r = ri / 20.0;
                const float lod = render::prefilter_lod(static_cast<float>(r), lv, sp.spacing);
                const std::vector<glm::dvec3> dirs =
                    on_lamp ? directions_about(lamp_dir, r, run.o.quick ? 5 : 11) : run.normals;
                std::vector<render::CubeProbePoint> points;
                for (const glm::dvec3& d : dirs) {
                    points.push_back({glm::vec3(d), lod});
                }
                auto got = probe(run.lab, *m, points);
                TEXEL_TRY(got);
                ErrorSum e;
                for (std::size_t i = 0; i < dirs.size(); ++i) {
                    e.add(luminance((*got)[i]),
                          luminance(image::exact_prefiltered(texels, dirs[i], r)));
                }
                csv << (on_lamp ? "one-texel lamp" : "sky") << ',' << sp.name << ',' << num(r)
                    << ',' << num(lod) << ',' << num(e.relative()) << '\n';
            }
        }
    }
    return csv.str();
}

// 3. The firefly clamp on a single-texel sun.
Result<std::string> clamp_csv(IblRun& run) {
    std::ostringstream csv;
    csv << "clamp_x_mean,clamp_luminance,level,roughness,removed_fraction,error\n";
    run.progress.next("firefly clamp");
    auto sun = sun_environment(run.lab, run.o.quick ? 64 : 256);
    TEXEL_TRY(sun);
    const Texels& sun_texels = sun->texels;
    const double mean = luminance(image::mean_radiance(sun_texels));
    const std::uint32_t size = run.o.quick ? 16 : 64;
    const std::uint32_t lv = render::prefilter_levels(size);
    for (double k : {0.0, 1024.0, 64.0, 16.0}) {
        auto m = run.lab.prefiltered(sun->cube, size, lv, run.defaults.samples,
                                     static_cast<float>(k * mean));
        TEXEL_TRY(m);
        auto pixels = run.lab.download_levels(*m, image::TexelFormat::Rgba16Float);
        TEXEL_TRY(pixels);
        render::IblData data;
        data.size = size;
        data.levels = lv;
        data.prefiltered = std::move(*pixels);
        const std::vector<double> lost = render::clamp_losses(data);
        for (std::uint32_t level = 1; level < lv; ++level) {
            std::vector<render::CubeProbePoint> points;
            for (const glm::dvec3& d : run.normals) {
                points.push_back({glm::vec3(d), static_cast<float>(level)});
            }
            auto got = probe(run.lab, *m, points);
            TEXEL_TRY(got);
            ErrorSum e;
            const double r = render::prefilter_level_roughness(level, lv);
            for (std::size_t i = 0; i < run.normals.size(); ++i) {
                e.add(luminance((*got)[i]),
                      luminance(image::exact_prefiltered(sun_texels, run.normals[i], r)));
            }
            csv << (k > 0.0 ? num(k) : "none") << ',' << num(k * mean) << ',' << level << ','
                << num(r) << ',' << num(lost[level]) << ',' << num(e.relative()) << '\n';
        }
    }
    return csv.str();
}

// The irradiance rows of one environment: SH9 with each window, the rendered cube and small
// exact cubes, each against the exact irradiance in `dirs`.
Status irradiance_rows(std::ostringstream& csv, const std::string& name,
                       const image::EnvironmentImage& e, const std::vector<glm::dvec3>& dirs) {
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
        csv << name << ',' << method << ',' << num(err.relative()) << ','
            << num(peak > 0.0 ? lowest / peak : 0.0) << ',' << num(ms) << '\n';
    };
    const double strength = math::sh_window_strength(sh);
    const std::array<double, 3> adaptive = math::sh_window(strength);
    row(
        "sh9 adaptive window (strength " + num(strength) + ")",
        [&](glm::dvec3 d) { return luminance(math::sh_irradiance(sh, d, adaptive)); }, sh_ms);
    row(
        "sh9 full window", [&](glm::dvec3 d) { return luminance(math::sh_irradiance(sh, d)); },
        sh_ms);
    row(
        "sh9 unwindowed",
        [&](glm::dvec3 d) { return luminance(math::sh_irradiance(sh, d, math::kShNoWindow)); },
        sh_ms);
    // What the renderer uses (render::kIrradianceSize): the Khronos sample renderer's kind
    // of term, a Lambertian-convolved cube; SH9 above is what texel used before, and rings
    // under a key light.
    timer.reset();
    auto rendered = image::environment_from_faces(
        image::irradiance_cube(e, 0.0, 1.0, render::kIrradianceSize, 1),
        image::EnvironmentLayout::Faces, "irradiance");
    const double rendered_ms = timer.elapsed_ms();
    TEXEL_TRY(rendered);
    row(
        "rendered cube " + std::to_string(render::kIrradianceSize) +
            "^2 (128x64 bins: exact cosine sums)",
        [&](glm::dvec3 d) { return luminance(rendered->lookup(d)); }, rendered_ms);
    for (std::uint32_t n : {8u, 16u}) {
        timer.reset();
        const image::EnvironmentImage c = irradiance_cube(texels, n);
        const double ms = timer.elapsed_ms();
        row(
            "cube " + std::to_string(n) + "^2",
            [&](glm::dvec3 d) { return luminance(c.lookup(d)); }, ms);
    }
    return ok_status();
}

// 4. Irradiance: SH and the rendered irradiance cube against exact sums.
Result<std::string> irradiance_csv(IblRun& run) {
    std::ostringstream csv;
    csv << "environment,method,error,most_negative_relative,cpu_ms\n";
    run.progress.next("irradiance");
    auto studio = image::builtin_environment("studio", run.face);
    TEXEL_TRY(studio);
    const std::vector<std::pair<std::string, image::EnvironmentImage>> envs = {
        {"sky", run.sky_env},
        {"studio", *studio},
        {"single sun", single_texel_sun(run.o.quick ? 64 : 128, 60000.0f)}};
    const std::vector<glm::dvec3> dirs = sphere_points(run.o.quick ? 32 : 256);
    for (const auto& [name, e] : envs) {
        TEXEL_TRY(irradiance_rows(csv, name, e, dirs));
    }
    return csv.str();
}

}  // namespace

int report_ibl(const fs::path& dir, const IblReportOptions& o) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    auto session = session::Device::create({o.validate, o.device, false});
    if (!session) {
        return report_fail(session.error());
    }
    const std::uint32_t face = o.quick ? 16 : 64;
    auto sky_env = image::builtin_environment("sky", face);
    if (!sky_env) {
        return report_fail(sky_env.error());
    }
    const Texels sky = image::environment_texels(*sky_env);
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(*sky_env);
    auto cube = (*session)->lab().environment_cube(env);
    if (!cube) {
        return report_fail(cube.error());
    }
    const std::vector<glm::dvec3> normals = sphere_points(o.quick ? 8 : 24);
    // The roughness rows, each sample count and size, the spacings on the sky and on a
    // lamp, the clamp, the irradiance.
    Progress progress(static_cast<std::size_t>(10 / roughness_step(o) + 1) +
                          sample_counts(o).size() + map_sizes(o).size() + 2 + 1 + 1,
                      o.progress);
    IblRun run{(*session)->lab(), o, progress, face, *sky_env, sky, *cube, normals, {}};
    image::PlotSpec plot;
    auto rough = split_sum_csv(run);
    auto samples = rough ? sweep_csv(run, plot) : Result<std::string>(rough.error());
    auto levels = samples ? level_spacing_csv(run) : Result<std::string>(samples.error());
    auto clamp = levels ? clamp_csv(run) : Result<std::string>(levels.error());
    auto diffuse = clamp ? irradiance_csv(run) : Result<std::string>(clamp.error());
    if (!diffuse) {
        return report_fail(diffuse.error());
    }
    progress.end();
    auto png = image::scatter_plot(plot);
    if (!png) {
        return report_fail(png.error());
    }
    const std::pair<const char*, std::string> files[] = {{"ibl_roughness.csv", *rough},
                                                         {"ibl_samples.csv", *samples},
                                                         {"ibl_clamp.csv", *clamp},
                                                         {"ibl_diffuse.csv", *diffuse},
                                                         {"ibl_levels.csv", *levels}};
    for (const auto& [name, text] : files) {
        if (auto w = write_file_atomic(dir / name, text); !w) {
            return report_fail(w.error());
        }
        std::printf("wrote %s\n", (dir / name).c_str());
    }
    if (auto w = image::save_image(dir / "ibl.png", *png); !w) {
        return report_fail(w.error());
    }
    if (auto v = (*session)->check_validation(); !v) {
        return report_fail(v.error());
    }
    return kExitOk;
}

}  // namespace texel::report
