#pragma once
// The reports, one table (registry.cpp): `texel report NAME -o DIR` runs the module of that
// name; `texel report all -o DIR` runs every module that has a section into DIR/<name>/ and
// writes DIR/index.html: one section per report with its plot, its tables (also CSV), the
// Pareto front and image strips, one self-contained folder to open in a browser. Adding a
// report is its files and one row of the table: the CLI's names and help come from it.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "core/progress.hpp"

namespace texel::report {

// What a report is asked for: the command line's options, common to every report.
struct Request {
    bool quick = false;  // the reduced sweep (small images, few frames) the test suite runs
    bool validate = false;
    std::string device;
    Progress::Settings progress;  // a line per measurement on a pipe; redrawn on a terminal
    // filtering, unless quick: image size, reference samples per pixel side, timed renders
    // per setting (the median is reported), samples per pixel of the measured renders.
    std::uint32_t width = 512;
    std::uint32_t height = 320;
    std::uint32_t supersample = 16;
    std::uint32_t frames = 15;
    std::uint32_t msaa = 1;
};

struct Module {
    std::string_view name;
    std::string_view title;  // its heading in index.html
    std::string_view help;   // what it measures and writes (texel report --help)
    int (*run)(const std::filesystem::path& dir, const Request& request);
    // Its section of DIR/index.html; none: `all` leaves the report out.
    std::string (*section)(const std::filesystem::path& dir);
};

// Every report in the order `all` runs them, then those it leaves out, then `all` itself.
std::span<const Module> modules();
const Module* find_module(std::string_view name);

}  // namespace texel::report
