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
        for (int i = 0; i <= 4096; ++i) {
            const float v = static_cast<float>(i) / 4096.0f;
            guess[i] = static_cast<std::uint8_t>(std::upper_bound(rise, rise + 255, v) - rise);
        }
    }
    // A guess from a table over [0, 1] in 4096 steps, put right by the decision levels
    // on either side (the guess is never more than one code away): exact, and a few
    // times faster than a search.
    std::uint8_t guess[4097];
    std::uint8_t encode(float v) const {
        const float clamped = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
        int c = guess[static_cast<int>(clamped * 4096.0f)];
        while (c < 255 && v >= rise[c]) {
            ++c;
        }
        while (c > 0 && v < rise[c - 1]) {
            --c;
        }
        return static_cast<std::uint8_t>(c);
    }
};

const Srgb8Tables& srgb8_tables() {
    static const Srgb8Tables tables;
    return tables;
}

// Even sides halved: each texel the mean of a 2x2 block, four channels at a time.
void halve_u8_rgba(const Image& src, Image& dst, bool srgb) {
    const Srgb8Tables& t = srgb8_tables();
    const auto* in = reinterpret_cast<const std::uint8_t*>(src.data());
    auto* out = reinterpret_cast<std::uint8_t*>(dst.data());
    const std::size_t row = static_cast<std::size_t>(src.width()) * 4;
    for (std::uint32_t y = 0; y < dst.height(); ++y) {
        const std::uint8_t* a = in + 2 * y * row;
        const std::uint8_t* b = a + row;
        std::uint8_t* o = out + static_cast<std::size_t>(y) * dst.width() * 4;
        for (std::uint32_t x = 0; x < dst.width(); ++x, a += 8, b += 8, o += 4) {
            for (int c = 0; c < 3; ++c) {
                if (srgb) {
                    const float sum =
                        t.decode[a[c]] + t.decode[a[c + 4]] + t.decode[b[c]] + t.decode[b[c + 4]];
                    o[c] = t.encode(0.25f * sum);
                } else {
                    // Round to nearest, halves away from zero, as lround of the mean does.
                    o[c] = static_cast<std::uint8_t>((a[c] + a[c + 4] + b[c] + b[c + 4] + 2) >> 2);
                }
            }
            o[3] = static_cast<std::uint8_t>((a[3] + a[7] + b[3] + b[7] + 2) >> 2);
        }
    }
}

void downsample_u8(const Image& src, Image& dst, bool srgb) {
    if (src.channels() == 4 && src.width() == 2 * dst.width() && src.height() == 2 * dst.height()) {
        halve_u8_rgba(src, dst, srgb);
        return;
    }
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
    Image dst = Image::uninitialized(w, h, src.channels(), src.type());  // every texel is written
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
