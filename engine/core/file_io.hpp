#pragma once
// Whole-file writes that never leave a partial file: the bytes go to a temporary file in
// the same folder, which is renamed over the destination only after a complete write.
// Input files are checked before anything reads them: only regular files, of a bounded
// size (a directory, FIFO or device would hang a reader or make it allocate without end).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace texel {

// Creates missing parent folders when `create_parents` is set.
Status write_file_atomic(const std::filesystem::path& path, std::span<const std::byte> bytes,
                         bool create_parents = false);
Status write_file_atomic(const std::filesystem::path& path, std::string_view text,
                         bool create_parents = false);
// The bytes `write` puts into the stream (large payloads written piece by piece).
Status write_file_atomic(const std::filesystem::path& path,
                         const std::function<void(std::ostream&)>& write,
                         bool create_parents = false);

// The most bytes texel reads from one input file.
inline constexpr std::uint64_t kMaxInputFileBytes = 4ull << 30;

// `path` exists and is a regular file (after following symlinks) of at most `max_bytes`:
// otherwise an error naming the file and what it is ("a directory", "a FIFO", ...).
Status check_input_file(const std::filesystem::path& path,
                        std::uint64_t max_bytes = kMaxInputFileBytes);
// The whole file, after check_input_file.
Result<std::vector<unsigned char>> read_input_file(const std::filesystem::path& path,
                                                   std::uint64_t max_bytes = kMaxInputFileBytes);

// The deepest nesting of arrays and objects in JSON text (strings skipped), scanned
// without parsing: recursive parsers are refused text deeper than they can take.
std::size_t json_nesting_depth(std::string_view text);

// The temporary name used beside `path`: ".<stem>.tmp<pid><extension>" (the extension is
// kept so tools that pick a format from it still work).
std::filesystem::path temporary_path_for(const std::filesystem::path& path);

}  // namespace texel
