#pragma once
// Reading and writing image files through OpenImageIO.

#include <filesystem>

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
// data); EXR takes F16 or F32 images holding linear values.
Status save_image(const std::filesystem::path& path, const Image& image);

// Reads any format OpenImageIO knows, keeping the stored type: 8-bit -> U8, 16-bit -> U16,
// half -> F16, everything else (float, 32-bit integers, ...) -> F32. 1 to 4 channels.
// Sides above `max_dimension` are refused from the header, before any pixel is read (so an
// absurd size in a corrupt file cannot exhaust memory).
Result<Image> load_image(const std::filesystem::path& path, std::uint32_t max_dimension = 65536);

}  // namespace texel::image
