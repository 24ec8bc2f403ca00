#include "texel/jobs.hpp"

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

namespace texel::cli {
namespace {
namespace fs = std::filesystem;

// The largest rip-map atlas side accepted before any device is known (lavapipe's and most
// GPUs' maxImageDimension2D); the device's own limit is checked again at upload.
constexpr std::uint32_t kMaxRipmapAtlasSide = 16384;
constexpr float kDefaultAzimuth = 30.0f;  // scene::AutoCamera's

// Why a job stopped, and the exit code a lone `texel render` gives for it.
struct Failure {
    int code = kExitFailure;
    std::string message;
};
Failure usage_failure(const Error& e) {
    return {kExitUsage, e.message};
}
Failure run_failure(const Error& e) {
    return {kExitFailure, e.message};
}

// The automatic camera's settings from the options, or an error naming the bad one.
Result<std::optional<scene::AutoCamera>> auto_camera(const RenderOptions& o) {
    if (!o.azimuth && !o.elevation && !o.distance_scale && !o.fov) {
        return std::optional<scene::AutoCamera>{};
    }
    scene::AutoCamera a;
    auto bad = [](const std::string& what) { return make_error(ErrorCode::InvalidArgument, what); };
    if (o.azimuth) {
        if (!std::isfinite(*o.azimuth)) {
            return bad("--azimuth must be finite");
        }
        a.azimuth_deg = *o.azimuth;
    }
    if (o.elevation) {
        if (!(std::fabs(*o.elevation) <= 90.0f)) {
            return bad("--elevation must be between -90 and 90 degrees");
        }
        a.elevation_deg = *o.elevation;
    }
    if (o.distance_scale) {
        if (!(*o.distance_scale > 0.0f && *o.distance_scale <= 1000.0f)) {
            return bad("--distance-scale must be above 0 and at most 1000");
        }
        a.distance_scale = *o.distance_scale;
    }
    if (o.fov) {
        if (!(*o.fov >= 1.0f && *o.fov <= 170.0f)) {
            return bad("--fov must be between 1 and 170 degrees");
        }
        a.fov_y_deg = *o.fov;
    }
    return std::optional<scene::AutoCamera>{a};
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
};

// Errors are usage errors (exit 2) except a scene texel cannot read (exit 1): `code`
// receives which.
Result<Job> plan_job(const RenderOptions& o, bool has_output, int* code) {
    *code = kExitUsage;
    Job job;
    job.o = o;
    job.has_output = has_output;
    auto size = parse_size(o.size);
    TEXEL_TRY(size);
    job.size = *size;
    auto budget = memory_budget(o.max_memory);
    TEXEL_TRY(budget);
    job.max_memory = *budget;
    // The render targets: per sample RGBA16F colour and 32-bit depth, per pixel the
    // resolved and tonemapped images, their read-back copies and the CPU images (peak RSS
    // on lavapipe at 4096^2: 43 bytes a pixel with 1 sample, 86 with 4).
    const std::uint64_t target_bytes =
        std::uint64_t{job.size.width} * job.size.height * (o.msaa * 14ull + 32ull);
    if (target_bytes > job.max_memory) {
        return make_error(ErrorCode::InvalidArgument,
                          "--size " + o.size +
                              (o.msaa > 1 ? " --msaa " + std::to_string(o.msaa) : "") +
                              ": the render targets need " + format_bytes(target_bytes) +
                              ", more than the memory budget of " + format_bytes(job.max_memory) +
                              (o.max_memory.empty() ? " (half this machine's memory; --max-memory "
                                                      "sets it)"
                                                    : " (--max-memory)"));
    }
    auto camera = parse_camera(o.camera);
    TEXEL_TRY(camera);
    job.camera = *camera;
    auto autocam = auto_camera(o);
    TEXEL_TRY(autocam);
    job.autocam = *autocam;
    // --fov is part of every perspective camera texel places (automatic, orbit, lookat);
    // the placement options belong to the automatic camera alone, and a glTF camera has
    // its own field of view.
    if (job.camera.kind == CameraSpec::Kind::Index && job.autocam) {
        return make_error(ErrorCode::InvalidArgument,
                          "--azimuth, --elevation, --distance-scale and --fov set the automatic "
                          "camera; they cannot be combined with --camera " +
                              o.camera + " (the file's own camera, with its own field of view)");
    }
    if (job.camera.kind != CameraSpec::Kind::SceneDefault &&
        (o.azimuth || o.elevation || o.distance_scale)) {
        return make_error(ErrorCode::InvalidArgument,
                          "--azimuth, --elevation and --distance-scale place the automatic camera; "
                          "they cannot be combined with --camera " +
                              o.camera);
    }
    auto tonemap = render::parse_tonemap(o.tonemap);
    if (!tonemap) {
        return make_error(ErrorCode::InvalidArgument, "--tonemap: " + tonemap.error().message);
    }
    job.tonemap = *tonemap;
    if (o.texture_levels != "view" && o.texture_levels != "all") {
        return make_error(ErrorCode::InvalidArgument,
                          "--texture-levels " + o.texture_levels + ": expected view or all");
    }
    if (o.mips != "cpu" && o.mips != "blit") {
        return make_error(ErrorCode::InvalidArgument,
                          "--mips " + o.mips + ": expected cpu or blit");
    }
    if (o.basis_target != "bc7" && o.basis_target != "rgba8") {
        return make_error(ErrorCode::InvalidArgument,
                          "--basis-target " + o.basis_target + ": expected bc7 or rgba8");
    }
    if (!std::isfinite(o.exposure) || std::fabs(o.exposure) > 64.0f) {
        return make_error(ErrorCode::InvalidArgument,
                          "--exposure must be a finite EV between -64 and 64");
    }
    if (o.msaa != 1 && o.msaa != 4) {
        return make_error(ErrorCode::InvalidArgument,
                          "--msaa " + std::to_string(o.msaa) + ": 1 or 4 samples per pixel");
    }
    if (o.default_anisotropy &&
        !(std::isfinite(*o.default_anisotropy) && *o.default_anisotropy >= 1.0f &&
          *o.default_anisotropy <= 64.0f)) {
        return make_error(ErrorCode::InvalidArgument,
                          "--default-anisotropy must be between 1 and 64");
    }
    auto uv = parse_uv_mapping(o.uv_map, o.uv_method, o.uv_method_given);
    TEXEL_TRY(uv);
    job.uv = *uv;
    auto env = plan_environment(o);
    TEXEL_TRY(env);
    job.env = *env;
    job.env.max_memory = job.max_memory;
    if (job.env.highlights == render::Highlights::Cube) {
        // The specular map's RGBA32F faces on the CPU, in the staging buffer and on the
        // device (the irradiance map is at most 32^2).
        const std::uint64_t side = job.env.highlight_size;
        const std::uint64_t cube_bytes = 3ull * 6ull * side * side * 16ull;
        if (target_bytes + cube_bytes > job.max_memory) {
            return make_error(ErrorCode::InvalidArgument,
                              "--highlights " + o.highlights + ": the light cube map needs " +
                                  format_bytes(cube_bytes) + ", which with the render targets' " +
                                  format_bytes(target_bytes) + " exceeds the memory budget of " +
                                  format_bytes(job.max_memory));
        }
    }
    auto surface = plan_surface(o);
    TEXEL_TRY(surface);
    job.surface = *surface;
    // The ray-traced reference traces the base surfaces, lit by the scene's lights and
    // projectors: what it would leave out is refused rather than drawn without.
    if (job.env.traced && job.surface.surface && *job.surface.surface != scene::Surface::Flat) {
        return make_error(ErrorCode::InvalidArgument,
                          "--env-method traced does not trace --surface " + o.surface +
                              " (the reference traces the base surface only)");
    }
    if (!o.background.empty() && o.background != "environment") {
        auto b = parse_background(o.background);
        TEXEL_TRY(b);
        job.background = glm::vec4((*b)[0], (*b)[1], (*b)[2], (*b)[3]);
    }
    if (!o.filter.empty()) {
        job.filter = scene::find_render_filter(o.filter);
        if (!job.filter) {
            std::string names;
            for (const auto& p : scene::render_filter_presets()) {
                names += (names.empty() ? "" : ", ") + p.name;
            }
            return make_error(ErrorCode::InvalidArgument,
                              "--filter " + o.filter + ": unknown (" + names + ")");
        }
    }
    auto ref = parse_scene(o.scene);
    if (!ref) {
        *code = kExitFailure;
        return ref.error();
    }
    job.ref = *ref;
    *code = kExitUsage;
    if (!o.variant.empty() && job.ref.file.empty()) {
        return make_error(ErrorCode::InvalidArgument,
                          "--variant " + o.variant + ": built-in scenes have no material variants");
    }
    if (has_output) {
        std::vector<std::pair<std::filesystem::path, std::string>> inputs = {
            {job.ref.file, "the scene file"},
            {o.texture, "the --texture file"},
            {o.job_list, "the job list"}};
        for (const scene::Projector& p : job.env.projectors) {
            inputs.emplace_back(p.file, "the --projector file");
        }
        TEXEL_TRY(check_output_path(o.output, inputs));
    }
    return job;
}

// A camera moved to a new eye keeps the whole scene between its planes: the planes it had
// were fitted to where the automatic camera stood (a lookat eye nearer than that clipped
// the model to a ring), so they widen to the scene's bounding sphere seen from the eye.
scene::Camera fit_depth_range(scene::Camera camera, const scene::Bounds& b) {
    const float radius = std::max(b.radius(), 1e-6f);
    const float d = glm::length(camera.pose.eye - b.center());
    camera.far_plane = std::max(camera.far_plane, d + 2.0f * radius);
    camera.near_plane =
        std::min(camera.near_plane, std::max(d - 1.5f * radius, camera.far_plane * 1e-4f));
    return camera;
}

// The render's camera. A glTF file gets the automatic camera unless --camera N picks one
// of its own; a built-in scene keeps its camera unless an automatic-camera option is given.
Result<scene::Camera> choose_camera(const Job& job, const scene::Scene& scene) {
    const CameraSpec& spec = job.camera;
    const float aspect = static_cast<float>(job.size.width) / static_cast<float>(job.size.height);
    scene::Camera camera = scene.camera;
    switch (spec.kind) {
        case CameraSpec::Kind::SceneDefault:
            if (!job.ref.file.empty() || job.autocam) {
                camera =
                    scene::frame_scene(scene, job.autocam.value_or(scene::AutoCamera{}), aspect);
            }
            return camera;
        case CameraSpec::Kind::Index: {
            if (spec.index >= static_cast<int>(scene.cameras.size())) {
                return make_error(ErrorCode::NotFound, "--camera " + std::to_string(spec.index) +
                                                           ": " + scene.name + " has " +
                                                           std::to_string(scene.cameras.size()) +
                                                           " camera(s)");
            }
            const scene::Camera& c = scene.cameras[spec.index];
            if (!c.placed) {
                return make_error(ErrorCode::NotFound,
                                  "--camera " + std::to_string(spec.index) + ": " + scene.name +
                                      ": cameras[" + std::to_string(spec.index) +
                                      "] is not used by any node of the scene rendered");
            }
            return c;
        }
        case CameraSpec::Kind::Orbit: {
            if (job.autocam) {  // --fov alone (plan_job refuses the placement options here)
                camera.projection = scene::Projection::Perspective;
                camera.fov_y_deg = job.autocam->fov_y_deg;
            }
            const scene::Bounds b = scene.bounds();
            const float distance =
                spec.distance.value_or(1.1f * math::framing_distance(std::max(b.radius(), 1e-3f),
                                                                     camera.fov_y_deg, aspect));
            camera.pose = math::orbit(b.center(), spec.azimuth_deg, spec.elevation_deg, distance);
            return fit_depth_range(camera, b);
        }
        case CameraSpec::Kind::LookAt:
            if (job.autocam) {
                camera.projection = scene::Projection::Perspective;
                camera.fov_y_deg = job.autocam->fov_y_deg;
            }
            camera.pose.eye = {spec.eye[0], spec.eye[1], spec.eye[2]};
            camera.pose.target = {spec.target[0], spec.target[1], spec.target[2]};
            return fit_depth_range(camera, scene.bounds());
    }
    return camera;
}

// --filter and --texture applied to a loaded scene, then --uv-map. The texture-cache
// entries the load left to write (`cache_writes`) lose those of replaced textures: they
// would store the --texture image under the file's key.
Status adjust_scene(const Job& job, scene::Scene& scene,
                    std::vector<scene::TextureCacheWrite>* cache_writes) {
    if (job.filter) {
        for (scene::Texture& t : scene.textures) {
            const scene::Sampler kept = t.sampler;
            t.sampler = *job.filter;
            // The preset is the filter; where the texture repeats or clamps stays the file's.
            t.sampler.wrap_s = kept.wrap_s;
            t.sampler.wrap_t = kept.wrap_t;
            t.sampler.border = kept.border;
            t.sampler.border_color = kept.border_color;
        }
    }
    if (!job.o.texture.empty()) {
        // The device limit is checked again at upload; 16384 bounds what is read here, and
        // the header's claim the memory budget first.
        TEXEL_TRY(claim_image_file(job.o.texture, "--texture", job.max_memory));
        auto tex = image::load_texture(job.o.texture, image::TextureUsage::Color, 16384);
        TEXEL_TRY(tex);
        // Base colour only: a normal or metallic-roughness map replaced by a colour image
        // would be a wrong picture, not a texture swap.
        std::vector<bool> base_colour(scene.textures.size(), false);
        for (const scene::Material& m : scene.materials) {
            if (m.base_color_texture >= 0 &&
                static_cast<std::size_t>(m.base_color_texture) < base_colour.size()) {
                base_colour[m.base_color_texture] = true;
            }
        }
        // The loader's CPU chain (--mips cpu) is made again from the new image; without one
        // the renderer makes it, as for any texture.
        std::vector<image::Image> mips;
        bool mips_made = false;
        for (std::size_t i = 0; i < scene.textures.size(); ++i) {
            if (!base_colour[i]) {
                continue;
            }
            scene::Texture& t = scene.textures[i];
            const bool cpu_chain = !t.mips.empty() || !t.blocks.empty() || t.level > 0;
            if (cpu_chain && job.o.mips == "cpu" && !mips_made) {
                mips = image::build_mips(tex->pixels, image::is_srgb(tex->format));
                mips_made = true;
            }
            scene::replace_texture_image(
                t, job.o.texture, tex->pixels, tex->format,
                cpu_chain && job.o.mips == "cpu" ? mips : std::vector<image::Image>{});
            t.shared_key = "--texture";  // one upload for every base colour
            if (cache_writes) {
                std::erase_if(*cache_writes, [&](const scene::TextureCacheWrite& w) {
                    return w.texture == static_cast<int>(i);
                });
            }
        }
    }
    if (job.uv.enabled) {
        scene::apply_uv_mapping(scene, job.uv.intermediate, job.uv.method);
    }
    return ok_status();
}

// The environment cube's default face size follows the source (no detail lost); a quarter
// of the memory budget bounds it (RGBA16F faces with their mips), halving it until it fits.
void fit_environment_to_budget(const Job& job, scene::Scene& scene) {
    scene::Environment& env = scene.environment;
    if (!env.image || env.face_size != 0) {
        return;
    }
    const std::uint32_t natural = env.resolved_face_size();
    std::uint32_t side = natural;
    auto cube_bytes = [](std::uint64_t n) { return 6ull * n * n * 8ull * 4ull / 3ull; };
    while (side > 16 && cube_bytes(side) > job.max_memory / 4) {
        side /= 2;
    }
    if (side != natural) {
        log::warn("--environment " + job.o.environment + ": a " + std::to_string(natural) +
                  "^2 cube would hold the source's detail; " + std::to_string(side) +
                  "^2 fits a quarter of the memory budget (" + format_bytes(job.max_memory) + ")");
        env.face_size = side;
    }
}

// A rip-map atlas is about twice the texture's size along each axis: a combination that
// cannot fit the largest image any Vulkan 1.3 device texel runs on accepts is a usage
// error, not a failure halfway through the upload.
Status check_ripmaps(const Job& job, const scene::Scene& scene) {
    for (const scene::Texture& t : scene.textures) {
        if (t.sampler.ripmap == scene::RipMap::None) {
            continue;
        }
        const std::uint32_t limit = scene::ripmap_ratio_limit(t.sampler.ripmap);
        const image::RipAtlasExtent e =
            image::ripmap_atlas_extent(t.pixels.width(), t.pixels.height(), limit);
        if (e.width > kMaxRipmapAtlasSide || e.height > kMaxRipmapAtlasSide) {
            return make_error(ErrorCode::Unsupported,
                              "--filter " + job.o.filter + ": texture \"" + t.name + "\" (" +
                                  std::to_string(t.pixels.width()) + "x" +
                                  std::to_string(t.pixels.height()) + ") needs a " +
                                  std::to_string(e.width) + "x" + std::to_string(e.height) +
                                  " rip-map atlas, above " + std::to_string(kMaxRipmapAtlasSide) +
                                  "; use aniso-16 or a smaller texture");
        }
    }
    return ok_status();
}

// The job's size and sample count against the device, the error naming the option.
Status check_device_limits(const vk::Context& ctx, const Job& job) {
    if (auto extent = render::RenderTarget::check_extent(ctx, job.size.width, job.size.height);
        !extent) {
        return make_error(extent.error().code,
                          "--size " + job.o.size + ": " + extent.error().message);
    }
    if (auto samples = render::RenderTarget::check_samples(ctx, job.o.msaa); !samples) {
        return make_error(samples.error().code,
                          "--msaa " + std::to_string(job.o.msaa) + ": " + samples.error().message);
    }
    return ok_status();
}

render::RenderSettings render_settings(const Job& job, const scene::Camera& camera) {
    render::RenderSettings settings;
    settings.width = job.size.width;
    settings.height = job.size.height;
    settings.msaa = job.o.msaa;
    settings.tonemap = job.tonemap;
    settings.exposure_ev = job.o.exposure;
    settings.default_anisotropy = job.o.default_anisotropy;
    settings.background = job.background;
    settings.camera = camera;
    if (!job.o.no_cache) {
        settings.ibl.cache_dir = paths::cache_dir();
    }
    apply_environment_settings(job.env, settings);
    return settings;
}

struct JobTimes {
    double load_ms = 0.0;     // 0 when the scene was loaded by an earlier job
    double prepare_ms = 0.0;  // upload; 0 when an earlier job's upload was reused
    double render_ms = 0.0;   // the render call (pipelines, passes, readback)
    std::optional<double> gpu_ms;
    double write_ms = 0.0;
    double total_ms = 0.0;
};

// $TEXEL_TEXTURE_CACHE_MB bounds the decoded-texture cache (default 2048 MiB).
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

// A file's identity for sharing: its canonical path (./m.gltf, ././m.gltf and m.gltf are
// one file, loaded once), or the text as given where it cannot be resolved.
std::string file_identity(const std::string& path) {
    if (path.empty()) {
        return path;
    }
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
    return ec ? path : canonical.string();
}

// What a loaded scene is made from: jobs with the same key share it.
std::string loaded_key(const Job& job) {
    const RenderOptions& o = job.o;
    return (job.ref.file.empty() ? o.scene : file_identity(job.ref.file)) + "\n" +
           std::to_string(o.gltf_scene) + "\n" + o.variant + "\n" + o.mips + "\n" + o.basis_target +
           "\n" + o.filter + "\n" + file_identity(o.texture) + "\n" + o.uv_map + "\n" +
           (job.uv.enabled ? o.uv_method : "") + "\n" + environment_scene_key(o) + "\n" +
           std::to_string(job.max_memory);
}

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
    return job.o.default_anisotropy.value_or(
        m_session ? render::default_anisotropy(m_session->context->device_info().type) : 1.0f);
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

samples::SessionOptions session_options(const RenderOptions& o) {
    return {o.validate, o.device, o.no_cache};
}

// --turntable N: N jobs around the scene, outputs from the -o pattern.
Result<std::vector<Job>> turntable_jobs(const RenderOptions& o, int* code) {
    *code = kExitUsage;
    if (o.camera != "default") {
        return make_error(ErrorCode::InvalidArgument,
                          "--turntable moves the automatic camera; it cannot be combined with "
                          "--camera " +
                              o.camera);
    }
    std::vector<Job> jobs;
    const float start = o.azimuth.value_or(kDefaultAzimuth);
    for (std::uint32_t i = 0; i < o.turntable; ++i) {
        RenderOptions view = o;
        view.turntable = 0;
        auto output = format_output_pattern(o.output, i);
        TEXEL_TRY(output);
        view.output = *output;
        view.azimuth = start + 360.0f * static_cast<float>(i) / static_cast<float>(o.turntable);
        auto job = plan_job(view, true, code);
        TEXEL_TRY(job);
        jobs.push_back(std::move(*job));
    }
    return jobs;
}

nlohmann::json summary(const std::vector<double>& v) {
    if (v.empty()) {
        return nullptr;
    }
    const Spread s = spread(v);
    return {{"median", s.median}, {"min", s.min}, {"iqr", s.iqr}, {"samples", v.size()}};
}

// The job file, at most 64 MiB.
Result<std::string> read_jobs_file(const std::string& path) {
    auto bytes = read_input_file(path, 64u << 20);
    if (!bytes) {
        return make_error(bytes.error().code, "cannot read the job list: " + bytes.error().message);
    }
    return std::string(bytes->begin(), bytes->end());
}

}  // namespace

int run_render(const RenderOptions& o) {
    if (o.turntable == 0) {
        int code = kExitUsage;
        auto job = plan_job(o, true, &code);
        if (!job) {
            log::error(job.error().message);
            return code;
        }
        JobRunner runner(session_options(o));
        runner.release_pixels_after_upload();  // one job: nothing reads them again
        JobTimes times;
        if (auto failure = runner.run(*job, &times, o.stats)) {
            log::error(failure->message);
            return failure->code;
        }
        return kExitOk;
    }
    int code = kExitUsage;
    auto jobs = turntable_jobs(o, &code);
    if (!jobs) {
        log::error(jobs.error().message);
        return code;
    }
    JobRunner runner(session_options(o));
    code = kExitOk;
    Progress progress(jobs->size(), Progress::style_for(stderr, o.quiet));
    for (std::size_t i = 0; i < jobs->size(); ++i) {
        JobTimes times;
        const std::string& out = (*jobs)[i].o.output;
        progress.begin(i, out);
        char line[64];
        if (auto failure = runner.run((*jobs)[i], &times, o.stats)) {
            std::snprintf(line, sizeof line, "texel: error: view %zu: ", i);
            progress.outcome(line + failure->message, true);
            code = kExitFailure;
        } else {
            std::snprintf(line, sizeof line, "[%zu/%zu] view %zu -> ", i + 1, jobs->size(), i);
            char ms[32];
            std::snprintf(ms, sizeof ms, ", %.0f ms", times.total_ms);
            progress.outcome(std::string(line).append(out).append(ms));
        }
    }
    return code;
}

int run_batch(const BatchOptions& b) {
    auto text = read_jobs_file(b.jobs);
    if (!text) {
        return exit_failure(text.error());
    }
    auto parsed = parse_jobs(*text);
    if (!parsed) {
        return exit_usage(make_error(parsed.error().code, b.jobs + ": " + parsed.error().message));
    }
    Timer wall;
    JobRunner runner({b.validate, b.device, b.no_cache});
    const std::size_t n = parsed->size();
    std::size_t failed = 0;
    std::vector<std::pair<std::size_t, JobTimes>> done;
    // Every job planned first (no file is read): then each loaded scene is kept only until
    // the last job that uses it, so a batch of many models holds one at a time.
    std::vector<std::optional<Result<Job>>> plans(n);
    std::vector<std::string> keys(n);
    std::map<std::string, std::size_t> last_use;
    for (std::size_t i = 0; i < n; ++i) {
        if (const Result<RenderOptions>& options = (*parsed)[i].options; options) {
            RenderOptions with_list = *options;
            with_list.job_list = b.jobs;
            int code = kExitUsage;
            plans[i] = plan_job(with_list, true, &code);
            if (*plans[i]) {
                keys[i] = loaded_key(**plans[i]);
                last_use[keys[i]] = i;
            }
        }
    }
    std::optional<Progress> progress(std::in_place, n, Progress::style_for(stderr, b.quiet));
    for (std::size_t i = 0; i < n; ++i) {
        const Result<RenderOptions>& options = (*parsed)[i].options;
        const std::string& scene = (*parsed)[i].scene;
        std::optional<Failure> failure;
        JobTimes times;
        progress->begin(i, scene);
        if (!options) {
            failure = usage_failure(options.error());
        } else {
            const Result<Job>& job = *plans[i];
            failure = job ? runner.run(*job, &times, false) : usage_failure(job.error());
            if (job && last_use[keys[i]] == i) {
                runner.release(keys[i]);
            }
        }
        char line[160];
        if (failure) {
            ++failed;
            std::snprintf(line, sizeof line, "[%zu/%zu] job %zu (%s) failed: ", i + 1, n, i,
                          scene.c_str());
            progress->outcome(line + failure->message, true);
        } else {
            std::snprintf(line, sizeof line, "[%zu/%zu] job %zu (%s) -> ", i + 1, n, i,
                          scene.c_str());
            char ms[32];
            std::snprintf(ms, sizeof ms, ", %.0f ms", times.total_ms);
            progress->outcome(std::string(line).append(options->output).append(ms));
            done.emplace_back(i, times);
        }
    }
    progress.reset();  // the status line goes before the totals
    if (b.stats) {
        for (const auto& [i, t] : done) {
            char gpu[32] = "n/a";
            if (t.gpu_ms) {
                std::snprintf(gpu, sizeof gpu, "%.2f ms", *t.gpu_ms);
            }
            std::printf(
                "job %zu: %.1f ms (scene load %.1f ms, upload %.1f ms, render %.1f ms, GPU %s, "
                "write %.1f ms)\n",
                i, t.total_ms, t.load_ms, t.prepare_ms, t.render_ms, gpu, t.write_ms);
        }
        std::printf("jobs: %zu (%zu failed)\n", n, failed);
        std::printf("scenes loaded: %zu, uploads: %u, held at once at most: %zu\n",
                    runner.scenes_loaded(), runner.uploads(), runner.scenes_held_at_most());
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        std::printf("peak resident memory: %.1f MiB\n",
                    static_cast<double>(usage.ru_maxrss) / 1024.0);
        if (samples::RenderSession* s = runner.current_session()) {
            std::printf("pipelines built: %u\n", s->renderer->pipelines().built());
            std::printf("instance creation: %.1f ms, device creation: %.1f ms\n",
                        s->context->instance_ms(), s->context->device_ms());
        }
        std::printf("total: %.1f ms\n", wall.elapsed_ms());
    }
    return failed ? kExitFailure : kExitOk;
}

int run_bench(const BenchOptions& b) {
    int code = kExitUsage;
    auto job = plan_job(b.render, false, &code);
    if (!job) {
        log::error(job.error().message);
        return code;
    }
    JobRunner runner(session_options(b.render));
    double load_ms = 0.0;
    auto loaded = runner.load(*job, &load_ms);
    if (!loaded) {
        return exit_failure(loaded.error());
    }
    if (auto rip = check_ripmaps(*job, (*loaded)->scene); !rip) {
        return exit_usage(rip.error());
    }
    auto camera = choose_camera(*job, (*loaded)->scene);
    if (!camera) {
        return exit_failure(camera.error());
    }
    auto session = runner.session();
    if (!session) {
        return exit_failure(session.error());
    }
    const vk::Context& ctx = *(*session)->context;
    if (auto limits = check_device_limits(ctx, *job); !limits) {
        return exit_failure(limits.error());
    }
    double prepare_ms = 0.0;
    auto prepared = runner.prepare(**loaded, *job, &prepare_ms);
    if (!prepared) {
        return exit_failure(prepared.error());
    }
    runner.write_cache_in_background(**loaded, *job);
    const render::RenderSettings settings = render_settings(*job, *camera);

    nlohmann::json first;
    std::vector<double> gpu, wall;
    std::map<std::string, std::vector<double>> passes;
    const std::uint32_t total = 1 + b.warmup + b.frames;
    for (std::uint32_t i = 0; i < total; ++i) {
        Timer call;
        auto r = (*session)->renderer->render(**prepared, settings);
        if (!r) {
            return exit_failure(r.error());
        }
        const double call_ms = call.elapsed_ms();
        std::optional<double> frame_gpu;
        for (const render::PassTime& p : r->stats.passes) {
            if (p.gpu_ms) {
                frame_gpu = frame_gpu.value_or(0.0) + *p.gpu_ms;
            }
        }
        if (i == 0) {
            // The first frame builds the pipelines; lavapipe compiles shaders at the first draw.
            first = {{"render_ms", call_ms},
                     {"wall_ms", r->stats.draw_submit_ms},
                     {"gpu_ms", frame_gpu ? nlohmann::json(*frame_gpu) : nlohmann::json()},
                     {"pipelines_built", r->stats.pipelines_built}};
        } else if (i > b.warmup) {
            wall.push_back(r->stats.draw_submit_ms);
            if (frame_gpu) {
                gpu.push_back(*frame_gpu);
            }
            for (const render::PassTime& p : r->stats.passes) {
                if (p.gpu_ms) {
                    passes[p.name].push_back(*p.gpu_ms);
                }
            }
        }
    }
    if (auto v = (*session)->check_validation(); !v) {
        return exit_failure(v.error());
    }
    nlohmann::json pass_json = nlohmann::json::object();
    for (const auto& [name, times] : passes) {
        pass_json[name] = summary(times);
    }
    const nlohmann::json out = {
        {"scene", b.render.scene},  {"device", ctx.device_info().name},
        {"size", b.render.size},    {"msaa", b.render.msaa},
        {"frames", b.frames},       {"warmup", b.warmup},
        {"scene_load_ms", load_ms}, {"upload_ms", prepare_ms},
        {"first_frame", first},     {"gpu_ms", summary(gpu)},
        {"wall_ms", summary(wall)}, {"passes", pass_json},
    };
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
}

}  // namespace texel::cli
