#pragma once
// Scenes rendered over one device, as texel render, batch and bench run them and as any
// program using find_package(texel) can: scenes loaded once and shared by every request with
// the same identity, the device brought up while the first scene loads, only the texture
// levels a view samples loaded and uploaded (loaded again, or uploaded again, when a later
// view samples finer ones), and the decoded-texture cache written on a thread of its own
// while the device compiles shaders and renders.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/names.hpp"
#include "core/result.hpp"
#include "render/renderer.hpp"
#include "render/texture_levels.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene.hpp"

namespace texel::session {

struct Device;  // session/device.hpp: the context, compiler, caches and renderer

struct DeviceOptions {
    bool validate = false;
    std::string device;     // empty: $TEXEL_DEVICE, else automatic
    bool no_cache = false;  // no shader, pipeline or IBL cache on disk (paths::cache_dir)
};

// Which texture levels a scene loads and uploads (texel's --texture-levels).
enum class TextureLevels : std::uint8_t {
    View,  // those the view samples (render/texture_levels.hpp); finer ones are left out
    All,
};
inline constexpr Named<TextureLevels> kTextureLevelNames[] = {
    {"view", TextureLevels::View},
    {"all", TextureLevels::All},
};

// Where mip chains are made (--mips): by the loader on the CPU (cached with the decoded
// texture), or by blits on the device when the scene is uploaded.
enum class MipSource : std::uint8_t { Cpu, Blit };
inline constexpr Named<MipSource> kMipSourceNames[] = {
    {"cpu", MipSource::Cpu},
    {"blit", MipSource::Blit},
};

// What Basis Universal textures become on the device (--basis-target).
enum class BasisTarget : std::uint8_t { Bc7, Rgba8 };
inline constexpr Named<BasisTarget> kBasisTargetNames[] = {
    {"bc7", BasisTarget::Bc7},
    {"rgba8", BasisTarget::Rgba8},
};

// $TEXEL_TEXTURE_CACHE_MB bounds the decoded-texture cache (default 2048 MiB).
std::uint64_t texture_cache_limit();
// A file's identity for sharing: its canonical path (./m.gltf, ././m.gltf and m.gltf are
// one file, loaded once), or the text as given where it cannot be resolved.
std::string file_identity(const std::filesystem::path& path);

// What a scene is made from, and what the program changes in it after loading.
struct SceneSource {
    std::filesystem::path file;      // a glTF file; empty: the built-in scene below
    std::string builtin = "sphere";  // scene/builtin_scenes.hpp
    std::optional<int> gltf_scene;   // the file's scene; unset: its default scene
    std::string variant;             // KHR_materials_variants: the variant's name
    MipSource mips = MipSource::Cpu;
    BasisTarget basis_target = BasisTarget::Bc7;
    std::uint64_t max_memory = 0;  // bytes the load may claim; 0: no limit
    bool texture_cache = true;     // read and write decoded textures in paths::cache_dir()
    // What the adjustment below does, for sharing: sources with the same file, options and
    // key share one loaded scene.
    std::string key;
    // Applied once to the loaded scene. It may drop cache writes the load left
    // (`cache_writes`) of textures it replaces: they would store its image under the file's key.
    std::function<Status(scene::Scene& scene, std::vector<scene::TextureCacheWrite>* cache_writes)>
        adjust;
    // The adjustment changes samplers, texture coordinates or surfaces: the loader keeps every
    // level (the upload still leaves out what the view does not sample).
    bool adjust_resamples = false;
};

// What a request renders from: the camera (chosen once the scene is loaded), the size, and
// the choices that decide which texture levels it samples.
struct View {
    // Unset: the scene's own camera.
    std::function<Result<scene::Camera>(const scene::Scene& scene)> camera;
    std::uint32_t width = 256;
    std::uint32_t height = 256;
    std::optional<float> default_anisotropy;  // unset: the device's default
    TextureLevels levels = TextureLevels::View;
};

// One loaded scene, with its uploads (one per default anisotropy).
struct LoadedScene {
    std::string key;  // loaded_key of its source
    scene::Scene scene;
    double load_ms = 0.0;
    struct Prepared {
        std::shared_ptr<render::PreparedScene> scene;
        std::vector<std::uint32_t> first_levels;  // per texture, as uploaded
    };
    std::map<float, Prepared> prepared;  // by default anisotropy, -1: the device's default
};

// What identifies a loaded scene: sources with the same key share it.
std::string loaded_key(const SceneSource& source);

class Session {
public:
    explicit Session(DeviceOptions options);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    // The scene `source` names, loaded for `view` (only the levels it samples, where nothing
    // after the load changes how textures are sampled), or the one an earlier request loaded
    // when it holds every level this view samples. The first load brings the device up on a
    // thread of its own meanwhile. `load_ms` receives the time, 0 when nothing was loaded.
    Result<LoadedScene*> load(const SceneSource& source, const View& view, double* load_ms);
    // The device, made on the first call (after the first scene loaded, so that a missing
    // file fails before any device work); its error for every later call if it failed.
    Result<Device*> device();
    Device* current_device() const { return m_device.get(); }
    // Uploads the scene for the view (only the texture levels it samples with
    // TextureLevels::View); a later request reuses the upload when it needs no finer level.
    // `prepare_ms` receives the time, 0 when an earlier upload was reused.
    Result<std::shared_ptr<render::PreparedScene>> prepare(LoadedScene& loaded, const View& view,
                                                           double* prepare_ms);
    // load, device, prepare, the cache writer, then one render from the view's camera. The
    // settings' size, camera and default anisotropy are the view's.
    Result<render::RenderResult> render(const SceneSource& source, const View& view,
                                        render::RenderSettings settings);

    // The texture-cache entries the last load left, written on a thread of their own while
    // the device compiles shaders and renders. With release_pixels_after_upload, the CPU copies
    // of the textures go once uploaded unless `pixels_read_later` (a CPU reference reads them):
    // those the cache still needs go to the writer, which frees each after writing it.
    void write_cache_in_background(LoadedScene& loaded, bool pixels_read_later);
    void join_cache_writes();
    // For a session of one render: after the upload nothing reads a texture's CPU pixels.
    void release_pixels_after_upload() { m_release_pixels = true; }

    std::size_t scenes_loaded() const { return m_loads; }  // loads done, reloads included
    // The most scenes held at once (texel batch releases each after its last job).
    std::size_t scenes_held_at_most() const { return m_held_at_most; }
    // Lets the scene `key` (loaded_key) go: no later request needs it.
    void release(const std::string& key);
    std::uint32_t uploads() const { return m_uploads; }
    // How many times a view's sampled texture levels were measured (a probe render each).
    std::uint32_t footprint_measures() const { return m_footprint_measures; }

private:
    void start_device();
    void wait_for_device();
    Result<Device*> make_device();
    bool needs_finer_levels(const LoadedScene& loaded, const std::string& key, const View& view);
    // The texture levels the view samples, measured once per view: by the loader's level
    // picker while it loads, else here. Null without a device or a camera.
    const render::SampledFootprints* view_footprints(const std::string& key, const View& view,
                                                     const scene::Scene& scene);
    float anisotropy(const View& view) const;
    // What the loader keeps of each texture (GltfOptions::pick_level) for the view.
    std::function<std::uint32_t(const scene::Scene&, int, std::uint32_t, std::uint32_t)>
    level_picker(const SceneSource& source, const std::string& key, const View& view);

    DeviceOptions m_device_options;
    std::unique_ptr<Device> m_device;
    std::optional<Error> m_device_error;  // creation failed: every request reports it
    std::shared_future<void> m_device_up;
    std::map<std::string, std::unique_ptr<LoadedScene>> m_scenes;
    std::set<std::string> m_reloaded;  // scenes loaded again with every level
    std::uint32_t m_uploads = 0;
    std::uint32_t m_footprint_measures = 0;
    std::size_t m_loads = 0;
    std::size_t m_held_at_most = 0;
    // The footprints last measured (by the loader's level picker or on first need), with
    // what they were measured for, so each view is measured once.
    struct ViewKey {
        std::string scene;  // loaded_key
        glm::mat4 view_projection{1.0f};
        std::uint32_t width = 0, height = 0;
        float anisotropy = 0.0f;
        bool operator==(const ViewKey&) const = default;
    };
    struct ViewFootprints {
        std::once_flag once;  // the level picker measures on the first decoding thread
        ViewKey key;
        std::optional<render::SampledFootprints> footprints;
    };
    ViewKey view_key(const std::string& key, const View& view, const scene::Camera& camera) const;
    std::shared_ptr<ViewFootprints> m_view;
    std::vector<scene::TextureCacheWrite> m_cache_writes;
    std::future<void> m_cache_writer;
    bool m_release_pixels = false;
};

}  // namespace texel::session
