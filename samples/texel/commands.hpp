#pragma once
// The subcommands of `texel`, run from parsed options. Each returns the exit code.

#include "texel/cli_options.hpp"

namespace texel::cli {

int run_render(const RenderOptions& options);
int run_diff(const DiffOptions& options);
int run_devices();

int run(const Command& command);

}  // namespace texel::cli
