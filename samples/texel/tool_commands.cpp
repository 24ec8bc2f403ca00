// The texture tools of `texel`: height-to-normal and bake-normals, their options and runs.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "image/height_to_normal.hpp"
#include "image/image_io.hpp"
#include "scene/builtin_scenes.hpp"
#include "scene/gltf_loader.hpp"
#include "scene/normal_bake.hpp"
#include "texel/commands.hpp"
#include "texel/environment_options.hpp"

namespace texel::cli {
namespace {

// What a texture tool checks before it reads anything: its output is a .png (a normal map:
// 8-bit, or 16-bit where asked) and none of its inputs, and the memory budget; the budget
// in bytes, or the usage error.
Result<std::uint64_t> tool_budget(
    const std::string& output,
    const std::vector<std::pair<std::filesystem::path, std::string>>& inputs,
    const std::string& max_memory) {
    TEXEL_TRY(check_output_path(output, inputs));
    if (image::output_kind(output).ok() && *image::output_kind(output) != image::FileKind::Png) {
        return make_error(ErrorCode::InvalidArgument, output + ": a normal map is written as .png");
    }
    return memory_budget(max_memory);
}

// A mesh to bake from or into: builtin:NAME or a glTF file, every instance in world space.
Result<scene::Mesh> bake_mesh(const std::string& input, std::uint64_t budget) {
    Result<scene::Scene> loaded = make_error(ErrorCode::InvalidArgument, input);
    if (input.rfind("builtin:", 0) == 0) {
        loaded = scene::make_builtin_scene(input.substr(8));
    } else {
        scene::GltfOptions options;
        options.max_memory = budget;
        options.geometry_only = true;  // the meshes are all a bake reads
        loaded = scene::load_gltf(input, options);
    }
    TEXEL_TRY(loaded);
    return scene::world_mesh(*loaded);
}

}  // namespace

CLI::App* add_height_to_normal_command(CLI::App& app, HeightToNormalOptions& hn) {
    CLI::App* h2n = app.add_subcommand(
        "height-to-normal",
        "Convert a height map (R channel) into a tangent-space normal map (glTF: +Y green up)");
    h2n->add_option("input", hn.input, "Height map")->required();
    h2n->add_option("output", hn.output, "Normal map, .png")->required();
    h2n->add_option("--scale", hn.scale,
                    "Height of white above black in texture-coordinate units (the texture is 1 "
                    "wide)")
        ->check(finite_range(0.0, 1e6))
        ->capture_default_str();
    h2n->add_option("--max-memory", hn.max_memory,
                    "Memory budget for the height map, e.g. 512M (default: half this "
                    "machine's memory), checked from its header before it is read");
    return h2n;
}

CLI::App* add_bake_normals_command(CLI::App& app, BakeNormalsOptions& b) {
    CLI::App* bake = app.add_subcommand(
        "bake-normals",
        "Bake HIGH's normals into a tangent-space normal map in LOW's texture layout: a ray "
        "from each texel's point on LOW along its normal, both ways within the cage, to "
        "HIGH's surface; the frame is the one the renderer builds from LOW's tangents");
    bake->add_option("high", b.high, "The detailed model: .gltf, .glb or builtin:NAME")->required();
    bake->add_option("low", b.low, "The model the map is for (its texture coordinates)")
        ->required();
    bake->add_option("-o,--output", b.output, "The normal map, .png")->required();
    bake->add_option("--size", b.size, "The map's side in texels")
        ->check(CLI::Range(16u, 8192u))
        ->capture_default_str();
    bake->add_option("--cage", b.cage,
                     "How far from LOW to look for HIGH, both ways along LOW's normal, in scene "
                     "units (default: 5 % of LOW's bounding-box diagonal)")
        ->check(finite_range(0.0, 1e30));
    bake->add_option("--uv-set", b.uv_set, "LOW's texture coordinates: 0 or 1 (TEXCOORD_K)")
        ->check(CLI::Range(0, 1))
        ->capture_default_str();
    bake->add_option("--padding", b.padding,
                     "Texels of dilation past the islands' borders (so mips do not bleed)")
        ->check(CLI::Range(0u, 256u))
        ->capture_default_str();
    bake->add_option("--bits", b.bits, "PNG channel depth: 8 or 16")
        ->check(CLI::IsMember({8u, 16u}))
        ->capture_default_str();
    bake->add_option("--max-memory", b.max_memory,
                     "Memory budget for each model and the map, e.g. 512M (default: half this "
                     "machine's memory)");
    return bake;
}

int run_height_to_normal(const HeightToNormalOptions& o) {
    auto budget = tool_budget(o.output, {{o.input, "the height map"}}, o.max_memory);
    if (!budget) {
        return exit_usage(budget.error());
    }
    if (auto claim = claim_image_file(o.input, "texel height-to-normal", *budget); !claim) {
        return exit_failure(claim.error());
    }
    auto height = image::load_image(o.input, 16384);
    if (!height) {
        return exit_failure(height.error());
    }
    const image::Image normals = image::height_to_normal(*height, o.scale);
    if (auto saved = image::save_image(o.output, normals.converted(image::PixelType::U8, 3));
        !saved) {
        return exit_failure(saved.error());
    }
    std::printf("wrote %s (%ux%u normal map, scale %g)\n", o.output.c_str(), normals.width(),
                normals.height(), o.scale);
    return kExitOk;
}

int run_bake_normals(const BakeNormalsOptions& o) {
    auto budget = tool_budget(o.output, {{o.high, "HIGH"}, {o.low, "LOW"}}, o.max_memory);
    if (!budget) {
        return exit_usage(budget.error());
    }
    // The bake holds per texel its triangle (4 bytes), the F32 map (12), two marks and the
    // written PNG (up to 6): 24 bytes.
    const std::uint64_t map_bytes = 24ull * o.size * o.size;
    if (map_bytes > *budget) {
        return exit_usage(make_error(ErrorCode::InvalidArgument,
                                     "--size " + std::to_string(o.size) + ": the bake needs " +
                                         std::to_string(map_bytes >> 20) +
                                         " MiB, more than the memory budget"));
    }
    auto high = bake_mesh(o.high, *budget);
    if (!high) {
        return exit_failure(high.error());
    }
    auto low = bake_mesh(o.low, *budget);
    if (!low) {
        return exit_failure(low.error());
    }
    scene::BakeOptions options;
    options.size = o.size;
    options.cage = o.cage;
    options.uv_set = o.uv_set;
    options.padding = o.padding;
    options.high_name = o.high;
    options.low_name = o.low;
    scene::BakeStats stats;
    auto map = scene::bake_normals(*high, *low, options, &stats);
    if (!map) {
        return exit_failure(map.error());
    }
    const auto type = o.bits == 16 ? image::PixelType::U16 : image::PixelType::U8;
    if (auto saved = image::save_image(o.output, map->converted(type, 3)); !saved) {
        return exit_failure(saved.error());
    }
    std::printf(
        "wrote %s (%ux%u normal map, %u-bit): HIGH %zu triangles, LOW %zu; %llu texels in LOW's "
        "islands (%llu found no HIGH within the cage %.4g), %llu padded; hierarchy %.0f ms, "
        "rays %.0f ms, padding %.0f ms\n",
        o.output.c_str(), o.size, o.size, o.bits, stats.high_triangles, stats.low_triangles,
        static_cast<unsigned long long>(stats.covered),
        static_cast<unsigned long long>(stats.missed), stats.cage,
        static_cast<unsigned long long>(stats.padded), stats.build_ms, stats.rays_ms, stats.pad_ms);
    return kExitOk;
}

}  // namespace texel::cli
