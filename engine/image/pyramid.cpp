#include "image/pyramid.hpp"

#include <algorithm>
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

// Source taps covering destination texel `d` along an axis of `n` source texels and `m`
// destination texels: the destination texel's footprint is [d r, (d + 1) r] with r = n / m,
// and each source texel weighs by its overlap with it. Even n: two taps of 1/2. Odd n:
// three taps, e.g. 15 -> 7 gives a footprint 2.14 texels wide.
struct Taps {
    std::uint32_t index[4];
    float weight[4];
    int count;
};

Taps taps_for(std::uint32_t d, std::uint32_t n, std::uint32_t m) {
    Taps t{};
    const double r = static_cast<double>(n) / static_cast<double>(m);
    const double lo = d * r;
    const double hi = (d + 1) * r;
    for (auto i = static_cast<std::uint32_t>(lo); i < n && i < hi && t.count < 4; ++i) {
        const double overlap = std::min<double>(hi, i + 1.0) - std::max<double>(lo, i);
        if (overlap > 1e-12) {
            t.index[t.count] = i;
            t.weight[t.count] = static_cast<float>(overlap / r);
            ++t.count;
        }
    }
    return t;
}

}  // namespace

Image downsample_box(const Image& src, bool srgb) {
    return downsample_box_axes(src, srgb, true, true);
}

namespace {

// The 8-bit path: the same footprints and weights, with sRGB decoded through a table and
// encoded by searching the 255 decision levels (the linear value at which rounding moves
// to the next code), about 20x faster than the per-channel path.
struct Srgb8Tables {
    float decode[256];
    float rise[255];  // rise[c]: the smallest linear value that encodes above code c
    Srgb8Tables() {
        for (int c = 0; c < 256; ++c) {
            decode[c] = srgb_to_linear(static_cast<float>(c) / 255.0f);
        }
        for (int c = 0; c < 255; ++c) {
            rise[c] = srgb_to_linear((static_cast<float>(c) + 0.5f) / 255.0f);
        }
    }
    std::uint8_t encode(float v) const {
        return static_cast<std::uint8_t>(std::upper_bound(rise, rise + 255, v) - rise);
    }
};

const Srgb8Tables& srgb8_tables() {
    static const Srgb8Tables tables;
    return tables;
}

void downsample_u8(const Image& src, Image& dst, bool srgb) {
    const Srgb8Tables& t = srgb8_tables();
    const std::uint32_t channels = src.channels();
    std::vector<Taps> xtaps(dst.width());
    for (std::uint32_t x = 0; x < dst.width(); ++x) {
        xtaps[x] = taps_for(x, src.width(), dst.width());
    }
    const auto* in = reinterpret_cast<const std::uint8_t*>(src.data());
    auto* out = reinterpret_cast<std::uint8_t*>(dst.data());
    for (std::uint32_t y = 0; y < dst.height(); ++y) {
        const Taps ty = taps_for(y, src.height(), dst.height());
        for (std::uint32_t x = 0; x < dst.width(); ++x) {
            const Taps& tx = xtaps[x];
            for (std::uint32_t c = 0; c < channels; ++c) {
                const bool decode = srgb && c < 3;
                float sum = 0.0f;
                for (int j = 0; j < ty.count; ++j) {
                    const std::uint8_t* row =
                        in + static_cast<std::size_t>(ty.index[j]) * src.width() * channels;
                    for (int i = 0; i < tx.count; ++i) {
                        const std::uint8_t v = row[tx.index[i] * channels + c];
                        sum += (decode ? t.decode[v] : static_cast<float>(v) / 255.0f) *
                               (tx.weight[i] * ty.weight[j]);
                    }
                }
                out[(static_cast<std::size_t>(y) * dst.width() + x) * channels + c] =
                    decode ? t.encode(sum)
                           : static_cast<std::uint8_t>(
                                 std::lround(std::clamp(sum, 0.0f, 1.0f) * 255.0f));
            }
        }
    }
}

}  // namespace

Image downsample_box_axes(const Image& src, bool srgb, bool halve_x, bool halve_y) {
    const std::uint32_t w = halve_x ? mip_extent(src.width(), 1) : src.width();
    const std::uint32_t h = halve_y ? mip_extent(src.height(), 1) : src.height();
    Image dst(w, h, src.channels(), src.type());
    if (src.type() == PixelType::U8) {
        downsample_u8(src, dst, srgb);
        return dst;
    }
    for (std::uint32_t y = 0; y < h; ++y) {
        const Taps ty = taps_for(y, src.height(), h);
        for (std::uint32_t x = 0; x < w; ++x) {
            const Taps tx = taps_for(x, src.width(), w);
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
    std::vector<Image> levels = build_mips(base, srgb);
    levels.insert(levels.begin(), base);
    return levels;
}

std::vector<Image> build_mips(const Image& base, bool srgb) {
    std::vector<Image> levels;
    const std::uint32_t count = mip_level_count(base.width(), base.height());
    for (std::uint32_t i = 1; i < count; ++i) {
        levels.push_back(downsample_box(i == 1 ? base : levels.back(), srgb));
    }
    return levels;
}

}  // namespace texel::image
