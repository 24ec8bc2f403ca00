#include "image/image_diff.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/assert.hpp"

namespace texel::image {

Result<DiffResult> compare_images(const Image& a, const Image& b, const DiffTolerance& tol) {
    if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels()) {
        return make_error(ErrorCode::InvalidArgument,
                          "images differ in shape: " + std::to_string(a.width()) + "x" +
                              std::to_string(a.height()) + "x" + std::to_string(a.channels()) +
                              " vs " + std::to_string(b.width()) + "x" +
                              std::to_string(b.height()) + "x" + std::to_string(b.channels()));
    }
    // A NaN makes every comparison false, so a NaN pixel would count as a match:
    // non-finite pixels are counted here and zeroed in both copies so the figures describe
    // the rest.
    Image fa = a.converted(PixelType::F32, a.channels());
    Image fb = b.converted(PixelType::F32, b.channels());
    std::uint64_t nonfinite = 0;
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            bool bad = false;
            for (std::uint32_t c = 0; c < a.channels(); ++c) {
                bad = bad || !std::isfinite(fa.get(x, y, c)) || !std::isfinite(fb.get(x, y, c));
            }
            if (bad) {
                ++nonfinite;
                for (std::uint32_t c = 0; c < a.channels(); ++c) {
                    fa.set(x, y, c, 0.0f);
                    fb.set(x, y, c, 0.0f);
                }
            }
        }
    }
    // Per channel value: the error's sum, square sum and maximum (the first in scan order);
    // a pixel fails when any of its channels differs by more than the tolerance.
    double sum = 0.0, sum_sq = 0.0, max_error = 0.0;
    int max_x = 0, max_y = 0;
    std::uint64_t failing = 0;
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            bool fails = false;
            for (std::uint32_t c = 0; c < a.channels(); ++c) {
                const double e = std::fabs(static_cast<double>(fa.get(x, y, c)) -
                                           static_cast<double>(fb.get(x, y, c)));
                sum += e;
                sum_sq += e * e;
                if (e > max_error) {
                    max_error = e;
                    max_x = static_cast<int>(x);
                    max_y = static_cast<int>(y);
                }
                fails = fails || e > tol.max_abs;
            }
            failing += fails ? 1 : 0;
        }
    }
    const double values = static_cast<double>(a.width()) * a.height() * a.channels();
    DiffResult r;
    r.max_abs = max_error;
    r.mean_abs = values > 0.0 ? sum / values : 0.0;
    r.rmse = values > 0.0 ? std::sqrt(sum_sq / values) : 0.0;
    r.psnr =
        r.rmse > 0.0 ? 20.0 * std::log10(1.0 / r.rmse) : std::numeric_limits<double>::infinity();
    r.failing_pixels = failing + nonfinite;
    r.nonfinite_pixels = nonfinite;
    r.pixels = static_cast<std::uint64_t>(a.width()) * a.height();
    r.fail_fraction =
        r.pixels ? static_cast<double>(r.failing_pixels) / static_cast<double>(r.pixels) : 0.0;
    r.max_x = max_x;
    r.max_y = max_y;
    r.passed = nonfinite == 0 && r.fail_fraction <= tol.max_fail_fraction;
    return r;
}

Image difference_image(const Image& a, const Image& b, float gain) {
    TEXEL_ASSERT(a.width() == b.width() && a.height() == b.height(), "difference of unequal sizes");
    const std::uint32_t channels = std::min<std::uint32_t>(3, std::min(a.channels(), b.channels()));
    Image out(a.width(), a.height(), channels, PixelType::U8);
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            for (std::uint32_t c = 0; c < channels; ++c) {
                const float d = std::fabs(a.get(x, y, c) - b.get(x, y, c));
                out.set(x, y, c, std::isfinite(d) ? d * gain : 1.0f);  // non-finite: full scale
            }
        }
    }
    return out;
}

std::uint64_t background_inside(const Image& shape, const Image& img, const float rgb[3]) {
    auto is_background = [&](const Image& i, std::int64_t x, std::int64_t y) {
        if (x < 0 || y < 0 || x >= i.width() || y >= i.height()) {
            return true;
        }
        const auto ux = static_cast<std::uint32_t>(x), uy = static_cast<std::uint32_t>(y);
        for (std::uint32_t c = 0; c < 3; ++c) {
            if (std::fabs(i.get(ux, uy, c) - rgb[c]) > 0.01f) {
                return false;
            }
        }
        return true;
    };
    std::uint64_t n = 0;
    for (std::int64_t y = 0; y < img.height(); ++y) {
        for (std::int64_t x = 0; x < img.width(); ++x) {
            bool inside = true;
            for (int dy = -1; dy <= 1 && inside; ++dy) {
                for (int dx = -1; dx <= 1 && inside; ++dx) {
                    inside = !is_background(shape, x + dx, y + dy);
                }
            }
            n += inside && is_background(img, x, y);
        }
    }
    return n;
}

double rmse_rgb(const Image& a, const Image& b) {
    return rmse_rgb(a, b,
                    std::vector<bool>(static_cast<std::size_t>(a.width()) * a.height(), true));
}

double rmse_rgb(const Image& a, const Image& b, const std::vector<bool>& mask) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::uint32_t y = 0; y < a.height(); ++y) {
        for (std::uint32_t x = 0; x < a.width(); ++x) {
            if (!mask[static_cast<std::size_t>(y) * a.width() + x]) {
                continue;
            }
            for (std::uint32_t c = 0; c < 3; ++c) {
                const double d = a.get(x, y, c) - b.get(x, y, c);
                sum += d * d;
            }
            n += 3;
        }
    }
    return n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

std::vector<bool> erode_mask(const std::vector<bool>& mask, std::uint32_t width,
                             std::uint32_t height) {
    auto on = [&](std::int64_t x, std::int64_t y) {
        return x >= 0 && y >= 0 && x < width && y < height &&
               mask[static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)];
    };
    std::vector<bool> out(mask.size(), false);
    for (std::int64_t y = 0; y < height; ++y) {
        for (std::int64_t x = 0; x < width; ++x) {
            bool all = true;
            for (int dy = -1; dy <= 1 && all; ++dy) {
                for (int dx = -1; dx <= 1 && all; ++dx) {
                    all = on(x + dx, y + dy);
                }
            }
            out[static_cast<std::size_t>(y) * width + static_cast<std::size_t>(x)] = all;
        }
    }
    return out;
}

}  // namespace texel::image
