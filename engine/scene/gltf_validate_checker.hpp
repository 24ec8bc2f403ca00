#pragma once
// The glTF JSON checker (gltf_validate.cpp runs it), private to the scene layer: the class,
// its small helpers, and its checks by glTF object, each defined in its own file:
// gltf_validate.cpp (asset, extensions), gltf_validate_buffers.cpp (buffers, views,
// accessors), gltf_validate_materials.cpp (images, samplers, textures, materials),
// gltf_validate_meshes.cpp (meshes, primitives, variants), gltf_validate_nodes.cpp
// (lights, nodes, scenes).

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/file_io.hpp"
#include "core/result.hpp"
#include "scene/gltf_validate.hpp"

namespace texel::scene::gltf::detail {
namespace fs = std::filesystem;
using nlohmann::json;

// An integral JSON number as int64 (a float with no fraction counts, as JSON does not
// tell them apart); none for anything else.
inline std::optional<std::int64_t> as_integer(const json& v) {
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
inline std::string show(const json& v) {
    std::string s = v.dump();
    if (s.size() > 48) {
        s = s.substr(0, 45) + "...";
    }
    return s;
}

inline std::string article_type(const json& v) {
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

    Status array_of_objects(const json& parent, const char* key, const std::string& where) const;

    // obj[key] as an integer in [lo, hi]: none when absent (an error when `required`).
    Result<std::optional<std::int64_t>> integer(const json& obj, const char* key,
                                                const std::string& where, std::int64_t lo,
                                                std::int64_t hi, bool required = false) const;

    // obj[key] as an index into the root's `array` (or into `n` items).
    Result<std::optional<std::int64_t>> reference(const json& obj, const char* key,
                                                  const std::string& where, const char* array,
                                                  bool required = false,
                                                  std::optional<std::size_t> n = {}) const;

    Status member_in(const json& obj, const char* key, const std::string& where,
                     const std::vector<std::int64_t>& allowed, const char* meaning) const;

    // obj[key] as an array of finite numbers whose length is one of `lengths`.
    Status numbers(const json& obj, const char* key, const std::string& where,
                   std::initializer_list<std::size_t> lengths) const;

    Status asset() const;

    Status extensions() const;

    // A uri member: a data: URI (its decoded size returned), or a relative path to a
    // regular file under the glTF's folder (its size returned).
    Result<std::optional<std::uint64_t>> uri(const json& obj, const std::string& where) const;

    Status buffers();

    Status buffer_views();

    // obj.extensions[name], or nullptr when obj has no such extension.
    static const json* extension(const json& obj, const char* name);
    // A buffer that EXT_meshopt_compression marks as a fallback (no uri needed).
    static bool is_meshopt_fallback(const json& buffer);

    // EXT_meshopt_compression on a buffer view: the compressed bytes inside a buffer with
    // data, and count x byteStride equal to the view's byteLength (the decoded size), with
    // a mode, stride and filter that go together (the extension's specification).
    Status meshopt_view(const json& view, const std::string& where, std::uint64_t decoded) const;

    static int components_of(const std::string& type);
    static std::uint64_t component_bytes(std::int64_t type);

    // `count` elements of `element` bytes at `offset` in a view, with the view's stride
    // (or `stride` when set), in overflow-safe arithmetic.
    Status fits_view(std::int64_t view, std::uint64_t offset, std::uint64_t n,
                     std::uint64_t element, std::uint64_t stride, const std::string& where) const;

    Status accessors();

    Status images();

    Status samplers_and_textures() const;

    Status texture_info(const json& parent, const char* key, const std::string& where) const;

    Status materials() const;
    Status module_textures(const json& material, const std::string& where) const;

    // True when the file lists `ext` in extensionsUsed (checked to be an array of names).
    bool uses(const char* ext) const;

    // An attribute's accessor against the formats glTF 2.0 allows for it, and with
    // KHR_mesh_quantization the quantized ones: positions and texture coordinates as
    // (normalized or not) signed and unsigned bytes and shorts, normals and tangents as
    // normalized signed bytes and shorts.
    Status attribute_format(const std::string& name, std::int64_t accessor,
                            const std::string& where) const;

    Status meshes() const;

    // KHR_draco_mesh_compression on a primitive: a buffer view holding the Draco mesh and
    // the Draco attribute id of each glTF attribute it holds (each one the primitive has).
    Status primitive_draco(const json& prim, const json& attributes,
                           const std::string& where) const;

    // KHR_materials_variants: a list of named variants.
    Status variants();

    // A primitive's KHR_materials_variants mappings: each a material and the variants it
    // is used in.
    Status primitive_variants(const json& prim, const std::string& where) const;

    Status lights();

    // obj[key] as an array of node indices (none when absent), each checked in range.
    Result<std::vector<std::size_t>> node_list(const json& obj, const char* key,
                                               const std::string& where) const;

    Status nodes();

    Status scenes() const;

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

}  // namespace texel::scene::gltf::detail
