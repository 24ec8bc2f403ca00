#pragma once
// `texel report uv-distortion -o DIR`: texture stretch of every two-part mapping
// (3 intermediates x 3 methods) on each built-in object, as DIR/uv_distortion.csv.

#include <filesystem>

#include "core/progress.hpp"

namespace texel::report {

int report_uv_distortion(const std::filesystem::path& dir, const Progress::Settings& progress);

}  // namespace texel::report
