#pragma once
// The subcommands of `texel`, run from parsed options. Each returns the exit code.

#include "texel/cli_options.hpp"

namespace texel::cli {

// `uv_method_given`: --uv-method appeared on the command line (it needs --uv-map).
int run_render(const RenderOptions& options, bool uv_method_given = false);
int run_diff(const DiffOptions& options);
int run_report(const ReportOptions& options);
int run_devices();

int run(const Command& command);

}  // namespace texel::cli
