#include "image/codecs.hpp"

#include "image/ktx2.hpp"

#include <png.h>
#include <zlib.h>
// jpeglib.h needs size_t and FILE declared first.
#include <algorithm>
#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <cstring>

#include <jerror.h>
#include <jpeglib.h>

namespace texel::image::codecs {

bool is_png(std::span<const unsigned char> bytes) {
    static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    return bytes.size() >= 8 && std::memcmp(bytes.data(), kSignature, 8) == 0;
}

bool is_jpeg(std::span<const unsigned char> bytes) {
    return bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
}

namespace {

using Bytes = std::span<const unsigned char>;

std::uint32_t be16(Bytes bytes, std::size_t at) {
    return static_cast<std::uint32_t>(bytes[at]) << 8 | bytes[at + 1];
}
std::uint32_t le16(Bytes bytes, std::size_t at) {
    return static_cast<std::uint32_t>(bytes[at]) | static_cast<std::uint32_t>(bytes[at + 1]) << 8;
}
std::uint32_t le24(Bytes bytes, std::size_t at) {
    return static_cast<std::uint32_t>(bytes[at]) | static_cast<std::uint32_t>(bytes[at + 1]) << 8 |
           static_cast<std::uint32_t>(bytes[at + 2]) << 16;
}
std::uint32_t le32(Bytes bytes, std::size_t at) {
    return le24(bytes, at) | static_cast<std::uint32_t>(bytes[at + 3]) << 24;
}

std::optional<ImageSize> peek_png(Bytes bytes) {
    if (bytes.size() < 33 || std::memcmp(bytes.data() + 12, "IHDR", 4) != 0) {
        return std::nullopt;
    }
    return ImageSize{be16(bytes, 16) << 16 | be16(bytes, 18),
                     be16(bytes, 20) << 16 | be16(bytes, 22), bytes[24] == 16 ? 2u : 1u};
}

std::optional<ImageSize> peek_ktx2_size(Bytes bytes) {
    auto info = peek_ktx2(bytes, "");
    if (!info) {
        return std::nullopt;
    }
    return ImageSize{info->width, info->height,
                     static_cast<std::uint32_t>(pixel_type_size(info->type)),
                     std::uint64_t{std::max(info->layers, 1u)} * std::max(info->faces, 1u),
                     info->payload != Ktx2Payload::Texels};
}

bool is_radiance(Bytes bytes) {
    return bytes.size() >= 10 && (std::memcmp(bytes.data(), "#?RADIANCE", 10) == 0 ||
                                  std::memcmp(bytes.data(), "#?RGBE", 6) == 0);
}

// Radiance HDR: text lines to an empty one, then the resolution, "-Y H +X W" (or another of
// the eight orientations: the Y axis first gives rows).
std::optional<ImageSize> peek_radiance(Bytes bytes) {
    std::size_t at = 0;
    bool blank = false;
    while (at < bytes.size() && !blank) {
        const std::size_t start = at;
        while (at < bytes.size() && bytes[at] != '\n') {
            ++at;
        }
        blank = at == start;
        ++at;
    }
    if (!blank || at >= bytes.size()) {
        return std::nullopt;
    }
    char a1 = 0, a2 = 0, s1 = 0, s2 = 0;
    unsigned long n1 = 0, n2 = 0;
    const std::string line(reinterpret_cast<const char*>(bytes.data()) + at,
                           std::min<std::size_t>(64, bytes.size() - at));
    if (std::sscanf(line.c_str(), "%c%c %lu %c%c %lu", &s1, &a1, &n1, &s2, &a2, &n2) != 6 ||
        n1 > 0xffffffffu || n2 > 0xffffffffu) {
        return std::nullopt;
    }
    const bool rows_first = a1 == 'Y';
    return ImageSize{static_cast<std::uint32_t>(rows_first ? n2 : n1),
                     static_cast<std::uint32_t>(rows_first ? n1 : n2), 4u};
}

bool is_exr(Bytes bytes) {
    return bytes.size() >= 8 && bytes[0] == 0x76 && bytes[1] == 0x2f && bytes[2] == 0x31 &&
           bytes[3] == 0x01;
}

// OpenEXR: magic 76 2f 31 01, version, then attributes (name, type, size, value) to an
// empty name; dataWindow is a box2i (xmin, ymin, xmax, ymax).
std::optional<ImageSize> peek_exr(Bytes bytes) {
    std::size_t at = 8;
    auto cstring = [&](std::string& out) {
        out.clear();
        while (at < bytes.size() && bytes[at] != 0 && out.size() < 256) {
            out += static_cast<char>(bytes[at++]);
        }
        return at++ < bytes.size();
    };
    std::string name, type;
    while (cstring(name) && !name.empty() && cstring(type) && at + 4 <= bytes.size()) {
        const std::uint32_t size = le32(bytes, at);
        at += 4;
        if (size > bytes.size() - at) {
            return std::nullopt;
        }
        if (name == "dataWindow" && type == "box2i" && size == 16) {
            const auto x0 = static_cast<std::int32_t>(le32(bytes, at)),
                       y0 = static_cast<std::int32_t>(le32(bytes, at + 4)),
                       x1 = static_cast<std::int32_t>(le32(bytes, at + 8)),
                       y1 = static_cast<std::int32_t>(le32(bytes, at + 12));
            if (x1 < x0 || y1 < y0) {
                return std::nullopt;
            }
            return ImageSize{static_cast<std::uint32_t>(std::int64_t{x1} - x0 + 1),
                             static_cast<std::uint32_t>(std::int64_t{y1} - y0 + 1), 4u};
        }
        at += size;
    }
    return std::nullopt;
}

bool is_webp(Bytes bytes) {
    return bytes.size() >= 30 && std::memcmp(bytes.data(), "RIFF", 4) == 0 &&
           std::memcmp(bytes.data() + 8, "WEBP", 4) == 0;
}

// WebP: the first chunk after "RIFF size WEBP" gives the canvas (VP8X), or the lossless
// (VP8L) or lossy (VP8) bitstream's own size.
std::optional<ImageSize> peek_webp(Bytes bytes) {
    const unsigned char* c = bytes.data() + 12;
    if (std::memcmp(c, "VP8X", 4) == 0) {
        return ImageSize{le24(bytes, 24) + 1, le24(bytes, 27) + 1, 1};
    }
    if (std::memcmp(c, "VP8L", 4) == 0 && bytes[20] == 0x2f) {
        const std::uint32_t bits = le32(bytes, 21);
        return ImageSize{(bits & 0x3fff) + 1, ((bits >> 14) & 0x3fff) + 1, 1};
    }
    // The lossy frame's sizes end at byte 30 (fuzz-header: a 30-byte file read one past its
    // end here).
    if (std::memcmp(c, "VP8 ", 4) == 0 && bytes.size() >= 31 && bytes[23] == 0x9d &&
        bytes[24] == 0x01 && bytes[25] == 0x2a) {
        return ImageSize{le24(bytes, 26) & 0x3fff, le24(bytes, 28) & 0x3fff, 1};
    }
    return std::nullopt;
}

// JPEG: markers after SOI until a start-of-frame (SOF0-SOF15 but DHT, JPG and DAC) or SOS.
std::optional<ImageSize> peek_jpeg(Bytes bytes) {
    for (std::size_t at = 2; at + 4 <= bytes.size();) {
        if (bytes[at] != 0xff) {
            return std::nullopt;
        }
        const unsigned char m = bytes[at + 1];
        if (m == 0xff) {
            ++at;  // fill byte
            continue;
        }
        if (m == 0xd8 || m == 0x01 || (m >= 0xd0 && m <= 0xd7)) {
            at += 2;  // no length
            continue;
        }
        if (m == 0xda || m == 0xd9) {
            return std::nullopt;
        }
        const std::uint32_t length = be16(bytes, at + 2);
        if (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc) {
            if (at + 9 > bytes.size()) {
                return std::nullopt;
            }
            return ImageSize{be16(bytes, at + 7), be16(bytes, at + 5), 1u};
        }
        at += 2 + length;
    }
    return std::nullopt;
}

// BMP: the DIB header's width and height after the 14-byte file header; a 12-byte core
// header holds them as 16 bits, the others as 32 (a negative height is a top-down image).
std::optional<ImageSize> peek_bmp(Bytes bytes) {
    if (bytes.size() < 26) {
        return std::nullopt;
    }
    const std::uint32_t header = le32(bytes, 14);
    if (header == 12) {
        return ImageSize{le16(bytes, 18), le16(bytes, 20), 1};
    }
    const auto w = static_cast<std::int32_t>(le32(bytes, 18));
    const auto h = static_cast<std::int32_t>(le32(bytes, 22));
    const auto side = [](std::int32_t v) {
        return v < 0 ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(v))
                     : static_cast<std::uint32_t>(v);
    };
    return ImageSize{side(w), side(h), 1};
}

}  // namespace

std::optional<ImageSize> peek_tga(std::span<const unsigned char> bytes) {
    if (bytes.size() < 18) {
        return std::nullopt;
    }
    return ImageSize{le16(bytes, 12), le16(bytes, 14), 1};
}

std::optional<ImageSize> peek_size(std::span<const unsigned char> bytes) {
    if (is_png(bytes)) {
        return peek_png(bytes);
    }
    if (is_ktx2(bytes)) {
        return peek_ktx2_size(bytes);
    }
    if (is_radiance(bytes)) {
        return peek_radiance(bytes);
    }
    if (is_exr(bytes)) {
        return peek_exr(bytes);
    }
    if (is_webp(bytes)) {
        return peek_webp(bytes);
    }
    if (is_jpeg(bytes)) {
        return peek_jpeg(bytes);
    }
    if (bytes.size() >= 2 && bytes[0] == 'B' && bytes[1] == 'M') {
        return peek_bmp(bytes);
    }
    return std::nullopt;
}

std::uint64_t decoded_claim(const ImageSize& size, bool with_mips) {
    const std::uint64_t texels = std::uint64_t{size.width} * size.height;
    std::uint64_t decoded = texels * 4 * size.bytes_per_channel;
    if (with_mips) {
        decoded += decoded / 3;
    }
    std::uint64_t stored = 0;
    if (size.images > 1 || size.blocks) {
        const std::uint64_t per_texel = size.blocks ? 2 : 4ull * size.bytes_per_channel;
        stored = size.images * texels * per_texel;
        stored += stored / 3;
    }
    return decoded + stored;
}

bool within_texels_per_byte(std::uint64_t texels, std::uint64_t file_bytes) {
    return texels <= kFreeTexels || texels / kTexelsPerByte <= file_bytes;
}

std::string texels_per_byte_text(std::uint64_t texels, std::uint64_t file_bytes) {
    return std::to_string(texels) + " texels from " + std::to_string(file_bytes) +
           " bytes; texel decodes at most " + std::to_string(kFreeTexels) +
           " texels from a file, or " + std::to_string(kTexelsPerByte) + " per byte of it";
}

namespace {

Error too_large(const std::string& where, std::uint64_t w, std::uint64_t h,
                std::uint32_t max_dimension) {
    return Error{ErrorCode::InvalidArgument,
                 where + ": " + std::to_string(w) + "x" + std::to_string(h) +
                     " exceeds the largest allowed side of " + std::to_string(max_dimension)};
}

// libpng reports errors through a callback that must not return: it longjmps back to
// the setjmp in the reading function, after the message is kept here.
struct PngState {
    std::span<const unsigned char> in;
    std::size_t at = 0;
    std::vector<unsigned char>* out = nullptr;
    char message[256] = {};
};

void png_on_error(png_structp png, png_const_charp msg) {
    auto* s = static_cast<PngState*>(png_get_error_ptr(png));
    std::snprintf(s->message, sizeof s->message, "%s", msg);
    png_longjmp(png, 1);
}

void png_on_warning(png_structp, png_const_charp) {}

void png_read_bytes(png_structp png, png_bytep data, png_size_t length) {
    auto* s = static_cast<PngState*>(png_get_io_ptr(png));
    if (s->in.size() - s->at < length) {
        png_error(png, "the file ends before its image data does");
    }
    std::memcpy(data, s->in.data() + s->at, length);
    s->at += length;
}

void png_write_bytes(png_structp png, png_bytep data, png_size_t length) {
    auto* s = static_cast<PngState*>(png_get_io_ptr(png));
    s->out->insert(s->out->end(), data, data + length);
}

void png_flush(png_structp) {}

// The bytes of compressed image data (every IDAT chunk) in a PNG file, from its chunk
// headers; a chunk that runs past the end counts what is there.
std::uint64_t png_idat_bytes(std::span<const unsigned char> bytes) {
    std::uint64_t total = 0;
    for (std::size_t at = 8; at < bytes.size() && bytes.size() - at >= 12;) {
        const std::uint32_t length = std::uint32_t{bytes[at]} << 24 |
                                     std::uint32_t{bytes[at + 1]} << 16 |
                                     std::uint32_t{bytes[at + 2]} << 8 | bytes[at + 3];
        const std::uint64_t present = std::min<std::uint64_t>(length, bytes.size() - at - 8);
        if (std::memcmp(bytes.data() + at + 4, "IDAT", 4) == 0) {
            total += present;
        }
        if (present < length) {
            break;
        }
        at += 12 + static_cast<std::size_t>(length);
    }
    return total;
}

// Deflate expands at most 1032 times (258-byte matches in about 2 bits each): a header
// that claims more decoded bytes than the compressed data could hold is refused before
// the image is allocated.
constexpr std::uint64_t kDeflateMaxRatio = 1032;

}  // namespace

Result<Image> read_png(std::span<const unsigned char> bytes, std::uint32_t max_dimension,
                       const std::string& where) {
    PngState state;
    state.in = bytes;
    Image image;
    std::vector<png_bytep> rows;
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, png_on_error, png_on_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_read_struct(&png, &info, nullptr);
        return make_error(ErrorCode::IoError, where + ": cannot start the PNG decoder");
    }
    // Nothing below declares an object with a destructor: a longjmp lands here.
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        return make_error(ErrorCode::ParseError,
                          where + ": cannot decode image: " + std::string(state.message));
    }
    png_set_read_fn(png, &state, png_read_bytes);
    png_set_user_limits(png, 0x7fffffff, 0x7fffffff);
    png_read_info(png, info);
    const png_uint_32 w = png_get_image_width(png, info);
    const png_uint_32 h = png_get_image_height(png, info);
    if (w > max_dimension || h > max_dimension) {
        png_destroy_read_struct(&png, &info, nullptr);
        return too_large(where, w, h, max_dimension);
    }
    const int depth = png_get_bit_depth(png, info);
    const int colour = png_get_color_type(png, info);
    const std::uint64_t file_row_bytes =
        (std::uint64_t{w} * png_get_channels(png, info) * static_cast<std::uint64_t>(depth) + 7) /
            8 +
        1;  // + the filter byte
    const std::uint64_t idat = png_idat_bytes(bytes);
    if (file_row_bytes * h > kDeflateMaxRatio * idat + 4096) {
        png_destroy_read_struct(&png, &info, nullptr);
        return make_error(ErrorCode::ParseError,
                          where + ": cannot decode image: its header claims " + std::to_string(w) +
                              "x" + std::to_string(h) + " (" + std::to_string(file_row_bytes * h) +
                              " bytes), more than its " + std::to_string(idat) +
                              " bytes of compressed data can hold");
    }
    if (colour == PNG_COLOR_TYPE_PALETTE) {
        png_set_palette_to_rgb(png);
    }
    if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) {
        png_set_expand_gray_1_2_4_to_8(png);
    }
    if (png_get_valid(png, info, PNG_INFO_tRNS)) {
        png_set_tRNS_to_alpha(png);
    }
    if (depth == 16) {
        png_set_swap(png);  // PNG stores 16-bit samples big-endian
    }
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const int channels = png_get_channels(png, info);
    const bool sixteen = png_get_bit_depth(png, info) == 16;
    image = Image::uninitialized(w, h, static_cast<std::uint32_t>(channels),
                                 sixteen ? PixelType::U16 : PixelType::U8);
    rows.resize(h);
    for (png_uint_32 y = 0; y < h; ++y) {
        rows[y] = reinterpret_cast<png_bytep>(image.data()) + y * image.row_bytes();
    }
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return image;
}

Result<std::vector<unsigned char>> encode_png(const Image& image, const std::string& where) {
    if ((image.type() != PixelType::U8 && image.type() != PixelType::U16) || image.channels() < 1 ||
        image.channels() > 4 || image.empty()) {
        return make_error(ErrorCode::InvalidArgument,
                          where + ": PNG output needs 8- or 16-bit pixels, 1 to 4 channels");
    }
    std::vector<unsigned char> out;
    PngState state;
    state.out = &out;
    std::vector<png_bytep> rows(image.height());
    for (std::uint32_t y = 0; y < image.height(); ++y) {
        rows[y] = const_cast<png_bytep>(reinterpret_cast<const unsigned char*>(image.data())) +
                  y * image.row_bytes();
    }
    png_structp png =
        png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, png_on_error, png_on_warning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        return make_error(ErrorCode::IoError, where + ": cannot start the PNG encoder");
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return make_error(ErrorCode::IoError,
                          where + ": write failed: " + std::string(state.message));
    }
    static constexpr int kColourTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                           PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
    png_set_write_fn(png, &state, png_write_bytes, png_flush);
    // zlib level 3: within a few per cent of level 6's size on renders, at half its time.
    // One filter (Paeth) instead of libpng's per-row choice among all five, and zlib's
    // run-length strategy: half the encoding time again on renders, within 3 % of the
    // size either way (tests/golden: +3.2 %, -0.8 %, +2.1 %; a 512^2 DamagedHelmet view
    // 9.7 -> 5.9 ms, 95.8 -> 95.0 kB). The pixels are the same; the bytes are not.
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_PAETH);
    png_set_compression_strategy(png, Z_RLE);
    png_set_IHDR(png, info, image.width(), image.height(), image.type() == PixelType::U16 ? 16 : 8,
                 kColourTypes[image.channels() - 1], PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (image.type() == PixelType::U16) {
        png_set_swap(png);
    }
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return out;
}

namespace {

struct JpegError {
    jpeg_error_mgr mgr;
    std::jmp_buf jump;
    char message[JMSG_LENGTH_MAX] = {};
    bool truncated = false;
};

void jpeg_on_error(j_common_ptr cinfo) {
    auto* e = reinterpret_cast<JpegError*>(cinfo->err);
    cinfo->err->format_message(cinfo, e->message);
    std::longjmp(e->jump, 1);
}

void jpeg_on_message(j_common_ptr cinfo, int level) {
    auto* e = reinterpret_cast<JpegError*>(cinfo->err);
    // Warnings (level -1): only the end of the data before the image's end matters; the
    // decoder would fill the rest with grey.
    if (level < 0 && cinfo->err->msg_code == JWRN_JPEG_EOF) {
        e->truncated = true;
    }
}

}  // namespace

Result<Image> read_jpeg(std::span<const unsigned char> bytes, std::uint32_t max_dimension,
                        const std::string& where, bool rgba) {
    jpeg_decompress_struct cinfo{};
    JpegError err;
    Image image;
    cinfo.err = jpeg_std_error(&err.mgr);
    err.mgr.error_exit = jpeg_on_error;
    err.mgr.emit_message = jpeg_on_message;
    // Nothing below declares an object with a destructor: a longjmp lands here.
    if (setjmp(err.jump)) {
        jpeg_destroy_decompress(&cinfo);
        return make_error(ErrorCode::ParseError,
                          where + ": cannot decode image: " + std::string(err.message));
    }
    jpeg_create_decompress(&cinfo);
    jpeg_mem_src(&cinfo, bytes.data(), static_cast<unsigned long>(bytes.size()));
    jpeg_read_header(&cinfo, TRUE);
    if (cinfo.image_width > max_dimension || cinfo.image_height > max_dimension) {
        const std::uint64_t w = cinfo.image_width, h = cinfo.image_height;
        jpeg_destroy_decompress(&cinfo);
        return too_large(where, w, h, max_dimension);
    }
    if (cinfo.num_components != 1 && cinfo.num_components != 3) {
        jpeg_destroy_decompress(&cinfo);
        return make_error(ErrorCode::Unsupported, where + ": a " +
                                                      std::to_string(cinfo.num_components) +
                                                      "-component JPEG (CMYK or YCCK)");
    }
    cinfo.out_color_space = cinfo.num_components == 1 ? JCS_GRAYSCALE
                            : rgba                    ? JCS_EXT_RGBA
                                                      : JCS_RGB;
    jpeg_start_decompress(&cinfo);
    image =
        Image::uninitialized(cinfo.output_width, cinfo.output_height,
                             static_cast<std::uint32_t>(cinfo.output_components), PixelType::U8);
    while (cinfo.output_scanline < cinfo.output_height && !err.truncated) {
        JSAMPROW row = reinterpret_cast<JSAMPROW>(image.data()) +
                       static_cast<std::size_t>(cinfo.output_scanline) * image.row_bytes();
        jpeg_read_scanlines(&cinfo, &row, 1);
    }
    if (err.truncated) {
        jpeg_destroy_decompress(&cinfo);
        return make_error(ErrorCode::ParseError,
                          where +
                              ": cannot decode image: the JPEG data ends before the image "
                              "does (a truncated file)");
    }
    jpeg_finish_decompress(&cinfo);
    jpeg_destroy_decompress(&cinfo);
    return image;
}

}  // namespace texel::image::codecs
