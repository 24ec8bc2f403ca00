#pragma once
// The subcommands of `texel`, run from parsed options. Each returns the exit code.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "texel/cli_options.hpp"
#include "texel/jobs.hpp"

namespace texel::cli {

// Logs the error and returns kExitFailure / kExitUsage.
int exit_failure(const Error& e);
int exit_usage(const Error& e);

// True when `a` and `b` name the same file: the same inode where both exist, else the
// same normalised absolute path (so a symlink or "./x/../y" cannot hide an input).
bool same_file(const std::filesystem::path& a, const std::filesystem::path& b);
// The output must be a .png or .exr (a usage error otherwise) and must not be one of the
// command's inputs (`what` names each); nothing on disk is touched either way.
Status check_output_path(const std::filesystem::path& output,
                         const std::vector<std::pair<std::filesystem::path, std::string>>& inputs);

// A path's extension in lower case (".ktx2"), and a check that the folder an output goes
// into exists (a usage error naming both otherwise).
std::string lower_extension(const std::string& path);
Status check_output_folder(const std::string& output);

int run_diff(const DiffOptions& options);
int run_report(const ReportOptions& options);
int run_devices();
// The texture tools (tool_commands.cpp).
int run_height_to_normal(const HeightToNormalOptions& options);
int run_bake_normals(const BakeNormalsOptions& options);
int run_encode(const EncodeOptions& options);  // encode_command.cpp
int run_cube(const CubeOptions& options);      // cube_command.cpp

int run(const Command& command);

}  // namespace texel::cli
