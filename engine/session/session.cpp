#include "session/session.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "core/log.hpp"
#include "core/paths.hpp"
#include "core/timer.hpp"
#include "image/mip.hpp"
#include "image/texture_cache.hpp"
#include "render/texture_levels.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/gltf_loader.hpp"
#include "session/device.hpp"
#include "session/scene_policy.hpp"

namespace texel::session {
namespace fs = std::filesystem;

std::uint64_t texture_cache_limit() {
    const char* env = std::getenv("TEXEL_TEXTURE_CACHE_MB");
    if (env && *env) {
        char* end = nullptr;
        const unsigned long long mb = std::strtoull(env, &end, 10);
        if (end && *end == '\0' && mb < (1ull << 40)) {
            return static_cast<std::uint64_t>(mb) << 20;
        }
        log::warn("TEXEL_TEXTURE_CACHE_MB=" + std::string(env) +
                  " is not a size in MiB; using the default");
    }
    return image::TextureCache::kDefaultLimitBytes;
}

std::string file_identity(const fs::path& path) {
    if (path.empty()) {
        return {};
    }
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(path, ec);
    return ec ? path.string() : canonical.string();
}

std::string loaded_key(const SceneSource& source) {
    std::string key =
        source.file.empty() ? "builtin:" + source.builtin : file_identity(source.file);
    for (const std::string_view part :
         {std::string_view(source.variant), name_of(kMipSourceNames, source.mips),
          name_of(kBasisTargetNames, source.basis_target), std::string_view(source.key)}) {
        key += '\n';
        key += part;
    }
    key += '\n';
    key += source.gltf_scene ? std::to_string(*source.gltf_scene) : std::string("default");
    key += '\n';
    key += std::to_string(source.max_memory);
    return key;
}

Session::Session(DeviceOptions options) : m_device_options(std::move(options)) {}

Session::~Session() {
    join_cache_writes();
}

void Session::release(const std::string& key) {
    if (auto it = m_scenes.find(key); it != m_scenes.end()) {
        join_cache_writes();  // the writer may still read its pixels
        m_scenes.erase(it);
    }
}

void Session::write_cache_in_background(LoadedScene& loaded, bool pixels_read_later) {
    join_cache_writes();
    std::vector<scene::TextureCacheWrite> writes = std::move(m_cache_writes);
    m_cache_writes.clear();
    const bool release = m_release_pixels && !pixels_read_later;
    if (writes.empty() && !release) {
        return;
    }
    // The writer reads the loaded scene's textures, or (when the pixels go after the upload)
    // takes those it writes over into a scene of its own, and the rest go now.
    std::shared_ptr<const scene::Scene> source(std::shared_ptr<void>(), &loaded.scene);
    if (release) {
        auto own = std::make_shared<scene::Scene>();
        own->textures.resize(loaded.scene.textures.size());
        for (const scene::TextureCacheWrite& w : writes) {
            if (w.texture >= 0 && static_cast<std::size_t>(w.texture) < own->textures.size()) {
                scene::Texture& from = loaded.scene.textures[w.texture];
                scene::Texture& to = own->textures[w.texture];
                to.name = from.name;
                to.format = from.format;
                to.level = from.level;
                to.full_width = from.full_width ? from.full_width : from.pixels.width();
                to.full_height = from.full_height ? from.full_height : from.pixels.height();
                to.pixels = std::move(from.pixels);
                to.mips = std::move(from.mips);
            }
        }
        for (scene::Texture& t : loaded.scene.textures) {
            t.pixels = image::Image();
            t.mips = {};
        }
        source = std::move(own);
    }
    if (!writes.empty()) {
        m_cache_writer = std::async(std::launch::async, [source, writes]() mutable {
            scene::write_texture_cache(*source, writes, paths::cache_dir() / "textures",
                                       texture_cache_limit());
            source.reset();  // the pixels go as soon as they are written
        });
    }
}

void Session::join_cache_writes() {
    if (m_cache_writer.valid()) {
        m_cache_writer.wait();
    }
}

// The first request brings the device up while its scene loads (file parsing, image
// decoding): the two are independent. device() then finds it made, or its error.
void Session::start_device() {
    if (!m_device && !m_device_error && !m_device_up.valid()) {
        m_device_up = std::async(std::launch::async, [this] { (void)make_device(); }).share();
    }
}

void Session::wait_for_device() {
    if (m_device_up.valid()) {
        m_device_up.wait();
        m_device_up = {};
    }
}

Result<Device*> Session::device() {
    wait_for_device();
    return make_device();
}

Result<Device*> Session::make_device() {
    if (m_device_error) {
        return *m_device_error;
    }
    if (!m_device) {
        auto d = Device::create(m_device_options);
        if (!d) {
            m_device_error = d.error();
            return d.error();
        }
        m_device = std::move(*d);
    }
    return m_device.get();
}

float Session::anisotropy(const View& view) const {
    return view.default_anisotropy.value_or(m_device ? m_device->renderer->default_anisotropy()
                                                     : 1.0f);
}

namespace {

Result<scene::Camera> view_camera(const View& view, const scene::Scene& scene) {
    return view.camera ? view.camera(scene) : Result<scene::Camera>(scene.camera);
}

// An upload from `first_levels` holds every texture's level `wanted` and those after it.
bool covers(const std::vector<std::uint32_t>& first_levels,
            const std::vector<std::uint32_t>& wanted) {
    for (std::size_t i = 0; i < wanted.size(); ++i) {
        if (first_levels[i] > wanted[i]) {
            return false;
        }
    }
    return true;
}

}  // namespace

Session::ViewKey Session::view_key(const std::string& key, const View& view,
                                   const scene::Camera& camera) const {
    const float aspect = static_cast<float>(view.width) / static_cast<float>(view.height);
    return {key, camera.view_projection(aspect), view.width, view.height, anisotropy(view)};
}

std::function<std::uint32_t(const scene::Scene&, int, std::uint32_t, std::uint32_t)>
Session::level_picker(const SceneSource& source, const std::string& key, const View& view) {
    if (view.levels != TextureLevels::View || source.mips != MipSource::Cpu ||
        source.adjust_resamples) {
        return {};
    }
    auto footprints = std::make_shared<ViewFootprints>();
    m_view = footprints;  // view_footprints takes it over when the key matches
    std::shared_future<void> device_up = m_device_up;
    return [this, key, view, footprints, device_up](const scene::Scene& scene, int index,
                                                    std::uint32_t w,
                                                    std::uint32_t h) -> std::uint32_t {
        std::call_once(footprints->once, [&] {
            auto camera = view_camera(view, scene);
            if (!camera) {
                return;  // reported when the request renders
            }
            if (!view.default_anisotropy && device_up.valid()) {
                device_up.wait();  // the device's default anisotropy decides the footprint
            }
            if (view.default_anisotropy || m_device) {
                footprints->key = view_key(key, view, *camera);
                footprints->footprints = render::SampledFootprints::measure(
                    scene, *camera, view.width, view.height, footprints->key.anisotropy);
            }
        });
        const std::optional<render::SampledFootprints>& plan = footprints->footprints;
        if (!plan) {
            return 0;
        }
        // Every texture made from the same image shares the pixels (Texture::shared_key).
        const std::string& shared = scene.textures[index].shared_key;
        std::uint32_t first = plan->levels(index, w, h).first_level;
        for (std::size_t i = 0; i < scene.textures.size(); ++i) {
            if (static_cast<int>(i) != index && !shared.empty() &&
                scene.textures[i].shared_key == shared) {
                first = std::min(first, plan->levels(i, w, h).first_level);
            }
        }
        return first;
    };
}

Result<LoadedScene*> Session::load(const SceneSource& source, const View& view, double* load_ms) {
    const std::string key = loaded_key(source);
    start_device();
    if (auto it = m_scenes.find(key); it != m_scenes.end()) {
        if (!needs_finer_levels(*it->second, key, view)) {
            *load_ms = 0.0;
            return it->second.get();
        }
        join_cache_writes();  // the writer reads the scene's pixels
        m_scenes.erase(it);   // loaded for a view that sampled coarser levels: load it all
        m_reloaded.insert(key);
    }
    Timer timer;
    scene::GltfOptions gltf_options;
    std::vector<scene::TextureCacheWrite> cache_writes;  // kept only if the load succeeds
    gltf_options.scene = source.gltf_scene;
    gltf_options.variant = source.variant;
    gltf_options.cpu_mips = source.mips == MipSource::Cpu;
    gltf_options.max_memory = source.max_memory;
    if (!m_reloaded.count(key)) {
        gltf_options.pick_level = level_picker(source, key, view);
    }
    if (source.texture_cache) {
        gltf_options.texture_cache_dir = paths::cache_dir() / "textures";
        gltf_options.texture_cache_limit = texture_cache_limit();
        gltf_options.defer_cache_writes = &cache_writes;
    }
    auto scene = source.file.empty() ? scene::make_builtin_scene(source.builtin)
                                     : scene::load_gltf(source.file, gltf_options);
    TEXEL_TRY(scene);
    auto loaded = std::make_unique<LoadedScene>();
    loaded->key = key;
    loaded->scene = std::move(*scene);
    if (source.adjust) {
        TEXEL_TRY(source.adjust(loaded->scene, &cache_writes));
    }
    TEXEL_TRY(add_stand_in_sky(loaded->scene));
    fit_environment_to_budget(loaded->scene, source.max_memory);
    for (scene::Texture& t : loaded->scene.textures) {
        t.device_mips = source.mips == MipSource::Blit;
        t.transcode_bc7 = t.transcode_bc7 && source.basis_target == BasisTarget::Bc7;
    }
    loaded->load_ms = timer.elapsed_ms();
    *load_ms = loaded->load_ms;
    join_cache_writes();
    m_cache_writes = std::move(cache_writes);
    LoadedScene* p = loaded.get();
    m_scenes.emplace(key, std::move(loaded));
    ++m_loads;
    m_held_at_most = std::max(m_held_at_most, m_scenes.size());
    return p;
}

// A later request of a scene loaded without its finer levels (Texture::level) may sample them.
bool Session::needs_finer_levels(const LoadedScene& loaded, const std::string& key,
                                 const View& view) {
    const scene::Scene& scene = loaded.scene;
    const bool partial = std::any_of(scene.textures.begin(), scene.textures.end(),
                                     [](const scene::Texture& t) { return t.level > 0; });
    if (!partial) {
        return false;
    }
    wait_for_device();
    const render::SampledFootprints* footprints = view_footprints(key, view, scene);
    if (!footprints || view.levels != TextureLevels::View) {
        return true;
    }
    const std::vector<render::SampledLevels> levels = footprints->levels(scene);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        if (levels[i].first_level < scene.textures[i].level) {
            return true;
        }
    }
    return false;
}

const render::SampledFootprints* Session::view_footprints(const std::string& key, const View& view,
                                                          const scene::Scene& scene) {
    auto camera = view_camera(view, scene);
    if (!camera || !m_device) {
        return nullptr;
    }
    const ViewKey vkey = view_key(key, view, *camera);
    if (!m_view || !m_view->footprints || !(m_view->key == vkey)) {
        m_view = std::make_shared<ViewFootprints>();
        m_view->key = vkey;
        m_view->footprints = render::SampledFootprints::measure(scene, *camera, view.width,
                                                                view.height, vkey.anisotropy);
        ++m_footprint_measures;
    }
    return &*m_view->footprints;
}

Result<std::shared_ptr<render::PreparedScene>> Session::prepare(LoadedScene& loaded,
                                                                const View& view,
                                                                double* prepare_ms) {
    Timer timer;
    TEXEL_TRY(device());
    scene::Scene& scene = loaded.scene;
    const float by = view.default_anisotropy.value_or(-1.0f);
    const auto earlier = loaded.prepared.find(by);
    // No view wants a level finer than the finest one loaded: an upload from those covers
    // any view without measuring what it samples (a turntable measured every view).
    std::vector<std::uint32_t> finest(scene.textures.size());
    for (std::size_t i = 0; i < finest.size(); ++i) {
        finest[i] = scene.textures[i].level;
    }
    if (earlier != loaded.prepared.end() && covers(earlier->second.first_levels, finest)) {
        *prepare_ms = 0.0;
        return earlier->second.scene;
    }
    std::vector<std::uint32_t> wanted(scene.textures.size(), 0);
    std::vector<std::string> notes(scene.textures.size(), "all levels: --texture-levels all");
    const render::SampledFootprints* footprints =
        view.levels == TextureLevels::View ? view_footprints(loaded.key, view, scene) : nullptr;
    if (footprints) {
        const std::vector<render::SampledLevels> levels = footprints->levels(scene);
        for (std::size_t i = 0; i < levels.size(); ++i) {
            const scene::Texture& t = scene.textures[i];
            if ((t.device_mips || t.mips.empty()) &&
                image::mip_level_count(t.pixels.width(), t.pixels.height()) > 1) {
                // The renderer makes this chain on upload (blits, or the CPU pyramid where
                // that is the device's faster path) from `pixels`: made from a coarser level
                // it would be another chain, not the one the whole upload samples.
                wanted[i] = t.level;
                notes[i] =
                    "all levels: its chain is made on upload (--mips blit, or no chain "
                    "from the loader)";
                continue;
            }
            wanted[i] = std::max(levels[i].first_level, t.level);
            notes[i] = levels[i].note;
        }
    }
    if (earlier != loaded.prepared.end()) {
        if (covers(earlier->second.first_levels, wanted)) {
            *prepare_ms = 0.0;
            return earlier->second.scene;
        }
        // This view samples finer levels than were uploaded: upload again with both's.
        for (std::size_t i = 0; i < wanted.size(); ++i) {
            wanted[i] = std::min(wanted[i], earlier->second.first_levels[i]);
        }
        loaded.prepared.erase(earlier);
    }
    for (std::size_t i = 0; i < wanted.size(); ++i) {
        scene.textures[i].first_level = wanted[i];
        scene.textures[i].levels_note = notes[i];
    }
    auto prepared = m_device->renderer->prepare(scene, view.default_anisotropy);
    TEXEL_TRY(prepared);
    *prepare_ms = timer.elapsed_ms();
    ++m_uploads;
    loaded.prepared[by] = {*prepared, wanted};
    return *prepared;
}

Result<render::RenderResult> Session::render(const SceneSource& source, const View& view,
                                             render::RenderSettings settings) {
    double load_ms = 0.0;
    double prepare_ms = 0.0;
    auto loaded = load(source, view, &load_ms);
    wait_for_device();
    TEXEL_TRY(loaded);
    auto camera = view_camera(view, (*loaded)->scene);
    TEXEL_TRY(camera);
    auto prepared = prepare(**loaded, view, &prepare_ms);
    TEXEL_TRY(prepared);
    write_cache_in_background(**loaded, false);
    settings.width = view.width;
    settings.height = view.height;
    settings.camera = *camera;
    settings.default_anisotropy = view.default_anisotropy;
    auto result = m_device->renderer->render(**prepared, settings);
    TEXEL_TRY(result);
    result->stats.scene_load_ms = (*loaded)->load_ms;
    result->stats.scene_uploaded = prepare_ms > 0.0;
    if (prepare_ms > 0.0) {
        result->stats.upload_ms = prepare_ms;
    }
    return result;
}

}  // namespace texel::session
