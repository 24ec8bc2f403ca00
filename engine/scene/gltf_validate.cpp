// glTF checks before tinygltf: the GLB container and the JSON's structure, each fault
// named by its element and what was expected.
#include "scene/gltf_validate.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "core/file_io.hpp"

namespace texel::scene::gltf {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::uint32_t read_u32(const unsigned char* p) {
    return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
           static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

std::string chunk_type_name(std::uint32_t type) {
    std::string s;
    for (int i = 0; i < 4; ++i) {
        const auto c = static_cast<char>((type >> (8 * i)) & 0xff);
        s += (c >= 0x20 && c < 0x7f) ? c : '?';
    }
    char hex[9];
    std::snprintf(hex, sizeof hex, "%08X", type);
    return "'" + s + "' (0x" + hex + ")";
}

constexpr std::uint32_t kChunkJson = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kChunkBin = 0x004E4942;   // "BIN\0"

}  // namespace

Result<GlbChunks> check_glb(std::span<const unsigned char> bytes, const std::string& file,
                            std::vector<std::string>* warnings) {
    const auto fail = [&](const std::string& what) {
        return make_error(ErrorCode::ParseError, file + ": GLB " + what);
    };
    if (bytes.size() < 12) {
        return fail("header: the file is " + std::to_string(bytes.size()) +
                    " bytes; a GLB header alone is 12");
    }
    if (std::memcmp(bytes.data(), "glTF", 4) != 0) {
        return fail("header: magic is " + chunk_type_name(read_u32(bytes.data())) +
                    ", expected 'glTF'");
    }
    const std::uint32_t version = read_u32(bytes.data() + 4);
    if (version != 2) {
        return fail("header: version " + std::to_string(version) +
                    "; texel reads GLB version 2 (glTF 2.0)");
    }
    const std::uint32_t length = read_u32(bytes.data() + 8);
    if (length != bytes.size()) {
        return fail("header: length " + std::to_string(length) + " does not match the file's " +
                    std::to_string(bytes.size()) + " bytes");
    }
    GlbChunks out;
    std::size_t at = 12;
    for (int chunk = 0; at < bytes.size(); ++chunk) {
        const std::string name =
            "chunk " + std::to_string(chunk) + " (at byte " + std::to_string(at) + ")";
        if (bytes.size() - at < 8) {
            return fail(name + ": its 8-byte header is cut off after " +
                        std::to_string(bytes.size() - at) + " bytes");
        }
        const std::uint32_t chunk_length = read_u32(bytes.data() + at);
        const std::uint32_t type = read_u32(bytes.data() + at + 4);
        if (chunk_length > bytes.size() - at - 8) {
            return fail(name + ": chunkLength " + std::to_string(chunk_length) +
                        " runs past the end of the file (" + std::to_string(bytes.size() - at - 8) +
                        " bytes left)");
        }
        if (chunk_length % 4 != 0 && warnings) {
            warnings->push_back(file + ": GLB " + name + ": chunkLength " +
                                std::to_string(chunk_length) +
                                " is not a multiple of 4 (the specification pads chunks to 4 "
                                "bytes); read as it is");
        }
        const auto* data = bytes.data() + at + 8;
        if (chunk == 0) {
            if (type != kChunkJson) {
                return fail(name + ": type " + chunk_type_name(type) +
                            ", expected 'JSON': the JSON chunk must come first");
            }
            if (chunk_length == 0) {
                return fail(name + ": the JSON chunk is empty");
            }
            out.json = {reinterpret_cast<const char*>(data), chunk_length};
        } else if (type == kChunkBin) {
            if (chunk != 1) {
                return fail(name + ": a BIN chunk may only be the second chunk");
            }
            out.bin = std::span<const unsigned char>(data, chunk_length);
        } else if (type == kChunkJson) {
            return fail(name + ": a second JSON chunk");
        } else if (warnings) {
            warnings->push_back(file + ": GLB " + name + ": unknown chunk type " +
                                chunk_type_name(type) + " skipped");
        }
        at += 8 + static_cast<std::size_t>(chunk_length);
    }
    if (out.json.empty()) {
        return fail("has no chunks: a JSON chunk must follow the header");
    }
    return out;
}

namespace {

// An integral JSON number as int64 (a float with no fraction counts, as JSON does not
// tell them apart); none for anything else.
std::optional<std::int64_t> as_integer(const json& v) {
    if (v.is_number_unsigned()) {
        const auto u = v.get<std::uint64_t>();
        if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
            return std::nullopt;
        }
        return static_cast<std::int64_t>(u);
    }
    if (v.is_number_integer()) {
        return v.get<std::int64_t>();
    }
    if (v.is_number_float()) {
        const double d = v.get<double>();
        if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) <= 9007199254740992.0) {
            return static_cast<std::int64_t>(d);
        }
    }
    return std::nullopt;
}

// A JSON value as a message shows it: short, and numbers as written.
std::string show(const json& v) {
    std::string s = v.dump();
    if (s.size() > 48) {
        s = s.substr(0, 45) + "...";
    }
    return s;
}

std::string article_type(const json& v) {
    switch (v.type()) {
        case json::value_t::object:
            return "an object";
        case json::value_t::array:
            return "an array";
        case json::value_t::string:
            return "a string";
        case json::value_t::boolean:
            return "a boolean";
        case json::value_t::null:
            return "null";
        default:
            return "a number";
    }
}

struct AttributeRule {
    const char* prefix;  // "TEXCOORD_" matches every set
    std::vector<const char*> types;
    std::vector<int> components;  // float, or normalised integer types
};

class Checker {
public:
    Checker(const json& root, std::string file, fs::path base_dir, const GlbChunks* glb,
            const std::vector<std::string>& supported, std::vector<std::string>* warnings)
        : m_root(root),
          m_glb(glb),
          m_file(std::move(file)),
          m_base_dir(std::move(base_dir)),
          m_supported(supported),
          m_warnings(warnings) {}

    Status run() {
        TEXEL_TRY(asset());
        TEXEL_TRY(extensions());
        for (const char* array :
             {"accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials",
              "meshes", "nodes", "samplers", "scenes", "skins", "textures"}) {
            TEXEL_TRY(array_of_objects(m_root, array, array));
        }
        TEXEL_TRY(buffers());
        TEXEL_TRY(buffer_views());
        TEXEL_TRY(accessors());
        TEXEL_TRY(images());
        TEXEL_TRY(samplers_and_textures());
        TEXEL_TRY(materials());
        TEXEL_TRY(variants());
        TEXEL_TRY(meshes());
        TEXEL_TRY(lights());
        TEXEL_TRY(nodes());
        TEXEL_TRY(scenes());
        return ok_status();
    }

private:
    Error fail(const std::string& where, const std::string& what) const {
        return make_error(ErrorCode::ParseError, m_file + ": " + where + ": " + what);
    }
    void warn(const std::string& where, const std::string& what) const {
        if (m_warnings) {
            m_warnings->push_back(m_file + ": " + where + ": " + what);
        }
    }
    static std::string at(const std::string& array, std::size_t i) {
        return array + "[" + std::to_string(i) + "]";
    }
    std::size_t count(const json& parent, const char* array) const {
        const auto it = parent.find(array);
        return it != parent.end() && it->is_array() ? it->size() : 0;
    }
    std::size_t count(const char* array) const { return count(m_root, array); }
    const json& items(const char* array) const {
        static const json kEmpty = json::array();
        const auto it = m_root.find(array);
        return it != m_root.end() && it->is_array() ? *it : kEmpty;
    }

    Status array_of_objects(const json& parent, const char* key, const std::string& where) const {
        const auto it = parent.find(key);
        if (it == parent.end()) {
            return ok_status();
        }
        if (!it->is_array()) {
            return fail(where, "is " + article_type(*it) + ", expected an array");
        }
        for (std::size_t i = 0; i < it->size(); ++i) {
            if (!(*it)[i].is_object()) {
                return fail(at(where, i), "is " + article_type((*it)[i]) + ", expected an object");
            }
        }
        return ok_status();
    }

    // obj[key] as an integer in [lo, hi]: none when absent (an error when `required`).
    Result<std::optional<std::int64_t>> integer(const json& obj, const char* key,
                                                const std::string& where, std::int64_t lo,
                                                std::int64_t hi, bool required = false) const {
        const auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) {
                return fail(where, "'" + std::string(key) + "' is missing");
            }
            return std::optional<std::int64_t>{};
        }
        const auto v = as_integer(*it);
        const bool integral = v || (it->is_number() && std::isfinite(it->get<double>()) &&
                                    it->get<double>() == std::floor(it->get<double>()));
        if (!integral) {
            return fail(where + "." + key, show(*it) + " is not an integer");
        }
        if (!v || *v < lo || *v > hi) {
            return fail(where + "." + key,
                        show(*it) + " is out of range: expected " +
                            (hi == std::numeric_limits<std::int64_t>::max()
                                 ? "at least " + std::to_string(lo)
                                 : std::to_string(lo) + ".." + std::to_string(hi)));
        }
        return std::optional<std::int64_t>(*v);
    }

    // obj[key] as an index into the root's `array` (or into `n` items).
    Result<std::optional<std::int64_t>> reference(const json& obj, const char* key,
                                                  const std::string& where, const char* array,
                                                  bool required = false,
                                                  std::optional<std::size_t> n = {}) const {
        const auto it = obj.find(key);
        if (it == obj.end()) {
            if (required) {
                return fail(where, "'" + std::string(key) + "' is missing");
            }
            return std::optional<std::int64_t>{};
        }
        const std::size_t size = n ? *n : count(array);
        const auto v = as_integer(*it);
        if (!v || *v < 0) {
            return fail(where + "." + key,
                        show(*it) + " is not an index into " + array + " (an integer from 0)");
        }
        if (static_cast<std::uint64_t>(*v) >= size) {
            return fail(where + "." + key, std::string(array) + "[" + std::to_string(*v) +
                                               "] does not exist (the file has " +
                                               std::to_string(size) + ")");
        }
        return std::optional<std::int64_t>(*v);
    }

    Status member_in(const json& obj, const char* key, const std::string& where,
                     const std::vector<std::int64_t>& allowed, const char* meaning) const {
        const auto it = obj.find(key);
        if (it == obj.end()) {
            return ok_status();
        }
        const auto v = as_integer(*it);
        if (!v || std::find(allowed.begin(), allowed.end(), *v) == allowed.end()) {
            std::string list;
            for (std::int64_t a : allowed) {
                list += (list.empty() ? "" : ", ") + std::to_string(a);
            }
            return fail(where + "." + key,
                        show(*it) + " is not a " + meaning + " (one of " + list + ")");
        }
        return ok_status();
    }

    // obj[key] as an array of finite numbers whose length is one of `lengths`.
    Status numbers(const json& obj, const char* key, const std::string& where,
                   std::initializer_list<std::size_t> lengths) const {
        const auto it = obj.find(key);
        if (it == obj.end()) {
            return ok_status();
        }
        const std::string name = where + "." + key;
        if (!it->is_array()) {
            return fail(name, "is " + article_type(*it) + ", expected an array of numbers");
        }
        if (std::find(lengths.begin(), lengths.end(), it->size()) == lengths.end()) {
            std::string list;
            for (std::size_t l : lengths) {
                list += (list.empty() ? "" : " or ") + std::to_string(l);
            }
            return fail(name, "has " + std::to_string(it->size()) + " numbers, expected " + list);
        }
        for (std::size_t i = 0; i < it->size(); ++i) {
            if (!(*it)[i].is_number() || !std::isfinite((*it)[i].get<double>())) {
                return fail(name + "[" + std::to_string(i) + "]",
                            show((*it)[i]) + " is not a finite number");
            }
        }
        return ok_status();
    }

    Status asset() const {
        const auto it = m_root.find("asset");
        if (it == m_root.end() || !it->is_object()) {
            return fail("asset", it == m_root.end()
                                     ? "is missing (every glTF file has one)"
                                     : "is " + article_type(*it) + ", expected an object");
        }
        const auto version_of = [&](const char* key) -> Result<std::optional<std::pair<int, int>>> {
            const auto v = it->find(key);
            if (v == it->end()) {
                return std::optional<std::pair<int, int>>{};
            }
            int major = 0, minor = 0;
            char tail = 0;
            if (!v->is_string() ||
                std::sscanf(v->get<std::string>().c_str(), "%d.%d%c", &major, &minor, &tail) != 2 ||
                major < 0 || minor < 0) {
                return fail(std::string("asset.") + key,
                            show(*v) + " is not a version \"MAJOR.MINOR\"");
            }
            return std::optional<std::pair<int, int>>(std::pair{major, minor});
        };
        auto version = version_of("version");
        TEXEL_TRY(version);
        if (!*version) {
            return fail("asset", "'version' is missing");
        }
        if ((*version)->first != 2) {
            return fail("asset.version",
                        "\"" + it->at("version").get<std::string>() + "\": texel reads glTF 2.x");
        }
        auto min_version = version_of("minVersion");
        TEXEL_TRY(min_version);
        if (*min_version && **min_version > std::pair{2, 0}) {
            return fail("asset.minVersion", "\"" + it->at("minVersion").get<std::string>() +
                                                "\": texel reads glTF 2.0 files");
        }
        return ok_status();
    }

    Status extensions() const {
        std::vector<std::string> used;
        for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
            const auto it = m_root.find(key);
            if (it == m_root.end()) {
                continue;
            }
            if (!it->is_array()) {
                return fail(key, "is " + article_type(*it) + ", expected an array of names");
            }
            for (std::size_t i = 0; i < it->size(); ++i) {
                if (!(*it)[i].is_string()) {
                    return fail(at(key, i), show((*it)[i]) + " is not an extension name");
                }
            }
        }
        if (const auto it = m_root.find("extensionsUsed"); it != m_root.end()) {
            used = it->get<std::vector<std::string>>();
        }
        // Reported first, by name: every later check would be about data texel cannot read.
        if (const auto it = m_root.find("extensionsRequired"); it != m_root.end()) {
            for (const std::string& ext : it->get<std::vector<std::string>>()) {
                if (std::find(m_supported.begin(), m_supported.end(), ext) == m_supported.end()) {
                    return make_error(ErrorCode::Unsupported,
                                      m_file + ": extensionsRequired lists " + ext +
                                          ", which texel does not support");
                }
                if (std::find(used.begin(), used.end(), ext) == used.end()) {
                    warn("extensionsRequired", ext + " is not also in extensionsUsed");
                }
            }
        }
        return ok_status();
    }

    // A uri member: a data: URI (its decoded size returned), or a relative path to a
    // regular file under the glTF's folder (its size returned).
    Result<std::optional<std::uint64_t>> uri(const json& obj, const std::string& where) const {
        const auto it = obj.find("uri");
        if (it == obj.end()) {
            return std::optional<std::uint64_t>{};
        }
        if (!it->is_string() || it->get<std::string>().empty()) {
            return fail(where + ".uri", show(*it) + " is not a URI");
        }
        const std::string u = it->get<std::string>();
        if (u.rfind("data:", 0) == 0) {
            const std::size_t comma = u.find(',');
            if (comma == std::string::npos || comma < 12 ||
                u.compare(comma - 7, 7, ";base64") != 0) {
                return fail(where + ".uri",
                            "a data: URI texel reads is base64 (data:...;base64,...)");
            }
            std::size_t n = u.size() - comma - 1;
            std::size_t pad = 0;
            while (pad < 2 && n > pad && u[u.size() - 1 - pad] == '=') {
                ++pad;
            }
            return std::optional<std::uint64_t>(n / 4 * 3 + (n % 4 ? n % 4 - 1 : 0) -
                                                (n % 4 ? 0 : pad));
        }
        const std::size_t colon = u.find(':');
        if (colon != std::string::npos && colon > 1 && u.find('/') > colon) {
            return fail(where + ".uri", "\"" + u.substr(0, 60) +
                                            "\": texel reads relative paths and data: URIs, "
                                            "not " +
                                            u.substr(0, colon) + ": URIs");
        }
        if (!u.empty() && (u[0] == '/' || u[0] == '\\')) {
            return fail(where + ".uri", "\"" + u.substr(0, 60) +
                                            "\" is an absolute path; texel reads paths relative "
                                            "to the glTF file's folder");
        }
        // glTF URIs are percent-encoded; the file is looked up decoded, as tinygltf does.
        std::string path;
        for (std::size_t i = 0; i < u.size(); ++i) {
            if (u[i] == '%' && i + 2 < u.size() &&
                std::isxdigit(static_cast<unsigned char>(u[i + 1])) &&
                std::isxdigit(static_cast<unsigned char>(u[i + 2]))) {
                path += static_cast<char>(std::stoi(u.substr(i + 1, 2), nullptr, 16));
                i += 2;
            } else {
                path += u[i];
            }
        }
        fs::path file = m_base_dir / path;
        std::error_code ec;
        if (!fs::exists(file, ec) && fs::exists(m_base_dir / u, ec)) {
            file = m_base_dir / u;  // a name with a literal '%'
        }
        if (!fs::exists(file, ec)) {
            return fail(where + ".uri",
                        "\"" + u.substr(0, 60) + "\": file not found (" + file.string() + ")");
        }
        if (auto regular = check_input_file(file); !regular) {
            return fail(where + ".uri", "\"" + u.substr(0, 60) + "\": " + regular.error().message);
        }
        return std::optional<std::uint64_t>(fs::file_size(file, ec));
    }

    Status buffers() {
        const json& list = items("buffers");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = at("buffers", i);
            auto length = integer(list[i], "byteLength", where, 1,
                                  std::numeric_limits<std::int64_t>::max(), true);
            TEXEL_TRY(length);
            m_buffer_lengths.push_back(static_cast<std::uint64_t>(**length));
            auto present = uri(list[i], where);
            TEXEL_TRY(present);
            std::string source;
            m_fallback_buffers.push_back(!*present && is_meshopt_fallback(list[i]));
            if (m_fallback_buffers.back()) {
                continue;  // no data: only EXT_meshopt_compression views point into it
            }
            if (!*present) {
                if (i != 0 || !m_glb || !m_glb->bin) {
                    return fail(where, !m_glb   ? "has no uri (only a .glb's buffers[0] may "
                                                  "leave it out)"
                                       : i != 0 ? "has no uri; only buffers[0] may use the "
                                                  "GLB BIN chunk"
                                                : "has no uri, and the GLB has no BIN chunk");
                }
                present = std::optional<std::uint64_t>(m_glb->bin->size());
                source = "the GLB BIN chunk";
            } else {
                source = "its uri";
            }
            if (**present < m_buffer_lengths.back()) {
                return fail(where, "byteLength " + std::to_string(m_buffer_lengths.back()) +
                                       ", but " + source + " holds " + std::to_string(**present) +
                                       " bytes");
            }
        }
        return ok_status();
    }

    Status buffer_views() {
        const json& list = items("bufferViews");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = at("bufferViews", i);
            auto buffer = reference(list[i], "buffer", where, "buffers", true);
            TEXEL_TRY(buffer);
            constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
            auto offset = integer(list[i], "byteOffset", where, 0, kMax);
            TEXEL_TRY(offset);
            auto length = integer(list[i], "byteLength", where, 1, kMax, true);
            TEXEL_TRY(length);
            auto stride = integer(list[i], "byteStride", where, 4, 252);
            TEXEL_TRY(stride);
            if (*stride && **stride % 4 != 0) {
                return fail(where + ".byteStride",
                            std::to_string(**stride) + " is not a multiple of 4");
            }
            TEXEL_TRY(member_in(list[i], "target", where, {34962, 34963}, "buffer-view target"));
            const auto begin = static_cast<std::uint64_t>(offset->value_or(0));
            const auto bytes = static_cast<std::uint64_t>(**length);
            const bool compressed = extension(list[i], "EXT_meshopt_compression") != nullptr;
            if (compressed) {
                TEXEL_TRY(meshopt_view(list[i], where, bytes));
            } else if (m_fallback_buffers[static_cast<std::size_t>(**buffer)]) {
                return fail(where, "points into buffers[" + std::to_string(**buffer) +
                                       "], an EXT_meshopt_compression fallback buffer with no "
                                       "data, without EXT_meshopt_compression of its own");
            }
            const std::uint64_t size = m_buffer_lengths[static_cast<std::size_t>(**buffer)];
            if (begin > size || bytes > size - begin) {
                return fail(where, "byteOffset " + std::to_string(begin) + " + byteLength " +
                                       std::to_string(bytes) + " lies beyond buffers[" +
                                       std::to_string(**buffer) + "] (byteLength " +
                                       std::to_string(size) + ")");
            }
            m_views.push_back({bytes, static_cast<std::uint64_t>(stride->value_or(0))});
        }
        return ok_status();
    }

    // obj.extensions[name], or nullptr when obj has no such extension.
    static const json* extension(const json& obj, const char* name) {
        const auto ext = obj.find("extensions");
        if (ext == obj.end() || !ext->is_object()) {
            return nullptr;
        }
        const auto e = ext->find(name);
        return e == ext->end() ? nullptr : &*e;
    }
    // A buffer that EXT_meshopt_compression marks as a fallback (no uri needed).
    static bool is_meshopt_fallback(const json& buffer) {
        const json* e = extension(buffer, "EXT_meshopt_compression");
        if (e == nullptr || !e->is_object()) {
            return false;
        }
        const auto f = e->find("fallback");
        return f != e->end() && f->is_boolean() && f->get<bool>();
    }

    // EXT_meshopt_compression on a buffer view: the compressed bytes inside a buffer with
    // data, and count x byteStride equal to the view's byteLength (the decoded size), with
    // a mode, stride and filter that go together (the extension's specification).
    Status meshopt_view(const json& view, const std::string& where, std::uint64_t decoded) const {
        const std::string ew = where + ".extensions.EXT_meshopt_compression";
        const json& e = *extension(view, "EXT_meshopt_compression");
        if (!e.is_object()) {
            return fail(ew, "is " + article_type(e) + ", expected an object");
        }
        constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
        auto buffer = reference(e, "buffer", ew, "buffers", true);
        TEXEL_TRY(buffer);
        auto offset = integer(e, "byteOffset", ew, 0, kMax);
        TEXEL_TRY(offset);
        auto length = integer(e, "byteLength", ew, 1, kMax, true);
        TEXEL_TRY(length);
        auto stride = integer(e, "byteStride", ew, 1, 256, true);
        TEXEL_TRY(stride);
        auto count = integer(e, "count", ew, 1, kMax, true);
        TEXEL_TRY(count);
        const auto b = static_cast<std::size_t>(**buffer);
        if (m_fallback_buffers[b]) {
            return fail(ew + ".buffer", "buffers[" + std::to_string(b) +
                                            "] is a fallback buffer with no data to decode");
        }
        const auto begin = static_cast<std::uint64_t>(offset->value_or(0));
        const auto bytes = static_cast<std::uint64_t>(**length);
        if (begin > m_buffer_lengths[b] || bytes > m_buffer_lengths[b] - begin) {
            return fail(ew, "byteOffset " + std::to_string(begin) + " + byteLength " +
                                std::to_string(bytes) + " lies beyond buffers[" +
                                std::to_string(b) + "] (byteLength " +
                                std::to_string(m_buffer_lengths[b]) + ")");
        }
        const auto n = static_cast<std::uint64_t>(**count),
                   s = static_cast<std::uint64_t>(**stride);
        std::uint64_t total = 0;
        if (__builtin_mul_overflow(n, s, &total) || total != decoded) {
            return fail(ew, "count " + std::to_string(n) + " x byteStride " + std::to_string(s) +
                                " is not the view's byteLength " + std::to_string(decoded));
        }
        const auto mode = e.find("mode");
        const std::string m = mode != e.end() && mode->is_string() ? mode->get<std::string>() : "";
        if (m != "ATTRIBUTES" && m != "TRIANGLES" && m != "INDICES") {
            return fail(ew + ".mode", (mode == e.end() ? std::string("is missing") : show(*mode)) +
                                          ": expected \"ATTRIBUTES\", \"TRIANGLES\" or "
                                          "\"INDICES\"");
        }
        const auto filter = e.find("filter");
        const std::string f = filter == e.end()     ? "NONE"
                              : filter->is_string() ? filter->get<std::string>()
                                                    : "?";
        if (f != "NONE" && f != "OCTAHEDRAL" && f != "QUATERNION" && f != "EXPONENTIAL") {
            return fail(ew + ".filter", show(*filter) +
                                            ": expected \"NONE\", \"OCTAHEDRAL\", "
                                            "\"QUATERNION\" or \"EXPONENTIAL\"");
        }
        if (m == "ATTRIBUTES" && s % 4 != 0) {
            return fail(ew + ".byteStride",
                        std::to_string(s) + " is not a multiple of 4 (ATTRIBUTES)");
        }
        if (m != "ATTRIBUTES" && s != 2 && s != 4) {
            return fail(ew + ".byteStride", std::to_string(s) + " is not 2 or 4 (" + m + ")");
        }
        if (m == "TRIANGLES" && n % 3 != 0) {
            return fail(ew + ".count", std::to_string(n) + " is not a multiple of 3 (TRIANGLES)");
        }
        if (f != "NONE" && (m != "ATTRIBUTES" || (f == "OCTAHEDRAL" && s != 4 && s != 8) ||
                            (f == "QUATERNION" && s != 8))) {
            return fail(ew + ".filter",
                        f + " does not go with " + m + " of byteStride " + std::to_string(s));
        }
        return ok_status();
    }

    static int components_of(const std::string& type) {
        static const std::pair<const char*, int> kTypes[] = {
            {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
            {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
        for (const auto& [name, n] : kTypes) {
            if (type == name) {
                return n;
            }
        }
        return 0;
    }
    static std::uint64_t component_bytes(std::int64_t type) {
        return type == 5120 || type == 5121 ? 1 : type == 5122 || type == 5123 ? 2 : 4;
    }

    // `count` elements of `element` bytes at `offset` in a view, with the view's stride
    // (or `stride` when set), in overflow-safe arithmetic.
    Status fits_view(std::int64_t view, std::uint64_t offset, std::uint64_t n,
                     std::uint64_t element, std::uint64_t stride, const std::string& where) const {
        const View& v = m_views[static_cast<std::size_t>(view)];
        const std::string view_name = at("bufferViews", static_cast<std::size_t>(view));
        if (stride == 0) {
            if (v.stride != 0 && v.stride < element) {
                return fail(where, view_name + ".byteStride " + std::to_string(v.stride) +
                                       " is smaller than its " + std::to_string(element) +
                                       "-byte elements (they would overlap)");
            }
            stride = v.stride ? v.stride : element;
        }
        std::uint64_t span = 0, end = 0;
        const bool wraps = __builtin_mul_overflow(n - 1, stride, &span) ||
                           __builtin_add_overflow(span, element, &end) ||
                           __builtin_add_overflow(end, offset, &end);
        if (wraps || end > v.bytes) {
            return fail(where, "byteOffset " + std::to_string(offset) + " and " +
                                   std::to_string(n) + " elements of " + std::to_string(element) +
                                   " bytes (stride " + std::to_string(stride) + ") do not fit " +
                                   view_name + "'s " + std::to_string(v.bytes) + " bytes");
        }
        return ok_status();
    }

    Status accessors() {
        const json& list = items("accessors");
        constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
        for (std::size_t i = 0; i < list.size(); ++i) {
            const json& a = list[i];
            const std::string where = at("accessors", i);
            auto view = reference(a, "bufferView", where, "bufferViews");
            TEXEL_TRY(view);
            auto offset = integer(a, "byteOffset", where, 0, kMax);
            TEXEL_TRY(offset);
            TEXEL_TRY(member_in(a, "componentType", where, {5120, 5121, 5122, 5123, 5125, 5126},
                                "component type"));
            auto component = integer(a, "componentType", where, 0, kMax, true);
            TEXEL_TRY(component);
            auto n = integer(a, "count", where, 1, kMax, true);
            TEXEL_TRY(n);
            const auto type = a.find("type");
            if (type == a.end()) {
                return fail(where, "'type' is missing");
            }
            const int components = type->is_string() ? components_of(*type) : 0;
            if (components == 0) {
                return fail(where + ".type", show(*type) +
                                                 " is not an accessor type (SCALAR, VEC2, VEC3, "
                                                 "VEC4, MAT2, MAT3, MAT4)");
            }
            if (const auto norm = a.find("normalized"); norm != a.end() && !norm->is_boolean()) {
                return fail(where + ".normalized", show(*norm) + " is not true or false");
            }
            const std::uint64_t csize = component_bytes(**component);
            if (offset->value_or(0) % static_cast<std::int64_t>(csize) != 0) {
                return fail(where + ".byteOffset", std::to_string(**offset) +
                                                       " is not a multiple of the component "
                                                       "size " +
                                                       std::to_string(csize));
            }
            m_accessors.push_back(
                {**component, type->get<std::string>(), a.value("normalized", false)});
            if (*view) {
                TEXEL_TRY(fits_view(**view, static_cast<std::uint64_t>(offset->value_or(0)),
                                    static_cast<std::uint64_t>(**n), csize * components, 0, where));
            }
            const auto sparse = a.find("sparse");
            if (sparse == a.end()) {
                continue;
            }
            const std::string sw = where + ".sparse";
            if (!sparse->is_object()) {
                return fail(sw, "is " + article_type(*sparse) + ", expected an object");
            }
            auto sn = integer(*sparse, "count", sw, 1, **n, true);
            TEXEL_TRY(sn);
            for (const char* part : {"indices", "values"}) {
                const auto p = sparse->find(part);
                const std::string pw = sw + "." + part;
                if (p == sparse->end() || !p->is_object()) {
                    return fail(sw, std::string("'") + part + "' is missing or not an object");
                }
                auto pv = reference(*p, "bufferView", pw, "bufferViews", true);
                TEXEL_TRY(pv);
                auto po = integer(*p, "byteOffset", pw, 0, kMax);
                TEXEL_TRY(po);
                std::uint64_t element = csize * components;
                if (std::strcmp(part, "indices") == 0) {
                    TEXEL_TRY(member_in(*p, "componentType", pw, {5121, 5123, 5125},
                                        "sparse index type"));
                    auto ic = integer(*p, "componentType", pw, 0, kMax, true);
                    TEXEL_TRY(ic);
                    element = component_bytes(**ic);
                }
                TEXEL_TRY(fits_view(**pv, static_cast<std::uint64_t>(po->value_or(0)),
                                    static_cast<std::uint64_t>(**sn), element, element, pw));
            }
        }
        return ok_status();
    }

    Status images() {
        const json& list = items("images");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = at("images", i);
            auto view = reference(list[i], "bufferView", where, "bufferViews");
            TEXEL_TRY(view);
            const bool has_uri = list[i].contains("uri");
            if (*view && has_uri) {
                return fail(where, "has both a uri and a bufferView");
            }
            if (!*view && !has_uri) {
                return fail(where, "has neither a uri nor a bufferView");
            }
            const auto mime = list[i].find("mimeType");
            if (*view && mime == list[i].end()) {
                return fail(where, "'mimeType' is missing (required with a bufferView)");
            }
            if (mime != list[i].end() &&
                (!mime->is_string() || (*mime != "image/png" && *mime != "image/jpeg" &&
                                        *mime != "image/webp" && *mime != "image/ktx2"))) {
                warn(where + ".mimeType", show(*mime) +
                                              " is not image/png, image/jpeg, image/webp or "
                                              "image/ktx2; the image is decoded by its contents");
            }
            TEXEL_TRY(uri(list[i], where));
        }
        return ok_status();
    }

    Status samplers_and_textures() const {
        const json& samplers = items("samplers");
        for (std::size_t i = 0; i < samplers.size(); ++i) {
            const std::string where = at("samplers", i);
            TEXEL_TRY(
                member_in(samplers[i], "magFilter", where, {9728, 9729}, "magnification filter"));
            TEXEL_TRY(member_in(samplers[i], "minFilter", where,
                                {9728, 9729, 9984, 9985, 9986, 9987}, "minification filter"));
            for (const char* key : {"wrapS", "wrapT"}) {
                TEXEL_TRY(member_in(samplers[i], key, where, {33071, 33648, 10497}, "wrap mode"));
            }
        }
        const json& textures = items("textures");
        for (std::size_t i = 0; i < textures.size(); ++i) {
            const std::string where = at("textures", i);
            TEXEL_TRY(reference(textures[i], "sampler", where, "samplers"));
            TEXEL_TRY(reference(textures[i], "source", where, "images"));
            // EXT_texture_webp and KHR_texture_basisu: their source is the image texel
            // reads (the plain source, if any, is the fallback for viewers without them).
            if (const auto ext = textures[i].find("extensions");
                ext != textures[i].end() && ext->is_object()) {
                for (const char* name : {"EXT_texture_webp", "KHR_texture_basisu"}) {
                    const auto e = ext->find(name);
                    if (e == ext->end()) {
                        continue;
                    }
                    const std::string ew = where + ".extensions." + name;
                    if (!e->is_object()) {
                        return fail(ew, "is " + article_type(*e) + ", expected an object");
                    }
                    TEXEL_TRY(reference(*e, "source", ew, "images", true));
                }
            }
        }
        return ok_status();
    }

    Status texture_info(const json& parent, const char* key, const std::string& where) const {
        const auto it = parent.find(key);
        if (it == parent.end()) {
            return ok_status();
        }
        const std::string name = where + "." + key;
        if (!it->is_object()) {
            return fail(name, "is " + article_type(*it) + ", expected an object");
        }
        TEXEL_TRY(reference(*it, "index", name, "textures", true));
        TEXEL_TRY(integer(*it, "texCoord", name, 0, 31));
        return ok_status();
    }

    Status materials() const {
        const json& list = items("materials");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const json& m = list[i];
            const std::string where = at("materials", i);
            if (const auto pbr = m.find("pbrMetallicRoughness"); pbr != m.end()) {
                const std::string pw = where + ".pbrMetallicRoughness";
                if (!pbr->is_object()) {
                    return fail(pw, "is " + article_type(*pbr) + ", expected an object");
                }
                TEXEL_TRY(numbers(*pbr, "baseColorFactor", pw, {4}));
                TEXEL_TRY(texture_info(*pbr, "baseColorTexture", pw));
                TEXEL_TRY(texture_info(*pbr, "metallicRoughnessTexture", pw));
            }
            for (const char* key : {"normalTexture", "occlusionTexture", "emissiveTexture"}) {
                TEXEL_TRY(texture_info(m, key, where));
            }
            TEXEL_TRY(numbers(m, "emissiveFactor", where, {3}));
            if (const auto mode = m.find("alphaMode"); mode != m.end()) {
                if (!mode->is_string() ||
                    (*mode != "OPAQUE" && *mode != "MASK" && *mode != "BLEND")) {
                    return fail(where + ".alphaMode",
                                show(*mode) + " is not OPAQUE, MASK or BLEND");
                }
            }
        }
        return ok_status();
    }

    // True when the file lists `ext` in extensionsUsed (checked to be an array of names).
    bool uses(const char* ext) const {
        const auto it = m_root.find("extensionsUsed");
        if (it == m_root.end() || !it->is_array()) {
            return false;
        }
        for (const json& e : *it) {
            if (e.is_string() && e.get<std::string>() == ext) {
                return true;
            }
        }
        return false;
    }

    // An attribute's accessor against the formats glTF 2.0 allows for it, and with
    // KHR_mesh_quantization the quantized ones: positions and texture coordinates as
    // (normalized or not) signed and unsigned bytes and shorts, normals and tangents as
    // normalized signed bytes and shorts.
    Status attribute_format(const std::string& name, std::int64_t accessor,
                            const std::string& where) const {
        static const std::vector<AttributeRule> kRules = {
            {"POSITION", {"VEC3"}, {5126}},
            {"NORMAL", {"VEC3"}, {5126}},
            {"TANGENT", {"VEC4"}, {5126}},
            {"TEXCOORD_", {"VEC2"}, {5126, 5121, 5123}},
            {"COLOR_", {"VEC3", "VEC4"}, {5126, 5121, 5123}},
            {"JOINTS_", {"VEC4"}, {5121, 5123}},
            {"WEIGHTS_", {"VEC4"}, {5126, 5121, 5123}},
        };
        const AccessorInfo& a = m_accessors[static_cast<std::size_t>(accessor)];
        if (uses("KHR_mesh_quantization")) {
            const bool integer = a.component == 5120 || a.component == 5121 ||
                                 a.component == 5122 || a.component == 5123;
            const bool signed_normalized =
                (a.component == 5120 || a.component == 5122) && a.normalized;
            if ((name == "POSITION" && a.type == "VEC3" && integer) ||
                (name.rfind("TEXCOORD_", 0) == 0 && a.type == "VEC2" && integer) ||
                (name == "NORMAL" && a.type == "VEC3" && signed_normalized) ||
                (name == "TANGENT" && a.type == "VEC4" && signed_normalized)) {
                return ok_status();
            }
        }
        for (const AttributeRule& r : kRules) {
            const std::string prefix = r.prefix;
            const bool set = prefix.back() == '_';
            if (set ? name.rfind(prefix, 0) != 0 : name != prefix) {
                continue;
            }
            const bool type_ok = std::find(r.types.begin(), r.types.end(), a.type) != r.types.end();
            const bool component_ok = std::find(r.components.begin(), r.components.end(),
                                                a.component) != r.components.end();
            const bool normalised_ok = a.component == 5126 || prefix == "JOINTS_" || a.normalized;
            if (!type_ok || !component_ok || !normalised_ok) {
                std::string allowed;
                for (const char* t : r.types) {
                    allowed += (allowed.empty() ? "" : " or ") + std::string(t);
                }
                return fail(where, "accessors[" + std::to_string(accessor) + "] is " + a.type +
                                       " of component type " + std::to_string(a.component) +
                                       (a.normalized ? " (normalized)" : "") + "; " + name +
                                       " must be " + allowed +
                                       (r.components.size() == 1
                                            ? " of floats (5126)"
                                            : " of floats or normalized unsigned bytes/shorts") +
                                       (uses("KHR_mesh_quantization")
                                            ? " (KHR_mesh_quantization adds signed and unsigned "
                                              "bytes and shorts for POSITION and TEXCOORD, "
                                              "normalized signed ones for NORMAL and TANGENT)"
                                            : " without KHR_mesh_quantization"));
            }
            return ok_status();
        }
        return ok_status();  // application-specific attributes (_FOO) are not read
    }

    Status meshes() const {
        const json& list = items("meshes");
        for (std::size_t m = 0; m < list.size(); ++m) {
            const std::string mw = at("meshes", m);
            const auto prims = list[m].find("primitives");
            if (prims == list[m].end() || !prims->is_array() || prims->empty()) {
                return fail(mw, "'primitives' is missing or empty");
            }
            TEXEL_TRY(array_of_objects(list[m], "primitives", mw + ".primitives"));
            for (std::size_t p = 0; p < prims->size(); ++p) {
                const json& prim = (*prims)[p];
                const std::string where = mw + ".primitives[" + std::to_string(p) + "]";
                const auto attributes = prim.find("attributes");
                if (attributes == prim.end() || !attributes->is_object()) {
                    return fail(where, "'attributes' is missing or not an object");
                }
                for (const auto& [name, ref] : attributes->items()) {
                    auto a = reference(*attributes, name.c_str(), where + ".attributes",
                                       "accessors", true);
                    TEXEL_TRY(a);
                    TEXEL_TRY(attribute_format(name, **a, where + ".attributes." + name));
                }
                TEXEL_TRY(primitive_variants(prim, where));
                TEXEL_TRY(primitive_draco(prim, *attributes, where));
                auto indices = reference(prim, "indices", where, "accessors");
                TEXEL_TRY(indices);
                if (*indices) {
                    const AccessorInfo& a = m_accessors[static_cast<std::size_t>(**indices)];
                    if (a.type != "SCALAR" ||
                        (a.component != 5121 && a.component != 5123 && a.component != 5125) ||
                        a.normalized) {
                        return fail(where + ".indices",
                                    "accessors[" + std::to_string(**indices) + "] is " + a.type +
                                        " of component type " + std::to_string(a.component) +
                                        "; indices are SCALAR unsigned bytes, shorts or ints");
                    }
                }
                TEXEL_TRY(reference(prim, "material", where, "materials"));
                TEXEL_TRY(member_in(prim, "mode", where, {0, 1, 2, 3, 4, 5, 6}, "primitive mode"));
            }
        }
        return ok_status();
    }

    // KHR_draco_mesh_compression on a primitive: a buffer view holding the Draco mesh and
    // the Draco attribute id of each glTF attribute it holds (each one the primitive has).
    Status primitive_draco(const json& prim, const json& attributes,
                           const std::string& where) const {
        const json* draco = extension(prim, "KHR_draco_mesh_compression");
        if (draco == nullptr) {
            return ok_status();
        }
        const std::string dw = where + ".extensions.KHR_draco_mesh_compression";
        if (!draco->is_object()) {
            return fail(dw, "is " + article_type(*draco) + ", expected an object");
        }
        TEXEL_TRY(reference(*draco, "bufferView", dw, "bufferViews", true));
        const auto ids = draco->find("attributes");
        if (ids == draco->end() || !ids->is_object() || ids->empty()) {
            return fail(dw, "'attributes' is missing, empty or not an object");
        }
        for (const auto& [name, id] : ids->items()) {
            TEXEL_TRY(integer(*ids, name.c_str(), dw + ".attributes", 0,
                              std::numeric_limits<std::int32_t>::max(), true));
            if (!attributes.contains(name)) {
                return fail(dw + ".attributes." + name,
                            "the primitive has no attribute " + name + " for it to fill");
            }
        }
        return ok_status();
    }

    // KHR_materials_variants: a list of named variants.
    Status variants() {
        const auto ext = m_root.find("extensions");
        if (ext == m_root.end() || !ext->is_object()) {
            return ok_status();
        }
        const auto mv = ext->find("KHR_materials_variants");
        if (mv == ext->end()) {
            return ok_status();
        }
        const std::string where = "extensions.KHR_materials_variants";
        if (!mv->is_object()) {
            return fail(where, "is " + article_type(*mv) + ", expected an object");
        }
        const auto list = mv->find("variants");
        if (list == mv->end() || !list->is_array()) {
            return fail(where + ".variants", "is missing or not an array");
        }
        TEXEL_TRY(array_of_objects(*mv, "variants", where + ".variants"));
        for (std::size_t i = 0; i < list->size(); ++i) {
            const auto name = (*list)[i].find("name");
            if (name == (*list)[i].end() || !name->is_string()) {
                return fail(where + ".variants[" + std::to_string(i) + "].name",
                            "is missing or not a string");
            }
        }
        m_variant_count = list->size();
        return ok_status();
    }

    // A primitive's KHR_materials_variants mappings: each a material and the variants it
    // is used in.
    Status primitive_variants(const json& prim, const std::string& where) const {
        const json* mv = extension(prim, "KHR_materials_variants");
        if (mv == nullptr) {
            return ok_status();
        }
        const std::string w = where + ".extensions.KHR_materials_variants";
        if (!mv->is_object() || mv->find("mappings") == mv->end()) {
            return fail(w, "expected an object with 'mappings'");
        }
        TEXEL_TRY(array_of_objects(*mv, "mappings", w + ".mappings"));
        const json& mappings = (*mv)["mappings"];
        for (std::size_t i = 0; i < mappings.size(); ++i) {
            const std::string mw = w + ".mappings[" + std::to_string(i) + "]";
            TEXEL_TRY(reference(mappings[i], "material", mw, "materials", true));
            const auto vs = mappings[i].find("variants");
            if (vs == mappings[i].end() || !vs->is_array()) {
                return fail(mw + ".variants", "is missing or not an array of variant indices");
            }
            for (std::size_t k = 0; k < vs->size(); ++k) {
                const auto v = as_integer((*vs)[k]);
                if (!v || *v < 0 || static_cast<std::uint64_t>(*v) >= m_variant_count) {
                    return fail(mw + ".variants[" + std::to_string(k) + "]",
                                show((*vs)[k]) + " is not one of the file's variants (it has " +
                                    std::to_string(m_variant_count) + ")");
                }
            }
        }
        return ok_status();
    }

    Status lights() {
        const auto ext = m_root.find("extensions");
        if (ext == m_root.end() || !ext->is_object()) {
            return ok_status();
        }
        const auto lp = ext->find("KHR_lights_punctual");
        if (lp == ext->end() || !lp->is_object()) {
            return ok_status();
        }
        const std::string where = "extensions.KHR_lights_punctual";
        TEXEL_TRY(array_of_objects(*lp, "lights", where + ".lights"));
        m_light_count = count(*lp, "lights");
        const auto list = lp->find("lights");
        for (std::size_t i = 0; i < m_light_count; ++i) {
            const json& l = (*list)[i];
            const std::string lw = where + ".lights[" + std::to_string(i) + "]";
            const auto type = l.find("type");
            if (type == l.end() || !type->is_string() ||
                (*type != "directional" && *type != "point" && *type != "spot")) {
                return fail(lw + ".type", (type == l.end() ? std::string("missing") : show(*type)) +
                                              ": expected directional, point or spot");
            }
            TEXEL_TRY(numbers(l, "color", lw, {3}));
        }
        return ok_status();
    }

    // obj[key] as an array of node indices (none when absent), each checked in range.
    Result<std::vector<std::size_t>> node_list(const json& obj, const char* key,
                                               const std::string& where) const {
        std::vector<std::size_t> out;
        const auto it = obj.find(key);
        if (it == obj.end()) {
            return out;
        }
        if (!it->is_array()) {
            return fail(where + "." + key,
                        "is " + article_type(*it) + ", expected an array of node indices");
        }
        const std::size_t nodes = count("nodes");
        for (std::size_t k = 0; k < it->size(); ++k) {
            const auto v = as_integer((*it)[k]);
            if (!v || *v < 0 || static_cast<std::uint64_t>(*v) >= nodes) {
                return fail(
                    where + "." + key + "[" + std::to_string(k) + "]",
                    show((*it)[k]) + " is not a node (the file has " + std::to_string(nodes) + ")");
            }
            out.push_back(static_cast<std::size_t>(*v));
        }
        return out;
    }

    Status nodes() {
        const json& list = items("nodes");
        m_parents.assign(list.size(), -1);
        for (std::size_t i = 0; i < list.size(); ++i) {
            const json& n = list[i];
            const std::string where = at("nodes", i);
            TEXEL_TRY(reference(n, "mesh", where, "meshes"));
            TEXEL_TRY(reference(n, "camera", where, "cameras"));
            TEXEL_TRY(reference(n, "skin", where, "skins"));
            {
                auto children = node_list(n, "children", where);
                TEXEL_TRY(children);
                for (std::size_t c = 0; c < children->size(); ++c) {
                    const std::string cw = where + ".children[" + std::to_string(c) + "]";
                    const auto v = (*children)[c];
                    if (v == i) {
                        return fail(cw, "the node is its own child");
                    }
                    // Nodes form strict trees: a second parent would draw a subtree once per
                    // path to it (2^depth times for a chain of shared children).
                    auto& parent = m_parents[v];
                    if (parent >= 0) {
                        return fail(cw, "nodes[" + std::to_string(v) +
                                            "] already has a parent, nodes[" +
                                            std::to_string(parent) + "] (a node has at most one)");
                    }
                    parent = static_cast<std::int64_t>(i);
                }
            }
            TEXEL_TRY(numbers(n, "matrix", where, {16}));
            TEXEL_TRY(numbers(n, "translation", where, {3}));
            TEXEL_TRY(numbers(n, "rotation", where, {4}));
            TEXEL_TRY(numbers(n, "scale", where, {3}));
            if (n.contains("matrix") &&
                (n.contains("translation") || n.contains("rotation") || n.contains("scale"))) {
                warn(where, "has both a matrix and translation/rotation/scale; the matrix is used");
            }
            if (const auto r = n.find("rotation"); r != n.end()) {
                double len2 = 0.0;
                for (const json& c : *r) {
                    len2 += c.get<double>() * c.get<double>();
                }
                if (!(len2 > 1e-12)) {
                    return fail(where + ".rotation", "is the zero quaternion (no rotation is)");
                }
                if (std::fabs(std::sqrt(len2) - 1.0) > 1e-3) {
                    warn(where + ".rotation", "is not a unit quaternion (length " +
                                                  std::to_string(std::sqrt(len2)) +
                                                  "); it is normalised");
                }
            }
            const auto ext = n.find("extensions");
            if (ext != n.end() && ext->is_object()) {
                const auto lp = ext->find("KHR_lights_punctual");
                if (lp != ext->end() && lp->is_object()) {
                    TEXEL_TRY(reference(*lp, "light", where + ".extensions.KHR_lights_punctual",
                                        "lights", true, m_light_count));
                }
            }
        }
        return ok_status();
    }

    Status scenes() const {
        const json& list = items("scenes");
        for (std::size_t i = 0; i < list.size(); ++i) {
            const std::string where = at("scenes", i);
            auto roots = node_list(list[i], "nodes", where);
            TEXEL_TRY(roots);
            for (std::size_t r = 0; r < roots->size(); ++r) {
                // With one parent each, nodes on a cycle have no root: a scene's roots
                // must be roots, so no walk from them meets a cycle.
                const std::size_t v = (*roots)[r];
                if (const std::int64_t p = m_parents[v]; p >= 0) {
                    return fail(where + ".nodes[" + std::to_string(r) + "]",
                                "nodes[" + std::to_string(v) + "] is not a root: nodes[" +
                                    std::to_string(p) + "] is its parent");
                }
            }
        }
        if (const auto it = m_root.find("scene"); it != m_root.end()) {
            const auto v = as_integer(*it);
            if (!v || *v < 0 || static_cast<std::uint64_t>(*v) >= list.size()) {
                return fail("scene", "the default scene " + show(*it) +
                                         " is not one of the file's scenes (it has " +
                                         std::to_string(list.size()) + ")");
            }
        }
        return ok_status();
    }

    struct View {
        std::uint64_t bytes;
        std::uint64_t stride;
    };
    struct AccessorInfo {
        std::int64_t component;
        std::string type;
        bool normalized;
    };

    const json& m_root;
    const GlbChunks* m_glb;  // nullptr for a .gltf
    std::string m_file;
    fs::path m_base_dir;
    const std::vector<std::string>& m_supported;
    std::vector<std::string>* m_warnings;
    std::vector<std::uint64_t> m_buffer_lengths;
    std::vector<bool> m_fallback_buffers;  // EXT_meshopt_compression fallbacks, without data
    std::vector<View> m_views;
    std::vector<AccessorInfo> m_accessors;
    std::size_t m_light_count = 0;
    std::size_t m_variant_count = 0;      // KHR_materials_variants
    std::vector<std::int64_t> m_parents;  // per node, -1 for roots
};

}  // namespace

namespace {

// What tinygltf cannot take as it is, changed where it does not change the meaning for
// texel's loader; true when something was changed. Meshopt fallback buffers (below), and
// Draco primitives: tinygltf insists
// that an indices accessor has a buffer view, and a Draco one has none, so the primitive's
// `indices` moves into its KHR_draco_mesh_compression object (read there by read_draco).
bool rewrite_for_tinygltf(json& root) {
    bool changed = false;
    // EXT_meshopt_compression fallback buffers have no data, which tinygltf refuses: they
    // get one byte (the views into them are read from their decoded data).
    if (const auto buffers = root.find("buffers"); buffers != root.end()) {
        for (json& b : *buffers) {
            const auto ext = b.find("extensions");
            if (!b.contains("uri") && ext != b.end() && ext->is_object() &&
                ext->contains("EXT_meshopt_compression") &&
                (*ext)["EXT_meshopt_compression"].is_object() &&
                (*ext)["EXT_meshopt_compression"].value("fallback", json(false)) == json(true)) {
                b["uri"] = "data:application/octet-stream;base64,AA==";
                b["byteLength"] = 1;
                changed = true;
            }
        }
    }
    const auto meshes = root.find("meshes");
    if (meshes == root.end()) {
        return changed;
    }
    for (json& mesh : *meshes) {
        for (json& prim : mesh["primitives"]) {
            const auto ext = prim.find("extensions");
            if (ext == prim.end() || !ext->contains("KHR_draco_mesh_compression")) {
                continue;
            }
            json& draco = (*ext)["KHR_draco_mesh_compression"];
            draco.erase("indices");
            if (const auto it = prim.find("indices"); it != prim.end()) {
                draco["indices"] = *it;
                prim.erase(it);
            }
            changed = true;
        }
    }
    return changed;
}

}  // namespace

Status check_json(std::string_view text, const std::string& file, const fs::path& base_dir,
                  const GlbChunks* glb, const std::vector<std::string>& supported,
                  std::vector<std::string>* warnings, std::string* rewritten) {
    const auto fail = [&](const std::string& what) {
        return make_error(ErrorCode::ParseError, file + ": " + what);
    };
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
        return fail("the file holds no JSON (it is empty or blank)");
    }
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        // nlohmann's message after its "[json.exception.parse_error.101] " prefix.
        std::string what = e.what();
        if (const std::size_t b = what.find("] "); b != std::string::npos) {
            what = what.substr(b + 2);
        }
        return fail("not valid JSON: " + what);
    }
    if (!root.is_object()) {
        return fail("the JSON is " + article_type(root) + "; a glTF file is one object");
    }
    TEXEL_TRY(Checker(root, file, base_dir, glb, supported, warnings).run());
    if (rewritten && rewrite_for_tinygltf(root)) {
        *rewritten = root.dump();
    }
    return ok_status();
}

}  // namespace texel::scene::gltf
