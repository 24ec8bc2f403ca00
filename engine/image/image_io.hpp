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
// PNG takes U8 images (values are written as they are: callers pass sRGB-encoded data);
// EXR takes F16 or F32 images holding linear values.
Status save_image(const std::filesystem::path& path, const Image& image);

// Reads any format OpenImageIO knows. 8-bit files stay U8; everything else becomes F32.
Result<Image> load_image(const std::filesystem::path& path);

}  // namespace texel::image
