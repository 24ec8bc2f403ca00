#pragma once
// Shared by image/ktx2.cpp (the container, its levels and supercompression) and
// image/ktx2_descriptor.cpp (the data format descriptor): field readers, errors that name
// the field, and the formats texel reads. Not part of the engine's interface.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "core/result.hpp"
#include "image/image.hpp"
#include "image/ktx2.hpp"

namespace texel::image::ktx2_detail {

// The VkFormats texel reads, with what each holds.
struct FormatInfo {
    std::uint32_t vk;
    const char* name;
    std::uint32_t channels;  // stored channels (BC: the decoded RGBA's 4)
    PixelType type;
    std::uint32_t type_size;    // KTX2 typeSize
    std::uint32_t block_bytes;  // bytes per texel, or per 4x4 block for BC
    bool srgb;
    bool bgr;    // B8G8R8(A8): blue first
    bool block;  // BC
};

// The format `vk` names, or null when texel does not read it.
const FormatInfo* find_format(std::uint32_t vk);

// Little-endian fields at byte `at` (the caller has checked the bounds).
std::uint32_t u32(std::span<const unsigned char> b, std::size_t at);
std::uint64_t u64(std::span<const unsigned char> b, std::size_t at);

// "WHERE: KTX2 FIELD: WHAT": a malformed file (ParseError), or a valid one in a form texel
// does not read (Unsupported; a glTF texture with a fallback uses it).
Error fail(const std::string& where, const std::string& field, const std::string& what);
Error refuse(const std::string& where, const std::string& field, const std::string& what);

// The data format descriptor (dfdByteOffset/Length, inside the file): the Khronos basic
// block, checked against info's vkFormat and supercompression and the header's typeSize;
// fills the payload, format name, channels, pixel type, sRGB and premultiplied fields.
Status read_descriptor(std::span<const unsigned char> b, const std::string& where,
                       std::uint32_t dfd_offset, std::uint32_t dfd_length, std::uint32_t type_size,
                       Ktx2Info& info);

}  // namespace texel::image::ktx2_detail
