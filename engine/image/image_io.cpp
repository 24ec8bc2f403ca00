#include "image/image_io.hpp"

#include "core/file_io.hpp"
#include "image/codecs.hpp"
#include "image/ktx2.hpp"
#include "image/oiio_api.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

namespace texel::image {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return ext;
}

fs::path parent_or_dot(const fs::path& path) {
    return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

}  // namespace

Result<FileKind> output_kind(const fs::path& path) {
    const std::string ext = lower_extension(path);
    if (ext == ".png") {
        return FileKind::Png;
    }
    if (ext == ".exr") {
        return FileKind::Exr;
    }
    return make_error(ErrorCode::InvalidArgument,
                      path.string() + ": unsupported output extension '" + ext +
                          "' (use .png for 8-bit sRGB or .exr for linear half float)");
}

Status check_writable(const fs::path& path) {
    TEXEL_TRY(output_kind(path));
    const fs::path dir = parent_or_dot(path);
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: folder '" +
                                                  dir.string() + "' does not exist");
    }
    if (::access(dir.c_str(), W_OK) != 0) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: folder '" +
                                                  dir.string() + "' is not writable");
    }
    if (fs::is_directory(path, ec)) {
        return make_error(ErrorCode::IoError, path.string() + ": cannot write: it is a folder");
    }
    return ok_status();
}

Status save_image(const fs::path& path, const Image& image) {
    auto kind = output_kind(path);
    TEXEL_TRY(kind);
    if (image.empty()) {
        return make_error(ErrorCode::InvalidArgument,
                          path.string() + ": refusing to write an empty image");
    }
    if (*kind == FileKind::Png && image.type() != PixelType::U8 && image.type() != PixelType::U16) {
        return make_error(ErrorCode::InvalidArgument,
                          path.string() + ": PNG output needs 8- or 16-bit pixels");
    }
    if (*kind == FileKind::Exr &&
        (image.type() == PixelType::U8 || image.type() == PixelType::U16)) {
        return make_error(ErrorCode::InvalidArgument,
                          path.string() + ": EXR output needs half or float pixels");
    }
    TEXEL_TRY(check_writable(path));

    if (*kind == FileKind::Png) {
        auto bytes = codecs::encode_png(image, path.string());
        TEXEL_TRY(bytes);
        return write_file_atomic(path, std::as_bytes(std::span(*bytes)));
    }
    // The temporary keeps the extension: OpenImageIO picks the writer from it.
    const fs::path tmp = temporary_path_for(path);
    auto plugin = oiio::api();
    TEXEL_TRY(plugin);
    if (auto written = (*plugin)->write_file(tmp, image); !written) {
        std::error_code ec;
        fs::remove(tmp, ec);
        return written;
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        return make_error(ErrorCode::IoError,
                          path.string() + ": write failed: rename: " + ec.message());
    }
    return ok_status();
}

Result<FileFormat> sniff_format(std::span<const unsigned char> head, const std::string& extension,
                                const std::string& where) {
    const auto starts = [&](std::string_view magic) {
        return head.size() >= magic.size() &&
               std::equal(magic.begin(), magic.end(), head.begin(), [](char m, unsigned char b) {
                   return static_cast<unsigned char>(m) == b;
               });
    };
    if (codecs::is_png(head)) {
        return FileFormat::Png;
    }
    if (codecs::is_jpeg(head)) {
        return FileFormat::Jpeg;
    }
    if (is_ktx2(head)) {
        return FileFormat::Ktx2;
    }
    if (starts("BM")) {
        return FileFormat::Bmp;
    }
    if (starts("#?RADIANCE") || starts("#?RGBE")) {
        return FileFormat::RadianceHdr;
    }
    if (starts("\x76\x2f\x31\x01")) {
        return FileFormat::OpenExr;
    }
    // A RIFF container whose form type is WEBP (other RIFF files are refused below).
    if (starts("RIFF") && head.size() >= 12 &&
        std::equal(head.begin() + 8, head.begin() + 12, "WEBP")) {
        return FileFormat::WebP;
    }
    // Formats texel recognises but does not read, named in the error.
    using namespace std::string_view_literals;  // signatures with NUL bytes
    struct Known {
        std::string_view magic;
        const char* name;
    };
    static const Known kKnown[] = {{"GIF8", "a GIF image"},
                                   {"II*\0"sv, "a TIFF image"},
                                   {"MM\0*"sv, "a TIFF image"},
                                   {"\xabKTX 11\xbb", "a KTX texture"},
                                   {"DDS ", "a DDS texture"},
                                   {"8BPS", "a Photoshop file"},
                                   {"RIFF", "a RIFF file that is not WebP"},
                                   {"\0\0\0\x0cjP  "sv, "a JPEG 2000 image"},
                                   {"qoif", "a QOI image"}};
    for (const Known& k : kKnown) {
        if (starts(k.magic)) {
            return make_error(ErrorCode::Unsupported,
                              where + ": " + k.name +
                                  ": not a format texel reads (PNG, JPEG, TGA, BMP, Radiance "
                                  "HDR, OpenEXR, WebP, KTX2)");
        }
    }
    if (extension == ".tga" || extension == ".tpic") {
        return FileFormat::Targa;  // no signature: trusted from the name
    }
    return make_error(ErrorCode::Unsupported,
                      where +
                          ": not an image texel reads (PNG, JPEG, TGA, BMP, Radiance HDR, "
                          "OpenEXR, WebP by their signatures; TGA by its .tga extension)");
}

namespace {
Result<Image> read_image(const fs::path& path, std::uint32_t max_dimension, bool* associated_alpha);

// A WebP canvas against the bytes that state it: lossless WebP's one-symbol codes cost no
// bits, so a few hundred bytes can state 16383^2 texels; the decoding work is bounded per
// byte like KTX2's (codecs::within_texels_per_byte).
Status check_webp(std::span<const unsigned char> head, std::uint64_t file_size,
                  const std::string& where) {
    const auto size = codecs::peek_size(head);
    if (!size) {
        return ok_status();  // OpenImageIO's reader names what is wrong
    }
    const std::uint64_t texels = std::uint64_t{size->width} * size->height;
    if (codecs::within_texels_per_byte(texels, file_size)) {
        return ok_status();
    }
    return make_error(ErrorCode::Unsupported, where + ": WebP " + std::to_string(size->width) +
                                                  "x" + std::to_string(size->height) + " is " +
                                                  codecs::texels_per_byte_text(texels, file_size));
}

// A BMP's header against what OpenImageIO's BMP reader handles safely: fuzz-image found it
// crashing (a read at address -2) on an RLE4 file of 24 bits a pixel. The header size is
// one of the known ones; bits per pixel 1, 4, 8, 16, 24 or 32; compression none, RLE8 with
// 8 bits, RLE4 with 4 bits (bottom-up only) or bit fields with 16 or 32; the pixel data
// starts inside the file, and uncompressed rows fit in it.
Status check_bmp(std::span<const unsigned char> head, std::uint64_t file_size,
                 const std::string& where) {
    const auto le16 = [&](std::size_t at) {
        return static_cast<std::uint32_t>(head[at] | head[at + 1] << 8);
    };
    const auto le32 = [&](std::size_t at) { return le16(at) | le16(at + 2) << 16; };
    const auto bad = [&](const std::string& why) {
        return make_error(ErrorCode::ParseError, where + ": BMP header: " + why);
    };
    if (head.size() < 26) {
        return bad("truncated");
    }
    const std::uint32_t offset = le32(10);
    const std::uint32_t header = le32(14);
    std::int64_t width = 0, height = 0;
    std::uint32_t planes = 0, bpp = 0, compression = 0;
    if (header == 12) {
        width = le16(18);
        height = le16(20);
        planes = le16(22);
        bpp = le16(24);
    } else if (header == 40 || header == 52 || header == 56 || header == 108 || header == 124) {
        if (head.size() < 34) {
            return bad("truncated");
        }
        width = static_cast<std::int32_t>(le32(18));
        height = static_cast<std::int32_t>(le32(22));
        planes = le16(26);
        bpp = le16(28);
        compression = le32(30);
    } else {
        return bad("header size " + std::to_string(header) +
                   " is not one of 12, 40, 52, 56, 108, 124");
    }
    if (width <= 0 || height == 0 || planes != 1) {
        return bad("width " + std::to_string(width) + ", height " + std::to_string(height) +
                   ", planes " + std::to_string(planes));
    }
    if (bpp != 1 && bpp != 4 && bpp != 8 && bpp != 16 && bpp != 24 && bpp != 32) {
        return bad(std::to_string(bpp) + " bits per pixel");
    }
    const bool ok = compression == 0 || (compression == 1 && bpp == 8 && height > 0) ||
                    (compression == 2 && bpp == 4 && height > 0) ||
                    (compression == 3 && (bpp == 16 || bpp == 32));
    if (!ok) {
        return bad(
            "compression " + std::to_string(compression) + " with " + std::to_string(bpp) +
            " bits per pixel (texel reads none, RLE8 at 8, RLE4 at 4, bit fields at 16 or 32)");
    }
    if (offset >= file_size) {
        return bad("pixel data offset " + std::to_string(offset) + " is beyond the file (" +
                   std::to_string(file_size) + " bytes)");
    }
    if (compression == 0 || compression == 3) {
        const std::uint64_t row = (static_cast<std::uint64_t>(width) * bpp + 31) / 32 * 4;
        const std::uint64_t rows = static_cast<std::uint64_t>(height < 0 ? -height : height);
        if (row * rows > file_size - offset) {
            return bad(std::to_string(rows) + " rows of " + std::to_string(row) +
                       " bytes do not fit in the file (" + std::to_string(file_size - offset) +
                       " bytes after the header)");
        }
    }
    return ok_status();
}

// The header checks made before OpenImageIO's reader sees a file (from its first 64 bytes
// and its size): BMP's layout, WebP's texels per byte.
bool has_header_check(FileFormat format) {
    return format == FileFormat::Bmp || format == FileFormat::WebP;
}
Status check_header(FileFormat format, std::span<const unsigned char> head, std::uint64_t file_size,
                    const std::string& where) {
    return format == FileFormat::Bmp ? check_bmp(head, file_size, where)
                                     : check_webp(head, file_size, where);
}
}  // namespace

Result<Image> load_image(const fs::path& path, std::uint32_t max_dimension,
                         bool* associated_alpha) {
    // Nothing a reader throws escapes: a file that starts like a GIF and goes on with
    // garbage made OpenImageIO throw std::length_error.
    try {
        return read_image(path, max_dimension, associated_alpha);
    } catch (const std::bad_alloc&) {
        return make_error(
            ErrorCode::InvalidArgument,
            path.string() + ": cannot read image: it needs more memory than there is");
    } catch (const std::exception& e) {
        return make_error(
            ErrorCode::ParseError,
            path.string() + ": cannot read image: its decoder failed (" + e.what() + ")");
    }
}

Result<FileFormat> sniff_file(const fs::path& path) {
    TEXEL_TRY(check_input_file(path));
    return sniff_format(file_head(path), lower_extension(path), path.string());
}

const char* format_reader_name(FileFormat format) {
    switch (format) {
        case FileFormat::Png:
            return "png";
        case FileFormat::Jpeg:
            return "jpeg";
        case FileFormat::Ktx2:
            return "ktx2";
        case FileFormat::Bmp:
            return "bmp";
        case FileFormat::RadianceHdr:
            return "hdr";
        case FileFormat::OpenExr:
            return "openexr";
        case FileFormat::WebP:
            return "webp";
        case FileFormat::Targa:
            return "targa";
    }
    return "unknown";
}

std::vector<unsigned char> file_head(const fs::path& path, std::size_t n) {
    std::vector<unsigned char> head(n);
    std::ifstream in(path, std::ios::binary);
    in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
    return head;
}

namespace {

Result<Image> read_image(const fs::path& path, std::uint32_t max_dimension,
                         bool* associated_alpha) {
    // Only a regular file of a bounded size: a device (/dev/zero) or FIFO would keep a
    // reader waiting for ever, a directory is no image.
    auto format = sniff_file(path);
    TEXEL_TRY(format);
    if (*format == FileFormat::Ktx2 || *format == FileFormat::Png || *format == FileFormat::Jpeg) {
        auto bytes = read_input_file(path);
        TEXEL_TRY(bytes);
        auto decoded = decode_image(*bytes, lower_extension(path), max_dimension, path.string());
        if (decoded && associated_alpha && *format != FileFormat::Ktx2) {
            *associated_alpha = false;  // PNG alpha is straight; JPEG has none
        }
        return decoded;
    }
    if (has_header_check(*format)) {
        std::error_code ec;
        const std::uint64_t size = fs::file_size(path, ec);
        TEXEL_TRY(check_header(*format, file_head(path, 64), ec ? 0 : size, path.string()));
    }
    auto plugin = oiio::api();
    TEXEL_TRY(plugin);
    return (*plugin)->read_file(path, format_reader_name(*format), max_dimension, associated_alpha);
}

}  // namespace

Result<Image> decode_image(std::span<const unsigned char> bytes, const std::string& extension,
                           std::uint32_t max_dimension, const std::string& where, bool rgba) {
    try {
        auto format =
            sniff_format(bytes.first(std::min<std::size_t>(bytes.size(), 16)), extension, where);
        TEXEL_TRY(format);
        if (*format == FileFormat::Png) {
            return codecs::read_png(bytes, max_dimension, where);
        }
        if (*format == FileFormat::Jpeg) {
            auto jpeg = codecs::read_jpeg(bytes, max_dimension, where, rgba);
            if (jpeg || jpeg.error().code != ErrorCode::Unsupported) {
                return jpeg;  // else a JPEG texel's decoder leaves to OpenImageIO (CMYK)
            }
        }
        if (*format == FileFormat::Ktx2) {  // the base level's first image, as stored
            auto ktx = read_ktx2(bytes, where, max_dimension);
            TEXEL_TRY(ktx);
            return ktx2_image(*ktx, 0, 0, 0, where);
        }
        if (has_header_check(*format)) {
            TEXEL_TRY(check_header(*format, bytes.first(std::min<std::size_t>(bytes.size(), 64)),
                                   bytes.size(), where));
        }
        auto plugin = oiio::api();
        TEXEL_TRY(plugin);
        return (*plugin)->read_memory(bytes, format_reader_name(*format), max_dimension, where);
    } catch (const std::bad_alloc&) {
        return make_error(ErrorCode::InvalidArgument,
                          where + ": cannot read image: it needs more memory than there is");
    } catch (const std::exception& e) {
        return make_error(ErrorCode::ParseError,
                          where + ": cannot read image: its decoder failed (" + e.what() + ")");
    }
}

}  // namespace texel::image
