#pragma once
// The session of texel render, batch and bench: jobs over one device, scenes loaded once
// and shared, device start-up overlapped with the first load, view-dependent level picking
// and reloads, and the background texture-cache writer.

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

#include "common/render_session.hpp"
#include "render/renderer.hpp"
#include "render/texture_levels.hpp"
#include "scene/gltf_loader.hpp"
#include "texel/job_plan.hpp"

namespace texel::cli::job {

// Jobs over one session. The session is made when the first job needs it (after its scene
// loaded, so a missing file fails before any device work).
class JobRunner {
public:
    explicit JobRunner(samples::SessionOptions session) : m_session_options(std::move(session)) {}
    ~JobRunner() { join_cache_writes(); }
    JobRunner(const JobRunner&) = delete;
    JobRunner& operator=(const JobRunner&) = delete;

    // Renders one job and writes its output atomically. On a failure once rendering has
    // begun, an earlier .png/.exr at the output is removed so no stale result remains.
    std::optional<Failure> run(const Job& job, JobTimes* times, bool print_stats);

    // One loaded, adjusted and (per anisotropy) prepared scene.
    struct Loaded {
        scene::Scene scene;
        double load_ms = 0.0;
        struct Prepared {
            std::shared_ptr<render::PreparedScene> scene;
            std::vector<std::uint32_t> first_levels;  // per texture, as uploaded
        };
        std::map<float, Prepared> prepared;  // by --default-anisotropy, -1: device default
    };
    Result<Loaded*> load(const Job& job, double* load_ms);
    Result<samples::RenderSession*> session();
    // Uploads the scene for the job's camera (only the texture levels it samples with
    // --texture-levels view); a later job reuses the upload when it needs no finer level.
    Result<std::shared_ptr<render::PreparedScene>> prepare(Loaded& loaded, const Job& job,
                                                           double* prepare_ms);

    // The texture-cache entries the last load left (GltfOptions::defer_cache_writes),
    // written on a thread of their own while the device compiles shaders and renders.
    // With release_pixels_after_upload, the CPU copies of the textures go once uploaded:
    // those the cache still needs go to the writer, which frees each after writing it.
    void write_cache_in_background(Loaded& loaded, const Job& job);
    void join_cache_writes();
    // For a runner of one job: after the upload nothing reads a texture's CPU pixels (the
    // render reads samplers only; the traced reference is the exception, and keeps them).
    void release_pixels_after_upload() { m_release_pixels = true; }

    std::size_t scenes_loaded() const { return m_loads; }  // loads done, reloads included
    // The most scenes held at once (texel batch releases each after its last job).
    std::size_t scenes_held_at_most() const { return m_held_at_most; }
    // Lets the scene `key` (loaded_key) go: no later job needs it.
    void release(const std::string& key) {
        if (auto it = m_scenes.find(key); it != m_scenes.end()) {
            join_cache_writes();  // the writer may still read its pixels
            m_scenes.erase(it);
        }
    }
    std::uint32_t uploads() const { return m_uploads; }
    samples::RenderSession* current_session() const { return m_session.get(); }

private:
    // The first job brings the device up while its scene loads (file parsing, image
    // decoding): the two are independent. session() then finds it made, or its error.
    void start_device();
    void wait_for_device();
    Result<samples::RenderSession*> make_session();
    bool needs_finer_levels(const Loaded& loaded, const Job& job);
    // The texture levels the job's view samples (--texture-levels view), measured once per
    // job: by the loader's level picker while it loads, else here. Null without a device or
    // a camera.
    const render::SampledFootprints* view_footprints(const Job& job, const scene::Scene& scene);
    // The default anisotropy samplers without a named filter get on this device.
    float job_anisotropy(const Job& job) const;
    // What the loader keeps of each texture (GltfOptions::pick_level) for the job's view.
    std::function<std::uint32_t(const scene::Scene&, int, std::uint32_t, std::uint32_t)>
    level_picker(const Job& job);

    std::optional<Failure> render_and_write(const Job& job, JobTimes* times, bool print_stats,
                                            bool* rendering);

    samples::SessionOptions m_session_options;
    std::unique_ptr<samples::RenderSession> m_session;
    std::optional<Error> m_session_error;  // creation failed: every job reports it
    std::map<std::string, std::unique_ptr<Loaded>> m_scenes;
    std::uint32_t m_uploads = 0;
    std::size_t m_loads = 0;
    std::size_t m_held_at_most = 0;
    std::shared_future<void> m_device_up;
    std::set<std::string> m_reloaded;  // scenes loaded again with every level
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
    ViewKey view_key(const Job& job, const scene::Camera& camera) const;
    std::shared_ptr<ViewFootprints> m_view;
    std::vector<scene::TextureCacheWrite> m_cache_writes;
    std::future<void> m_cache_writer;
    bool m_release_pixels = false;
};

}  // namespace texel::cli::job
