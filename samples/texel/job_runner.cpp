// texel/job_runner.hpp: the JobRunner's members.
#include "texel/job_runner.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "common/render_session.hpp"
#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/paths.hpp"
#include "core/progress.hpp"
#include "core/stats.hpp"
#include "core/timer.hpp"
#include "image/image_io.hpp"
#include "image/mip.hpp"
#include "image/pyramid.hpp"
#include "image/ripmap.hpp"
#include "image/texture_cache.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "render/pipeline_library.hpp"
#include "render/render_target.hpp"
#include "render/renderer.hpp"
#include "render/texture_levels.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/filter_presets.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/ray_trace.hpp"
#include "scene/uv_generation.hpp"
#include "texel/commands.hpp"
#include "texel/environment_options.hpp"
#include "texel/surface_options.hpp"
#include "vk/context.hpp"

namespace texel::cli::job {
namespace fs = std::filesystem;

void JobRunner::write_cache_in_background(Loaded& loaded, const Job& job) {
    join_cache_writes();
    std::vector<scene::TextureCacheWrite> writes = std::move(m_cache_writes);
    m_cache_writes.clear();
    if (writes.empty() && (!m_release_pixels || job.env.traced)) {
        return;
    }
    // The writer reads the loaded scene's textures, or (with release_pixels_after_upload)
    // takes those it writes over into a scene of its own, and the rest go now.
    std::shared_ptr<const scene::Scene> source(std::shared_ptr<void>(), &loaded.scene);
    if (m_release_pixels && !job.env.traced) {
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

void JobRunner::join_cache_writes() {
    if (m_cache_writer.valid()) {
        m_cache_writer.wait();
    }
}

void JobRunner::start_device() {
    if (!m_session && !m_session_error && !m_device_up.valid()) {
        m_device_up = std::async(std::launch::async, [this] { (void)make_session(); }).share();
    }
}

void JobRunner::wait_for_device() {
    if (m_device_up.valid()) {
        m_device_up.wait();
        m_device_up = {};
    }
}

std::function<std::uint32_t(const scene::Scene&, int, std::uint32_t, std::uint32_t)>
JobRunner::level_picker(const Job& job) {
    const RenderOptions& o = job.o;
    // What changes samplers, coordinates or surfaces after loading keeps every level
    // there; the upload still leaves out what the view does not sample.
    if (o.texture_levels != "view" || o.mips != "cpu" || job.filter || !o.texture.empty() ||
        job.uv.enabled || !o.surface.empty() || !o.height.empty()) {
        return {};
    }
    auto view = std::make_shared<ViewFootprints>();
    m_view = view;  // view_footprints takes it over when the key matches
    std::shared_future<void> device_up = m_device_up;
    return [this, job, view, device_up](const scene::Scene& scene, int index, std::uint32_t w,
                                        std::uint32_t h) -> std::uint32_t {
        std::call_once(view->once, [&] {
            auto camera = choose_camera(job, scene);
            if (!camera) {
                return;  // reported when the job renders
            }
            if (!job.o.default_anisotropy && device_up.valid()) {
                device_up.wait();  // the device's default anisotropy decides the footprint
            }
            if (job.o.default_anisotropy || m_session) {
                view->key = view_key(job, *camera);
                view->footprints = render::SampledFootprints::measure(
                    scene, *camera, job.size.width, job.size.height, view->key.anisotropy);
            }
        });
        const std::optional<render::SampledFootprints>& plan = view->footprints;
        if (!plan) {
            return 0;
        }
        // Every texture made from the same image shares the pixels (Texture::shared_key).
        const std::string& key = scene.textures[index].shared_key;
        std::uint32_t first = plan->levels(index, w, h).first_level;
        for (std::size_t i = 0; i < scene.textures.size(); ++i) {
            if (static_cast<int>(i) != index && !key.empty() &&
                scene.textures[i].shared_key == key) {
                first = std::min(first, plan->levels(i, w, h).first_level);
            }
        }
        return first;
    };
}

Result<JobRunner::Loaded*> JobRunner::load(const Job& job, double* load_ms) {
    const RenderOptions& o = job.o;
    const std::string key = loaded_key(job);
    start_device();
    if (auto it = m_scenes.find(key); it != m_scenes.end()) {
        if (!needs_finer_levels(*it->second, job)) {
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
    if (o.gltf_scene >= 0) {
        gltf_options.scene = o.gltf_scene;
    }
    gltf_options.variant = o.variant;
    gltf_options.cpu_mips = o.mips == "cpu";
    gltf_options.max_memory = job.max_memory;
    if (!m_reloaded.count(key)) {
        gltf_options.pick_level = level_picker(job);
    }
    if (!o.no_cache) {
        gltf_options.texture_cache_dir = paths::cache_dir() / "textures";
        gltf_options.texture_cache_limit = texture_cache_limit();
        gltf_options.defer_cache_writes = &cache_writes;
    }
    auto scene = job.ref.file.empty() ? scene::make_builtin_scene(job.ref.builtin)
                                      : scene::load_gltf(job.ref.file, gltf_options);
    TEXEL_TRY(scene);
    auto loaded = std::make_unique<Loaded>();
    loaded->scene = std::move(*scene);
    TEXEL_TRY(adjust_scene(job, loaded->scene, &cache_writes));
    for (scene::Texture& t : loaded->scene.textures) {
        t.device_mips = o.mips == "blit";
        t.transcode_bc7 = t.transcode_bc7 && o.basis_target == "bc7";
    }
    TEXEL_TRY(apply_surface(job.surface, loaded->scene));
    TEXEL_TRY(apply_environment(job.env, loaded->scene));
    if (job.env.method == render::EnvMethod::Dynamic && !job.env.traced &&
        !loaded->scene.has_reflections()) {
        log::warn("--env-method dynamic: " + loaded->scene.name +
                  " has no mirror material (--material mirror, or chrome above 0), so the "
                  "probe has nothing to reflect into; the picture is as without it");
    }
    fit_environment_to_budget(job, loaded->scene);
    loaded->load_ms = timer.elapsed_ms();
    *load_ms = loaded->load_ms;
    join_cache_writes();
    m_cache_writes = std::move(cache_writes);
    Loaded* p = loaded.get();
    m_scenes.emplace(key, std::move(loaded));
    ++m_loads;
    m_held_at_most = std::max(m_held_at_most, m_scenes.size());
    return p;
}

// A later job of a scene loaded without its finer levels (Texture::level) may sample them.
bool JobRunner::needs_finer_levels(const Loaded& loaded, const Job& job) {
    const scene::Scene& scene = loaded.scene;
    const bool partial = std::any_of(scene.textures.begin(), scene.textures.end(),
                                     [](const scene::Texture& t) { return t.level > 0; });
    if (!partial) {
        return false;
    }
    wait_for_device();
    const render::SampledFootprints* view = view_footprints(job, scene);
    if (!view || job.o.texture_levels != "view") {
        return true;
    }
    const std::vector<render::SampledLevels> levels = view->levels(scene);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        if (levels[i].first_level < scene.textures[i].level) {
            return true;
        }
    }
    return false;
}

float JobRunner::job_anisotropy(const Job& job) const {
    return job.o.default_anisotropy.value_or(m_session ? m_session->renderer->default_anisotropy()
                                                       : 1.0f);
}

JobRunner::ViewKey JobRunner::view_key(const Job& job, const scene::Camera& camera) const {
    const float aspect = static_cast<float>(job.size.width) / static_cast<float>(job.size.height);
    return {loaded_key(job), camera.view_projection(aspect), job.size.width, job.size.height,
            job_anisotropy(job)};
}

const render::SampledFootprints* JobRunner::view_footprints(const Job& job,
                                                            const scene::Scene& scene) {
    auto camera = choose_camera(job, scene);
    if (!camera || !m_session) {
        return nullptr;
    }
    const ViewKey key = view_key(job, *camera);
    if (!m_view || !m_view->footprints || !(m_view->key == key)) {
        m_view = std::make_shared<ViewFootprints>();
        m_view->key = key;
        m_view->footprints = render::SampledFootprints::measure(scene, *camera, job.size.width,
                                                                job.size.height, key.anisotropy);
    }
    return &*m_view->footprints;
}

Result<samples::RenderSession*> JobRunner::session() {
    wait_for_device();
    return make_session();
}

Result<samples::RenderSession*> JobRunner::make_session() {
    if (m_session_error) {
        return *m_session_error;
    }
    if (!m_session) {
        auto s = samples::RenderSession::create(m_session_options);
        if (!s) {
            m_session_error = s.error();
            return s.error();
        }
        m_session = std::move(*s);
    }
    return m_session.get();
}

Result<std::shared_ptr<render::PreparedScene>> JobRunner::prepare(Loaded& loaded, const Job& job,
                                                                  double* prepare_ms) {
    Timer timer;
    scene::Scene& scene = loaded.scene;
    const float key = job.o.default_anisotropy.value_or(-1.0f);
    std::vector<std::uint32_t> wanted(scene.textures.size(), 0);
    std::vector<std::string> notes(scene.textures.size(), "all levels: --texture-levels all");
    const render::SampledFootprints* view =
        job.o.texture_levels == "view" ? view_footprints(job, scene) : nullptr;
    if (view) {
        const std::vector<render::SampledLevels> levels = view->levels(scene);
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
    if (auto it = loaded.prepared.find(key); it != loaded.prepared.end()) {
        bool covered = true;
        for (std::size_t i = 0; i < wanted.size(); ++i) {
            covered = covered && it->second.first_levels[i] <= wanted[i];
        }
        if (covered) {
            *prepare_ms = 0.0;
            return it->second.scene;
        }
        // This view samples finer levels than were uploaded: upload again with both's.
        for (std::size_t i = 0; i < wanted.size(); ++i) {
            wanted[i] = std::min(wanted[i], it->second.first_levels[i]);
        }
        loaded.prepared.erase(it);
    }
    for (std::size_t i = 0; i < wanted.size(); ++i) {
        scene.textures[i].first_level = wanted[i];
        scene.textures[i].levels_note = notes[i];
    }
    auto prepared = m_session->renderer->prepare(scene, job.o.default_anisotropy);
    TEXEL_TRY(prepared);
    *prepare_ms = timer.elapsed_ms();
    ++m_uploads;
    loaded.prepared[key] = {*prepared, wanted};
    return *prepared;
}

std::optional<Failure> JobRunner::run(const Job& job, JobTimes* times, bool print_stats) {
    bool rendering = false;
    std::optional<Failure> failure = render_and_write(job, times, print_stats, &rendering);
    // A failure while rendering (from device creation on: a size or sample count the device
    // cannot do, the render, validation, the write): an image left from an earlier run
    // would pass for this run's result. Only a .png or .exr texel would have written goes
    // (the extension and the inputs were checked before); any earlier failure, usage errors
    // included, leaves every file as it was.
    if (failure && rendering && job.has_output) {
        std::error_code ec;
        const std::string& out = job.o.output;
        if (fs::is_regular_file(out, ec) && image::output_kind(out).ok() && fs::remove(out, ec)) {
            log::warn("removed the earlier " + out + " so no stale output remains");
        }
    }
    return failure;
}

std::optional<Failure> JobRunner::render_and_write(const Job& job, JobTimes* times,
                                                   bool print_stats, bool* rendering) {
    Timer total;
    const RenderOptions& o = job.o;
    if (job.has_output) {
        if (auto writable = image::check_writable(o.output); !writable) {
            return run_failure(writable.error());
        }
    }
    auto loaded = load(job, &times->load_ms);
    wait_for_device();
    if (!loaded) {
        return run_failure(loaded.error());
    }
    const scene::Scene& scene = (*loaded)->scene;
    if (job.has_output) {
        for (const fs::path& input : scene.source_files) {
            if (same_file(o.output, input)) {
                return usage_failure(make_error(ErrorCode::InvalidArgument,
                                                "-o " + o.output + " is a file of the scene " +
                                                    o.scene + " (" + input.string() +
                                                    "); refusing to write over an input"));
            }
        }
    }
    if (auto rip = check_ripmaps(job, scene); !rip) {
        return usage_failure(rip.error());
    }
    auto camera = choose_camera(job, scene);
    if (!camera) {
        return run_failure(camera.error());
    }
    auto s = session();
    if (!s) {
        return run_failure(s.error());
    }
    // From here on the device is up: a failure may leave a stale output to remove.
    *rendering = true;
    samples::RenderSession& session = **s;
    const vk::Context& ctx = *session.context;
    if (auto limits = check_device_limits(ctx, job); !limits) {
        return run_failure(limits.error());
    }
    const vk::ValidationCounts before = ctx.validation_counts();
    auto prepared = prepare(**loaded, job, &times->prepare_ms);
    if (!prepared) {
        return run_failure(prepared.error());
    }
    write_cache_in_background(**loaded, job);
    Timer render_timer;
    render::RenderSettings settings = render_settings(job, *camera);
    // The ray-traced reference is made on the CPU and shown through the same tonemap.
    image::Image traced;
    if (job.env.traced) {
        scene::TraceOptions trace;
        trace.width = job.size.width;
        trace.height = job.size.height;
        trace.background_environment = job.env.background;
        trace.transparent_misses = job.background.has_value();  // composited by the tonemap
        trace.samples = job.env.trace_samples;
        auto image = scene::trace_reference(scene, *camera, trace);
        if (!image) {
            // A material the reference does not shade: the combination never succeeds.
            return image.error().code == ErrorCode::Unsupported ? usage_failure(image.error())
                                                                : run_failure(image.error());
        }
        traced = std::move(*image);
        settings.hdr_image = &traced;
    }
    auto result = session.renderer->render(**prepared, settings);
    if (!result) {
        return run_failure(result.error());
    }
    times->render_ms = render_timer.elapsed_ms();
    times->gpu_ms = result->stats.draw_gpu_ms;
    const vk::ValidationCounts after = ctx.validation_counts();
    if (after.total() != before.total()) {
        return run_failure(make_error(
            ErrorCode::ValidationError,
            "the validation layer reported " + std::to_string(after.errors - before.errors) +
                " errors and " + std::to_string(after.warnings - before.warnings) +
                " warnings; nothing was written"));
    }
    if (!job.has_output) {
        times->total_ms = total.elapsed_ms();
        return std::nullopt;
    }
    Timer write_timer;
    auto kind = image::output_kind(o.output);
    // A translucent background keeps the alpha channel (straight in PNG, associated in EXR).
    const bool alpha = job.background && (*job.background)[3] < 1.0f;
    const Status saved =
        *kind == image::FileKind::Exr
            ? image::save_image(o.output, result->hdr)
            : image::save_image(
                  o.output, alpha ? result->ldr : result->ldr.converted(image::PixelType::U8, 3));
    if (!saved) {
        return run_failure(saved.error());
    }
    times->write_ms = write_timer.elapsed_ms();
    result->stats.write_ms = times->write_ms;
    result->stats.scene_load_ms = (*loaded)->load_ms;
    result->stats.scene_uploaded = times->prepare_ms > 0.0;
    if (times->prepare_ms > 0.0) {
        result->stats.upload_ms = times->prepare_ms;
    }
    if (o.default_anisotropy) {
        result->stats.default_anisotropy_source = "--default-anisotropy";
    }
    std::printf(
        "wrote %s (%ux%u, %s%s)\n", o.output.c_str(), job.size.width, job.size.height,
        *kind == image::FileKind::Exr ? "linear half-float EXR" : "8-bit sRGB PNG",
        alpha ? (*kind == image::FileKind::Exr ? ", associated alpha" : " with straight alpha")
              : "");
    if (print_stats) {
        render::print_stats(stdout, result->stats);
    }
    times->total_ms = total.elapsed_ms();
    return std::nullopt;
}

}  // namespace texel::cli::job
