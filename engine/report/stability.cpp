#include "report/stability.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>

#include "core/exit_codes.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/image_io.hpp"
#include "image/mip.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "math/quadratic.hpp"
#include "math/two_part_mapping.hpp"
#include "render/renderer.hpp"
#include "report/output.hpp"
#include "scene/filter_presets.hpp"
#include "scene/primitives.hpp"
#include "scene/tangents.hpp"
#include "session/device.hpp"

namespace texel::report {
namespace fs = std::filesystem;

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
std::vector<StabilityCase> make_cases() {
    return joined_cases({math_stability_cases, render_stability_cases, environment_stability_cases,
                         surface_stability_cases, ibl_stability_cases, highlight_stability_cases,
                         extreme_stability_cases, material_stability_cases});
}

}  // namespace

StabilityEnv::StabilityEnv(bool validate, std::string device, fs::path scratch)
    : m_validate(validate), m_device(std::move(device)), m_scratch(std::move(scratch)) {}

StabilityEnv::~StabilityEnv() = default;

Result<session::Device*> StabilityEnv::session() {
    if (!m_session) {
        auto s = session::Device::create({m_validate, m_device, false});
        TEXEL_TRY(s);
        m_session = std::move(*s);
    }
    return m_session.get();
}

namespace {

// Each case's expected value, in words (stability.csv's `expected` column), in one table.
constexpr std::pair<const char*, const char*> kExpectedValues[] = {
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

}  // namespace

const std::map<std::string, std::string>& expected_values() {
    static const std::map<std::string, std::string> table(std::begin(kExpectedValues),
                                                          std::end(kExpectedValues));
    return table;
}

std::vector<StabilityCase> joined_cases(
    std::initializer_list<std::vector<StabilityCase> (*)()> parts) {
    std::vector<StabilityCase> c;
    for (auto part : parts) {
        std::vector<StabilityCase> cases = part();
        c.insert(c.end(), std::make_move_iterator(cases.begin()),
                 std::make_move_iterator(cases.end()));
    }
    return c;
}

const std::vector<StabilityCase>& stability_cases() {
    static const std::vector<StabilityCase> cases = [] {
        std::vector<StabilityCase> c = make_cases();
        for (StabilityCase& one : c) {
            // A case states its expected value itself or in the table.
            if (const auto it = expected_values().find(one.name); it != expected_values().end()) {
                one.expected = it->second;
            }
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

}  // namespace texel::report
