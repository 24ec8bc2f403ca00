#include "image/pyramid.hpp"

#include <cmath>

#include "image/mip.hpp"

namespace texel::image {

float srgb_to_linear(float v) {
    return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

float linear_to_srgb(float v) {
    return v <= 0.0031308f ? v * 12.92f : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

namespace {

// Source taps (index, weight) covering destination texel `d` along an axis of size n.
struct Taps {
    std::uint32_t index[3];
    float weight[3];
    int count;
};

Taps taps_for(std::uint32_t d, std::uint32_t n) {
    if (n == 1) {
        return {{0, 0, 0}, {1.0f, 0, 0}, 1};
    }
    if (n % 2 == 0) {
        return {{2 * d, 2 * d + 1, 0}, {0.5f, 0.5f, 0}, 2};
    }
    // Odd n = 2k + 1 gives k destination texels; a (1/4, 1/2, 1/4) kernel centred on source
    // texel 2d + 1 reaches every source texel, including the last one.
    const float w = 1.0f / 4.0f;
    return {{2 * d, 2 * d + 1, 2 * d + 2}, {w, 2 * w, w}, 3};
}

}  // namespace

Image downsample_box(const Image& src, bool srgb) {
    const std::uint32_t w = mip_extent(src.width(), 1);
    const std::uint32_t h = mip_extent(src.height(), 1);
    Image dst(w, h, src.channels(), src.type());
    for (std::uint32_t y = 0; y < h; ++y) {
        const Taps ty = taps_for(y, src.height());
        for (std::uint32_t x = 0; x < w; ++x) {
            const Taps tx = taps_for(x, src.width());
            for (std::uint32_t c = 0; c < src.channels(); ++c) {
                const bool decode = srgb && c < 3;
                double sum = 0.0;
                for (int j = 0; j < ty.count; ++j) {
                    for (int i = 0; i < tx.count; ++i) {
                        float v = src.get(tx.index[i], ty.index[j], c);
                        if (decode) {
                            v = srgb_to_linear(v);
                        }
                        sum += static_cast<double>(v) * tx.weight[i] * ty.weight[j];
                    }
                }
                const float out = static_cast<float>(sum);
                dst.set(x, y, c, decode ? linear_to_srgb(out) : out);
            }
        }
    }
    return dst;
}

std::vector<Image> build_pyramid(const Image& base, bool srgb) {
    std::vector<Image> levels;
    levels.push_back(base);
    const std::uint32_t count = mip_level_count(base.width(), base.height());
    for (std::uint32_t i = 1; i < count; ++i) {
        levels.push_back(downsample_box(levels.back(), srgb));
    }
    return levels;
}

}  // namespace texel::image
