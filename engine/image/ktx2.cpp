#include "image/ktx2.hpp"

#include <zstd.h>

#include "image/bc6h.hpp"
#include "image/bc7.hpp"
#include "image/codecs.hpp"
#include "image/etc1s.hpp"
#include "image/ktx2_internal.hpp"
#include "image/uastc.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>
#include <numeric>
#include <optional>

namespace texel::image {
namespace ktx2_detail {

std::uint32_t u32(std::span<const unsigned char> b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;  // little-endian files on little-endian hosts
}
std::uint64_t u64(std::span<const unsigned char> b, std::size_t at) {
    std::uint64_t v = 0;
    std::memcpy(&v, b.data() + at, 8);
    return v;
}

Error fail(const std::string& where, const std::string& field, const std::string& what) {
    return make_error(ErrorCode::ParseError, where + ": KTX2 " + field + ": " + what);
}
// A valid file in a form texel does not read (a glTF texture with a fallback uses it).
Error refuse(const std::string& where, const std::string& field, const std::string& what) {
    return make_error(ErrorCode::Unsupported, where + ": KTX2 " + field + ": " + what);
}

}  // namespace ktx2_detail

namespace {

using namespace ktx2_detail;

constexpr unsigned char kIdentifier[12] = {0xAB, 'K',  'T',  'X',  ' ',  '2',
                                           '0',  0xBB, '\r', '\n', 0x1A, '\n'};
constexpr std::size_t kHeaderBytes = 80;  // identifier, nine fields, the index
constexpr std::size_t kLevelEntryBytes = 24;
// The most texel data one file may decompress to (every level, layer and face).
constexpr std::uint64_t kMaxDecodedBytes = std::uint64_t{2} << 30;

std::uint32_t level_extent(std::uint32_t size, std::uint32_t level) {
    return std::max(1u, size >> level);
}

// Bytes of one image (one layer, one face) of `level`.
std::uint64_t image_bytes(const Ktx2Info& info, std::uint32_t block_bytes, bool block,
                          std::uint32_t level) {
    const std::uint64_t w = level_extent(info.width, level);
    const std::uint64_t h = level_extent(info.height, level);
    return block ? ((w + 3) / 4) * ((h + 3) / 4) * block_bytes : w * h * block_bytes;
}

struct Layout {
    std::uint32_t block_bytes = 0;
    bool block = false;
};

Layout layout_of(const Ktx2Info& info) {
    if (info.payload == Ktx2Payload::Uastc) {
        return {16, true};
    }
    if (info.payload == Ktx2Payload::Etc1s) {  // decoded blocks, RGB then alpha
        return {static_cast<std::uint32_t>(kEtc1sBlockBytes * (info.basis_alpha ? 2 : 1)), true};
    }
    if (const FormatInfo* f = find_format(info.vk_format)) {
        return {f->block_bytes, f->block};
    }
    return {};
}

// Level `l`'s bytes as the level index places them: inside the file, after its metadata
// (from `data_start`), or an error naming the entry.
Result<std::span<const unsigned char>> level_bytes(std::span<const unsigned char> b,
                                                   std::uint32_t l, std::uint64_t data_start,
                                                   const std::string& where) {
    const std::size_t e = kHeaderBytes + l * kLevelEntryBytes;
    const std::uint64_t offset = u64(b, e), length = u64(b, e + 8);
    if (offset < data_start || offset > b.size() || length > b.size() - offset) {
        return fail(where, "levels[" + std::to_string(l) + "].byteOffset",
                    "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                        " are not inside the file's " + std::to_string(b.size()) +
                        " bytes after its metadata (the file is truncated, or the level "
                        "index lies)");
    }
    return b.subspan(offset, length);
}

// The image's extent, faces, layers and levels from the header (`depth`, `layers` and
// `levels` as the file states them) into `info`.
Status check_extent(const std::string& where, std::uint32_t depth, std::uint32_t layers,
                    std::uint32_t levels, Ktx2Info& info) {
    if (info.width == 0) {
        return fail(where, "pixelWidth", "is 0");
    }
    if (info.height == 0) {
        info.height = 1;  // a 1D texture, read as one row
    }
    if (depth != 0) {
        return refuse(where, "pixelDepth",
                      std::to_string(depth) +
                          ": 3D textures are not supported (only 2D, arrays "
                          "and cube maps)");
    }
    if (info.faces != 1 && info.faces != 6) {
        return fail(where, "faceCount", std::to_string(info.faces) + " is not 1 or 6");
    }
    if (info.faces == 6 && info.width != info.height) {
        return fail(where, "faceCount",
                    "a cube map's faces must be square, not " + std::to_string(info.width) + "x" +
                        std::to_string(info.height));
    }
    info.layers = std::max(1u, layers);
    if (info.layers > 2048) {
        return fail(where, "layerCount", std::to_string(layers) + " is more than 2048");
    }
    std::uint32_t full = 1;
    for (std::uint32_t m = std::max(info.width, info.height); m > 1; m >>= 1) {
        ++full;
    }
    if (levels > full) {
        return fail(where, "levelCount",
                    std::to_string(levels) + " is more than the " + std::to_string(full) +
                        " levels a " + std::to_string(info.width) + "x" +
                        std::to_string(info.height) + " chain has");
    }
    info.levels = std::max(1u, levels);
    info.generate_mips = levels == 0;
    return ok_status();
}

// A region the header points at (`length` bytes at `offset`): inside the file, after the
// level index (which ends at `index_end`), or absent.
Status check_region(std::span<const unsigned char> b, const std::string& where, const char* field,
                    std::uint64_t index_end, std::uint64_t offset, std::uint64_t length) {
    if (length == 0) {
        return ok_status();
    }
    if (offset < index_end || offset > b.size() || length > b.size() - offset) {
        return fail(where, field,
                    "bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                        " are not inside the file's " + std::to_string(b.size()) +
                        " bytes after the level index");
    }
    return ok_status();
}

// Key/value data: entries of a length, a NUL-terminated key and a value, 4-aligned.
Status check_key_values(std::span<const unsigned char> b, const std::string& where,
                        std::uint32_t kvd_offset, std::uint32_t kvd_length) {
    for (std::uint64_t at = kvd_offset, end = std::uint64_t{kvd_offset} + kvd_length; at < end;) {
        if (end - at < 4) {
            return fail(where, "keyAndValueByteLength",
                        "the key/value data ends inside an entry's length");
        }
        const std::uint32_t n = u32(b, static_cast<std::size_t>(at));
        if (n == 0 || n > end - at - 4) {
            return fail(where, "keyAndValueByteLength",
                        std::to_string(n) + " at byte " + std::to_string(at) +
                            " runs past the key/value data");
        }
        const auto* key = b.data() + at + 4;
        if (std::memchr(key, 0, n) == nullptr) {
            return fail(where, "keyAndValue",
                        "the key at byte " + std::to_string(at + 4) + " has no terminating NUL");
        }
        at += 4 + ((std::uint64_t{n} + 3) & ~std::uint64_t{3});
    }
    return ok_status();
}

// The header and the descriptor (everything but the levels' contents).
Result<Ktx2Info> parse(std::span<const unsigned char> b, const std::string& where) {
    if (b.size() < sizeof kIdentifier || std::memcmp(b.data(), kIdentifier, 12) != 0) {
        return fail(where, "identifier", "the file does not start with «KTX 20»");
    }
    if (b.size() < kHeaderBytes) {
        return fail(where, "header",
                    "the file is " + std::to_string(b.size()) +
                        " bytes long, shorter than the 80-byte header and index");
    }
    Ktx2Info info;
    info.file_bytes = b.size();
    info.vk_format = u32(b, 12);
    const std::uint32_t type_size = u32(b, 16);
    info.width = u32(b, 20);
    info.height = u32(b, 24);
    const std::uint32_t depth = u32(b, 28);
    const std::uint32_t layers = u32(b, 32);
    info.faces = u32(b, 36);
    const std::uint32_t levels = u32(b, 40);
    info.supercompression = u32(b, 44);
    const std::uint32_t dfd_offset = u32(b, 48), dfd_length = u32(b, 52);
    const std::uint32_t kvd_offset = u32(b, 56), kvd_length = u32(b, 60);
    const std::uint64_t sgd_offset = u64(b, 64), sgd_length = u64(b, 72);

    TEXEL_TRY(check_extent(where, depth, layers, levels, info));
    if (info.supercompression == 3) {
        return refuse(where, "supercompressionScheme",
                      "ZLIB (3) is not supported (none, BasisLZ or Zstandard)");
    }
    if (info.supercompression > 3) {
        return fail(where, "supercompressionScheme",
                    std::to_string(info.supercompression) +
                        " is not a scheme the specification "
                        "defines (0-3)");
    }
    const std::uint64_t index_end = kHeaderBytes + std::uint64_t{info.levels} * kLevelEntryBytes;
    if (index_end > b.size()) {
        return fail(where, "level index",
                    "the file ends inside the level index (" + std::to_string(info.levels) +
                        " levels of 24 bytes after the header)");
    }
    // The descriptor, key/value data and supercompression data: inside the file, after
    // the level index.
    TEXEL_TRY(check_region(b, where, "dfdByteOffset", index_end, dfd_offset, dfd_length));
    TEXEL_TRY(check_region(b, where, "kvdByteOffset", index_end, kvd_offset, kvd_length));
    TEXEL_TRY(check_region(b, where, "sgdByteOffset", index_end, sgd_offset, sgd_length));
    if (sgd_length != 0 && info.supercompression != 1) {
        return fail(where, "sgdByteLength",
                    "is " + std::to_string(sgd_length) +
                        " but only BasisLZ has supercompression global data");
    }

    TEXEL_TRY(check_key_values(b, where, kvd_offset, kvd_length));

    TEXEL_TRY(read_descriptor(b, where, dfd_offset, dfd_length, type_size, info));
    return info;
}

// One Zstandard frame decoded into `out` (cleared) in chunks, at most `limit` bytes: the
// bytes written, or an error (the library's, or "more than stated").
Result<std::uint64_t> zstd_stream(const unsigned char* src, std::uint64_t length,
                                  std::uint64_t limit, std::vector<unsigned char>& out) {
    std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> ctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
    if (!ctx) {
        return make_error(ErrorCode::ParseError, "no Zstandard context");
    }
    out.clear();
    std::vector<unsigned char> chunk(std::size_t{1} << 18);
    ZSTD_inBuffer in{src, static_cast<std::size_t>(length), 0};
    std::size_t left = 1;
    while (in.pos < in.size && left != 0) {
        ZSTD_outBuffer o{chunk.data(), chunk.size(), 0};
        left = ZSTD_decompressStream(ctx.get(), &o, &in);
        if (ZSTD_isError(left)) {
            return make_error(ErrorCode::ParseError, ZSTD_getErrorName(left));
        }
        if (out.size() + o.pos > limit) {
            return make_error(ErrorCode::ParseError, "more than the stated size");
        }
        // Grown as data arrives (doubling, never past the stated size): a frame that fails
        // early has taken almost nothing (reserving the whole stated size up front cost
        // address space, and under AddressSanitizer an eighth of it in shadow memory).
        if (out.size() + o.pos > out.capacity()) {
            out.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(
                limit, std::max<std::uint64_t>(out.capacity() * 2, out.size() + o.pos))));
        }
        out.insert(out.end(), chunk.data(), chunk.data() + o.pos);
    }
    if (left != 0) {
        return make_error(ErrorCode::ParseError, "the frame is truncated");
    }
    return static_cast<std::uint64_t>(out.size());
}

// BasisLZ: each level's bytes hold its images' slices, which the global data's codebooks
// and tables decode (image/etc1s.hpp) into ETC1S blocks.
Result<Ktx2Texture> read_basislz(std::span<const unsigned char> b, std::uint64_t data_start,
                                 const std::string& where, Ktx2Texture t) {
    const Ktx2Info& info = t.info;
    const std::uint64_t sgd_offset = u64(b, 64), sgd_length = u64(b, 72);
    if (sgd_length == 0) {
        return fail(where, "sgdByteLength", "is 0: BasisLZ needs its global data");
    }
    std::vector<std::span<const unsigned char>> levels;
    std::vector<std::uint32_t> bx, by;
    std::uint64_t total = 0;
    const std::uint64_t stride = layout_of(info).block_bytes;
    for (std::uint32_t l = 0; l < info.levels; ++l) {
        auto level = level_bytes(b, l, data_start, where);
        TEXEL_TRY(level);
        const std::uint64_t uncompressed = u64(b, kHeaderBytes + l * kLevelEntryBytes + 16);
        if (uncompressed != 0) {
            return fail(where, "levels[" + std::to_string(l) + "].uncompressedByteLength",
                        std::to_string(uncompressed) + " is not 0, as BasisLZ levels have");
        }
        levels.push_back(*level);
        bx.push_back((level_extent(info.width, l) + 3) / 4);
        by.push_back((level_extent(info.height, l) + 3) / 4);
        total += std::uint64_t{bx.back()} * by.back() * stride * info.layers * info.faces;
    }
    if (total > kMaxDecodedBytes) {
        return fail(where, "pixelWidth/pixelHeight/layerCount",
                    "the ETC1S blocks take more than texel reads from one file (" +
                        std::to_string(kMaxDecodedBytes >> 20) + " MiB)");
    }
    auto blocks = decode_basislz(b.subspan(sgd_offset, sgd_length), levels,
                                 info.layers * info.faces, bx, by, info.basis_alpha);
    if (!blocks) {
        return make_error(blocks.error().code, where + ": KTX2 " + blocks.error().message);
    }
    t.levels = std::move(*blocks);
    return t;
}

}  // namespace

bool is_ktx2(std::span<const unsigned char> bytes) {
    return bytes.size() >= sizeof kIdentifier && std::memcmp(bytes.data(), kIdentifier, 12) == 0;
}

Result<Ktx2Info> peek_ktx2(std::span<const unsigned char> bytes, const std::string& where) {
    return parse(bytes, where);
}

namespace {

// Level `l` of the file, checked against the format's size and the specification's mip
// padding, copied as stored or decompressed (Zstandard) into `out`.
Status read_level(std::span<const unsigned char> b, const Ktx2Info& info, const Layout& lay,
                  std::uint32_t l, std::uint64_t data_start, const std::string& where,
                  std::vector<unsigned char>& out) {
    auto level = level_bytes(b, l, data_start, where);
    TEXEL_TRY(level);
    const std::size_t e = kHeaderBytes + l * kLevelEntryBytes;
    const std::uint64_t offset = u64(b, e), length = level->size(), uncompressed = u64(b, e + 16);
    const std::string field = "levels[" + std::to_string(l) + "]";
    const std::uint64_t expected =
        image_bytes(info, lay.block_bytes, lay.block, l) * info.layers * info.faces;
    if (uncompressed != expected) {
        return fail(where, field + ".uncompressedByteLength",
                    std::to_string(uncompressed) + " is not the " + std::to_string(expected) +
                        " bytes a " + std::to_string(level_extent(info.width, l)) + "x" +
                        std::to_string(level_extent(info.height, l)) + " " + info.format_name +
                        " level of " + std::to_string(info.layers) + " layer(s) and " +
                        std::to_string(info.faces) + " face(s) holds");
    }
    const auto* src = b.data() + offset;
    if (info.supercompression == 0) {
        if (length != uncompressed) {
            return fail(where, field + ".byteLength",
                        std::to_string(length) + " differs from uncompressedByteLength " +
                            std::to_string(uncompressed) + " without supercompression");
        }
        // Mip padding: levels start on multiples of lcm(texel block size, 4).
        const std::uint64_t align = std::lcm<std::uint64_t>(lay.block_bytes, 4);
        if (offset % align != 0) {
            return fail(where, field + ".byteOffset",
                        std::to_string(offset) + " is not a multiple of " + std::to_string(align) +
                            " (the specification's mip padding)");
        }
        out.assign(src, src + length);
        return ok_status();
    }
    // Zstandard: no more than it can expand to (a block of at most 128 KiB takes at
    // least 4 bytes: 32768:1), then the frame's stated size, then the data itself.
    if (uncompressed > length * 32768 + 1024) {
        return fail(where, field + ".uncompressedByteLength",
                    std::to_string(uncompressed) + " bytes from " + std::to_string(length) +
                        " is more than Zstandard can expand to (32768:1)");
    }
    const unsigned long long stated = ZSTD_getFrameContentSize(src, length);
    if (stated == ZSTD_CONTENTSIZE_ERROR) {
        return fail(where, field, "is not a Zstandard frame");
    }
    if (stated != ZSTD_CONTENTSIZE_UNKNOWN && stated != uncompressed) {
        return fail(where, field,
                    "its Zstandard frame holds " + std::to_string(stated) +
                        " bytes, not uncompressedByteLength " + std::to_string(uncompressed));
    }
    // Streamed in chunks: memory is taken only as the frame really decodes (garbage
    // after a header stating no size fails at its first block, instead of after a
    // zero-filled buffer of the claimed size), and never beyond the stated size.
    auto got = zstd_stream(src, length, uncompressed, out);
    if (!got) {
        return fail(where, field, "does not decompress: " + got.error().message);
    }
    if (*got != uncompressed) {
        return fail(where, field,
                    "decompresses to " + std::to_string(*got) +
                        " bytes, not uncompressedByteLength " + std::to_string(uncompressed));
    }
    return ok_status();
}

// The work of decoding is bounded per byte of the file (image/codecs.hpp): every level,
// layer and face counts.
Status check_expansion(const Ktx2Info& info, std::uint64_t file_bytes, const std::string& where) {
    std::uint64_t texels = 0;
    for (std::uint32_t l = 0; l < info.levels; ++l) {
        texels += std::uint64_t{level_extent(info.width, l)} * level_extent(info.height, l) *
                  info.layers * info.faces;
    }
    if (codecs::within_texels_per_byte(texels, file_bytes)) {
        return ok_status();
    }
    return refuse(where, "pixelWidth/pixelHeight/layerCount",
                  std::to_string(info.width) + "x" + std::to_string(info.height) + " with " +
                      std::to_string(info.levels) + " level(s) of " +
                      std::to_string(info.layers * info.faces) + " image(s) is " +
                      codecs::texels_per_byte_text(texels, file_bytes));
}

}  // namespace

Result<Ktx2Texture> read_ktx2(std::span<const unsigned char> b, const std::string& where,
                              std::uint32_t max_dimension) {
    auto parsed = parse(b, where);
    TEXEL_TRY(parsed);
    Ktx2Texture t;
    t.info = std::move(*parsed);
    const Ktx2Info& info = t.info;
    if (info.width > max_dimension || info.height > max_dimension) {
        return fail(where, "pixelWidth/pixelHeight",
                    std::to_string(info.width) + "x" + std::to_string(info.height) +
                        " is larger than the device's " + std::to_string(max_dimension));
    }
    const Layout lay = layout_of(info);
    // Level data begins after the metadata; each level lies inside the file.
    const std::uint32_t dfd_end = u32(b, 48) + u32(b, 52);
    const std::uint64_t index_end = kHeaderBytes + std::uint64_t{info.levels} * kLevelEntryBytes;
    const std::uint64_t data_start = std::max<std::uint64_t>(index_end, dfd_end);
    t.levels.resize(info.levels);
    if (info.payload == Ktx2Payload::Etc1s) {
        TEXEL_TRY(check_expansion(info, b.size(), where));
        return read_basislz(b, data_start, where, std::move(t));
    }
    // Every level's stated size against what texel reads from one file first, before any
    // is allocated (a file whose levels together claim too much allocated level 0 and then
    // refused level 1).
    std::uint64_t total = 0;
    for (std::uint32_t l = 0; l < info.levels; ++l) {
        total += u64(b, kHeaderBytes + l * kLevelEntryBytes + 16);
        if (total > kMaxDecodedBytes) {
            return fail(where, "levels[" + std::to_string(l) + "]",
                        "the levels decompress to more than texel reads from one file (" +
                            std::to_string(kMaxDecodedBytes >> 20) + " MiB)");
        }
    }
    TEXEL_TRY(check_expansion(info, b.size(), where));
    for (std::uint32_t l = 0; l < info.levels; ++l) {
        TEXEL_TRY(read_level(b, info, lay, l, data_start, where, t.levels[l]));
    }
    return t;
}

std::span<const unsigned char> ktx2_image_bytes(const Ktx2Texture& t, std::uint32_t level,
                                                std::uint32_t layer, std::uint32_t face) {
    const std::size_t one = t.levels[level].size() / (std::size_t{t.info.layers} * t.info.faces);
    return std::span(t.levels[level])
        .subspan((std::size_t{layer} * t.info.faces + face) * one, one);
}

Result<Image> ktx2_image(const Ktx2Texture& t, std::uint32_t level, std::uint32_t layer,
                         std::uint32_t face, const std::string& where) {
    const Ktx2Info& info = t.info;
    if (level >= info.levels || layer >= info.layers || face >= info.faces) {
        return make_error(ErrorCode::InvalidArgument, where + ": KTX2 level " +
                                                          std::to_string(level) + " layer " +
                                                          std::to_string(layer) + " face " +
                                                          std::to_string(face) + " does not exist");
    }
    const std::span<const unsigned char> src = ktx2_image_bytes(t, level, layer, face);
    const std::uint32_t w = level_extent(info.width, level), h = level_extent(info.height, level);
    if (info.payload == Ktx2Payload::Uastc) {
        auto img = decode_uastc(src, w, h);
        if (!img) {
            return make_error(
                ErrorCode::ParseError,
                where + ": KTX2 UASTC level " + std::to_string(level) + ": " + img.error().message);
        }
        return img;
    }
    if (info.payload == Ktx2Payload::Etc1s) {
        return decode_etc1s(src, w, h, info.basis_alpha);
    }
    const FormatInfo& f = *find_format(info.vk_format);
    if (f.block) {
        return info.vk_format == 143 || info.vk_format == 144
                   ? decode_bc6h(src, w, h, info.vk_format == 144)
                   : decode_bc(src, w, h, info.vk_format);
    }
    Image img = Image::uninitialized(w, h, f.channels, f.type);
    std::memcpy(img.data(), src.data(), src.size());
    if (f.bgr) {
        auto* p = reinterpret_cast<unsigned char*>(img.data());
        for (std::size_t i = 0; i + 2 < img.size_bytes(); i += f.channels) {
            std::swap(p[i], p[i + 2]);
        }
    }
    return img;
}

}  // namespace texel::image
