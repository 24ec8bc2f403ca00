#include "image/ktx2_write.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <numeric>

#include "image/ktx2_internal.hpp"
#include "image/mip.hpp"

namespace texel::image {
namespace {

using ktx2_detail::FormatInfo;

// Khronos Data Format Specification 1.3: colour models, primaries, transfer functions,
// sample qualifiers (the high nibble of the channel byte) and channel ids.
constexpr std::uint32_t kModelRgbsda = 1;
constexpr std::uint32_t kModelBc6h = 133;
constexpr std::uint32_t kModelBc7 = 134;
constexpr std::uint32_t kPrimariesBt709 = 1;
constexpr std::uint32_t kTransferLinear = 1;
constexpr std::uint32_t kTransferSrgb = 2;
constexpr std::uint32_t kQualifierLinear = 0x1;
constexpr std::uint32_t kQualifierSigned = 0x4;
constexpr std::uint32_t kQualifierFloat = 0x8;
constexpr std::uint32_t kChannelAlpha = 15;
constexpr std::uint32_t kFloatMinusOne = 0xBF800000u;
constexpr std::uint32_t kFloatOne = 0x3F800000u;
constexpr std::uint32_t kFloatInfinity = 0x7F800000u;

Error unwritable(std::uint32_t vk) {
    return make_error(ErrorCode::Unsupported,
                      "KTX2 vkFormat " + std::to_string(vk) +
                          ": texel writes 8-bit UNORM/sRGB, 16-bit UNORM and half float and "
                          "32-bit float texels in R, RG, RGB or RGBA order, BC6H and BC7");
}

// One sample: bitOffset, bitLength - 1, channel and qualifiers; its position (0); lower
// and upper values.
void put_sample(std::vector<std::uint32_t>& w, std::uint32_t offset, std::uint32_t bits,
                std::uint32_t channel, std::uint32_t qualifiers, std::uint32_t lower,
                std::uint32_t upper) {
    w.push_back(offset | ((bits - 1) << 16) | (channel << 24) | (qualifiers << 28));
    w.push_back(0);
    w.push_back(lower);
    w.push_back(upper);
}

Result<std::vector<std::uint32_t>> descriptor(const FormatInfo& f) {
    std::vector<std::uint32_t> w(7, 0);
    const std::uint32_t transfer = f.srgb ? kTransferSrgb : kTransferLinear;
    std::uint32_t model = kModelRgbsda;
    if (f.block) {
        if (f.vk < 143) {
            return unwritable(f.vk);
        }
        model = f.vk <= 144 ? kModelBc6h : kModelBc7;
        w[4] = 0x0303u;  // 4x4x1x1 blocks, each dimension minus one
        std::uint32_t qualifiers = 0, lower = 0, upper = 0xFFFFFFFFu;
        if (model == kModelBc6h) {
            qualifiers = kQualifierFloat | (f.vk == 144 ? kQualifierSigned : 0u);
            lower = f.vk == 144 ? (kFloatInfinity | 0x80000000u) : 0u;
            upper = kFloatInfinity;
        }
        put_sample(w, 0, 128, 0, qualifiers, lower, upper);
    } else {
        const std::uint32_t bits = static_cast<std::uint32_t>(pixel_type_size(f.type)) * 8;
        const bool is_float = f.type == PixelType::F16 || f.type == PixelType::F32;
        for (std::uint32_t c = 0; c < f.channels; ++c) {
            const bool alpha = c == 3;
            std::uint32_t qualifiers = is_float ? kQualifierFloat | kQualifierSigned : 0u;
            if (alpha && f.srgb) {
                qualifiers |= kQualifierLinear;  // alpha is never sRGB-encoded
            }
            const std::uint32_t upper = is_float ? kFloatOne : (1u << bits) - 1u;
            put_sample(w, c * bits, bits, alpha ? kChannelAlpha : c, qualifiers,
                       is_float ? kFloatMinusOne : 0u, upper);
        }
    }
    const std::uint32_t block_bytes = static_cast<std::uint32_t>(4 * w.size()) - 4;
    w[0] = block_bytes + 4;           // dfdTotalSize
    w[1] = 0;                         // vendorId 0 (Khronos), descriptorType 0 (basic)
    w[2] = 2u | (block_bytes << 16);  // versionNumber 2, descriptorBlockSize
    w[3] = model | (kPrimariesBt709 << 8) | (transfer << 16);  // flags 0: straight alpha
    w[5] = f.block_bytes;                                      // bytesPlane0
    return w;
}

void put32(std::vector<unsigned char>& b, std::size_t at, std::uint32_t v) {
    std::memcpy(b.data() + at, &v, 4);
}
void put64(std::vector<unsigned char>& b, std::size_t at, std::uint64_t v) {
    std::memcpy(b.data() + at, &v, 8);
}

std::vector<unsigned char> key_value_data(const Ktx2Contents& c) {
    std::vector<std::pair<std::string, std::string>> pairs = c.key_values;
    pairs.emplace_back("KTXorientation", "rd");
    pairs.emplace_back("KTXwriter", "texel");
    std::sort(pairs.begin(), pairs.end());
    std::vector<unsigned char> kvd;
    for (const auto& [key, value] : pairs) {
        const std::size_t at = kvd.size();
        kvd.resize(at + 4);
        put32(kvd, at, static_cast<std::uint32_t>(key.size() + value.size() + 2));
        kvd.insert(kvd.end(), key.begin(), key.end());
        kvd.push_back(0);
        kvd.insert(kvd.end(), value.begin(), value.end());
        kvd.push_back(0);
        kvd.resize((kvd.size() + 3) & ~std::size_t{3}, 0);
    }
    return kvd;
}

// The bytes level `l` of `c` must hold.
std::uint64_t level_bytes(const Ktx2Contents& c, const FormatInfo& f, std::uint32_t l) {
    const std::uint64_t w = mip_extent(c.width, l), h = mip_extent(c.height, l);
    const std::uint64_t units = f.block ? ((w + 3) / 4) * ((h + 3) / 4) : w * h;
    return units * f.block_bytes * c.faces;
}

}  // namespace

Result<std::vector<std::uint32_t>> ktx2_descriptor_words(std::uint32_t vk_format) {
    const FormatInfo* f = ktx2_detail::find_format(vk_format);
    if (f == nullptr || f->bgr) {
        return unwritable(vk_format);
    }
    return descriptor(*f);
}

Result<std::vector<unsigned char>> write_ktx2(const Ktx2Contents& c) {
    auto dfd = ktx2_descriptor_words(c.vk_format);
    TEXEL_TRY(dfd);
    const FormatInfo& f = *ktx2_detail::find_format(c.vk_format);
    const auto n = static_cast<std::uint32_t>(c.levels.size());
    if (c.width == 0 || c.height == 0 || (c.faces != 1 && c.faces != 6) || n == 0 ||
        n > mip_level_count(c.width, c.height) || (c.faces == 6 && c.width != c.height)) {
        return make_error(ErrorCode::InvalidArgument,
                          "KTX2: " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                              ", " + std::to_string(c.faces) + " faces and " + std::to_string(n) +
                              " levels do not make a texture");
    }
    for (std::uint32_t l = 0; l < n; ++l) {
        if (c.levels[l].size() != level_bytes(c, f, l)) {
            return make_error(ErrorCode::InvalidArgument, "KTX2 level " + std::to_string(l) + ": " +
                                                              std::to_string(c.levels[l].size()) +
                                                              " bytes, not " +
                                                              std::to_string(level_bytes(c, f, l)));
        }
    }
    std::vector<unsigned char> out(80 + 24 * std::size_t{n}, 0);
    const unsigned char id[12] = {0xAB, 'K', 'T', 'X', ' ', '2', '0', 0xBB, '\r', '\n', 0x1A, '\n'};
    std::memcpy(out.data(), id, 12);
    const std::uint32_t header[9] = {
        c.vk_format,
        f.type_size,
        c.width,
        c.height,
        0,
        0,
        c.faces,
        n,
        c.zstd_level > 0 ? 2u : 0u};  // pixelDepth 0, layerCount 0: not an array
    for (int i = 0; i < 9; ++i) {
        put32(out, 12 + 4 * static_cast<std::size_t>(i), header[i]);
    }
    put32(out, 48, static_cast<std::uint32_t>(out.size()));
    put32(out, 52, static_cast<std::uint32_t>(4 * dfd->size()));
    for (std::uint32_t word : *dfd) {
        out.resize(out.size() + 4);
        put32(out, out.size() - 4, word);
    }
    const std::vector<unsigned char> kvd = key_value_data(c);
    put32(out, 56, static_cast<std::uint32_t>(out.size()));
    put32(out, 60, static_cast<std::uint32_t>(kvd.size()));
    out.insert(out.end(), kvd.begin(), kvd.end());
    // sgdByteOffset and sgdByteLength (64-67, 72-79 with the level index at 80) stay 0.
    const std::size_t align = c.zstd_level > 0 ? 1 : std::lcm<std::size_t>(4, f.block_bytes);
    for (std::uint32_t l = n; l-- > 0;) {
        out.resize((out.size() + align - 1) / align * align, 0);
        const std::vector<unsigned char>& raw = c.levels[l];
        put64(out, 80 + 24 * std::size_t{l}, out.size());
        put64(out, 80 + 24 * std::size_t{l} + 16, raw.size());
        if (c.zstd_level <= 0) {
            put64(out, 80 + 24 * std::size_t{l} + 8, raw.size());
            out.insert(out.end(), raw.begin(), raw.end());
            continue;
        }
        std::vector<unsigned char> z(ZSTD_compressBound(raw.size()));
        const std::size_t size = ZSTD_compress(z.data(), z.size(), raw.data(), raw.size(),
                                               std::min(c.zstd_level, ZSTD_maxCLevel()));
        if (ZSTD_isError(size)) {
            return make_error(ErrorCode::IoError,
                              std::string("KTX2 Zstandard: ") + ZSTD_getErrorName(size));
        }
        put64(out, 80 + 24 * std::size_t{l} + 8, size);
        out.insert(out.end(), z.begin(), z.begin() + static_cast<std::ptrdiff_t>(size));
    }
    return out;
}

Result<std::vector<unsigned char>> write_ktx2_cube(
    std::span<const Image> faces, std::uint32_t levels,
    std::vector<std::pair<std::string, std::string>> key_values) {
    if (faces.size() != 6 * std::size_t{levels} || faces.empty()) {
        return make_error(ErrorCode::InvalidArgument, "KTX2 cube: " + std::to_string(faces.size()) +
                                                          " faces for " + std::to_string(levels) +
                                                          " levels");
    }
    Ktx2Contents c;
    c.vk_format = 97;  // R16G16B16A16_SFLOAT
    c.width = c.height = faces.front().width();
    c.faces = 6;
    c.key_values = std::move(key_values);
    for (std::uint32_t l = 0; l < levels; ++l) {
        std::vector<unsigned char> level;
        for (std::uint32_t f = 0; f < 6; ++f) {
            const Image face = faces[l * 6 + f].converted(PixelType::F16, 4);
            const auto* p = reinterpret_cast<const unsigned char*>(face.data());
            level.insert(level.end(), p, p + face.size_bytes());
        }
        c.levels.push_back(std::move(level));
    }
    return write_ktx2(c);
}

}  // namespace texel::image
