#include "texel/commands.hpp"

#include "texel/environment_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "image/image_diff.hpp"
#include "image/image_io.hpp"
#include "report/registry.hpp"
#include "session/device.hpp"

namespace texel::cli {
namespace fs = std::filesystem;

int exit_failure(const Error& e) {
    log::error(e.message);
    return kExitFailure;
}

int exit_usage(const Error& e) {
    log::error(e.message);
    return kExitUsage;
}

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

std::string lower_extension(const std::string& path) {
    std::string ext = fs::path(path).extension().string();
    for (char& ch : ext) {
        ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    }
    return ext;
}

Status check_output_folder(const std::string& output) {
    std::error_code ec;
    const fs::path parent = fs::absolute(output, ec).parent_path();
    if (!fs::is_directory(parent, ec)) {
        return make_error(ErrorCode::NotFound,
                          "-o " + output + ": the folder " + parent.string() + " does not exist");
    }
    return ok_status();
}

int run_diff(const DiffOptions& o) {
    if (!o.output.empty()) {
        if (auto output =
                check_output_path(o.output, {{o.a, "the first image"}, {o.b, "the second image"}});
            !output) {
            return exit_usage(output.error());
        }
    }
    auto budget = memory_budget(o.max_memory);
    if (!budget) {
        return exit_usage(budget.error());
    }
    for (const std::string& file : {o.a, o.b}) {
        if (auto claim = claim_image_file(file, "texel diff", *budget); !claim) {
            return exit_failure(claim.error());
        }
    }
    auto a = image::load_image(o.a);
    if (!a) {
        return exit_failure(a.error());
    }
    auto b = image::load_image(o.b);
    if (!b) {
        return exit_failure(b.error());
    }
    if (!o.output.empty()) {
        if (auto writable = image::check_writable(o.output); !writable) {
            return exit_failure(writable.error());
        }
    }
    auto r = image::compare_images(*a, *b, {o.max_abs, o.max_fail_fraction});
    if (!r) {
        return exit_failure(
            make_error(r.error().code, o.a + " vs " + o.b + ": " + r.error().message));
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
            return exit_failure(saved.error());
        }
    }
    std::printf("%s\n", r->passed ? "PASS" : "FAIL");
    return r->passed ? kExitOk : kExitFailure;
}

int run_devices() {
    auto devices = session::list_devices();
    if (!devices) {
        return exit_failure(devices.error());
    }
    for (const session::DeviceSummary& d : *devices) {
        std::printf("%u: %s (%s)\n", d.index, d.name.c_str(), d.type.c_str());
        std::printf("   optional features: %s\n", d.features.c_str());
    }
    return devices->empty() ? kExitFailure : kExitOk;
}

int run_report(const ReportOptions& o) {
    const report::Module* module = report::find_module(o.name);
    if (!module) {  // the option's check lists every name
        return exit_usage(make_error(ErrorCode::InvalidArgument, "report " + o.name + ": unknown"));
    }
    auto size = parse_size(o.size);
    if (!size) {
        return exit_usage(size.error());
    }
    report::Request r;
    r.quick = o.quick;
    r.validate = o.validate;
    r.device = o.device;
    r.progress = {Progress::style_for(stderr, o.quiet), {}};
    r.width = size->width;
    r.height = size->height;
    r.supersample = o.supersample;
    r.frames = o.frames;
    r.msaa = o.msaa;
    return module->run(o.output, r);
}

int run(const Command& command) {
    log::set_verbose(command.verbose);
    switch (command.kind) {
        case Command::Kind::Render:
            return run_render(command.render);
        case Command::Kind::Batch:
            return run_batch(command.batch);
        case Command::Kind::Bench:
            return run_bench(command.bench);
        case Command::Kind::Diff:
            return run_diff(command.diff);
        case Command::Kind::Report:
            return run_report(command.report);
        case Command::Kind::Devices:
            return run_devices();
        case Command::Kind::HeightToNormal:
            return run_height_to_normal(command.height_to_normal);
        case Command::Kind::BakeNormals:
            return run_bake_normals(command.bake_normals);
        case Command::Kind::Encode:
            return run_encode(command.encode);
        case Command::Kind::Cube:
            return run_cube(command.cube);
        case Command::Kind::Exit:
            return command.exit_code;
    }
    return kExitFailure;
}

}  // namespace texel::cli
