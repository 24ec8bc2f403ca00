#pragma once
// Reading and writing image files: PNG and JPEG with libpng and libjpeg, every other
// format through OpenImageIO (loaded on first use, image/oiio_api.hpp).

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"

namespace texel::image {

enum class FileKind { Png, Exr };

// The output kind for a path, from its extension (.png, .exr; case-insensitive), or an
// error naming the path when the extension is neither.
Result<FileKind> output_kind(const std::filesystem::path& path);

// Checks, before any work is done, that `path` can be written: a known extension and an
// existing, writable parent folder. Does not create anything.
Status check_writable(const std::filesystem::path& path);

// Writes atomically: the image goes to a temporary file beside `path` which is renamed over
// `path` only when the write succeeded, so a failure never leaves a partial or stale file.
// PNG takes U8 or U16 images (values are written as they are: callers pass sRGB-encoded
// data, with straight alpha when there is an alpha channel); EXR takes F16 or F32 images
// holding linear values (with associated alpha, EXR's convention).
Status save_image(const std::filesystem::path& path, const Image& image);

// Reads any format OpenImageIO knows, keeping the stored type: 8-bit -> U8, 16-bit -> U16,
// half -> F16, everything else (float, 32-bit integers, ...) -> F32. 1 to 4 channels.
// Sides above `max_dimension` are refused from the header, before any pixel is read (so an
// absurd size in a corrupt file cannot exhaust memory).
// Alpha: values come back as the file stores them, never premultiplied on the way (PNG,
// TGA, TIFF, BMP hold straight alpha). `associated_alpha`, when given, is set true for a
// file whose colour is premultiplied by its alpha (EXR, by that format's convention).
Result<Image> load_image(const std::filesystem::path& path, std::uint32_t max_dimension = 65536,
                         bool* associated_alpha = nullptr);

// The formats texel reads. The one place a file's format is decided is sniff_format: from
// its first bytes (16 are enough) and, for TGA, which has no signature, its extension. Any
// other format is an error naming it where it can ("a GIF image: not a format texel reads
// (PNG, JPEG, TGA, BMP, Radiance HDR, OpenEXR, WebP, KTX2)"): OpenImageIO's other readers
// are never handed untrusted bytes.
enum class FileFormat : std::uint8_t { Png, Jpeg, Ktx2, Bmp, RadianceHdr, OpenExr, WebP, Targa };
Result<FileFormat> sniff_format(std::span<const unsigned char> head, const std::string& extension,
                                const std::string& where);
// A file's format (sniff_format of its head, its lower-case extension); only a regular file
// is opened (check_input_file), so a FIFO or device never blocks the look.
Result<FileFormat> sniff_file(const std::filesystem::path& path);
// OpenImageIO's reader name for a format it reads for texel ("bmp", "targa", "hdr",
// "openexr", "webp"); "png", "jpeg", "ktx2" for texel's own decoders.
const char* format_reader_name(FileFormat format);

// The first `n` bytes of a file (fewer when it is shorter; none when it cannot be read).
std::vector<unsigned char> file_head(const std::filesystem::path& path, std::size_t n = 16);

// An image file held in memory (a glTF buffer view or data URI), as load_image reads files,
// with straight alpha. `extension` (".png", ".ktx" ...) picks the reader for formats
// without a signature texel knows; `where` names it in messages.
// `rgba`: JPEG colour comes back as 4 channels, alpha 1 (texture loads expand to RGBA).
Result<Image> decode_image(std::span<const unsigned char> bytes, const std::string& extension,
                           std::uint32_t max_dimension, const std::string& where,
                           bool rgba = false);

}  // namespace texel::image
