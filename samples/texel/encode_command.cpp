// `texel encode IN -o OUT.ktx2`: an image written as a KTX2 texture with the encoders texel
// has (8-bit RGBA, half-float RGBA, BC7, BC6H), optionally with its mip chain and
// Zstandard supercompression.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "core/timer.hpp"
#include "image/bc6h.hpp"
#include "image/bc7.hpp"
#include "image/image_io.hpp"
#include "image/ktx2_write.hpp"
#include "image/pyramid.hpp"
#include "texel/commands.hpp"
#include "texel/environment_options.hpp"

namespace texel::cli {
namespace {

namespace fs = std::filesystem;

struct Encoding {
    std::uint32_t vk_format;
    bool is_float;  // the texels are linear half floats (rgba16f, bc6h)
};

// The format and its VkFormat for the source and the transfer options.
Result<Encoding> pick_encoding(const EncodeOptions& o, bool float_source, bool srgb) {
    std::string format = o.format;
    if (format.empty()) {
        format = float_source ? "rgba16f" : "rgba8";
    }
    if (format == "rgba8") {
        return Encoding{srgb ? 43u : 37u, false};
    }
    if (format == "bc7") {
        return Encoding{srgb ? 146u : 145u, false};
    }
    if (o.srgb) {
        return make_error(
            ErrorCode::InvalidArgument,
            "--srgb: --format " + format + " holds linear half floats, which have no sRGB form");
    }
    return Encoding{format == "bc6h" ? 143u : 97u, true};
}

// A level's bytes in the encoding: the image converted or its blocks.
std::vector<unsigned char> encode_level(const image::Image& level, const Encoding& e) {
    if (e.vk_format == 143) {
        return image::encode_bc6h(level);
    }
    const image::Image texels =
        level.converted(e.is_float ? image::PixelType::F16 : image::PixelType::U8, 4);
    if (e.vk_format == 145 || e.vk_format == 146) {
        return image::encode_bc7(reinterpret_cast<const std::uint8_t*>(texels.data()),
                                 texels.width(), texels.height());
    }
    const auto* p = reinterpret_cast<const unsigned char*>(texels.data());
    return std::vector<unsigned char>(p, p + texels.size_bytes());
}

// The source's values as the encoding stores them: 8-bit sRGB-encoded colour decoded to
// linear floats for rgba16f and bc6h, linear floats encoded for an sRGB 8-bit format;
// `srgb_source`: the source's colour is sRGB-encoded.
image::Image to_encoding(const image::Image& source, bool srgb_source, const Encoding& e,
                         bool srgb_target) {
    const bool float_source =
        source.type() == image::PixelType::F16 || source.type() == image::PixelType::F32;
    image::Image out = source.converted(
        float_source || e.is_float ? image::PixelType::F32 : image::PixelType::U8, 4);
    const bool decode = e.is_float && srgb_source && !float_source;
    const bool encode = !e.is_float && float_source && srgb_target;
    if (!decode && !encode) {
        return out;
    }
    for (std::uint32_t y = 0; y < out.height(); ++y) {
        for (std::uint32_t x = 0; x < out.width(); ++x) {
            for (std::uint32_t c = 0; c < 3; ++c) {
                const float v = out.get(x, y, c);
                out.set(x, y, c, decode ? image::srgb_to_linear(v) : image::linear_to_srgb(v));
            }
        }
    }
    return out;
}

Status check_ktx2_output(const EncodeOptions& o) {
    if (lower_extension(o.output) != ".ktx2") {
        return make_error(ErrorCode::InvalidArgument,
                          "-o " + o.output + ": texel encode writes .ktx2 files");
    }
    if (same_file(o.output, o.input)) {
        return make_error(ErrorCode::InvalidArgument,
                          "-o " + o.output + " is the input; refusing to write over it");
    }
    return check_output_folder(o.output);
}

}  // namespace

CLI::App* add_encode_command(CLI::App& app, EncodeOptions& e) {
    CLI::App* encode = app.add_subcommand(
        "encode", "Write an image as a KTX2 texture: 8-bit or half-float RGBA, BC7 or BC6H");
    encode->add_option("input", e.input, "The image (PNG, JPEG, EXR, HDR, KTX2 ...)")->required();
    encode->add_option("-o,--output", e.output, "The texture, .ktx2")->required();
    encode
        ->add_option("--format", e.format,
                     "rgba8 | rgba16f | bc7 | bc6h (default: rgba16f for a float source, "
                     "rgba8 otherwise)")
        ->check(CLI::IsMember({"rgba8", "rgba16f", "bc7", "bc6h"}));
    encode->add_flag("--mips", e.mips, "Write the whole mip chain (box-filtered on linear values)");
    auto* srgb = encode->add_flag(
        "--srgb", e.srgb,
        "The colour is sRGB-encoded: an 8-bit source as it is stored (the default for 8- and "
        "16-bit sources), a float source encoded; rgba8 and bc7 are written as _SRGB formats");
    encode
        ->add_flag("--linear", e.linear,
                   "The values are linear data (normal maps, masks): stored as they are, "
                   "UNORM formats")
        ->excludes(srgb);
    encode->add_option("--zstd", e.zstd, "Zstandard supercompression level, 1-22 (default: none)")
        ->check(CLI::Range(1, 22));
    encode->add_option("--max-memory", e.max_memory,
                       "Memory budget for the image, e.g. 512M (default: half this machine's "
                       "memory), checked from its header before it is read");
    return encode;
}

int run_encode(const EncodeOptions& o) {
    if (auto checked = check_ktx2_output(o); !checked) {
        return exit_usage(checked.error());
    }
    auto budget = memory_budget(o.max_memory);
    if (!budget) {
        return exit_usage(budget.error());
    }
    if (auto claim = claim_image_file(o.input, "texel encode", *budget); !claim) {
        return exit_failure(claim.error());
    }
    const Timer timer;
    auto source = image::load_image(o.input, 16384);
    if (!source) {
        return exit_failure(source.error());
    }
    const bool float_source =
        source->type() == image::PixelType::F16 || source->type() == image::PixelType::F32;
    const bool srgb = o.srgb || (!o.linear && !float_source);
    auto encoding = pick_encoding(o, float_source, srgb);
    if (!encoding) {
        return exit_usage(encoding.error());
    }
    const double load_ms = timer.elapsed_ms();
    const image::Image base = to_encoding(*source, srgb && !o.linear, *encoding, srgb);
    const bool srgb_filter = !encoding->is_float && srgb;
    std::vector<image::Image> chain;
    if (o.mips) {
        chain = image::build_pyramid(base, srgb_filter);
    } else {
        chain.push_back(base);
    }
    image::Ktx2Contents contents;
    contents.vk_format = encoding->vk_format;
    contents.width = base.width();
    contents.height = base.height();
    contents.zstd_level = o.zstd;
    for (const image::Image& level : chain) {
        contents.levels.push_back(encode_level(level, *encoding));
    }
    auto file = image::write_ktx2(contents);
    if (!file) {
        return exit_failure(file.error());
    }
    const double encode_ms = timer.elapsed_ms() - load_ms;
    const bool blocks = encoding->vk_format >= 143;
    if (blocks && (base.width() % 4 != 0 || base.height() % 4 != 0)) {
        log::warn(o.output + ": " + std::to_string(base.width()) + "x" +
                  std::to_string(base.height()) +
                  " is not a multiple of 4 on both sides: Vulkan and texel read it, WebGL "
                  "(three.js, browsers) refuses such a block-compressed texture");
    }
    if (auto saved = write_file_atomic(o.output, std::as_bytes(std::span(*file))); !saved) {
        return exit_failure(saved.error());
    }
    std::error_code ec;
    const auto source_bytes = fs::file_size(o.input, ec);
    std::printf(
        "wrote %s (%ux%u, %s, %zu level%s%s): %zu bytes from %llu (%.3gx); load %.0f ms, "
        "encode %.0f ms\n",
        o.output.c_str(), base.width(), base.height(),
        o.format.empty() ? (float_source ? "rgba16f" : "rgba8") : o.format.c_str(), chain.size(),
        chain.size() == 1 ? "" : "s",
        o.zstd > 0 ? (", zstd " + std::to_string(o.zstd)).c_str() : "", file->size(),
        static_cast<unsigned long long>(source_bytes),
        source_bytes > 0 ? double(file->size()) / double(source_bytes) : 0.0, load_ms, encode_ms);
    return kExitOk;
}

}  // namespace texel::cli
