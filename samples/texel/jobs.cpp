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
#include "session/device.hpp"
#include "texel/commands.hpp"
#include "texel/environment_options.hpp"
#include "texel/surface_options.hpp"

#include "texel/job_plan.hpp"
#include "texel/job_runner.hpp"

namespace texel::cli {
using namespace job;  // the job plan and runner (job_plan.hpp, job_runner.hpp)
namespace {
namespace fs = std::filesystem;

session::DeviceOptions device_options(const RenderOptions& o) {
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
        JobRunner runner(device_options(o));
        runner.session().release_pixels_after_upload();  // one job: nothing reads them again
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
    JobRunner runner(device_options(o));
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

namespace {

// Every job planned first (no file is read): then each loaded scene is kept only until the
// last job that uses it, so a batch of many models holds one at a time.
struct BatchPlan {
    std::vector<std::optional<Result<Job>>> jobs;
    std::vector<std::string> keys;                // each planned job's loaded-scene key
    std::map<std::string, std::size_t> last_use;  // key -> the last job that uses it
};
BatchPlan plan_batch(const std::vector<BatchJob>& parsed, const std::string& list) {
    const std::size_t n = parsed.size();
    BatchPlan plan;
    plan.jobs.resize(n);
    plan.keys.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (const Result<RenderOptions>& options = parsed[i].options; options) {
            RenderOptions with_list = *options;
            with_list.job_list = list;
            int code = kExitUsage;
            plan.jobs[i] = plan_job(with_list, true, &code);
            if (*plan.jobs[i]) {
                plan.keys[i] = loaded_key(**plan.jobs[i]);
                plan.last_use[plan.keys[i]] = i;
            }
        }
    }
    return plan;
}

// texel batch --stats: each job's times, then the batch's.
void print_batch_stats(const std::vector<std::pair<std::size_t, JobTimes>>& done, std::size_t n,
                       std::size_t failed, JobRunner& runner, const Timer& wall) {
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
                runner.session().scenes_loaded(), runner.session().uploads(),
                runner.session().scenes_held_at_most());
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    std::printf("peak resident memory: %.1f MiB\n", static_cast<double>(usage.ru_maxrss) / 1024.0);
    if (const session::Device* s = runner.session().current_device()) {
        std::printf("pipelines built: %u\n", s->renderer->pipelines_built());
        std::printf("instance creation: %.1f ms, device creation: %.1f ms\n", s->instance_ms(),
                    s->device_ms());
    }
    std::printf("total: %.1f ms\n", wall.elapsed_ms());
}

}  // namespace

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
    const BatchPlan plan = plan_batch(*parsed, b.jobs);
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
            const Result<Job>& job = *plan.jobs[i];
            failure = job ? runner.run(*job, &times, false) : usage_failure(job.error());
            if (job && plan.last_use.at(plan.keys[i]) == i) {
                runner.session().release(plan.keys[i]);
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
        print_batch_stats(done, n, failed, runner, wall);
    }
    return failed ? kExitFailure : kExitOk;
}

// The figures of one bench run: the first frame's, and each timed frame's GPU and wall
// time, and each pass's GPU time.
struct FrameTimes {
    nlohmann::json first;
    std::vector<double> gpu, wall;
    std::map<std::string, std::vector<double>> passes;
};

// Renders `prepared` with `settings` 1 + warmup + frames times; the frames after the warmup
// are timed.
Result<FrameTimes> time_frames(render::Renderer& renderer, render::PreparedScene& prepared,
                               const render::RenderSettings& settings, const BenchOptions& b) {
    FrameTimes t;
    const std::uint32_t total = 1 + b.warmup + b.frames;
    for (std::uint32_t i = 0; i < total; ++i) {
        Timer call;
        auto r = renderer.render(prepared, settings);
        TEXEL_TRY(r);
        const double call_ms = call.elapsed_ms();
        std::optional<double> frame_gpu;
        for (const PassTime& p : r->stats.passes) {
            if (p.gpu_ms) {
                frame_gpu = frame_gpu.value_or(0.0) + *p.gpu_ms;
            }
        }
        if (i == 0) {
            // The first frame builds the pipelines; lavapipe compiles shaders at the first draw.
            t.first = {{"render_ms", call_ms},
                       {"wall_ms", r->stats.draw_submit_ms},
                       {"gpu_ms", frame_gpu ? nlohmann::json(*frame_gpu) : nlohmann::json()},
                       {"pipelines_built", r->stats.pipelines_built}};
        } else if (i > b.warmup) {
            t.wall.push_back(r->stats.draw_submit_ms);
            if (frame_gpu) {
                t.gpu.push_back(*frame_gpu);
            }
            for (const PassTime& p : r->stats.passes) {
                if (p.gpu_ms) {
                    t.passes[p.name].push_back(*p.gpu_ms);
                }
            }
        }
    }
    return t;
}

nlohmann::json pass_summaries(const std::map<std::string, std::vector<double>>& passes) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [name, times] : passes) {
        out[name] = summary(times);
    }
    return out;
}

// texel's medians as multiples of the floor's: the frame (GPU and wall) and each pass the
// two share (scene, tonemap: the full-screen pass alone, readback).
nlohmann::json over_floor(const FrameTimes& frame, const FrameTimes& floor) {
    const auto ratio = [](const std::vector<double>& a, const std::vector<double>& b) {
        if (a.empty() || b.empty()) {
            return nlohmann::json();
        }
        const double fb = spread(b).median;
        return fb > 0.0 ? nlohmann::json(spread(a).median / fb) : nlohmann::json();
    };
    nlohmann::json out = {{"gpu_ms", ratio(frame.gpu, floor.gpu)},
                          {"wall_ms", ratio(frame.wall, floor.wall)}};
    nlohmann::json passes = nlohmann::json::object();
    for (const auto& [name, times] : frame.passes) {
        if (const auto it = floor.passes.find(name); it != floor.passes.end()) {
            passes[name] = ratio(times, it->second);
        }
    }
    out["passes"] = passes;
    return out;
}

int run_bench(const BenchOptions& b) {
    int code = kExitUsage;
    auto job = plan_job(b.render, false, &code);
    if (!job) {
        log::error(job.error().message);
        return code;
    }
    session::Session session(device_options(b.render));
    const session::View view = job_view(*job);
    double load_ms = 0.0;
    auto loaded = session.load(scene_source(*job), view, &load_ms);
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
    auto device = session.device();
    if (!device) {
        return exit_failure(device.error());
    }
    if (auto limits = check_device_limits(**device, *job); !limits) {
        return exit_failure(limits.error());
    }
    double prepare_ms = 0.0;
    auto prepared = session.prepare(**loaded, view, &prepare_ms);
    if (!prepared) {
        return exit_failure(prepared.error());
    }
    session.write_cache_in_background(**loaded, job->env.traced);
    const render::RenderSettings settings = render_settings(*job, *camera);

    auto timed = time_frames(*(*device)->renderer, **prepared, settings, b);
    if (!timed) {
        return exit_failure(timed.error());
    }
    std::optional<FrameTimes> floor;
    if (b.floor) {
        render::RenderSettings floor_settings = settings;
        floor_settings.debug_view = render::DebugView::Floor;
        auto f = time_frames(*(*device)->renderer, **prepared, floor_settings, b);
        if (!f) {
            return exit_failure(f.error());
        }
        floor = std::move(*f);
    }
    if (auto v = (*device)->check_validation(); !v) {
        return exit_failure(v.error());
    }
    nlohmann::json out = {
        {"scene", b.render.scene},
        {"device", (*device)->name()},
        {"size", b.render.size},
        {"msaa", b.render.msaa},
        {"frames", b.frames},
        {"warmup", b.warmup},
        {"scene_load_ms", load_ms},
        {"upload_ms", prepare_ms},
        {"first_frame", timed->first},
        {"gpu_ms", summary(timed->gpu)},
        {"wall_ms", summary(timed->wall)},
        {"passes", pass_summaries(timed->passes)},
    };
    if (floor) {
        out["floor"] = {{"gpu_ms", summary(floor->gpu)},
                        {"wall_ms", summary(floor->wall)},
                        {"passes", pass_summaries(floor->passes)}};
        out["over_floor"] = over_floor(*timed, *floor);
    }
    std::printf("%s\n", out.dump(2).c_str());
    return kExitOk;
}

}  // namespace texel::cli
