#pragma once
// The last step every contact-sheet sample shares: check validation, lay the cells out,
// write the PNG atomically, say where it went. Also the options every sample takes.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "image/contact_sheet.hpp"
#include "session/device.hpp"

namespace texel::samples {

// -o/--output (default `output`), --validate, --device, --no-cache.
void add_sample_options(CLI::App& app, std::string& output, session::DeviceOptions& options);

// --cell: the side of each view in pixels, 16..1024 (default: the value `cell` holds).
void add_cell_option(CLI::App& app, std::uint32_t& cell);

// Parses argv. Returns the exit code when the program should stop here: 0 after --help,
// 2 for a usage error (printed), as the texel CLI does; nothing when it should run.
std::optional<int> parse_options(CLI::App& app, int argc, char** argv);

// Checks that `output` can be written, then creates the session: both before any work.
Result<std::unique_ptr<session::Device>> open_session(const std::string& output,
                                                      const session::DeviceOptions& options);

// Returns the process exit code (0, or 1 with the reason on stderr).
int write_sheet(const session::Device& session, const std::vector<image::SheetCell>& cells,
                const image::SheetLayout& layout, const std::string& output);

// Prints `error` and returns 1: for the samples' early exits.
int fail(const Error& error);

}  // namespace texel::samples
