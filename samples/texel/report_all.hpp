#pragma once
// `texel report all -o DIR`: every report (filtering, uv-distortion, environment, surface,
// stability; a new one registers in report_all.cpp's list), each into DIR/<name>/, and
// DIR/index.html: one section per report with its plot, its tables (also CSV), the Pareto front and
// image strips. One self-contained folder to open in a browser. `quick`: a reduced sweep (small
// images, few frames) that the test suite runs.

#include <filesystem>
#include <functional>
#include <string>

namespace texel::cli {

struct ReportAllOptions {
    bool quick = false;
    bool validate = false;
    std::string device;
    bool quiet = false;
};

int report_all(const std::filesystem::path& dir, const ReportAllOptions& options);

}  // namespace texel::cli
