// glTF checks before tinygltf: the GLB container and the JSON's structure, each fault
// named by its element and what was expected.
#include "scene/gltf_validate.hpp"
#include "scene/gltf_validate_checker.hpp"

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

namespace detail {

Status Checker::array_of_objects(const json& parent, const char* key,
                                 const std::string& where) const {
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

Result<std::optional<std::int64_t>> Checker::integer(const json& obj, const char* key,
                                                     const std::string& where, std::int64_t lo,
                                                     std::int64_t hi, bool required) const {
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
        return fail(where + "." + key, show(*it) + " is out of range: expected " +
                                           (hi == std::numeric_limits<std::int64_t>::max()
                                                ? "at least " + std::to_string(lo)
                                                : std::to_string(lo) + ".." + std::to_string(hi)));
    }
    return std::optional<std::int64_t>(*v);
}

Result<std::optional<std::int64_t>> Checker::reference(const json& obj, const char* key,
                                                       const std::string& where, const char* array,
                                                       bool required,
                                                       std::optional<std::size_t> n) const {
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

Status Checker::member_in(const json& obj, const char* key, const std::string& where,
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

Status Checker::numbers(const json& obj, const char* key, const std::string& where,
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

Status Checker::asset() const {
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

Status Checker::extensions() const {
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
                return make_error(ErrorCode::Unsupported, m_file + ": extensionsRequired lists " +
                                                              ext +
                                                              ", which texel does not support");
            }
            if (std::find(used.begin(), used.end(), ext) == used.end()) {
                warn("extensionsRequired", ext + " is not also in extensionsUsed");
            }
        }
    }
    return ok_status();
}

Result<std::optional<std::uint64_t>> Checker::uri(const json& obj, const std::string& where) const {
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
        if (comma == std::string::npos || comma < 12 || u.compare(comma - 7, 7, ";base64") != 0) {
            return fail(where + ".uri", "a data: URI texel reads is base64 (data:...;base64,...)");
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

const json* Checker::extension(const json& obj, const char* name) {
    const auto ext = obj.find("extensions");
    if (ext == obj.end() || !ext->is_object()) {
        return nullptr;
    }
    const auto e = ext->find(name);
    return e == ext->end() ? nullptr : &*e;
}

bool Checker::is_meshopt_fallback(const json& buffer) {
    const json* e = extension(buffer, "EXT_meshopt_compression");
    if (e == nullptr || !e->is_object()) {
        return false;
    }
    const auto f = e->find("fallback");
    return f != e->end() && f->is_boolean() && f->get<bool>();
}

int Checker::components_of(const std::string& type) {
    static const std::pair<const char*, int> kTypes[] = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3},
                                                         {"VEC4", 4},   {"MAT2", 4}, {"MAT3", 9},
                                                         {"MAT4", 16}};
    for (const auto& [name, n] : kTypes) {
        if (type == name) {
            return n;
        }
    }
    return 0;
}

std::uint64_t Checker::component_bytes(std::int64_t type) {
    return type == 5120 || type == 5121 ? 1 : type == 5122 || type == 5123 ? 2 : 4;
}

bool Checker::uses(const char* ext) const {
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

Result<std::vector<std::size_t>> Checker::node_list(const json& obj, const char* key,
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

}  // namespace detail

using detail::article_type;
using detail::Checker;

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
