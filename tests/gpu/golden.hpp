#pragma once
// Golden-image comparison for GPU tests.
//
// Goldens live in tests/golden/<suite>/<name>.png (8-bit sRGB, rendered on lavapipe).
// On a mismatch the actual image and an amplified difference image are written to
// <build>/test_output/gpu/<suite>/ and their paths printed. With --update-goldens (or
// TEXEL_UPDATE_GOLDENS=1) the golden is rewritten instead and the test notes it.

#include <string>

#include "image/image.hpp"
#include "image/image_diff.hpp"

namespace texel::test {

void set_update_goldens(bool update);
bool update_goldens();

// `actual` must be an 8-bit image (3 or 4 channels; compared as RGB).
// `tolerance.max_abs` is in [0, 1] units (1/255 = one code value).
void expect_image_matches(const image::Image& actual, const std::string& suite_and_name,
                          const image::DiffTolerance& tolerance);

}  // namespace texel::test
