#include "texel/commands.hpp"

#include "texel/report_filtering.hpp"
#include "texel/report_uv_distortion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/render_session.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "image/ripmap.hpp"
#include "image/texture_load.hpp"
#include "math/camera.hpp"
#include "render/render_target.hpp"
#include "render/renderer.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/filter_presets.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/uv_generation.hpp"
#include "vk/context.hpp"

namespace texel::cli {
namespace {
namespace fs = std::filesystem;

// The largest rip-map atlas side accepted before any device is known (lavapipe's and most
// GPUs' maxImageDimension2D); the device's own limit is checked again at upload.
constexpr std::uint32_t kMaxRipmapAtlasSide = 16384;

int fail(const Error& e) {
    log::error(e.message);
    return kExitFailure;
}

int usage(const Error& e) {
    log::error(e.message);
    return kExitUsage;
}

// True when `a` and `b` name the same file: the same inode where both exist, else the
// same normalised absolute path (so a symlink or "./x/../y" cannot hide an input).
bool same_file(const fs::path& a, const fs::path& b) {
    std::error_code ec;
    if (fs::exists(a, ec) && fs::exists(b, ec)) {
        const bool eq = fs::equivalent(a, b, ec);
        return !ec && eq;
    }
    const fs::path ca = fs::weakly_canonical(fs::absolute(a, ec), ec);
    const fs::path cb = fs::weakly_canonical(fs::absolute(b, ec), ec);
    return ca == cb;
}

// The output must be a .png or .exr (a usage error otherwise) and must not be one of the
// command's inputs (`what` names each); nothing on disk is touched either way.
Status check_output_path(const fs::path& output,
                         const std::vector<std::pair<fs::path, std::string>>& inputs) {
    TEXEL_TRY(image::output_kind(output));
    for (const auto& [input, what] : inputs) {
        if (!input.empty() && same_file(output, input)) {
            return make_error(ErrorCode::InvalidArgument, "-o " + output.string() + " is " + what +
                                                              " (" + input.string() +
                                                              "); refusing to write over an input");
        }
    }
    return ok_status();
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

// Chooses the render's camera. A glTF file gets the automatic camera unless --camera N
// picks one of its own; a built-in scene keeps its camera unless an automatic-camera
// option is given.
Status apply_camera(const CameraSpec& spec, const std::optional<scene::AutoCamera>& autocam,
                    bool from_file, float aspect, scene::Scene& scene) {
    switch (spec.kind) {
        case CameraSpec::Kind::SceneDefault:
            if (from_file || autocam) {
                scene.camera =
                    scene::frame_scene(scene, autocam.value_or(scene::AutoCamera{}), aspect);
            }
            return ok_status();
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
            scene.camera = c;
            return ok_status();
        }
        case CameraSpec::Kind::Orbit: {
            const scene::Bounds b = scene.bounds();
            const float distance = spec.distance.value_or(
                1.1f * math::framing_distance(std::max(b.radius(), 1e-3f), scene.camera.fov_y_deg,
                                              aspect));
            scene.camera.pose =
                math::orbit(b.center(), spec.azimuth_deg, spec.elevation_deg, distance);
            scene.camera.far_plane = std::max(scene.camera.far_plane, distance + 2.0f * b.radius());
            return ok_status();
        }
        case CameraSpec::Kind::LookAt:
            scene.camera.pose.eye = {spec.eye[0], spec.eye[1], spec.eye[2]};
            scene.camera.pose.target = {spec.target[0], spec.target[1], spec.target[2]};
            return ok_status();
    }
    return ok_status();
}

// `rendering` is set once the render itself starts: failures before it change nothing on
// disk; failures after it may leave a stale output, which run_render removes.
int render_to_file(const RenderOptions& o, bool uv_method_given, bool* rendering) {
    // Everything that can be checked without a device is checked first.
    auto size = parse_size(o.size);
    if (!size) {
        return usage(size.error());
    }
    auto camera = parse_camera(o.camera);
    if (!camera) {
        return usage(camera.error());
    }
    auto autocam = auto_camera(o);
    if (!autocam) {
        return usage(autocam.error());
    }
    if (*autocam && camera->kind != CameraSpec::Kind::SceneDefault) {
        return usage(make_error(
            ErrorCode::InvalidArgument,
            "--azimuth, --elevation, --distance-scale and --fov set the automatic camera; "
            "they cannot be combined with --camera " +
                o.camera));
    }
    auto tonemap = render::parse_tonemap(o.tonemap);
    if (!tonemap) {
        return usage(
            make_error(ErrorCode::InvalidArgument, "--tonemap: " + tonemap.error().message));
    }
    if (!std::isfinite(o.exposure) || std::fabs(o.exposure) > 64.0f) {
        return usage(make_error(ErrorCode::InvalidArgument,
                                "--exposure must be a finite EV between -64 and 64"));
    }
    auto uv_spec = parse_uv_mapping(o.uv_map, o.uv_method, uv_method_given);
    if (!uv_spec) {
        return usage(uv_spec.error());
    }
    std::optional<glm::vec4> background;
    if (!o.background.empty()) {
        auto b = parse_background(o.background);
        if (!b) {
            return usage(b.error());
        }
        background = glm::vec4((*b)[0], (*b)[1], (*b)[2], (*b)[3]);
    }
    auto ref = parse_scene(o.scene);
    if (!ref) {
        return fail(ref.error());
    }
    if (auto output = check_output_path(
            o.output, {{ref->file, "the scene file"}, {o.texture, "the --texture file"}});
        !output) {
        return usage(output.error());
    }
    if (auto writable = image::check_writable(o.output); !writable) {
        return fail(writable.error());
    }
    Timer load_timer;
    scene::GltfOptions gltf_options;
    if (o.gltf_scene >= 0) {
        gltf_options.scene = o.gltf_scene;
    }
    auto scene = ref->file.empty() ? scene::make_builtin_scene(ref->builtin)
                                   : scene::load_gltf(ref->file, gltf_options);
    if (!scene) {
        return fail(scene.error());
    }
    const double scene_load_ms = load_timer.elapsed_ms();
    for (const fs::path& input : scene->source_files) {
        if (same_file(o.output, input)) {
            return usage(make_error(ErrorCode::InvalidArgument,
                                    "-o " + o.output + " is a file of the scene " + o.scene + " (" +
                                        input.string() + "); refusing to write over an input"));
        }
    }
    if (!o.filter.empty()) {
        const std::optional<scene::Sampler> preset = scene::find_render_filter(o.filter);
        if (!preset) {
            std::string names;
            for (const auto& p : scene::render_filter_presets()) {
                names += (names.empty() ? "" : ", ") + p.name;
            }
            return usage(make_error(ErrorCode::InvalidArgument,
                                    "--filter " + o.filter + ": unknown (" + names + ")"));
        }
        for (scene::Texture& t : scene->textures) {
            const scene::Sampler kept = t.sampler;
            t.sampler = *preset;
            // The preset is the filter; where the texture repeats or clamps stays the file's.
            t.sampler.wrap_s = kept.wrap_s;
            t.sampler.wrap_t = kept.wrap_t;
            t.sampler.border = kept.border;
            t.sampler.border_color = kept.border_color;
        }
    }
    if (!o.texture.empty()) {
        // The device limit is checked again at upload; 16384 bounds what is read here.
        auto tex = image::load_texture(o.texture, image::TextureUsage::Color, 16384);
        if (!tex) {
            return fail(tex.error());
        }
        // Base colour only: a normal or metallic-roughness map replaced by a colour image
        // would be a wrong picture, not a texture swap.
        std::vector<bool> base_colour(scene->textures.size(), false);
        for (const scene::Material& m : scene->materials) {
            if (m.base_color_texture >= 0 &&
                static_cast<std::size_t>(m.base_color_texture) < base_colour.size()) {
                base_colour[m.base_color_texture] = true;
            }
        }
        for (std::size_t i = 0; i < scene->textures.size(); ++i) {
            if (base_colour[i]) {
                scene::Texture& t = scene->textures[i];
                t.name = o.texture;
                t.pixels = tex->pixels;
                t.format = tex->format;
                t.shared_key = "--texture";  // one upload for every base colour
            }
        }
    }
    if (uv_spec->enabled) {
        scene::apply_uv_mapping(*scene, uv_spec->intermediate, uv_spec->method);
    }
    // A rip-map atlas is about twice the texture's size along each axis: a combination
    // that cannot fit the largest image any Vulkan 1.3 device texel runs on accepts is a
    // usage error, not a failure halfway through the upload.
    for (const scene::Texture& t : scene->textures) {
        if (t.sampler.ripmap == scene::RipMap::None) {
            continue;
        }
        const std::uint32_t limit = scene::ripmap_ratio_limit(t.sampler.ripmap);
        const image::RipAtlasExtent e =
            image::ripmap_atlas_extent(t.pixels.width(), t.pixels.height(), limit);
        if (e.width > kMaxRipmapAtlasSide || e.height > kMaxRipmapAtlasSide) {
            return usage(make_error(
                ErrorCode::Unsupported,
                "--filter " + o.filter + ": texture \"" + t.name + "\" (" +
                    std::to_string(t.pixels.width()) + "x" + std::to_string(t.pixels.height()) +
                    ") needs a " + std::to_string(e.width) + "x" + std::to_string(e.height) +
                    " rip-map atlas, above " + std::to_string(kMaxRipmapAtlasSide) +
                    "; use aniso-16 or a smaller texture"));
        }
    }
    if (auto placed = apply_camera(
            *camera, *autocam, !ref->file.empty(),
            static_cast<float>(size->width) / static_cast<float>(size->height), *scene);
        !placed) {
        return fail(placed.error());
    }

    auto session = samples::RenderSession::create({o.validate, o.device, o.no_cache});
    if (!session) {
        return fail(session.error());
    }
    // From here on the device is up: a failure may leave a stale output to remove.
    *rendering = true;
    const vk::Context& ctx = *(*session)->context;
    if (auto extent = render::RenderTarget::check_extent(ctx, size->width, size->height); !extent) {
        return fail(
            make_error(extent.error().code, "--size " + o.size + ": " + extent.error().message));
    }
    if (auto samples = render::RenderTarget::check_samples(ctx, o.msaa); !samples) {
        return fail(make_error(samples.error().code, "--msaa " + std::to_string(o.msaa) + ": " +
                                                         samples.error().message));
    }
    render::RenderSettings settings;
    settings.width = size->width;
    settings.height = size->height;
    settings.msaa = o.msaa;
    settings.tonemap = *tonemap;
    settings.exposure_ev = o.exposure;
    settings.default_anisotropy = o.default_anisotropy;
    settings.background = background;
    auto result = (*session)->renderer->render(*scene, settings);
    if (!result) {
        return fail(result.error());
    }
    if (auto v = (*session)->check_validation(); !v) {
        return fail(v.error());
    }

    Timer write_timer;
    auto kind = image::output_kind(o.output);
    // A translucent background keeps the alpha channel (straight in PNG, associated in EXR).
    const bool alpha = background && (*background)[3] < 1.0f;
    const Status saved =
        *kind == image::FileKind::Exr
            ? image::save_image(o.output, result->hdr)
            : image::save_image(
                  o.output, alpha ? result->ldr : result->ldr.converted(image::PixelType::U8, 3));
    if (!saved) {
        return fail(saved.error());
    }
    result->stats.write_ms = write_timer.elapsed_ms();
    result->stats.scene_load_ms = scene_load_ms;
    if (o.default_anisotropy) {
        result->stats.default_anisotropy_source = "--default-anisotropy";
    }
    std::printf(
        "wrote %s (%ux%u, %s%s)\n", o.output.c_str(), size->width, size->height,
        *kind == image::FileKind::Exr ? "linear half-float EXR" : "8-bit sRGB PNG",
        alpha ? (*kind == image::FileKind::Exr ? ", associated alpha" : " with straight alpha")
              : "");
    if (o.stats) {
        render::print_stats(stdout, result->stats);
    }
    return kExitOk;
}

}  // namespace

int run_render(const RenderOptions& o, bool uv_method_given) {
    bool rendering = false;
    const int code = render_to_file(o, uv_method_given, &rendering);
    // A failure while rendering (from device creation on: a size or sample count the device
    // cannot do, the render, validation, the write): an image left from an earlier run
    // would pass for this run's result. Only a .png or .exr texel would have written goes
    // (the extension and the inputs were checked before); any earlier failure, usage errors
    // included, leaves every file as it was.
    if (code != kExitOk && rendering) {
        std::error_code ec;
        if (fs::is_regular_file(o.output, ec) && image::output_kind(o.output).ok() &&
            fs::remove(o.output, ec)) {
            log::warn("removed the earlier " + o.output + " so no stale output remains");
        }
    }
    return code;
}

int run_diff(const DiffOptions& o) {
    if (!o.output.empty()) {
        if (auto output =
                check_output_path(o.output, {{o.a, "the first image"}, {o.b, "the second image"}});
            !output) {
            return usage(output.error());
        }
    }
    auto a = image::load_image(o.a);
    if (!a) {
        return fail(a.error());
    }
    auto b = image::load_image(o.b);
    if (!b) {
        return fail(b.error());
    }
    if (!o.output.empty()) {
        if (auto writable = image::check_writable(o.output); !writable) {
            return fail(writable.error());
        }
    }
    auto r = image::compare_images(*a, *b, {o.max_abs, o.max_fail_fraction});
    if (!r) {
        return fail(make_error(r.error().code, o.a + " vs " + o.b + ": " + r.error().message));
    }
    std::printf("max abs error: %.6f at (%d, %d)\n", r->max_abs, r->max_x, r->max_y);
    std::printf("mean abs error: %.6f\n", r->mean_abs);
    std::printf("RMSE: %.6f\n", r->rmse);
    if (std::isinf(r->psnr) && r->nonfinite_pixels == 0) {
        std::printf("PSNR: inf dB (identical)\n");
    } else if (std::isinf(r->psnr)) {
        std::printf("PSNR: inf dB over the finite pixels\n");
    } else {
        std::printf("PSNR: %.2f dB\n", r->psnr);
    }
    if (r->nonfinite_pixels > 0) {
        std::printf("non-finite pixels: %llu (NaN or Inf in either image; each one fails)\n",
                    static_cast<unsigned long long>(r->nonfinite_pixels));
    }
    std::printf("failing pixels: %llu of %llu (%.6f; allowed %.6f above %.6f)\n",
                static_cast<unsigned long long>(r->failing_pixels),
                static_cast<unsigned long long>(r->pixels), r->fail_fraction, o.max_fail_fraction,
                static_cast<double>(o.max_abs));
    if (!o.output.empty()) {
        if (auto saved = image::save_image(o.output, image::difference_image(*a, *b)); !saved) {
            return fail(saved.error());
        }
    }
    std::printf("%s\n", r->passed ? "PASS" : "FAIL");
    return r->passed ? kExitOk : kExitFailure;
}

int run_devices() {
    auto devices = vk::Context::list_devices();
    if (!devices) {
        return fail(devices.error());
    }
    for (const auto& d : *devices) {
        std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), vk::device_type_name(d.type));
        std::printf("   optional features: %s\n", vk::describe_features(d.features).c_str());
    }
    return devices->empty() ? kExitFailure : kExitOk;
}

int run_report(const ReportOptions& o) {
    if (o.name == "uv-distortion") {
        return report_uv_distortion(o.output);
    }
    auto size = parse_size(o.size);
    if (!size) {
        return usage(size.error());
    }
    FilteringReportOptions f;
    f.width = size->width;
    f.height = size->height;
    f.supersample = o.supersample;
    f.frames = o.frames;
    f.msaa = o.msaa;
    f.validate = o.validate;
    f.device = o.device;
    return report_filtering(o.output, f);
}

int run(const Command& command) {
    log::set_verbose(command.verbose);
    switch (command.kind) {
        case Command::Kind::Render:
            return run_render(command.render, command.uv_method_given);
        case Command::Kind::Diff:
            return run_diff(command.diff);
        case Command::Kind::Report:
            return run_report(command.report);
        case Command::Kind::Devices:
            return run_devices();
        case Command::Kind::Exit:
            return command.exit_code;
    }
    return kExitFailure;
}

}  // namespace texel::cli
