#pragma once
// `texel report stability -o DIR`: the stiff and extreme cases, each a named entry with
// what it stresses, the value measured, the bound it must meet (and why that bound), and
// the NaN/Inf values it produced (which must be none). Writes DIR/stability.csv and prints
// the table; exits 1 when any case fails. The test suite runs every case and asserts it.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "core/progress.hpp"
#include "core/result.hpp"

namespace texel::session {
struct Device;
}
namespace texel::image {
class Image;
}

namespace texel::report {

struct StabilityMeasure {
    double value = 0.0;
    std::uint64_t nonfinite = 0;  // NaN or Inf values the case produced
    std::string detail;           // what else was seen (the naive formula's error, ...)
};

// What a case may use: a GPU session, made on first use.
class StabilityEnv {
public:
    StabilityEnv(bool validate, std::string device, std::filesystem::path scratch);
    ~StabilityEnv();
    Result<session::Device*> session();
    const std::filesystem::path& scratch() const { return m_scratch; }  // for files a case writes

private:
    bool m_validate;
    std::string m_device;
    std::filesystem::path m_scratch;
    std::unique_ptr<session::Device> m_session;
};

struct StabilityCase {
    std::string name;      // "quadratic/large-b"
    std::string stresses;  // what is stressed
    std::string unit;      // of value and bound
    double bound = 0.0;    // value <= bound passes
    std::string why;       // the bound's justification
    std::function<Result<StabilityMeasure>(StabilityEnv&)> run;
    std::string expected;  // the expected value in words (report_stability.cpp's table)
};

const std::vector<StabilityCase>& stability_cases();
// Adds the image's NaN/Inf values (any channel) to m.nonfinite; `max_value`, when given,
// receives its largest finite colour value (R, G, B).
void scan_image(const image::Image& img, StabilityMeasure& m, double* max_value = nullptr);

// The cases of each part, in order, as one list (a family's table kept in parts).
std::vector<StabilityCase> joined_cases(
    std::initializer_list<std::vector<StabilityCase> (*)()> parts);

// The quadratic, mapping and tangent cases (stability_math.cpp), part of stability_cases().
std::vector<StabilityCase> math_stability_cases();
// The shading, tonemap, texture, grazing and scale cases (stability_render.cpp), part of
// stability_cases().
std::vector<StabilityCase> render_stability_cases();
// The environment-mapping cases (stability_environment.cpp), part of stability_cases().
std::vector<StabilityCase> environment_stability_cases();
// The surface-detail cases (stability_surface.cpp), part of stability_cases().
std::vector<StabilityCase> surface_stability_cases();
// The image-based-lighting cases (stability_ibl.cpp), part of stability_cases().
std::vector<StabilityCase> ibl_stability_cases();
// The light-cube-map and projector cases (stability_highlights.cpp), part of stability_cases().
std::vector<StabilityCase> highlight_stability_cases();
// The decoder, level-picking and camera cases (stability_extremes.cpp), part of
// stability_cases().
std::vector<StabilityCase> extreme_stability_cases();
// The material modules' cases (stability_materials.cpp), part of stability_cases().
std::vector<StabilityCase> material_stability_cases();

struct StabilityOutcome {
    const StabilityCase* c = nullptr;
    StabilityMeasure m;
    std::string error;  // the case could not run
    bool passed() const;
};

StabilityOutcome run_stability_case(const StabilityCase& c, StabilityEnv& env);

struct StabilityReportOptions {
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
};
int report_stability(const std::filesystem::path& dir, const StabilityReportOptions& options);

}  // namespace texel::report
