// texel/job_runner.hpp: the JobRunner's members.
#include "texel/job_runner.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "image/image_io.hpp"
#include "render/renderer.hpp"
#include "scene/ray_trace.hpp"
#include "session/device.hpp"
#include "texel/commands.hpp"

namespace texel::cli::job {
namespace fs = std::filesystem;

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

namespace {

// -o names a file of the scene (a buffer or an image): refused.
std::optional<Failure> output_over_input(const Job& job, const scene::Scene& scene) {
    if (!job.has_output) {
        return std::nullopt;
    }
    for (const fs::path& input : scene.source_files) {
        if (same_file(job.o.output, input)) {
            return usage_failure(make_error(ErrorCode::InvalidArgument,
                                            "-o " + job.o.output + " is a file of the scene " +
                                                job.o.scene + " (" + input.string() +
                                                "); refusing to write over an input"));
        }
    }
    return std::nullopt;
}

// The ray-traced reference of the job's view, made on the CPU.
Result<image::Image> trace_for(const Job& job, const scene::Scene& scene,
                               const scene::Camera& camera) {
    scene::TraceOptions trace;
    trace.width = job.size.width;
    trace.height = job.size.height;
    trace.background_environment = job.env.background;
    trace.transparent_misses = job.background.has_value();  // composited by the tonemap
    trace.samples = job.env.trace_samples;
    return scene::trace_reference(scene, camera, trace);
}

}  // namespace

std::optional<Failure> JobRunner::render_and_write(const Job& job, JobTimes* times,
                                                   bool print_stats, bool* rendering) {
    Timer total;
    const RenderOptions& o = job.o;
    if (job.has_output) {
        if (auto writable = image::check_writable(o.output); !writable) {
            return run_failure(writable.error());
        }
    }
    const session::SceneSource source = scene_source(job);
    const session::View view = job_view(job);
    auto loaded = m_session.load(source, view, &times->load_ms);
    auto s = m_session.device();  // brought up while the scene loaded
    if (!loaded) {
        return run_failure(loaded.error());
    }
    const scene::Scene& scene = (*loaded)->scene;
    if (auto over = output_over_input(job, scene)) {
        return over;
    }
    if (auto rip = check_ripmaps(job, scene); !rip) {
        return usage_failure(rip.error());
    }
    auto camera = choose_camera(job, scene);
    if (!camera) {
        return run_failure(camera.error());
    }
    if (!s) {
        return run_failure(s.error());
    }
    // From here on the device is up: a failure may leave a stale output to remove.
    *rendering = true;
    session::Device& device = **s;
    if (auto limits = check_device_limits(device, job); !limits) {
        return run_failure(limits.error());
    }
    const session::ValidationCounts before = device.validation_counts();
    auto prepared = m_session.prepare(**loaded, view, &times->prepare_ms);
    if (!prepared) {
        return run_failure(prepared.error());
    }
    m_session.write_cache_in_background(**loaded, job.env.traced);
    Timer render_timer;
    render::RenderSettings settings = render_settings(job, *camera);
    // The ray-traced reference is made on the CPU and shown through the same tonemap.
    image::Image traced;
    if (job.env.traced) {
        auto image = trace_for(job, scene, *camera);
        if (!image) {
            // A material the reference does not shade: the combination never succeeds.
            return image.error().code == ErrorCode::Unsupported ? usage_failure(image.error())
                                                                : run_failure(image.error());
        }
        traced = std::move(*image);
        settings.hdr_image = &traced;
    }
    auto result = device.renderer->render(**prepared, settings);
    if (!result) {
        return run_failure(result.error());
    }
    times->render_ms = render_timer.elapsed_ms();
    times->gpu_ms = result->stats.draw_gpu_ms;
    const session::ValidationCounts after = device.validation_counts();
    if (after.total() != before.total()) {
        return run_failure(make_error(
            ErrorCode::ValidationError,
            "the validation layer reported " + std::to_string(after.errors - before.errors) +
                " errors and " + std::to_string(after.warnings - before.warnings) +
                " warnings; nothing was written"));
    }
    if (job.has_output) {
        result->stats.scene_load_ms = (*loaded)->load_ms;
        if (auto failed = write_output(job, *result, times, print_stats)) {
            return failed;
        }
    }
    times->total_ms = total.elapsed_ms();
    return std::nullopt;
}

std::optional<Failure> JobRunner::write_output(const Job& job, render::RenderResult& result,
                                               JobTimes* times, bool print_stats) {
    const RenderOptions& o = job.o;
    Timer write_timer;
    auto kind = image::output_kind(o.output);
    // A translucent background keeps the alpha channel (straight in PNG, associated in EXR).
    const bool alpha = job.background && (*job.background)[3] < 1.0f;
    const Status saved =
        *kind == image::FileKind::Exr
            ? image::save_image(o.output, result.hdr)
            : image::save_image(o.output,
                                alpha ? result.ldr : result.ldr.converted(image::PixelType::U8, 3));
    if (!saved) {
        return run_failure(saved.error());
    }
    times->write_ms = write_timer.elapsed_ms();
    result.stats.write_ms = times->write_ms;
    result.stats.scene_uploaded = times->prepare_ms > 0.0;
    if (times->prepare_ms > 0.0) {
        result.stats.upload_ms = times->prepare_ms;
    }
    if (o.default_anisotropy) {
        result.stats.default_anisotropy_source = "--default-anisotropy";
    }
    std::printf(
        "wrote %s (%ux%u, %s%s)\n", o.output.c_str(), job.size.width, job.size.height,
        *kind == image::FileKind::Exr ? "linear half-float EXR" : "8-bit sRGB PNG",
        alpha ? (*kind == image::FileKind::Exr ? ", associated alpha" : " with straight alpha")
              : "");
    if (print_stats) {
        render::print_stats(stdout, result.stats);
    }
    return std::nullopt;
}

}  // namespace texel::cli::job
