#include "scene/gltf_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "scene/gltf_loader_internal.hpp"
#include "scene/gltf_validate.hpp"
#include "scene/material_modules.hpp"

namespace texel::scene {
namespace fs = std::filesystem;
namespace gltf {

bool keep_image_bytes(tinygltf::Image* img, int index, std::string*, std::string*, int, int,
                      const unsigned char* bytes, int size, void* user) {
    auto* store = static_cast<ImageStore*>(user);
    store->encoded[index].assign(bytes, bytes + size);
    img->as_is = true;
    return true;
}

const std::vector<std::string>& supported_extensions() {
    static const std::vector<std::string> kSupported = {
        "KHR_texture_transform",  "KHR_materials_emissive_strength", "KHR_materials_unlit",
        "KHR_lights_punctual",    "KHR_mesh_quantization",           "KHR_materials_variants",
        "EXT_texture_webp",       "KHR_draco_mesh_compression",      "KHR_texture_basisu",
        "EXT_meshopt_compression"};
    // With the material modules' extensions (scene/material_modules.hpp).
    static const std::vector<std::string> kWithModules = [] {
        std::vector<std::string> all = kSupported;
        for (const MaterialModule& m : kMaterialModules) {
            all.emplace_back(m.extension);
        }
        return all;
    }();
    return kWithModules;
}

namespace {

// The index of KHR_materials_variants variant `variant` (by name) in `model`.
Result<int> variant_index(const tinygltf::Model& model, const std::string& variant,
                          const std::string& file) {
    // The file's variant names (the checker has made sure they are well formed).
    std::vector<std::string> names;
    if (auto it = model.extensions.find("KHR_materials_variants"); it != model.extensions.end()) {
        const tinygltf::Value& list = it->second.Get("variants");
        for (std::size_t i = 0; list.IsArray() && i < list.ArrayLen(); ++i) {
            names.push_back(list.Get(static_cast<int>(i)).Get("name").Get<std::string>());
        }
    }
    const auto found = std::find(names.begin(), names.end(), variant);
    if (found == names.end()) {
        std::string known;
        for (const std::string& n : names) {
            known += (known.empty() ? "" : ", ") + ("\"" + n + "\"");
        }
        return make_error(ErrorCode::NotFound,
                          file + ": --variant " + variant + ": " +
                              (names.empty() ? "the file has no KHR_materials_variants"
                                             : "not one of the file's variants (" + known + ")"));
    }
    return static_cast<int>(found - names.begin());
}

}  // namespace

Result<Scene> Loader::run() {
    // extensionsRequired was checked before tinygltf parsed the file (check_json).
    const auto& supported = supported_extensions();
    for (const std::string& ext : m_model.extensionsUsed) {
        if (std::find(supported.begin(), supported.end(), ext) == supported.end()) {
            log::warn(m_file + ": extension " + ext + " is used but not supported; it is ignored");
        }
    }
    if (m_model.scenes.empty()) {
        return make_error(ErrorCode::ParseError, m_file + ": the file has no scenes");
    }
    TEXEL_TRY(decode_meshopt());
    const int scene_index =
        m_options.scene.value_or(m_model.defaultScene >= 0 ? m_model.defaultScene : 0);
    if (scene_index < 0 || scene_index >= static_cast<int>(m_model.scenes.size())) {
        return make_error(ErrorCode::NotFound, m_file + ": scenes[" + std::to_string(scene_index) +
                                                   "] does not exist: the file has scenes 0.." +
                                                   std::to_string(m_model.scenes.size() - 1));
    }
    if (!m_options.variant.empty()) {
        auto index = variant_index(m_model, m_options.variant, m_file);
        TEXEL_TRY(index);
        m_variant = *index;
    }
    m_scene.name = m_file;
    m_scene.cameras.resize(m_model.cameras.size());
    for (Camera& c : m_scene.cameras) {
        c.placed = false;
    }
    for (int root : m_model.scenes[scene_index].nodes) {
        TEXEL_TRY(node(root, glm::mat4(1.0f), 0));
    }
    if (m_scene.instances.empty()) {
        return make_error(
            ErrorCode::ParseError,
            m_file + ": scenes[" + std::to_string(scene_index) + "] has no triangles to draw");
    }
    if (!m_options.geometry_only) {
        TEXEL_TRY(decode_images());
    }
    // The file's punctual lights, or the default rig when it has none: a key directional
    // light whose intensity is close to pi, so a white Lambert surface facing it comes
    // out near 1; it is only used without image-based lighting (Scene::stand_in_lights).
    // Ambient (the constant term of --ibl off) is there in both cases.
    m_scene.ambient = glm::vec3(0.08f);
    if (!m_file_lights.empty()) {
        m_scene.lights = m_file_lights;
    } else {
        Light key;
        key.direction = {0.4f, 0.8f, 0.45f};
        key.intensity = 3.0f;
        m_scene.lights = {key};
        m_scene.stand_in_lights = true;
    }
    // The automatic camera (the CLI frames again for the image's aspect); cameras without
    // a far plane get one just behind the scene.
    const Bounds b = m_scene.bounds();
    m_scene.camera = frame_scene(m_scene, AutoCamera{}, 1.0f);
    for (Camera& c : m_scene.cameras) {
        if (c.placed && c.far_plane == 0.0f) {
            c.far_plane = std::max(glm::length(c.pose.eye - b.center()) + 2.0f * b.radius(),
                                   c.near_plane * 2.0f);
        }
    }
    return std::move(m_scene);
}

}  // namespace gltf

namespace {

// A glTF file read once and checked before tinygltf sees it: its bytes, its GLB chunks,
// and the JSON rewritten by the checks (empty: as it was).
struct CheckedFile {
    std::vector<unsigned char> bytes;
    bool glb = false;
    std::optional<gltf::GlbChunks> chunks;
    std::string rewritten;
};

Result<CheckedFile> read_checked(const fs::path& path) {
    CheckedFile f;
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    // Only a regular file, and JSON no deeper than the parser's recursion can take (nested
    // "extras" 100,000 deep overflowed the stack in tinygltf's value parser).
    // tinygltf takes lengths as unsigned int: at most 4 GiB - 1.
    auto bytes = read_input_file(path, 0xffffffffull);
    TEXEL_TRY(bytes);
    f.bytes = std::move(*bytes);
    // The container and the JSON's structure are checked before tinygltf sees them
    // (gltf_validate.hpp): every fault is named by its element.
    f.glb = ext == ".glb";
    std::vector<std::string> warnings;
    std::string_view json{reinterpret_cast<const char*>(f.bytes.data()), f.bytes.size()};
    if (f.glb) {
        auto checked = gltf::check_glb(f.bytes, path.string(), &warnings);
        TEXEL_TRY(checked);
        f.chunks = *checked;
        json = f.chunks->json;
    }
    if (const std::size_t depth = json_nesting_depth(json); depth > gltf::kMaxJsonDepth) {
        return make_error(ErrorCode::ParseError, path.string() + ": JSON nested " +
                                                     std::to_string(depth) +
                                                     " levels deep; texel reads at most " +
                                                     std::to_string(gltf::kMaxJsonDepth));
    }
    try {
        TEXEL_TRY(gltf::check_json(json, path.string(), path.parent_path(),
                                   f.chunks ? &*f.chunks : nullptr, gltf::supported_extensions(),
                                   &warnings, &f.rewritten));
    } catch (const std::exception& e) {
        return make_error(ErrorCode::ParseError,
                          path.string() + ": cannot check glTF: " + e.what());
    }
    for (const std::string& w : warnings) {
        log::warn(w);
    }
    return f;
}

// tinygltf's file access: only regular files, each recorded in `read_files` (the scene's
// inputs, which a caller must never overwrite).
tinygltf::FsCallbacks reading_callbacks(std::vector<fs::path>* read_files) {
    return tinygltf::FsCallbacks{
        // tinygltf's FileExists opens the file, which blocks on a FIFO: ask the filesystem.
        [](const std::string& file, void*) {
            std::error_code ec;
            return fs::exists(file, ec);
        },
        &tinygltf::ExpandFilePath,
        [](std::vector<unsigned char>* out, std::string* err, const std::string& file, void* user) {
            static_cast<std::vector<fs::path>*>(user)->push_back(file);
            // Buffers and images too: only regular files (a directory made tinygltf throw
            // std::bad_alloc, a FIFO hung it).
            auto read = read_input_file(file);
            if (!read) {
                *err += read.error().message + "\n";
                return false;
            }
            *out = std::move(*read);
            return true;
        },
        &tinygltf::WriteWholeFile, read_files};
}

}  // namespace

Result<Scene> load_gltf(const fs::path& path, const GltfOptions& options) {
    auto checked = read_checked(path);
    TEXEL_TRY(checked);
    const bool glb = checked->glb;
    std::vector<unsigned char>* bytes = &checked->bytes;
    gltf::ImageStore store;
    tinygltf::TinyGLTF gltf;
    gltf.SetImageLoader(gltf::keep_image_bytes, &store);
    // Every file tinygltf reads (buffers, images) is recorded: the scene's inputs.
    std::vector<fs::path> read_files{path};
    const tinygltf::FsCallbacks fs_callbacks = reading_callbacks(&read_files);
    gltf.SetFsCallbacks(fs_callbacks);
    tinygltf::Model model;
    std::string err, warn;
    bool ok = false;
    try {  // nothing tinygltf throws (std::bad_alloc, std::length_error, json errors) escapes
        // From the bytes already read: the file is read once.
        const std::string base_dir = path.parent_path().string();
        const std::string& rewritten = checked->rewritten;
        if (!rewritten.empty()) {
            *bytes = glb ? gltf::rebuild_glb(rewritten, checked->chunks->bin)
                         : std::vector<unsigned char>(rewritten.begin(), rewritten.end());
        }
        const auto size = static_cast<unsigned int>(bytes->size());
        ok = glb ? gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes->data(), size, base_dir)
                 : gltf.LoadASCIIFromString(&model, &err, &warn,
                                            reinterpret_cast<const char*>(bytes->data()), size,
                                            base_dir);
    } catch (const std::exception& e) {
        return make_error(ErrorCode::ParseError, path.string() + ": cannot load glTF: " + e.what());
    }
    if (!warn.empty()) {
        log::warn(path.string() + ": " + warn);
    }
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) {
            err.pop_back();
        }
        return make_error(ErrorCode::ParseError, path.string() + ": cannot load glTF: " + err);
    }
    gltf::Loader loader(path, model, store, options);
    auto scene = loader.run();
    if (!scene) {
        // Messages name the file by its name; give the whole path once.
        return make_error(scene.error().code, scene.error().message + " (" + path.string() + ")");
    }
    scene->source_files = std::move(read_files);
    return scene;
}

}  // namespace texel::scene
