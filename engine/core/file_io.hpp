#pragma once
// Whole-file writes that never leave a partial file: the bytes go to a temporary file in
// the same folder, which is renamed over the destination only after a complete write.

#include <filesystem>
#include <span>
#include <string_view>

#include "core/result.hpp"

namespace texel {

// Creates missing parent folders when `create_parents` is set.
Status write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes,
                         bool create_parents = false);
Status write_file_atomic(const std::filesystem::path& path, std::string_view text,
                         bool create_parents = false);

// The temporary name used beside `path`: ".<stem>.tmp<pid><extension>" (the extension is
// kept so tools that pick a format from it still work).
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

}  // namespace texel
