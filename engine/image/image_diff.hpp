#pragma once
// Image comparison in the manner of OpenImageIO's idiff (ImageBufAlgo::compare).
// Values are compared as stored floats: U8 images as [0, 1], so 1/255 is one code value.

#include <cstdint>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

struct DiffTolerance {
    float max_abs = 0.0f;            // a pixel fails when any channel differs by more
    double max_fail_fraction = 0.0;  // the comparison passes when at most this fraction fails
};

struct DiffResult {
    double max_abs = 0.0;
    double mean_abs = 0.0;
    double rmse = 0.0;
    double psnr = 0.0;  // dB, relative to a peak of 1.0; +infinity for identical images
    std::uint64_t failing_pixels = 0;
    std::uint64_t pixels = 0;
    double fail_fraction = 0.0;
    int max_x = 0;
    int max_y = 0;
    // Pixels with a NaN or an infinity in some channel, in either image. Any such pixel
    // fails the comparison whatever the tolerance: a non-finite value is never "close".
    std::uint64_t nonfinite_pixels = 0;
    bool passed = false;
};

// Both images must have the same size and channel count (an error otherwise). The
// error figures (max, mean, RMSE, PSNR) are over the pixels that are finite in both.
Result<DiffResult> compare_images(const Image& a, const Image& b, const DiffTolerance& tol);

// RMSE over the colour channels (R, G, B) of two images of one size, in the values get()
// returns (linear for float images): the error measure of the environment and surface
// comparisons against their references.
double rmse_rgb(const Image& a, const Image& b);
// The same over the pixels `mask` marks (row-major, width x height); 0 when it marks none.
double rmse_rgb(const Image& a, const Image& b, const std::vector<bool>& mask);

// `mask` (row-major, width x height) eroded by one pixel: a pixel stays only where its
// whole 3x3 neighbourhood is marked (outside the image counts as unmarked). Comparisons
// leave an object's silhouette pixels out with it.
std::vector<bool> erode_mask(const std::vector<bool>& mask, std::uint32_t width,
                             std::uint32_t height);

// Cracks: the pixels of `img` showing the background colour `rgb` (within 1/100) inside an
// object's outline, which `shape` (the same view of the object undisplaced, against the
// same background) gives: pixels whose whole 3x3 neighbourhood in `shape` is not background.
std::uint64_t background_inside(const Image& shape, const Image& img, const float rgb[3]);

// |a - b| per channel scaled by `gain` and clamped, as an 8-bit image, for looking at;
// a channel that is NaN or infinite in either image shows at full scale.
Image difference_image(const Image& a, const Image& b, float gain = 8.0f);

}  // namespace texel::image
