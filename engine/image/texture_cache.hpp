#pragma once
// On-disk cache of decoded textures: the pixels a file decodes to, converted to the GPU
// format, with the CPU-made mip chain (from a chosen first level down to 1x1), so a later
// run skips the decode, the conversion and the mip generation.
//
// Entries live in `<dir>/<key>.tex`, the key hashing the file's bytes and every parameter
// that changes the pixels (use, mip chain, the entry layout version). An entry is stored
// raw (the levels as the GPU takes them) behind a header and a level table, which carry a
// checksum of their own and one per level, so a reader that needs only the coarser levels
// reads and checks only those. One that is truncated, has a flipped byte or a header that
// does not match its key is removed and rebuilt, never used. Writes are atomic (temporary file,
// then rename). After each store, the oldest entries (by last use) go until the folder is within
// its limit.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "image/image.hpp"
#include "image/texture_load.hpp"

namespace texel::image {

// What a texture's stored levels are: their format, the full chain's size and which level
// of it comes first.
struct TextureLevelsInfo {
    TexelFormat format = TexelFormat::Rgba8Srgb;
    std::uint32_t source_channels = 0;
    std::uint32_t full_width = 0;
    std::uint32_t full_height = 0;
    std::uint32_t first_level = 0;
};

// A texture's pixels from level `first_level` of its full chain on: levels[0] is that
// level (mip_extent(full_width, first_level) wide), each next one half the last.
struct TextureLevels : TextureLevelsInfo {
    std::vector<Image> levels;
};

// The same, its levels held elsewhere (a scene's texture and its mips).
struct TextureLevelsView : TextureLevelsInfo {
    std::vector<const Image*> levels;
};

// The key of a file's texture: its bytes, its use and whether it carries a mip chain.
std::uint64_t texture_cache_key(std::span<const unsigned char> file_bytes, TextureUsage usage,
                                bool mipmapped);

class TextureCache {
public:
    static constexpr std::uint64_t kDefaultLimitBytes = 2ull << 30;

    TextureCache(std::filesystem::path dir, std::uint64_t limit_bytes = kDefaultLimitBytes);

    // The entry for `key` from level pick(full width, full height) on, when it holds that
    // level: only those levels are read, each checked against its own checksum. nullopt on
    // a miss; `why` then says what was found ("no entry", "entry starts at level 2",
    // "corrupt: ..."). A corrupt entry is removed.
    std::optional<TextureLevels> load(
        std::uint64_t key, const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& pick,
        std::string* why = nullptr) const;
    // Writes the entry (replacing any), then evicts the least recently used entries beyond
    // the limit. A failure to write is reported and changes nothing else.
    Status store(std::uint64_t key, const TextureLevels& levels) const;
    Status store(std::uint64_t key, const TextureLevelsView& levels) const;

    const std::filesystem::path& dir() const { return m_dir; }
    std::uint64_t limit_bytes() const { return m_limit; }
    std::filesystem::path entry_path(std::uint64_t key) const;

private:
    void evict(const std::filesystem::path& keep) const;

    std::filesystem::path m_dir;
    std::uint64_t m_limit;
};

}  // namespace texel::image
