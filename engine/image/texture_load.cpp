#include "image/texture_load.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "image/image_io.hpp"
#include "image/ktx2.hpp"
#include "image/pyramid.hpp"
#include "image/uastc.hpp"

namespace texel::image {

BlockFormat block_format_from_ktx2(std::uint32_t vk_format) {
    // KTX2 stores Vulkan's numbering: BC1_RGB_UNORM_BLOCK (131) to BC7_SRGB_BLOCK (146) in
    // the order of BlockFormat.
    constexpr std::uint32_t kFirst = 131, kLast = 146;
    if (vk_format < kFirst || vk_format > kLast) {
        return BlockFormat::None;
    }
    return static_cast<BlockFormat>(vk_format - kFirst + 1);
}

const char* texel_format_name(TexelFormat f) {
    switch (f) {
        case TexelFormat::Rgba8Srgb:
            return "R8G8B8A8_SRGB";
        case TexelFormat::Rgba8Unorm:
            return "R8G8B8A8_UNORM";
        case TexelFormat::Rgba16Unorm:
            return "R16G16B16A16_UNORM";
        case TexelFormat::Rgba16Float:
            return "R16G16B16A16_SFLOAT";
        case TexelFormat::Rgba32Float:
            return "R32G32B32A32_SFLOAT";
    }
    return "?";
}

PixelType texel_pixel_type(TexelFormat f) {
    switch (f) {
        case TexelFormat::Rgba8Srgb:
        case TexelFormat::Rgba8Unorm:
            return PixelType::U8;
        case TexelFormat::Rgba16Unorm:
            return PixelType::U16;
        case TexelFormat::Rgba16Float:
            return PixelType::F16;
        case TexelFormat::Rgba32Float:
            return PixelType::F32;
    }
    return PixelType::U8;
}

bool is_srgb(TexelFormat f) {
    return f == TexelFormat::Rgba8Srgb;
}

namespace {

TexelFormat choose_format(PixelType source, TextureUsage usage, float max_value) {
    const bool fits_half = max_value <= 65504.0f;
    switch (usage) {
        case TextureUsage::Color:
            if (source == PixelType::U8) {
                return TexelFormat::Rgba8Srgb;
            }
            return fits_half ? TexelFormat::Rgba16Float : TexelFormat::Rgba32Float;
        case TextureUsage::Data:
            if (source == PixelType::U8) {
                return TexelFormat::Rgba8Unorm;
            }
            if (source == PixelType::U16) {
                return TexelFormat::Rgba16Unorm;
            }
            return source == PixelType::F16 ? TexelFormat::Rgba16Float : TexelFormat::Rgba32Float;
        case TextureUsage::Hdr:
            return fits_half ? TexelFormat::Rgba16Float : TexelFormat::Rgba32Float;
    }
    return TexelFormat::Rgba8Srgb;
}

}  // namespace

void unpremultiply(Image& image) {
    const std::uint32_t a = image.channels() - 1;  // RGBA or grey + alpha
    if (image.channels() != 4 && image.channels() != 2) {
        return;
    }
    for (std::uint32_t y = 0; y < image.height(); ++y) {
        for (std::uint32_t x = 0; x < image.width(); ++x) {
            const float alpha = image.get(x, y, a);
            if (alpha > 0.0f && alpha < 1.0f) {
                for (std::uint32_t c = 0; c < a; ++c) {
                    image.set(x, y, c, image.get(x, y, c) / alpha);
                }
            }
        }
    }
}

namespace {

// A float image's largest |value| (what its format must hold), or the first texel that is
// not finite; 0 for integer images.
Result<float> largest_magnitude(const Image& source, const std::string& name) {
    float max_value = 0.0f;
    if (source.type() != PixelType::F16 && source.type() != PixelType::F32) {
        return max_value;
    }
    for (std::uint32_t y = 0; y < source.height(); ++y) {
        for (std::uint32_t x = 0; x < source.width(); ++x) {
            for (std::uint32_t c = 0; c < source.channels(); ++c) {
                const float v = source.get(x, y, c);
                if (!std::isfinite(v)) {
                    return make_error(ErrorCode::InvalidArgument,
                                      name + ": pixel (" + std::to_string(x) + ", " +
                                          std::to_string(y) + ") channel " + std::to_string(c) +
                                          " is not finite");
                }
                max_value = std::max(max_value, std::fabs(v));
            }
        }
    }
    return max_value;
}

}  // namespace

Result<TextureImage> prepare_texture(const Image& source, TextureUsage usage,
                                     std::uint32_t max_dimension, const std::string& name) {
    if (source.empty() || source.width() == 0 || source.height() == 0) {
        return make_error(ErrorCode::InvalidArgument, name + ": image has no pixels");
    }
    if (source.width() > max_dimension || source.height() > max_dimension) {
        return make_error(
            ErrorCode::InvalidArgument,
            name + ": " + std::to_string(source.width()) + "x" + std::to_string(source.height()) +
                " exceeds the device's maxImageDimension2D of " + std::to_string(max_dimension));
    }
    const std::uint32_t channels = source.channels();
    auto max_value = largest_magnitude(source, name);
    TEXEL_TRY(max_value);
    TextureImage out;
    out.source_channels = channels;
    out.format = choose_format(source.type(), usage, *max_value);
    const bool colour = usage == TextureUsage::Color;
    // 16-bit colour is sRGB-encoded in the file but stored linear (no 16-bit sRGB format).
    const bool decode_srgb = colour && source.type() == PixelType::U16;
    out.pixels = Image::uninitialized(source.width(), source.height(), 4,
                                      texel_pixel_type(out.format));  // every texel is written
    if (source.type() == PixelType::U8 && channels >= 3) {
        // Fast path for the common 8-bit RGB(A) case (JPEG, PNG): bytes are copied as they
        // are; the generic per-channel path below costs ~10x more on 2048^2 images.
        const std::byte* src = source.data();
        std::byte* dst = out.pixels.data();
        const std::size_t n = static_cast<std::size_t>(source.width()) * source.height();
        for (std::size_t i = 0; i < n; ++i) {
            dst[i * 4 + 0] = src[i * channels + 0];
            dst[i * 4 + 1] = src[i * channels + 1];
            dst[i * 4 + 2] = src[i * channels + 2];
            dst[i * 4 + 3] = channels == 4 ? src[i * 4 + 3] : std::byte{255};
        }
        return out;
    }
    for (std::uint32_t y = 0; y < source.height(); ++y) {
        for (std::uint32_t x = 0; x < source.width(); ++x) {
            float rgba[4] = {0.0f, 0.0f, 0.0f, 1.0f};
            const float v0 = source.get(x, y, 0);
            switch (channels) {
                case 1:
                    rgba[0] = v0;
                    if (colour) {
                        rgba[1] = rgba[2] = v0;
                    }
                    break;
                case 2:
                    rgba[0] = v0;
                    if (colour) {
                        rgba[1] = rgba[2] = v0;
                        rgba[3] = source.get(x, y, 1);
                    } else {
                        rgba[1] = source.get(x, y, 1);
                    }
                    break;
                default:
                    for (std::uint32_t c = 0; c < channels; ++c) {
                        rgba[c] = source.get(x, y, c);
                    }
            }
            for (std::uint32_t c = 0; c < 4; ++c) {
                out.pixels.set(x, y, c, decode_srgb && c < 3 ? srgb_to_linear(rgba[c]) : rgba[c]);
            }
        }
    }
    return out;
}

Result<TextureImage> prepare_texture(Image&& source, TextureUsage usage,
                                     std::uint32_t max_dimension, const std::string& name) {
    if (source.type() != PixelType::U8 || source.channels() != 4 || usage == TextureUsage::Hdr) {
        return prepare_texture(static_cast<const Image&>(source), usage, max_dimension, name);
    }
    // Checks first (sizes), on a view of the shape alone.
    if (source.width() == 0 || source.height() == 0 || source.width() > max_dimension ||
        source.height() > max_dimension) {
        return prepare_texture(static_cast<const Image&>(source), usage, max_dimension, name);
    }
    TextureImage out;
    out.source_channels = 4;
    out.format = choose_format(PixelType::U8, usage, 0.0f);
    out.pixels = std::move(source);
    return out;
}

namespace {

// Grey (and grey + alpha) as RGBA: the grey replicated, alpha 1 or the second channel.
Image grey_as_rgba(const Image& img) {
    Image grey = Image::uninitialized(img.width(), img.height(), 4, img.type());
    for (std::uint32_t y = 0; y < img.height(); ++y) {
        for (std::uint32_t x = 0; x < img.width(); ++x) {
            const float g = img.get(x, y, 0);
            for (std::uint32_t c = 0; c < 3; ++c) {
                grey.set(x, y, c, g);
            }
            grey.set(x, y, 3, img.channels() == 2 ? img.get(x, y, 1) : 1.0f);
        }
    }
    return grey;
}

// Each UASTC block's partition, for the BC7 encoder to keep (image/bc7.hpp's hints).
std::vector<Bc7Hint> uastc_hints(std::span<const unsigned char> level_bytes) {
    std::vector<Bc7Hint> hints(level_bytes.size() / 16);
    for (std::size_t b = 0; b < hints.size(); ++b) {
        UastcLayout layout;
        if (uastc_block_layout(level_bytes.subspan(b * 16).first<16>(), layout)) {
            hints[b].subsets = static_cast<std::uint8_t>(layout.subsets);
            hints[b].separate = static_cast<std::int8_t>(layout.second_plane);
            for (std::uint32_t t = 0; t < 16; ++t) {
                hints[b].pattern |= std::uint32_t{layout.subset[t]} << (2 * t);
            }
        }
    }
    return hints;
}

}  // namespace

Result<PreparedLevels> prepare_ktx2(std::span<const unsigned char> bytes, TextureUsage usage,
                                    std::uint32_t max_dimension, const std::string& name,
                                    std::uint32_t layer, std::uint32_t face, KtxLevels wanted) {
    const auto start = std::chrono::steady_clock::now();
    auto file = read_ktx2(bytes, name, max_dimension);
    TEXEL_TRY(file);
    const Ktx2Info& info = file->info;
    const bool colour = usage == TextureUsage::Color;
    if (usage == TextureUsage::Data && info.srgb) {
        log::warn(name + ": KTX2 " + info.format_name +
                  " is sRGB-encoded but holds data (normals, roughness ...): read as stored");
    }
    // Linear colour keeps its values: prepared as data (no sRGB decode, no sRGB format),
    // with grey replicated as colour is.
    const TextureUsage as = colour && !info.srgb ? TextureUsage::Data : usage;
    PreparedLevels out;
    // Only the levels asked for are decoded (the last always exists).
    const std::uint32_t first = std::min(wanted.first, info.levels - 1);
    const std::uint32_t end =
        std::min<std::uint64_t>(info.levels, std::uint64_t{first} + std::max(wanted.count, 1u));
    out.first_level = first;
    for (std::uint32_t level = first; level < end; ++level) {
        auto img = ktx2_image(*file, level, layer, face, name);
        TEXEL_TRY(img);
        if (info.premultiplied && usage != TextureUsage::Data) {
            unpremultiply(*img);
        }
        if (as != usage && img->channels() < 3) {
            *img = grey_as_rgba(*img);
        }
        auto prepared = prepare_texture(std::move(*img), as, max_dimension, name);
        TEXEL_TRY(prepared);
        if (level == first) {
            out.format = prepared->format;
            out.source_channels = info.channels;
        }
        out.levels.push_back(std::move(prepared->pixels));
    }
    // The stored blocks, and the transcoding hints, serve an upload from level 0 on.
    if (info.payload == Ktx2Payload::Bc && first == 0) {
        out.block_format = block_format_from_ktx2(info.vk_format);
        out.block_format_name = info.format_name;
        for (std::uint32_t level = 0; level < end; ++level) {
            const auto level_bytes = ktx2_image_bytes(*file, level, layer, face);
            out.blocks.emplace_back(level_bytes.begin(), level_bytes.end());
        }
    }
    const bool basis = info.payload == Ktx2Payload::Uastc || info.payload == Ktx2Payload::Etc1s;
    out.basis =
        basis && (out.format == TexelFormat::Rgba8Srgb || out.format == TexelFormat::Rgba8Unorm);
    if (out.basis && info.payload == Ktx2Payload::Uastc && first == 0) {
        for (std::uint32_t level = 0; level < end; ++level) {
            out.bc7_hints.push_back(uastc_hints(ktx2_image_bytes(*file, level, layer, face)));
        }
    }
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const char* how = basis                             ? "transcoded to RGBA8 on the CPU"
                      : info.payload == Ktx2Payload::Bc ? "decoded to RGBA8 on the CPU"
                                                        : "read as stored";
    char buf[96];
    if (first > 0 || end < info.levels) {
        std::snprintf(buf, sizeof buf, "levels %u-%u, %.1f ms", first, end - 1, ms);
    } else {
        std::snprintf(buf, sizeof buf, "%.1f ms", ms);
    }
    out.origin = "KTX2 " + info.format_name +
                 (info.supercompression == 2   ? " (Zstandard)"
                  : info.supercompression == 1 ? " (BasisLZ)"
                                               : "") +
                 ", " + std::to_string(info.levels) +
                 (info.levels == 1 ? " level, " : " levels, ") + std::to_string(info.file_bytes) +
                 " bytes: " + how + ", " + buf;
    return out;
}

Result<TextureImage> load_texture(const std::filesystem::path& path, TextureUsage usage,
                                  std::uint32_t max_dimension) {
    auto format = sniff_file(path);
    TEXEL_TRY(format);
    if (*format == FileFormat::Ktx2) {
        auto bytes = read_input_file(path);
        TEXEL_TRY(bytes);
        auto levels = prepare_ktx2(*bytes, usage, max_dimension, path.string(), 0, 0, {0, 1});
        TEXEL_TRY(levels);
        TextureImage t;
        t.format = levels->format;
        t.source_channels = levels->source_channels;
        t.pixels = std::move(levels->levels[0]);
        return t;
    }
    bool associated = false;
    auto img = load_image(path, max_dimension, &associated);
    TEXEL_TRY(img);
    if (associated && usage != TextureUsage::Data) {
        unpremultiply(*img);
    }
    return prepare_texture(*img, usage, max_dimension, path.string());
}

}  // namespace texel::image
