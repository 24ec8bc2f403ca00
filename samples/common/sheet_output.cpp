#include "common/sheet_output.hpp"

#include <cstdio>

#include "core/log.hpp"
#include "image/image_io.hpp"

namespace texel::samples {

void add_sample_options(CLI::App& app, std::string& output, session::DeviceOptions& options) {
    app.add_option("-o,--output", output, "Contact sheet to write (.png)")->capture_default_str();
    app.add_flag("--validate", options.validate,
                 "Enable the Khronos validation layer; any message fails the run");
    app.add_option("--device", options.device,
                   "Device index or part of its name (default: $TEXEL_DEVICE)");
    app.add_flag("--no-cache", options.no_cache, "Disable texel's SPIR-V and pipeline caches");
}

void add_cell_option(CLI::App& app, std::uint32_t& cell) {
    app.add_option("--cell", cell, "Size of each view in pixels")
        ->check(CLI::Range(16u, 1024u))
        ->capture_default_str();
}

std::optional<int> parse_options(CLI::App& app, int argc, char** argv) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    return std::nullopt;
}

Result<std::unique_ptr<session::Device>> open_session(const std::string& output,
                                                      const session::DeviceOptions& options) {
    TEXEL_TRY(image::check_writable(output));
    return session::Device::create(options);
}

int fail(const Error& error) {
    log::error(error.message);
    return 1;
}

int write_sheet(const session::Device& session, const std::vector<image::SheetCell>& cells,
                const image::SheetLayout& layout, const std::string& output) {
    if (auto v = session.check_validation(); !v) {
        return fail(v.error());
    }
    auto sheet = image::make_contact_sheet(cells, layout);
    if (!sheet) {
        return fail(sheet.error());
    }
    if (auto saved = image::save_image(output, *sheet); !saved) {
        return fail(saved.error());
    }
    std::printf("wrote %s (%ux%u)\n", output.c_str(), sheet->width(), sheet->height());
    return 0;
}

}  // namespace texel::samples
