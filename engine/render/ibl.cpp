#include "render/ibl.hpp"

#include <iterator>

#include "render/brdf_table.inc"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/file_io.hpp"
#include "core/hash.hpp"
#include "core/timer.hpp"
#include "image/mip.hpp"
#include "math/environment_math.hpp"

namespace texel::render {
namespace {

constexpr char kMagic[8] = {'t', 'e', 'x', 'e', 'l', 'I', 'B', 'L'};
constexpr std::uint32_t kVersion = 5;  // bump when the prefilter, the table or the format change
enum : std::uint32_t { kKindPrefilter = 1, kKindBrdf = 2 };

class Writer {
public:
    // Grown, then copied into: GCC 12 reports a false -Wstringop-overflow for a range
    // insert into a vector that may be empty.
    template <typename T>
    void put(const T& v) {
        put_bytes(std::span<const std::byte>(reinterpret_cast<const std::byte*>(&v), sizeof(T)));
    }
    void put_bytes(std::span<const std::byte> b) {
        if (b.empty()) {
            return;
        }
        const std::size_t at = bytes.size();
        bytes.resize(at + b.size());
        std::memcpy(bytes.data() + at, b.data(), b.size());
    }
    std::vector<std::byte> bytes;
};

class Reader {
public:
    explicit Reader(std::span<const unsigned char> b) : m_bytes(b) {}
    template <typename T>
    bool get(T& v) {
        if (m_bytes.size() - m_at < sizeof(T)) {
            return false;
        }
        std::memcpy(&v, m_bytes.data() + m_at, sizeof(T));
        m_at += sizeof(T);
        return true;
    }
    bool get_bytes(std::byte* out, std::size_t n) {
        if (m_bytes.size() - m_at < n) {
            return false;
        }
        std::memcpy(out, m_bytes.data() + m_at, n);
        m_at += n;
        return true;
    }
    std::size_t left() const { return m_bytes.size() - m_at; }

private:
    std::span<const unsigned char> m_bytes;
    std::size_t m_at = 0;
};

// magic, version, kind, key, payload size, payload, FNV-1a of the payload.
Status write_container(const std::filesystem::path& file, std::uint32_t kind, std::uint64_t key,
                       const std::vector<std::byte>& payload) {
    Writer w;
    w.put(kMagic);
    w.put(kVersion);
    w.put(kind);
    w.put(key);
    w.put(static_cast<std::uint64_t>(payload.size()));
    w.put_bytes(payload);
    w.put(hash_bytes(payload.data(), payload.size()));
    return write_file_atomic(file, w.bytes, true);
}

Result<std::vector<unsigned char>> read_container(const std::filesystem::path& file,
                                                  std::uint32_t kind, std::uint64_t key) {
    auto bytes = read_input_file(file, 1ull << 30);
    TEXEL_TRY(bytes);
    Reader r(*bytes);
    char magic[8];
    std::uint32_t version = 0, got_kind = 0;
    std::uint64_t got_key = 0, size = 0;
    auto corrupt = [&](const std::string& why) {
        return make_error(ErrorCode::ParseError, file.string() + ": " + why);
    };
    if (!r.get(magic) || std::memcmp(magic, kMagic, sizeof magic) != 0) {
        return corrupt("not a texel IBL cache file");
    }
    if (!r.get(version) || version != kVersion || !r.get(got_kind) || got_kind != kind) {
        return corrupt("made by another texel version");
    }
    if (!r.get(got_key) || got_key != key) {
        return corrupt("made for another environment or settings");
    }
    if (!r.get(size) || r.left() != size + sizeof(std::uint64_t)) {
        return corrupt("truncated (payload size does not match the file)");
    }
    std::vector<unsigned char> payload(size);
    r.get_bytes(reinterpret_cast<std::byte*>(payload.data()), size);
    std::uint64_t checksum = 0;
    r.get(checksum);
    if (checksum != hash_bytes(payload.data(), payload.size())) {
        return corrupt("checksum mismatch (corrupt)");
    }
    return payload;
}

void hash_image(Hasher& h, const image::Image& img) {
    h.value(img.width());
    h.value(img.height());
    h.value(img.channels());
    h.value(static_cast<std::uint32_t>(img.type()));
    h.words(img.data(), img.size_bytes());
}

}  // namespace

std::uint32_t prefilter_levels(std::uint32_t size) {
    const auto full = static_cast<std::uint32_t>(std::bit_width(std::max(size, 1u)));
    return std::max(full, 3u) - 2u;  // down to 4^2
}

float prefilter_level_roughness(std::uint32_t level, std::uint32_t levels,
                                RoughnessLevels spacing) {
    if (levels <= 1) {
        return 1.0f;
    }
    const double t = static_cast<double>(level) / (levels - 1);
    switch (spacing) {
        case RoughnessLevels::Quadratic:
            return static_cast<float>(1.0 - std::sqrt(std::max(0.0, 1.0 - t)));
        case RoughnessLevels::Linear:
            return static_cast<float>(t);
        case RoughnessLevels::Resolved:
            break;
    }
    if (level == 0 || level + 1 >= levels) {
        return level == 0 ? 0.0f : 1.0f;
    }
    // alpha_k = kLobeTexels * (2 / side_k), side_k = 4 * 2^(L - 1 - k); roughness = sqrt(alpha).
    const double side = std::ldexp(4.0, static_cast<int>(levels - 1 - level));
    return static_cast<float>(std::min(1.0, std::sqrt(kLobeTexels * 2.0 / side)));
}

float prefilter_lod(float roughness, std::uint32_t levels, RoughnessLevels spacing) {
    const double r = std::clamp(static_cast<double>(roughness), 0.0, 1.0);
    if (levels <= 1) {
        return 0.0f;
    }
    const double last = levels - 1.0;
    switch (spacing) {
        case RoughnessLevels::Quadratic:
            return static_cast<float>(last * r * (2.0 - r));
        case RoughnessLevels::Linear:
            return static_cast<float>(last * r);
        case RoughnessLevels::Resolved:
            break;
    }
    if (levels == 2) {
        return static_cast<float>(r);
    }
    // Linear up to level 1, then two levels per doubling of roughness (one per doubling of
    // alpha, as the face side halves), then linear to roughness 1 at the last level.
    const double r1 = prefilter_level_roughness(1, levels, spacing);
    const double rl = prefilter_level_roughness(levels - 2, levels, spacing);
    if (r <= r1) {
        return static_cast<float>(r / r1);
    }
    if (r <= rl) {
        return static_cast<float>(1.0 + 2.0 * std::log2(r / r1));
    }
    return static_cast<float>(last - 1.0 + (r - rl) / (1.0 - rl));
}

std::vector<double> clamp_losses(const IblData& data) {
    std::vector<double> lost(data.levels, 0.0);
    for (std::uint32_t level = 0; level < data.levels; ++level) {
        double kept = 0.0, removed = 0.0;
        for (std::uint32_t f = 0; f < 6; ++f) {
            const image::Image& img = data.prefiltered[level * 6 + f];
            const std::uint32_t n = img.width();
            for (std::uint32_t y = 0; y < n; ++y) {
                for (std::uint32_t x = 0; x < n; ++x) {
                    // dOmega of a face texel ~ (2/n)^2 / (1 + s^2 + t^2)^(3/2).
                    const double s = 2.0 * (x + 0.5) / n - 1.0, t = 2.0 * (y + 0.5) / n - 1.0;
                    const double w = 1.0 / std::pow(1.0 + s * s + t * t, 1.5);
                    kept += w * (0.2126 * img.get(x, y, 0) + 0.7152 * img.get(x, y, 1) +
                                 0.0722 * img.get(x, y, 2));
                    removed += w * img.get(x, y, 3);
                }
            }
        }
        lost[level] = kept + removed > 0.0 ? removed / (kept + removed) : 0.0;
    }
    return lost;
}

std::uint64_t ibl_key(const scene::Environment& env, const IblSettings& settings) {
    Hasher h;
    h.string("texel ibl");
    h.value(kVersion);
    if (env.image) {
        const image::EnvironmentImage& e = *env.image;
        h.value(static_cast<std::uint32_t>(e.layout));
        if (e.layout == image::EnvironmentLayout::Equirect) {
            hash_image(h, e.equirect);
        } else {
            for (const image::Image& f : e.faces) {
                hash_image(h, f);
            }
            for (const auto& level : e.stored_mips) {  // the cube the prefilter reads
                for (const image::Image& f : level) {
                    hash_image(h, f);
                }
            }
        }
    }
    const float floats[] = {env.rotation_deg, env.intensity, settings.clamp};
    h.bytes(floats, sizeof floats);
    h.value(env.resolved_face_size());
    h.value(settings.samples);
    h.value(settings.size);
    h.bytes(math::kShWindow.data(), sizeof(double) * math::kShWindow.size());
    return h.digest();
}

std::filesystem::path ibl_cache_file(const std::filesystem::path& cache_dir, std::uint64_t key) {
    Hasher h;
    h.value(key);
    return cache_dir / "ibl" / (h.hex() + ".ibl");
}

Status write_ibl_cache(const std::filesystem::path& file, std::uint64_t key, const IblData& data) {
    Writer w;
    w.put(data.size);
    w.put(data.levels);
    for (const glm::dvec3& c : data.sh) {
        w.put(c);
    }
    w.put(data.window_strength);
    w.put(data.mean_luminance);
    w.put(data.clamp_luminance);
    for (std::uint32_t level = 0; level < data.levels; ++level) {
        w.put(data.lost_fraction.at(level));
    }
    for (const image::Image& img : data.prefiltered) {
        w.put_bytes(img.bytes());
    }
    for (const image::Image& img : data.irradiance) {
        w.put_bytes(img.bytes());
    }
    return write_container(file, kKindPrefilter, key, w.bytes);
}

Result<IblData> read_ibl_cache(const std::filesystem::path& file, std::uint64_t key) {
    auto payload = read_container(file, kKindPrefilter, key);
    TEXEL_TRY(payload);
    Reader r(*payload);
    IblData d;
    auto corrupt = [&]() {
        return make_error(ErrorCode::ParseError, file.string() + ": inconsistent contents");
    };
    if (!r.get(d.size) || !r.get(d.levels) || d.size == 0 || d.size > 4096 ||
        d.levels != prefilter_levels(d.size)) {
        return corrupt();
    }
    for (glm::dvec3& c : d.sh) {
        if (!r.get(c)) {
            return corrupt();
        }
    }
    d.lost_fraction.resize(d.levels);
    if (!r.get(d.window_strength) || !r.get(d.mean_luminance) || !r.get(d.clamp_luminance)) {
        return corrupt();
    }
    for (double& l : d.lost_fraction) {
        if (!r.get(l)) {
            return corrupt();
        }
    }
    for (std::uint32_t level = 0; level < d.levels; ++level) {
        const std::uint32_t side = image::mip_extent(d.size, level);
        for (std::uint32_t f = 0; f < 6; ++f) {
            image::Image img(side, side, 4, image::PixelType::F16);
            if (!r.get_bytes(img.data(), img.size_bytes())) {
                return corrupt();
            }
            d.prefiltered.push_back(std::move(img));
        }
    }
    for (std::uint32_t f = 0; f < 6; ++f) {
        image::Image img(kIrradianceSize, kIrradianceSize, 4, image::PixelType::F16);
        if (!r.get_bytes(img.data(), img.size_bytes())) {
            return corrupt();
        }
        d.irradiance.push_back(std::move(img));
    }
    if (r.left() != 0) {
        return corrupt();
    }
    return d;
}

BrdfTableLoad load_brdf_table() {
    Timer timer;
    static_assert(kBakedBrdfSize == kBrdfTableSize && kBakedBrdfSamples == kBrdfTableSamples,
                  "the build computes the table with the sizes ibl.hpp names");
    static_assert(std::size(kBakedBrdf) == 2u * kBrdfTableSize * kBrdfTableSize);
    BrdfTableLoad out;
    out.table.size = kBrdfTableSize;
    out.table.values.resize(static_cast<std::size_t>(kBrdfTableSize) * kBrdfTableSize);
    for (std::size_t i = 0; i < out.table.values.size(); ++i) {
        out.table.values[i] = {kBakedBrdf[2 * i], kBakedBrdf[2 * i + 1]};
    }
    out.ms = timer.elapsed_ms();
    return out;
}

}  // namespace texel::render
