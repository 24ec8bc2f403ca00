// texel/job_plan.hpp: a job's options planned and applied, with no device.
#include "texel/job_plan.hpp"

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

namespace texel::cli::job {
namespace fs = std::filesystem;

// The largest rip-map atlas side accepted before any device is known (lavapipe's and most
// GPUs' maxImageDimension2D); the device's own limit is checked again at upload.
constexpr std::uint32_t kMaxRipmapAtlasSide = 16384;

namespace {
// One of an option's names (its table: core/names.hpp), or an error listing them.
template <class E, std::size_t N>
Result<E> parse_choice(const Named<E> (&table)[N], const std::string& option,
                       const std::string& value) {
    if (const std::optional<E> v = from_name(table, value)) {
        return *v;
    }
    return make_error(ErrorCode::InvalidArgument,
                      option + " " + value + ": expected " + names_list(table));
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

// The render targets: per sample RGBA16F colour and 32-bit depth, per pixel the resolved
// and tonemapped images, their read-back copies and the CPU images (peak RSS on lavapipe at
// 4096^2: 43 bytes a pixel with 1 sample, 86 with 4).
std::uint64_t render_target_bytes(const Size& size, std::uint32_t msaa) {
    return std::uint64_t{size.width} * size.height * (msaa * 14ull + 32ull);
}

// The image size, the memory budget and the render targets within it.
Status plan_targets(Job& job, const RenderOptions& o) {
    auto size = parse_size(o.size);
    TEXEL_TRY(size);
    job.size = *size;
    auto budget = memory_budget(o.max_memory);
    TEXEL_TRY(budget);
    job.max_memory = *budget;
    const std::uint64_t target_bytes = render_target_bytes(job.size, o.msaa);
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
    return ok_status();
}

// The camera: --camera, and the automatic camera's placement where it applies.
Status plan_camera(Job& job, const RenderOptions& o) {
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
    return ok_status();
}

// The named choices: tone mapping, texture levels, mip chains, the Basis target.
Status plan_choices(Job& job, const RenderOptions& o) {
    auto tonemap = render::parse_tonemap(o.tonemap);
    if (!tonemap) {
        return make_error(ErrorCode::InvalidArgument, "--tonemap: " + tonemap.error().message);
    }
    job.tonemap = *tonemap;
    auto levels = parse_choice(session::kTextureLevelNames, "--texture-levels", o.texture_levels);
    TEXEL_TRY(levels);
    job.texture_levels = *levels;
    auto mips = parse_choice(session::kMipSourceNames, "--mips", o.mips);
    TEXEL_TRY(mips);
    job.mips = *mips;
    auto basis = parse_choice(session::kBasisTargetNames, "--basis-target", o.basis_target);
    TEXEL_TRY(basis);
    job.basis_target = *basis;
    return ok_status();
}

// Numbers CLI11 does not range-check for a job list's values.
Status check_values(const RenderOptions& o) {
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
    return ok_status();
}

// Two-part mapping, the environment and lights (the light cube within the budget), and
// surface detail.
Status plan_lighting(Job& job, const RenderOptions& o) {
    const std::uint64_t target_bytes = render_target_bytes(job.size, o.msaa);
    auto uv = parse_uv_mapping(o.uv_map, o.uv_method, o.uv_method_given);
    TEXEL_TRY(uv);
    job.uv = *uv;
    auto env = plan_environment(o);
    TEXEL_TRY(env);
    job.env = *env;
    if (!o.ibl_maps.empty() && o.ibl == "off") {
        return make_error(ErrorCode::InvalidArgument, "--ibl-maps needs --ibl on");
    }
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
    // Triplanar reads every texture from three projections in the fragment shader; the
    // surface modes move or differentiate one set of coordinates, and the traced
    // reference reads the mesh's own.
    if (job.uv.triplanar > 0.0f &&
        ((job.surface.surface && *job.surface.surface != scene::Surface::Flat) || job.env.traced)) {
        return make_error(
            ErrorCode::InvalidArgument,
            "--uv-method " + o.uv_method + " cannot be combined with " +
                (job.env.traced ? std::string("--env-method traced") : "--surface " + o.surface) +
                " (they read one set of texture coordinates)");
    }
    return ok_status();
}

// The background colour and the filter preset.
Status plan_looks(Job& job, const RenderOptions& o) {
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
    return ok_status();
}

// The scene (a scene texel cannot read: exit 1 in `code`) and -o, which may name none of
// the job's inputs.
Status plan_inputs(Job& job, const RenderOptions& o, bool has_output, int* code) {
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
        if (!o.ibl_maps.empty()) {
            const render::IblMapFiles maps = render::ibl_maps_companions(o.ibl_maps);
            for (const auto& file : {maps.prefiltered, maps.irradiance, maps.sh}) {
                inputs.emplace_back(file, "an --ibl-maps file");
            }
        }
        TEXEL_TRY(check_output_path(o.output, inputs));
    }
    return ok_status();
}

}  // namespace

// Errors are usage errors (exit 2) except a scene texel cannot read (exit 1): `code`
// receives which.
Result<Job> plan_job(const RenderOptions& o, bool has_output, int* code) {
    *code = kExitUsage;
    Job job;
    job.o = o;
    job.has_output = has_output;
    TEXEL_TRY(plan_targets(job, o));
    TEXEL_TRY(plan_camera(job, o));
    TEXEL_TRY(plan_choices(job, o));
    TEXEL_TRY(check_values(o));
    TEXEL_TRY(plan_lighting(job, o));
    TEXEL_TRY(plan_looks(job, o));
    TEXEL_TRY(plan_inputs(job, o, has_output, code));
    if (!o.ibl_maps.empty()) {  // maps texel cannot read: exit 1, as a scene
        auto maps = render::read_ibl_maps(o.ibl_maps);
        if (!maps) {
            *code = kExitFailure;
            return make_error(maps.error().code, "--ibl-maps " + maps.error().message);
        }
        job.env.ibl.given = std::make_shared<const render::IblData>(std::move(*maps));
    }
    return job;
}

namespace {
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
}  // namespace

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
            if (cpu_chain && job.mips == session::MipSource::Cpu && !mips_made) {
                mips = image::build_mips(tex->pixels, image::is_srgb(tex->format));
                mips_made = true;
            }
            scene::replace_texture_image(t, job.o.texture, tex->pixels, tex->format,
                                         cpu_chain && job.mips == session::MipSource::Cpu
                                             ? mips
                                             : std::vector<image::Image>{});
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
        scene.triplanar = job.uv.triplanar;
    }
    return ok_status();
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
Status check_device_limits(const session::Device& device, const Job& job) {
    if (auto extent = device.check_extent(job.size.width, job.size.height); !extent) {
        return make_error(extent.error().code,
                          "--size " + job.o.size + ": " + extent.error().message);
    }
    if (auto samples = device.check_samples(job.o.msaa); !samples) {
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
    // Only an EXR output shows the linear image (a PNG and texel bench the tonemapped one).
    const auto kind = image::output_kind(job.o.output);
    settings.read_hdr = job.has_output && kind && *kind == image::FileKind::Exr;
    if (!job.o.no_cache) {
        settings.ibl.cache_dir = paths::cache_dir();
    }
    apply_environment_settings(job.env, settings);
    return settings;
}

namespace {

// What identifies the job's scene: its source without the adjustment (which copies the job).
session::SceneSource source_identity(const Job& job) {
    const RenderOptions& o = job.o;
    session::SceneSource source;
    source.file = job.ref.file;
    source.builtin = job.ref.builtin;
    if (o.gltf_scene >= 0) {
        source.gltf_scene = o.gltf_scene;
    }
    source.variant = o.variant;
    source.mips = job.mips;
    source.basis_target = job.basis_target;
    source.max_memory = job.max_memory;
    source.texture_cache = !o.no_cache;
    // Every option the loaded scene is made with (all but the view-only ones, as
    // add_scene_options declares them), and what the --texture file holds now.
    source.key = o.scene_options + session::file_identity(o.texture);
    source.adjust_resamples = job.filter || !o.texture.empty() || job.uv.enabled ||
                              !o.surface.empty() || !o.height.empty();
    return source;
}

}  // namespace

session::SceneSource scene_source(const Job& job) {
    session::SceneSource source = source_identity(job);
    source.adjust = [job](scene::Scene& scene,
                          std::vector<scene::TextureCacheWrite>* cache_writes) -> Status {
        TEXEL_TRY(adjust_scene(job, scene, cache_writes));
        TEXEL_TRY(apply_surface(job.surface, scene));
        TEXEL_TRY(apply_environment(job.env, scene));
        if (job.env.method == render::EnvMethod::Dynamic && !job.env.traced &&
            !scene.has_reflections()) {
            log::warn("--env-method dynamic: " + scene.name +
                      " has no mirror material (--material mirror, or chrome above 0), so the "
                      "probe has nothing to reflect into; the picture is as without it");
        }
        return ok_status();
    };
    return source;
}

session::View job_view(const Job& job) {
    session::View view;
    view.camera = [job](const scene::Scene& scene) { return choose_camera(job, scene); };
    view.width = job.size.width;
    view.height = job.size.height;
    view.default_anisotropy = job.o.default_anisotropy;
    view.levels = job.texture_levels;
    return view;
}

std::string loaded_key(const Job& job) {
    return session::loaded_key(source_identity(job));
}

}  // namespace texel::cli::job
