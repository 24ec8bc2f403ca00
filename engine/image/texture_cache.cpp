#include "image/texture_cache.hpp"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/file_io.hpp"
#include "core/hash.hpp"
#include "image/mip.hpp"

namespace texel::image {
namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kMagic = 0x324c5854;  // "TXL2"
constexpr std::uint32_t kVersion = 2;
constexpr std::uint32_t kMaxLevels = 32;

struct Header {
    std::uint32_t magic;
    std::uint32_t version;
    std::uint64_t key;
    std::uint32_t format;
    std::uint32_t source_channels;
    std::uint32_t full_width;
    std::uint32_t full_height;
    std::uint32_t first_level;
    std::uint32_t level_count;
};
static_assert(std::has_unique_object_representations_v<Header>);

struct LevelHeader {
    std::uint32_t width;
    std::uint32_t height;
    std::uint64_t checksum;
};
static_assert(std::has_unique_object_representations_v<LevelHeader>);

std::uint64_t checksum(const void* data, std::size_t size) {
    Hasher h;
    h.words(data, size);
    return h.digest();
}

}  // namespace

std::uint64_t texture_cache_key(std::span<const unsigned char> file_bytes, TextureUsage usage,
                                bool mipmapped) {
    Hasher h;
    h.string("texel texture cache");
    h.value(kVersion);
    h.value(static_cast<std::uint32_t>(usage));
    h.value(static_cast<std::uint32_t>(mipmapped));
    h.words(file_bytes.data(), file_bytes.size());
    return h.digest();
}

TextureCache::TextureCache(fs::path dir, std::uint64_t limit_bytes)
    : m_dir(std::move(dir)), m_limit(limit_bytes) {}

fs::path TextureCache::entry_path(std::uint64_t key) const {
    static constexpr char kHex[] = "0123456789abcdef";
    std::string name(16, '0');
    for (int i = 0; i < 16; ++i) {
        name[15 - i] = kHex[(key >> (4 * i)) & 0xf];
    }
    return m_dir / (name + ".tex");
}

namespace {

// Why an entry's header cannot be read as `key`'s (a corrupt entry), or nothing.
std::optional<std::string> header_problem(const Header& h, std::uint64_t key) {
    if (h.magic != kMagic || h.version != kVersion) {
        return "not a version-" + std::to_string(kVersion) + " entry";
    }
    if (h.key != key) {
        return "holds another key";
    }
    if (h.format > static_cast<std::uint32_t>(TexelFormat::Rgba32Float) || h.level_count == 0 ||
        h.level_count > kMaxLevels || h.full_width == 0 || h.full_height == 0 ||
        h.full_width > (1u << 16) || h.full_height > (1u << 16) ||
        h.first_level + h.level_count > mip_level_count(h.full_width, h.full_height)) {
        return "header out of range";
    }
    return std::nullopt;
}

// Why the level table does not describe the header's chain in a file of `file_size` bytes
// (`texel` bytes a texel), or nothing.
std::optional<std::string> table_problem(const Header& h, const std::vector<LevelHeader>& table,
                                         std::size_t texel, std::uint64_t file_size) {
    std::uint64_t expected = sizeof h + table.size() * sizeof(LevelHeader) + sizeof(std::uint64_t);
    for (std::uint32_t i = 0; i < h.level_count; ++i) {
        const std::uint32_t level = h.first_level + i;
        if (table[i].width != mip_extent(h.full_width, level) ||
            table[i].height != mip_extent(h.full_height, level)) {
            return "level " + std::to_string(level) + " has the wrong size";
        }
        expected += static_cast<std::uint64_t>(table[i].width) * table[i].height * texel;
    }
    if (expected != file_size) {
        return "size " + std::to_string(file_size) + " where the table says " +
               std::to_string(expected);
    }
    return std::nullopt;
}

// The checksum of an entry's header and level table.
std::uint64_t header_sum(const Header& h, const std::vector<LevelHeader>& table) {
    Hasher hs;
    hs.bytes(&h, sizeof h);
    hs.bytes(table.data(), table.size() * sizeof(LevelHeader));
    return hs.digest();
}

// Where the table's level `index` begins in the file (`texel` bytes a texel).
std::uint64_t level_offset(const std::vector<LevelHeader>& table, std::uint32_t index,
                           std::size_t texel) {
    std::uint64_t offset =
        sizeof(Header) + table.size() * sizeof(LevelHeader) + sizeof(std::uint64_t);
    for (std::uint32_t i = 0; i < index; ++i) {
        offset += static_cast<std::uint64_t>(table[i].width) * table[i].height * texel;
    }
    return offset;
}

}  // namespace

std::optional<TextureLevels> TextureCache::load(
    std::uint64_t key, const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& pick,
    std::string* why) const {
    const fs::path path = entry_path(key);
    auto miss = [&](const std::string& what, bool corrupt) -> std::optional<TextureLevels> {
        if (corrupt) {
            std::error_code ec;
            fs::remove(path, ec);  // rebuilt by the caller's store
        }
        if (why) {
            *why = corrupt ? "corrupt: " + what : what;
        }
        return std::nullopt;
    };
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
        return miss("no entry", false);
    }
    const std::uint64_t file_size = fs::file_size(path, ec);
    std::ifstream in(path, std::ios::binary);
    if (ec || !in) {
        return miss("unreadable", false);
    }
    Header h{};
    std::vector<LevelHeader> table;
    std::uint64_t table_sum = 0;
    if (!in.read(reinterpret_cast<char*>(&h), sizeof h)) {
        return miss("shorter than its header", true);
    }
    if (auto problem = header_problem(h, key)) {
        return miss(*problem, true);
    }
    table.resize(h.level_count);
    if (!in.read(reinterpret_cast<char*>(table.data()),
                 static_cast<std::streamsize>(table.size() * sizeof(LevelHeader))) ||
        !in.read(reinterpret_cast<char*>(&table_sum), sizeof table_sum)) {
        return miss("level table truncated", true);
    }
    if (header_sum(h, table) != table_sum) {
        return miss("header checksum mismatch", true);
    }
    const PixelType type = texel_pixel_type(static_cast<TexelFormat>(h.format));
    const std::size_t texel = 4 * pixel_type_size(type);
    if (auto problem = table_problem(h, table, texel, file_size)) {
        return miss(*problem, true);
    }
    const std::uint32_t wanted = pick(h.full_width, h.full_height);
    if (wanted < h.first_level) {
        return miss("entry starts at level " + std::to_string(h.first_level) + ", level " +
                        std::to_string(wanted) + " wanted",
                    false);
    }
    const std::uint32_t skip = std::min(wanted - h.first_level, h.level_count - 1);
    in.seekg(static_cast<std::streamoff>(level_offset(table, skip, texel)));
    TextureLevels out;
    out.format = static_cast<TexelFormat>(h.format);
    out.source_channels = h.source_channels;
    out.full_width = h.full_width;
    out.full_height = h.full_height;
    out.first_level = h.first_level + skip;
    for (std::uint32_t i = skip; i < h.level_count; ++i) {
        Image img = Image::uninitialized(table[i].width, table[i].height, 4, type);
        if (!in.read(reinterpret_cast<char*>(img.data()),
                     static_cast<std::streamsize>(img.size_bytes()))) {
            return miss("level " + std::to_string(h.first_level + i) + " truncated", true);
        }
        if (checksum(img.data(), img.size_bytes()) != table[i].checksum) {
            return miss("level " + std::to_string(h.first_level + i) + " checksum mismatch", true);
        }
        out.levels.push_back(std::move(img));
    }
    in.close();
    fs::last_write_time(path, fs::file_time_type::clock::now(), ec);  // last use, for eviction
    return out;
}

Status TextureCache::store(std::uint64_t key, const TextureLevels& levels) const {
    TextureLevelsView view;
    static_cast<TextureLevelsInfo&>(view) = levels;
    for (const Image& img : levels.levels) {
        view.levels.push_back(&img);
    }
    return store(key, view);
}

Status TextureCache::store(std::uint64_t key, const TextureLevelsView& levels) const {
    if (levels.levels.empty() || levels.levels.size() > kMaxLevels) {
        return make_error(ErrorCode::InvalidArgument, "texture cache: no levels to store");
    }
    const Header h{kMagic,
                   kVersion,
                   key,
                   static_cast<std::uint32_t>(levels.format),
                   levels.source_channels,
                   levels.full_width,
                   levels.full_height,
                   levels.first_level,
                   static_cast<std::uint32_t>(levels.levels.size())};
    std::vector<LevelHeader> table;
    for (const Image* img : levels.levels) {
        table.push_back({img->width(), img->height(), checksum(img->data(), img->size_bytes())});
    }
    Hasher hs;
    hs.bytes(&h, sizeof h);
    hs.bytes(table.data(), table.size() * sizeof(LevelHeader));
    const std::uint64_t table_sum = hs.digest();
    // Straight from the levels to a temporary beside the entry, renamed over it when whole.
    const fs::path path = entry_path(key);
    TEXEL_TRY(write_file_atomic(
        path,
        [&](std::ostream& out) {
            out.write(reinterpret_cast<const char*>(&h), sizeof h);
            out.write(reinterpret_cast<const char*>(table.data()),
                      static_cast<std::streamsize>(table.size() * sizeof(LevelHeader)));
            out.write(reinterpret_cast<const char*>(&table_sum), sizeof table_sum);
            for (const Image* img : levels.levels) {
                out.write(reinterpret_cast<const char*>(img->data()),
                          static_cast<std::streamsize>(img->size_bytes()));
            }
        },
        true));
    evict(path);
    return ok_status();
}

void TextureCache::evict(const fs::path& keep) const {
    struct Entry {
        fs::path path;
        fs::file_time_type used;
        std::uint64_t bytes;
    };
    std::vector<Entry> entries;
    std::uint64_t total = 0;
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(m_dir, ec)) {
        std::error_code ec2;
        if (e.path().extension() != ".tex" || !e.is_regular_file(ec2)) {
            continue;
        }
        const std::uint64_t bytes = e.file_size(ec2);
        entries.push_back({e.path(), e.last_write_time(ec2), bytes});
        total += bytes;
    }
    std::sort(entries.begin(), entries.end(),
              [](const Entry& a, const Entry& b) { return a.used < b.used; });
    for (const Entry& e : entries) {
        if (total <= m_limit) {
            break;
        }
        if (e.path == keep) {
            continue;
        }
        if (fs::remove(e.path, ec)) {
            total -= e.bytes;
        }
    }
}

}  // namespace texel::image
