#pragma once
// One job of texel render, batch and bench, before any device: its options checked and
// planned (plan_job), its camera, its scene adjusted to the options, its render settings,
// and what identifies a loaded scene (loaded_key). The JobRunner (job_runner.hpp) runs them.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "render/renderer.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/scene.hpp"
#include "session/device.hpp"
#include "session/session.hpp"
#include "texel/cli_options.hpp"
#include "texel/environment_options.hpp"
#include "texel/surface_options.hpp"

namespace texel::cli::job {

constexpr float kDefaultAzimuth = 30.0f;  // scene::AutoCamera's

// Why a job stopped, and the exit code a lone `texel render` gives for it.
struct Failure {
    int code = kExitFailure;
    std::string message;
};

inline Failure usage_failure(const Error& e) {
    return {kExitUsage, e.message};
}
inline Failure run_failure(const Error& e) {
    return {kExitFailure, e.message};
}

// A job whose options passed every check that needs neither a file nor a device.
struct Job {
    RenderOptions o;
    Size size;
    CameraSpec camera;
    std::optional<scene::AutoCamera> autocam;
    render::Tonemap tonemap = render::Tonemap::Aces;
    UvMapSpec uv;
    std::optional<glm::vec4> background;
    SceneRef ref;
    std::optional<scene::Sampler> filter;
    EnvironmentPlan env;
    SurfacePlan surface;
    bool has_output = true;        // texel bench renders without writing
    std::uint64_t max_memory = 0;  // --max-memory in bytes
    session::TextureLevels texture_levels = session::TextureLevels::View;
    session::MipSource mips = session::MipSource::Cpu;
    session::BasisTarget basis_target = session::BasisTarget::Bc7;
};

struct JobTimes {
    double load_ms = 0.0;     // 0 when the scene was loaded by an earlier job
    double prepare_ms = 0.0;  // upload; 0 when an earlier job's upload was reused
    double render_ms = 0.0;   // the render call (pipelines, passes, readback)
    std::optional<double> gpu_ms;
    double write_ms = 0.0;
    double total_ms = 0.0;
};

// Errors are usage errors (exit 2) except a scene texel cannot read (exit 1): `code`
// receives which.
Result<Job> plan_job(const RenderOptions& o, bool has_output, int* code);
// The render's camera. A glTF file gets the automatic camera unless --camera N picks one
// of its own; a built-in scene keeps its camera unless an automatic-camera option is given.
Result<scene::Camera> choose_camera(const Job& job, const scene::Scene& scene);
// --filter and --texture applied to a loaded scene, then --uv-map. The texture-cache
// entries the load left to write (`cache_writes`) lose those of replaced textures: they
// would store the --texture image under the file's key.
Status adjust_scene(const Job& job, scene::Scene& scene,
                    std::vector<scene::TextureCacheWrite>* cache_writes);
// A rip-map atlas is about twice the texture's size along each axis: a combination that
// cannot fit the largest image any Vulkan 1.3 device texel runs on accepts is a usage
// error, not a failure halfway through the upload.
Status check_ripmaps(const Job& job, const scene::Scene& scene);
// The job's size and sample count against the device, the error naming the option.
Status check_device_limits(const session::Device& device, const Job& job);
render::RenderSettings render_settings(const Job& job, const scene::Camera& camera);
// What the job's scene is made from: the file or built-in scene, and the options that
// change it once loaded (adjust_scene, the surface, the environment).
session::SceneSource scene_source(const Job& job);
// The job's camera, size and the choices that decide which texture levels it samples.
session::View job_view(const Job& job);
// What identifies a loaded scene: jobs with the same key share it.
std::string loaded_key(const Job& job);

}  // namespace texel::cli::job
