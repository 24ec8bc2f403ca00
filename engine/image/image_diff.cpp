#include "image/image_diff.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/assert.hpp"

namespace texel::image {
namespace {

OIIO::ImageBuf wrap_as_float(const Image& image) {
    // Convert to F32 so the comparison sees the same value scale whatever the storage.
    Image f = image.converted(PixelType::F32, image.channels());
    OIIO::ImageSpec spec(static_cast<int>(f.width()), static_cast<int>(f.height()),
                         static_cast<int>(f.channels()), OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec);
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, f.data());
    return buf;
}

}  // namespace

Result<DiffResult> compare_images(const Image& a, const Image& b, const DiffTolerance& tol) {
    if (a.width() != b.width() || a.height() != b.height() || a.channels() != b.channels()) {
        return make_error(ErrorCode::InvalidArgument,
                          "images differ in shape: " + std::to_string(a.width()) + "x" +
                              std::to_string(a.height()) + "x" + std::to_string(a.channels()) +
                              " vs " + std::to_string(b.width()) + "x" +
                              std::to_string(b.height()) + "x" + std::to_string(b.channels()));
    }
    // OIIO's compare skips nothing: a NaN makes every comparison false, so a NaN pixel
    // would count as a match. Non-finite pixels are counted here and zeroed in both copies
    // so the figures describe the rest.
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
    const OIIO::ImageBuf ba = wrap_as_float(fa);
    const OIIO::ImageBuf bb = wrap_as_float(fb);
    // nthreads = 1: the figures must not depend on thread scheduling.
    const auto cr = OIIO::ImageBufAlgo::compare(ba, bb, tol.max_abs, tol.max_abs, OIIO::ROI(), 1);
    DiffResult r;
    r.max_abs = cr.maxerror;
    r.mean_abs = cr.meanerror;
    r.rmse = cr.rms_error;
    r.psnr = cr.rms_error > 0.0 ? 20.0 * std::log10(1.0 / cr.rms_error)
                                : std::numeric_limits<double>::infinity();
    r.failing_pixels = static_cast<std::uint64_t>(cr.nfail) + nonfinite;
    r.nonfinite_pixels = nonfinite;
    r.pixels = static_cast<std::uint64_t>(a.width()) * a.height();
    r.fail_fraction =
        r.pixels ? static_cast<double>(r.failing_pixels) / static_cast<double>(r.pixels) : 0.0;
    r.max_x = cr.maxx;
    r.max_y = cr.maxy;
    // cr.error only says that some pixel exceeded the threshold; the fraction decides.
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
