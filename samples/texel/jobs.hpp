#pragma once
// Render jobs over one session: `texel render` (one job, or --turntable N), `texel batch`
// (a JSON list) and `texel bench` (one scene, many frames). Scenes are loaded, adjusted
// (--filter, --texture, --uv-map) and uploaded once and shared by every job naming the same
// ones; the instance, device, shaders and pipelines are made once per process.

#include <string>
#include <vector>

#include "texel/cli_options.hpp"

namespace texel::cli {

int run_render(const RenderOptions& options);
int run_batch(const BatchOptions& options);
int run_bench(const BenchOptions& options);

// The JSON job list of `texel batch` as render options, or an error naming the job and
// key: each job an object whose keys are `texel render`'s option names without their
// dashes; scene and output required.
// Malformed JSON, a top level other than a list, more than kMaxBatchJobs entries or an
// entry that is not an object fail as a whole (before any job is built); a job with a bad
// key fails alone.
inline constexpr std::size_t kMaxBatchJobs = 100000;
struct BatchJob {
    std::string scene;  // as the job names it ("?" when it names none)
    Result<RenderOptions> options;
};
Result<std::vector<BatchJob>> parse_jobs(const std::string& json_text);

// `pattern` with its one integer conversion (%d, %03d, ...) replaced by `index`; an error
// if it has none, several, or another conversion (%% is a literal %).
Result<std::string> format_output_pattern(const std::string& pattern, std::uint32_t index);

}  // namespace texel::cli
