// The data format descriptor of a KTX2 file (image/ktx2.hpp): its basic block checked
// against the vkFormat and the supercompression, and what it says the texels are.
#include <cstring>
#include <string>

#include "image/ktx2_internal.hpp"

namespace texel::image::ktx2_detail {
namespace {

// Descriptor colour models (Khronos Data Format Specification).
constexpr std::uint32_t kModelRgbsda = 1;
constexpr std::uint32_t kModelBc1 = 128;  // BC2 129 ... BC5 132
constexpr std::uint32_t kModelEtc1s = 163;
constexpr std::uint32_t kModelUastc = 166;
constexpr std::uint32_t kTransferSrgb = 2;

constexpr FormatInfo kFormats[] = {
    {9, "R8_UNORM", 1, PixelType::U8, 1, 1, false, false, false},
    {15, "R8_SRGB", 1, PixelType::U8, 1, 1, true, false, false},
    {16, "R8G8_UNORM", 2, PixelType::U8, 1, 2, false, false, false},
    {22, "R8G8_SRGB", 2, PixelType::U8, 1, 2, true, false, false},
    {23, "R8G8B8_UNORM", 3, PixelType::U8, 1, 3, false, false, false},
    {29, "R8G8B8_SRGB", 3, PixelType::U8, 1, 3, true, false, false},
    {30, "B8G8R8_UNORM", 3, PixelType::U8, 1, 3, false, true, false},
    {36, "B8G8R8_SRGB", 3, PixelType::U8, 1, 3, true, true, false},
    {37, "R8G8B8A8_UNORM", 4, PixelType::U8, 1, 4, false, false, false},
    {43, "R8G8B8A8_SRGB", 4, PixelType::U8, 1, 4, true, false, false},
    {44, "B8G8R8A8_UNORM", 4, PixelType::U8, 1, 4, false, true, false},
    {50, "B8G8R8A8_SRGB", 4, PixelType::U8, 1, 4, true, true, false},
    {70, "R16_UNORM", 1, PixelType::U16, 2, 2, false, false, false},
    {76, "R16_SFLOAT", 1, PixelType::F16, 2, 2, false, false, false},
    {77, "R16G16_UNORM", 2, PixelType::U16, 2, 4, false, false, false},
    {83, "R16G16_SFLOAT", 2, PixelType::F16, 2, 4, false, false, false},
    {84, "R16G16B16_UNORM", 3, PixelType::U16, 2, 6, false, false, false},
    {90, "R16G16B16_SFLOAT", 3, PixelType::F16, 2, 6, false, false, false},
    {91, "R16G16B16A16_UNORM", 4, PixelType::U16, 2, 8, false, false, false},
    {97, "R16G16B16A16_SFLOAT", 4, PixelType::F16, 2, 8, false, false, false},
    {100, "R32_SFLOAT", 1, PixelType::F32, 4, 4, false, false, false},
    {103, "R32G32_SFLOAT", 2, PixelType::F32, 4, 8, false, false, false},
    {106, "R32G32B32_SFLOAT", 3, PixelType::F32, 4, 12, false, false, false},
    {109, "R32G32B32A32_SFLOAT", 4, PixelType::F32, 4, 16, false, false, false},
    {131, "BC1_RGB_UNORM_BLOCK", 4, PixelType::U8, 1, 8, false, false, true},
    {132, "BC1_RGB_SRGB_BLOCK", 4, PixelType::U8, 1, 8, true, false, true},
    {133, "BC1_RGBA_UNORM_BLOCK", 4, PixelType::U8, 1, 8, false, false, true},
    {134, "BC1_RGBA_SRGB_BLOCK", 4, PixelType::U8, 1, 8, true, false, true},
    {135, "BC2_UNORM_BLOCK", 4, PixelType::U8, 1, 16, false, false, true},
    {136, "BC2_SRGB_BLOCK", 4, PixelType::U8, 1, 16, true, false, true},
    {137, "BC3_UNORM_BLOCK", 4, PixelType::U8, 1, 16, false, false, true},
    {138, "BC3_SRGB_BLOCK", 4, PixelType::U8, 1, 16, true, false, true},
    {139, "BC4_UNORM_BLOCK", 4, PixelType::U8, 1, 8, false, false, true},
    {141, "BC5_UNORM_BLOCK", 4, PixelType::U8, 1, 16, false, false, true},
    {143, "BC6H_UFLOAT_BLOCK", 4, PixelType::F16, 1, 16, false, false, true},
    {144, "BC6H_SFLOAT_BLOCK", 4, PixelType::F16, 1, 16, false, false, true},
    {145, "BC7_UNORM_BLOCK", 4, PixelType::U8, 1, 16, false, false, true},
    {146, "BC7_SRGB_BLOCK", 4, PixelType::U8, 1, 16, true, false, true},
};

// Formats that are known but not read, named in the refusal.
std::string unsupported_format_name(std::uint32_t vk) {
    if (vk == 140 || vk == 142) {
        return vk == 140 ? "BC4_SNORM_BLOCK" : "BC5_SNORM_BLOCK";
    }
    if (vk >= 147 && vk <= 184) {
        return "an ETC2, EAC or ASTC format";
    }
    return "VkFormat " + std::to_string(vk);
}

// What the basic descriptor block says, for the checks of the format it describes.
struct Descriptor {
    std::size_t at = 0;  // its first byte in the file
    std::uint32_t samples = 0;
    std::uint32_t model = 0;
    std::uint32_t block_dims = 0;  // each dimension minus one, 8 bits each
};

// The Khronos basic descriptor block at `dfd_offset` (its header words), and the sRGB and
// premultiplied flags into `info`.
Result<Descriptor> basic_block(std::span<const unsigned char> b, const std::string& where,
                               std::uint32_t dfd_offset, std::uint32_t dfd_length, Ktx2Info& info) {
    if (dfd_length < 4 + 24) {
        return fail(where, "dfdByteLength",
                    std::to_string(dfd_length) + " is too short for a basic descriptor block");
    }
    const std::size_t d = dfd_offset;
    if (u32(b, d) != dfd_length) {
        return fail(
            where, "dfdTotalSize",
            std::to_string(u32(b, d)) + " is not dfdByteLength " + std::to_string(dfd_length));
    }
    const std::uint32_t w0 = u32(b, d + 4), w1 = u32(b, d + 8), w2 = u32(b, d + 12);
    const std::uint32_t w3 = u32(b, d + 16);
    if ((w0 & 0x1FFFFu) != 0 || (w0 >> 17) != 0) {
        return fail(where, "DFD vendorId/descriptorType",
                    "the first block is not the Khronos basic descriptor block");
    }
    if ((w1 & 0xFFFFu) != 2) {
        return fail(where, "DFD versionNumber",
                    std::to_string(w1 & 0xFFFFu) + " is not 2 (Data Format 1.3)");
    }
    const std::uint32_t block_size = w1 >> 16;
    if (block_size < 24 || (block_size - 24) % 16 != 0 || block_size > dfd_length - 4) {
        return fail(where, "DFD descriptorBlockSize",
                    std::to_string(block_size) +
                        " is not 24 + 16 per sample inside the "
                        "descriptor");
    }
    const std::uint32_t samples = (block_size - 24) / 16;
    const std::uint32_t model = w2 & 0xFFu;
    info.srgb = ((w2 >> 16) & 0xFFu) == kTransferSrgb;
    info.premultiplied = ((w2 >> 24) & 1u) != 0;
    const std::uint32_t block_dims = w3;  // each dimension minus one, 8 bits each
    return Descriptor{d, samples, model, block_dims};
}

// Basis Universal (vkFormat 0): the colour model says UASTC or ETC1S.
Status basis_descriptor(const std::string& where, const Descriptor& dfd, Ktx2Info& info) {
    const std::uint32_t samples = dfd.samples, model = dfd.model, block_dims = dfd.block_dims;
    // Basis Universal: the descriptor says which.
    if (model == kModelUastc) {
        info.payload = Ktx2Payload::Uastc;
        info.format_name = "UASTC";
        if (info.supercompression == 1) {
            return fail(where, "supercompressionScheme",
                        "BasisLZ (1) with a UASTC descriptor: BasisLZ is for ETC1S");
        }
    } else if (model == kModelEtc1s) {
        info.payload = Ktx2Payload::Etc1s;
        info.format_name = "ETC1S";
        // The second sample (AAA) says each image has an alpha slice.
        info.basis_alpha = samples == 2;
        if (samples != 1 && samples != 2) {
            return fail(where, "DFD samples",
                        std::to_string(samples) +
                            " samples: ETC1S has 1 (RGB) or 2 (RGB, "
                            "alpha)");
        }
        if (info.supercompression != 1) {
            return fail(where, "supercompressionScheme",
                        "an ETC1S descriptor needs BasisLZ (1), not " +
                            std::to_string(info.supercompression));
        }
    } else {
        return fail(where, "vkFormat",
                    "is VK_FORMAT_UNDEFINED with DFD colorModel " + std::to_string(model) +
                        ": only Basis Universal (UASTC 166, ETC1S 163) may leave it out");
    }
    if (block_dims != 0x0303u) {
        return fail(where, "DFD texelBlockDimension",
                    "Basis Universal blocks are 4x4, the descriptor says otherwise");
    }
    info.channels = 4;
    info.type = PixelType::U8;
    return ok_status();
}

// A vkFormat texel reads: the descriptor must describe exactly it.
Status format_descriptor(std::span<const unsigned char> b, const std::string& where,
                         const Descriptor& dfd, std::uint32_t type_size, Ktx2Info& info) {
    const std::uint32_t samples = dfd.samples, model = dfd.model, block_dims = dfd.block_dims;
    const std::size_t d = dfd.at;
    if (info.supercompression == 1) {
        return fail(where, "supercompressionScheme",
                    "BasisLZ (1) needs vkFormat VK_FORMAT_UNDEFINED, not " +
                        std::to_string(info.vk_format));
    }
    const FormatInfo* f = find_format(info.vk_format);
    if (f == nullptr) {
        return make_error(ErrorCode::Unsupported,
                          where + ": KTX2 vkFormat: " + unsupported_format_name(info.vk_format) +
                              " (" + std::to_string(info.vk_format) +
                              ") is not a format texel reads (8-bit UNORM/sRGB, 16-bit UNORM "
                              "and half float, 32-bit float, BC1-BC5 UNORM, BC6H, BC7)");
    }
    info.format_name = f->name;
    info.payload = f->block ? Ktx2Payload::Bc : Ktx2Payload::Texels;
    info.channels = f->channels;
    info.type = f->type;
    if (type_size != f->type_size) {
        return fail(where, "typeSize",
                    std::to_string(type_size) + " is not " + std::to_string(f->type_size) +
                        " for " + f->name);
    }
    if (f->block) {
        if (model != kModelBc1 + (info.vk_format <= 134 ? 0 : (info.vk_format - 133) / 2)) {
            return fail(where, "DFD colorModel",
                        std::to_string(model) + " does not describe " + f->name);
        }
        if (block_dims != 0x0303u) {
            return fail(where, "DFD texelBlockDimension",
                        std::string(f->name) + " has 4x4 blocks, the descriptor says otherwise");
        }
    } else {
        if (model != kModelRgbsda) {
            return fail(where, "DFD colorModel",
                        std::to_string(model) + " is not RGBSDA (1) for " + f->name);
        }
        if (block_dims != 0) {
            return fail(where, "DFD texelBlockDimension",
                        std::string(f->name) +
                            " has 1x1 texel blocks, the descriptor says "
                            "otherwise");
        }
        if (samples != f->channels) {
            return fail(where, "DFD samples",
                        std::to_string(samples) + " samples, " + f->name + " has " +
                            std::to_string(f->channels) + " channels");
        }
        // Each sample a whole channel at its place, with the format's bit width.
        const std::uint32_t bits = f->block_bytes / f->channels * 8;
        for (std::uint32_t s = 0; s < samples; ++s) {
            const std::uint32_t sw = u32(b, d + 4 + 24 + 16 * s);
            const std::uint32_t offset = sw & 0xFFFFu, length = ((sw >> 16) & 0xFFu) + 1;
            if (length != bits || offset != bits * s) {
                return fail(where, "DFD sample " + std::to_string(s),
                            "bits " + std::to_string(offset) + "+" + std::to_string(length) +
                                " are not the format's channel " + std::to_string(s) + " (" +
                                std::to_string(bits * s) + "+" + std::to_string(bits) + ")");
            }
        }
    }
    const std::uint32_t plane0 = u32(b, d + 20) & 0xFFu;
    if (info.supercompression == 0 && plane0 != f->block_bytes) {
        return fail(where, "DFD bytesPlane0",
                    std::to_string(plane0) + " is not the " + std::to_string(f->block_bytes) +
                        " bytes of a " + f->name + (f->block ? " block" : " texel"));
    }
    if (info.srgb != f->srgb) {
        return fail(where, "DFD transferFunction",
                    std::string(info.srgb ? "sRGB" : "linear") + " does not match " + f->name);
    }
    return ok_status();
}

}  // namespace

const FormatInfo* find_format(std::uint32_t vk) {
    for (const FormatInfo& f : kFormats) {
        if (f.vk == vk) {
            return &f;
        }
    }
    return nullptr;
}

Status read_descriptor(std::span<const unsigned char> b, const std::string& where,
                       std::uint32_t dfd_offset, std::uint32_t dfd_length, std::uint32_t type_size,
                       Ktx2Info& info) {
    auto dfd = basic_block(b, where, dfd_offset, dfd_length, info);
    TEXEL_TRY(dfd);
    if (info.vk_format == 0) {
        return basis_descriptor(where, *dfd, info);
    }
    return format_descriptor(b, where, *dfd, type_size, info);
}

}  // namespace texel::image::ktx2_detail
