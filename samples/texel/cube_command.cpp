// `texel cube ENV -o OUT`: the environment cube the renderer makes, written out as a cross,
// six face images or a KTX2 cube with every level; with --prefiltered, image-based
// lighting's own maps (the prefiltered specular cube, the irradiance cube, the SH
// coefficients) as another renderer, or texel's --ibl-maps, reads them.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/timer.hpp"
#include "image/environment_image.hpp"
#include "image/image_io.hpp"
#include "image/ktx2_write.hpp"
#include "image/pyramid.hpp"
#include "render/gpu_lab.hpp"
#include "render/ibl.hpp"
#include "session/device.hpp"
#include "texel/commands.hpp"
#include "texel/environment_options.hpp"

namespace texel::cli {
namespace {

enum class CubeOutput { Ktx2, Cross, Faces };

// What -o asks for, and every file it names, checked before anything is made.
Result<CubeOutput> plan_output(const CubeOptions& o, std::vector<std::string>& files) {
    const std::string ext = lower_extension(o.output);
    const bool pattern = o.output.find("%s") != std::string::npos;
    CubeOutput kind = CubeOutput::Cross;
    if (ext == ".ktx2" && !pattern) {
        kind = CubeOutput::Ktx2;
    } else if (ext != ".png" && ext != ".exr") {
        return make_error(ErrorCode::InvalidArgument,
                          "-o " + o.output +
                              ": texel cube writes a .ktx2 cube, a .png or .exr cross, or six "
                              ".png or .exr faces (a name with %s)");
    } else if (pattern) {
        kind = CubeOutput::Faces;
    }
    if (o.prefiltered && kind != CubeOutput::Ktx2) {
        return make_error(ErrorCode::InvalidArgument,
                          "-o " + o.output + ": --prefiltered writes a .ktx2 cube with its levels");
    }
    if (kind == CubeOutput::Faces) {
        for (const char* face : image::kCubeFaceNames) {
            std::string name = o.output;
            name.replace(name.find("%s"), 2, face);
            files.push_back(name);
        }
    } else if (o.prefiltered) {
        const render::IblMapFiles maps = render::ibl_maps_companions(o.output);
        files = {maps.prefiltered.string(), maps.irradiance.string(), maps.sh.string()};
    } else {
        files = {o.output};
    }
    for (const std::string& file : files) {
        if (o.environment.rfind("builtin:", 0) != 0 && same_file(file, o.environment)) {
            return make_error(ErrorCode::InvalidArgument,
                              "-o " + file + " is the environment; refusing to write over it");
        }
        TEXEL_TRY(check_output_folder(file));
    }
    return kind;
}

// Level 0's faces (RGBA F16) as a PNG (sRGB-encoded, radiance above 1 clipped) or an EXR
// (half floats, as they are).
image::Image for_file(const image::Image& linear, bool png) {
    if (!png) {
        return linear.converted(image::PixelType::F16, 3);
    }
    image::Image out(linear.width(), linear.height(), 3, image::PixelType::U8);
    for (std::uint32_t y = 0; y < linear.height(); ++y) {
        for (std::uint32_t x = 0; x < linear.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                out.set(x, y, c, image::linear_to_srgb(std::min(linear.get(x, y, c), 1.0f)));
            }
        }
    }
    return out;
}

Status write_cube(const CubeOptions& o, CubeOutput kind, const std::vector<std::string>& files,
                  const std::vector<image::Image>& levels, const std::string& source) {
    if (kind == CubeOutput::Ktx2) {
        auto bytes = image::write_ktx2_cube(levels, static_cast<std::uint32_t>(levels.size() / 6),
                                            {{"texel.environment", source}});
        TEXEL_TRY(bytes);
        return write_file_atomic(o.output, std::as_bytes(std::span(*bytes)));
    }
    std::array<image::Image, 6> faces;
    for (std::size_t f = 0; f < 6; ++f) {
        faces[f] = levels[f];
    }
    const bool png = lower_extension(o.output) == ".png";
    if (kind == CubeOutput::Cross) {
        return image::save_image(
            o.output,
            for_file(image::environment_cross(faces, image::EnvironmentLayout::HorizontalCross),
                     png));
    }
    const std::array<image::Image, 6> images = image::cube_face_images(faces);
    for (std::size_t f = 0; f < 6; ++f) {
        TEXEL_TRY(image::save_image(files[f], for_file(images[f], png)));
    }
    return ok_status();
}

}  // namespace

CLI::App* add_cube_command(CLI::App& app, CubeOptions& c) {
    CLI::App* cube = app.add_subcommand(
        "cube",
        "Write the environment cube the renderer makes: a .ktx2 cube with every level, a .png "
        "or .exr cross, or six faces (-o faces_%s.png); --prefiltered: image-based lighting's "
        "maps");
    cube->add_option("environment", c.environment,
                     "An environment (--environment's forms: 2:1, cross, faces, KTX2 cube, "
                     "builtin:NAME)")
        ->required();
    cube->add_option("-o,--output", c.output, "OUT.ktx2, OUT.png, OUT.exr or faces_%s.png/.exr")
        ->required();
    cube->add_option("--size", c.size,
                     "Face side (default: the renderer's, from the source's resolution)")
        ->check(CLI::Range(1u, 16384u));
    cube->add_flag("--prefiltered", c.prefiltered,
                   "Write the prefiltered specular cube (OUT.ktx2, every level), the irradiance "
                   "cube (OUT.irradiance.ktx2) and the 9 SH coefficients (OUT.sh.json), which "
                   "texel render --ibl-maps OUT.ktx2 reads back");
    cube->add_option("--ibl-size", c.ibl.size, "--prefiltered: the specular cube's face side")
        ->check(CLI::Range(4u, 2048u))
        ->capture_default_str();
    cube->add_option("--ibl-samples", c.ibl.samples, "--prefiltered: GGX samples per texel")
        ->check(CLI::Range(1u, 65536u))
        ->capture_default_str();
    cube->add_option("--ibl-clamp", c.ibl.clamp,
                     "--prefiltered: firefly clamp, a multiple of the mean luminance; 0: none")
        ->check(finite_range(0.0, 1e9))
        ->capture_default_str();
    cube->add_flag("--validate", c.validate, "Run with the Khronos validation layer");
    cube->add_option("--device", c.device, "Vulkan device: index or name substring");
    cube->add_option("--max-memory", c.max_memory,
                     "Memory budget for the environment image, e.g. 512M (default: half this "
                     "machine's memory), checked from its header before it is read");
    return cube;
}

int run_cube(const CubeOptions& o) {
    std::vector<std::string> files;
    auto kind = plan_output(o, files);
    if (!kind) {
        return exit_usage(kind.error());
    }
    auto budget = memory_budget(o.max_memory);
    if (!budget) {
        return exit_usage(budget.error());
    }
    if (auto claim = claim_image_file(o.environment, "texel cube", *budget); !claim) {
        return exit_failure(claim.error());
    }
    auto image = image::load_environment(o.environment);
    if (!image) {
        return exit_failure(image.error());
    }
    if (const std::string report = image->sanitise_report(); !report.empty()) {
        log::warn(report);
    }
    scene::Environment env;
    env.image = std::make_shared<const image::EnvironmentImage>(std::move(*image));
    env.face_size = o.size;
    auto device = session::Device::create({o.validate, o.device, false});
    if (!device) {
        return exit_failure(device.error());
    }
    render::GpuLab& lab = (*device)->lab();
    const Timer timer;
    auto cube = lab.environment_cube(env);
    if (!cube) {
        return exit_failure(cube.error());
    }
    std::vector<image::Image> levels;
    std::string what;
    if (o.prefiltered) {
        render::IblData data = render::ibl_environment_terms(env, o.ibl);
        data.size = o.ibl.size;
        data.levels = render::prefilter_levels(o.ibl.size);
        auto map = lab.prefiltered(*cube, data.size, data.levels, o.ibl.samples,
                                   static_cast<float>(data.clamp_luminance));
        auto pixels = map ? lab.download_levels(*map, image::TexelFormat::Rgba16Float)
                          : Result<std::vector<image::Image>>(map.error());
        if (!pixels) {
            return exit_failure(pixels.error());
        }
        data.prefiltered = std::move(*pixels);
        data.lost_fraction = render::clamp_losses(data);
        if (auto written = render::write_ibl_maps(o.output, data, o.ibl, env.image->name);
            !written) {
            return exit_failure(written.error());
        }
        what = "prefiltered " + std::to_string(data.size) + "^2, " + std::to_string(data.levels) +
               " levels; irradiance " + std::to_string(render::kIrradianceSize) + "^2; 9 SH";
    } else {
        auto pixels = lab.download_levels(*cube, image::TexelFormat::Rgba16Float);
        if (!pixels) {
            return exit_failure(pixels.error());
        }
        levels = std::move(*pixels);
        if (auto written = write_cube(o, *kind, files, levels, env.image->name); !written) {
            return exit_failure(written.error());
        }
        what = "environment cube " + std::to_string(cube->width()) + "^2, " +
               (*kind == CubeOutput::Ktx2 ? std::to_string(cube->levels()) + " levels"
                                          : std::string("level 0"));
    }
    if (auto valid = (*device)->check_validation(); !valid) {
        return exit_failure(valid.error());
    }
    std::string names;
    for (const std::string& f : files) {
        names += (names.empty() ? "" : ", ") + f;
    }
    std::printf("wrote %s (%s, from %s): %.0f ms\n", names.c_str(), what.c_str(),
                env.image->describe().c_str(), timer.elapsed_ms());
    return kExitOk;
}

}  // namespace texel::cli
