#include "texel/cli_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <set>
#include <vector>

#include "core/names.hpp"
#include "report/registry.hpp"
#include "scene/scene.hpp"
#include "session/session.hpp"
#include "texel/environment_options.hpp"

namespace texel::cli {
namespace {

// The reports' names, and "NAME: what it measures; ..." for --help (report/registry.hpp).
std::vector<std::string> report_names() {
    std::vector<std::string> names;
    for (const report::Module& m : report::modules()) {
        names.emplace_back(m.name);
    }
    return names;
}

std::string report_names_help() {
    std::string help;
    for (const report::Module& m : report::modules()) {
        help.append(help.empty() ? "" : "; ").append(m.name).append(": ").append(m.help);
    }
    return help;
}

// An index into a file's list (0, 1, 2 ...): a plain decimal integer that fits an int.
CLI::Validator index_value() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            const bool digits = !text.empty() && text.size() <= 10 &&
                                text.find_first_not_of("0123456789") == std::string::npos;
            if (!digits || std::stoll(text) > 0x7fffffffll) {
                return "'" + text.substr(0, 40) + "' is not an index (0, 1, 2, ...)";
            }
            return {};
        },
        "INDEX");
}

// The options add_scene_options declares view-only (view_only below): a render applies them
// to a loaded scene, so jobs that differ only in them share one load.
std::mutex g_view_mutex;
std::set<std::string>& view_options() {
    static std::set<std::string> names;
    return names;
}

// Marks `option` view-only where it is declared.
CLI::Option* view_only(CLI::Option* option) {
    const std::lock_guard<std::mutex> lock(g_view_mutex);
    view_options().insert(option->get_name());
    return option;
}

}  // namespace

bool is_view_option(const std::string& name) {
    const std::lock_guard<std::mutex> lock(g_view_mutex);
    return view_options().count(name) > 0;
}

void record_scene_options(const CLI::App& app, RenderOptions& r) {
    r.scene_options.clear();
    for (const CLI::Option* opt : app.get_options()) {
        const std::string name = opt->get_name();
        if (opt->count() == 0 || name == "scene" || name == "--output" || name == "--help" ||
            is_view_option(name)) {
            continue;
        }
        for (const std::string& value : opt->results()) {
            r.scene_options.append(name).append("=").append(value).append("\n");
        }
        if (opt->results().empty()) {
            r.scene_options.append(name).append("\n");  // a flag
        }
    }
}

namespace {

// The scene, its background and environment, mirrors.
void add_environment_options(CLI::App* render, RenderOptions& r) {
    render
        ->add_option("scene", r.scene,
                     "A .gltf/.glb file, or builtin:sphere (default), builtin:plane, builtin:cube, "
                     "builtin:torus, "
                     "builtin:blob")
        ->capture_default_str();

    view_only(render->add_option(
        "--background", r.background,
        "Colour where nothing is drawn, exactly as given (not lit or tonemapped): R,G,B[,A] linear "
        "0..1, #rrggbb[aa], or transparent (PNG and EXR then keep an alpha channel); or "
        "environment: the --environment behind the scene (skybox)"));
    render->add_option(
        "--environment", r.environment,
        "Environment image: equirectangular 2:1 (HDR, EXR, PNG ...), a cross "
        "(4:3 or 3:4), a folder of px nx py ny pz nz faces, a path with %s, or "
        "builtin:sky / builtin:overcast / builtin:studio / builtin:faces; it also lights "
        "metallic-roughness materials (--ibl)");
    render
        ->add_option("--environment-size", r.environment_size,
                     "Cube face side of the environment (default: from the source's resolution)")
        ->check(CLI::Range(1u, 16384u));
    render
        ->add_option("--environment-rotation", r.environment_rotation,
                     "Turn the environment DEG degrees about +Y")
        ->check(finite_range(-36000.0, 36000.0));
    render
        ->add_option("--environment-intensity", r.environment_intensity,
                     "Scale the environment's radiance")
        ->check(finite_range(0.0, 65504.0));
    view_only(
        render
            ->add_option("--cube-seams", r.cube_seams,
                         "on: cube maps filtered across face edges (default); off: face by face "
                         "(VK_EXT_non_seamless_cube_map), which shows the seams")
            ->check(CLI::IsMember({"on", "off"})));
    render
        ->add_option("--material", r.material,
                     "mirror: every lit material reflects the environment (unlit ones keep "
                     "their colour)")
        ->check(CLI::IsMember({"mirror"}));
    render
        ->add_option("--chrome", r.chrome,
                     "Mirror factor of --material mirror: 0 the material's own shading, 1 a "
                     "perfect mirror (default 1)")
        ->check(finite_range(0.0, 1.0));
    view_only(
        render
            ->add_option("--env-method", r.env_method,
                         "How mirrors look the environment up: cube (static cube map), sphere "
                         "(sphere map for the view), paraboloid (dual paraboloid), dynamic (a cube "
                         "rendered from each mirror's centre), traced (the CPU ray-traced "
                         "reference)")
            ->check(CLI::IsMember(env_method_choices()))
            ->capture_default_str());
}

// Surface detail: the height map and its modes.
void add_surface_options(CLI::App* render, RenderOptions& r) {
    render
        ->add_option("--surface", r.surface,
                     "Surface detail from the height map: flat, bump (normal from the height's "
                     "derivatives), parallax-offset, parallax-limited (offset limiting), steep, "
                     "occlusion (parallax occlusion mapping), relief, displacement (tessellated "
                     "true geometry)")
        ->check(CLI::IsMember(names_of(scene::kSurfaceNames)));
    render
        ->add_option("--tess-pixels", r.tess_pixels,
                     "displacement: projected pixels per tessellated edge segment (default 4)")
        ->check(finite_range(0.25, 4096.0));
    render
        ->add_option("--tess-max-level", r.tess_max_level,
                     "displacement: most segments per edge (1..64, default 64)")
        ->check(CLI::Range(1u, 64u));
    render
        ->add_option("--tess-spacing", r.tess_spacing,
                     "displacement: equal (integer levels, default) or fractional (odd)")
        ->check(CLI::IsMember({"equal", "fractional"}));
    render
        ->add_option("--tess-surface", r.tess_surface,
                     "displacement: the surface tessellated before the height moves it: flat "
                     "(the triangles, default), phong (Phong tessellation) or pn (PN "
                     "triangles); the curved ones round a coarse mesh's silhouette")
        ->check(CLI::IsMember(names_of(scene::kTessSurfaceNames)));
    render->add_option("--height", r.height,
                       "Height map (single channel used: R; 8 or 16 bit) replacing every "
                       "material's; white is high");
    render->add_option("--height-scale", r.height_scale, "Height of white above black, world units")
        ->check(finite_range(0.0, 1e6));
    render
        ->add_option("--parallax-steps", r.parallax_steps,
                     "steep, occlusion, relief: steps at grazing angles (a quarter of them "
                     "head-on; default 32)")
        ->check(CLI::Range(1u, 256u));
    render
        ->add_option("--parallax-refine", r.parallax_refine,
                     "relief: binary refinement steps after the search (default 5)")
        ->check(CLI::Range(0u, 32u));
    render->add_flag("--parallax-depth", r.parallax_depth,
                     "parallax modes: per-pixel displacement: each pixel's depth is that of the "
                     "point its ray found below the surface, so the relief meets other geometry "
                     "correctly; with a clamped height texture, rays leaving it are discarded");
    render->add_flag("--parallax-shadows", r.parallax_shadows,
                     "parallax modes: the height field shadows itself from each light");
    render
        ->add_option("--normal-filter", r.normal_filter,
                     "toksvig: a normal map's averaged (shortened) mip normals widen the "
                     "specular lobe, so minified normal maps keep their highlight; none (default)")
        ->check(CLI::IsMember({"none", "toksvig"}))
        ->capture_default_str();
}

// Lighting: traced reference, IBL, highlights, projectors, the proxy.
void add_lighting_options(CLI::App* render, RenderOptions& r) {
    view_only(
        render
            ->add_option("--trace-samples", r.trace_samples,
                         "--env-method traced: N x N stratified rays per pixel (1: one through the "
                         "centre, as the rasteriser samples at --msaa 1)")
            ->check(CLI::Range(1u, 16u)));
    view_only(
        render
            ->add_option("--ibl", r.ibl,
                         "on (default): lit metallic-roughness materials are lit by the "
                         "--environment (builtin:studio without one), prefiltered; off: a constant "
                         "ambient term instead")
            ->check(CLI::IsMember({"on", "off"}))
            ->capture_default_str());
    view_only(render
                  ->add_option("--ibl-samples", r.ibl_samples,
                               "GGX samples per texel of the prefiltered specular cube")
                  ->check(CLI::Range(1u, 65536u))
                  ->capture_default_str());
    view_only(
        render
            ->add_option("--ibl-size", r.ibl_size,
                         "Face side of the prefiltered specular cube at roughness 0 (levels down "
                         "to 4^2, the last roughness 1)")
            ->check(CLI::Range(4u, 2048u))
            ->capture_default_str());
    view_only(
        render
            ->add_option("--ibl-clamp", r.ibl_clamp,
                         "Firefly clamp: prefilter samples brighter than this many times the "
                         "environment's mean luminance are scaled down to it (what it removes is "
                         "printed by --stats); 0: none")
            ->check(finite_range(0.0, 1e9))
            ->capture_default_str());
    view_only(render->add_option(
        "--ibl-maps", r.ibl_maps,
        "Image-based lighting from maps `texel cube ENV --prefiltered -o FILE.ktx2` wrote "
        "(FILE.ktx2, "
        "FILE.irradiance.ktx2, FILE.sh.json), used as they are: the render is the one lit by ENV"));
    view_only(
        render
            ->add_option("--highlights", r.highlights,
                         "direct (default): every light evaluated per pixel; cube[:SIZE]: the "
                         "lights' specular lobes baked into a light cube map of SIZE^2 texels per "
                         "face (default 128) looked up by the reflected view vector, and their "
                         "diffuse light into a small irradiance cube (distant lights, one lobe per "
                         "material)")
            ->capture_default_str());
    render->add_option("--projector", r.projectors,
                       "A light projecting an image: spot:FILE,EX,EY,EZ,TX,TY,TZ,FOV_DEG (a slide "
                       "projector at E aimed at T, vertical field of view in degrees, the "
                       "image's aspect) or omni:FILE,X,Y,Z (a point light coloured by the cube "
                       "map FILE, any environment layout, in the direction from the light); "
                       "optional ,INTENSITY at the end. Repeatable, one of each kind");
    render
        ->add_option("--projector-wrap", r.projector_wrap,
                     "The slide projector's image outside [0, 1]^2: border (black, default), "
                     "edge, repeat or mirror")
        ->check(CLI::IsMember({"border", "edge", "repeat", "mirror"}))
        ->capture_default_str();
    render->add_option("--env-proxy", r.env_proxy,
                       "box:MINX,MINY,MINZ,MAXX,MAXY,MAXZ: the static cube's geometry proxy, for "
                       "parallax-corrected reflections");
}

// The view: size, MSAA, camera, tone mapping, and the run itself.
void add_view_options(CLI::App* render, RenderOptions& r) {
    view_only(
        render->add_option("--size", r.size, "Image size WIDTHxHEIGHT")->capture_default_str());
    view_only(render->add_option("--msaa", r.msaa, "Samples per pixel: 1 or 4")
                  ->check(CLI::IsMember({1u, 4u}))
                  ->capture_default_str());
    view_only(render
                  ->add_option("--camera", r.camera,
                               "default | N (the glTF file's cameras[N]) | orbit:AZ,EL[,DIST] | "
                               "lookat:EX,EY,EZ,TX,TY,TZ")
                  ->capture_default_str());
    view_only(render->add_option("--azimuth", r.azimuth,
                                 "Automatic camera: degrees about +y from +z (default 30)"));
    view_only(render->add_option("--elevation", r.elevation,
                                 "Automatic camera: degrees above the horizon (default 20)"));
    view_only(
        render->add_option("--distance-scale", r.distance_scale,
                           "Automatic camera: distance as a multiple of the one that just fits the "
                           "scene (default 1.1)"));
    view_only(render->add_option(
        "--fov", r.fov,
        "Vertical field of view in degrees (default 45) of the automatic, orbit: and "
        "lookat: cameras"));
    view_only(render
                  ->add_option("--tonemap", r.tonemap,
                               "none (clamp), aces or pbr-neutral (Khronos PBR Neutral)")
                  ->capture_default_str());
    view_only(render
                  ->add_option("--exposure", r.exposure,
                               "Exposure in EV (colour x 2^EV before tonemapping)")
                  ->capture_default_str());
    view_only(render->add_flag("--stats", r.stats,
                               "Print per-phase times, shader variants, pipelines and memory"));
    view_only(render->add_option("--device", r.device,
                                 "Device index or part of its name (default: $TEXEL_DEVICE, else "
                                 "a discrete GPU, else lavapipe)"));
    view_only(
        render->add_flag("--validate", r.validate,
                         "Enable the Khronos validation layer; any message fails the render"));
    render->add_flag("--no-cache", r.no_cache, "Disable texel's SPIR-V and pipeline caches");
    view_only(
        render->add_flag("--quiet", r.quiet,
                         "--turntable: no progress line (a terminal) or per-view lines (a pipe); "
                         "failures still print"));
    view_only(
        render
            ->add_option("--default-anisotropy", r.default_anisotropy,
                         "glTF samplers that name no filter get trilinear filtering with this "
                         "anisotropy (1 = off; "
                         "clamped to the device limit)")
            ->check(finite_range(1.0, 64.0)));
    view_only(
        render
            ->add_option("--texture-levels", r.texture_levels,
                         "view: upload only the mip levels the camera can sample (the rest are "
                         "left out, said in --stats); all: every level")
            ->check(CLI::IsMember(names_of(session::kTextureLevelNames))));
}

// Textures: mip chains, glTF scene, Basis target, variant, budget, overrides and
// two-part mapping; returns the last option added.
CLI::Option* add_texture_options(CLI::App* render, RenderOptions& r) {
    render
        ->add_option("--mips", r.mips,
                     "Mip chains: cpu (file textures' made while decoding and kept in the "
                     "texture cache, the others by the faster path for the device) or blit "
                     "(every chain blitted on the device)")
        ->check(CLI::IsMember(names_of(session::kMipSourceNames)));
    render
        ->add_option("--scene", r.gltf_scene,
                     "glTF: which of the file's scenes (default: its default scene)")
        ->check(index_value());
    render
        ->add_option("--basis-target", r.basis_target,
                     "Basis Universal (KTX2 UASTC and ETC1S) textures on the GPU: bc7 "
                     "(transcoded to BC7 where the device samples it, a quarter of RGBA8's "
                     "memory; the default) or rgba8 (the decoded texels as they are)")
        ->check(CLI::IsMember(names_of(session::kBasisTargetNames)));
    render->add_option("--variant", r.variant,
                       "glTF: the KHR_materials_variants variant to show, by name (default: "
                       "each primitive's own material)");
    render->add_option("--max-memory", r.max_memory,
                       "Memory budget of the job, e.g. 4G or 512M (default: half this machine's "
                       "memory): a scene whose decoded geometry and textures, or render targets "
                       "whose size, would take more is refused before anything is allocated");
    render->add_option("--texture", r.texture,
                       "Image file to use as every base-colour texture of the scene (PNG, JPEG, "
                       "TGA, BMP, HDR, EXR); other slots keep their own");
    render->add_option(
        "--filter", r.filter,
        "Texture filtering: point, bilinear, nearest-mipmap-nearest, linear-mipmap-nearest, "
        "nearest-mipmap-linear, linear-mipmap-linear (default), aniso-2/4/8/16, ripmap, "
        "ripmap-2:1, ripmap-4:1, bicubic-bspline, catmull-rom (bicubic magnification, trilinear "
        "minification), footprint-2/4/8 (anisotropic filtering in the shader: up to N trilinear "
        "taps along the footprint's major axis), footprint-fast-2/4 (bilinear taps on the "
        "nearest level); applies to every texture of the scene, keeping each one's wrap modes");
    render->add_option("--uv-map", r.uv_map,
                       "Generate texture coordinates by two-part mapping: sphere, cylinder or box");
    return render
        ->add_option("--uv-method", r.uv_method,
                     "How object points meet the intermediate: intermediate-normal, "
                     "object-normal or centroid; or, with --uv-map box, triplanar[:SHARPNESS] "
                     "(the three axis projections blended by |normal|^SHARPNESS, 1..64, default "
                     "4)")
        ->capture_default_str();
}

}  // namespace

CLI::Option* add_scene_options(CLI::App* render, RenderOptions& r) {
    add_environment_options(render, r);
    add_surface_options(render, r);
    add_lighting_options(render, r);
    add_view_options(render, r);
    return add_texture_options(render, r);
}

namespace {

// texel render: -o, the scene options, --turntable; `uv_method` the option whose count says
// whether --uv-method was given.
CLI::App* add_render_command(CLI::App& app, RenderOptions& r, CLI::Option*& uv_method) {
    CLI::App* render = app.add_subcommand(
        "render", "Render a scene to a PNG (8-bit sRGB) or EXR (linear half) file");
    render
        ->add_option(
            "-o,--output", r.output,
            "Output file, .png or .exr, never one of the render's inputs; written atomically. When "
            "the "
            "render itself fails, an earlier .png/.exr at that path is removed; a usage error or a "
            "failure before rendering leaves every file as it was")
        ->required();
    uv_method = add_scene_options(render, r);
    view_only(render
                  ->add_option("--turntable", r.turntable,
                               "Render N views evenly spaced in azimuth (from --azimuth, default "
                               "30) in one process; -o is then a pattern with one integer "
                               "conversion, e.g. out_%03d.png")
                  ->check(CLI::Range(1u, 3600u)));
    return render;
}

CLI::App* add_batch_command(CLI::App& app, BatchOptions& b) {
    CLI::App* batch = app.add_subcommand(
        "batch",
        "Render many jobs in one process: JOBS.json is a list of objects whose keys are the "
        "render options without their dashes (scene and output required)");
    batch->add_option("jobs", b.jobs, "The JSON job list")->required();
    batch->add_flag("--stats", b.stats, "Print per-job times and totals");
    batch->add_option("--device", b.device, "Device index or part of its name");
    batch->add_flag("--validate", b.validate,
                    "Enable the Khronos validation layer; any message fails the job");
    batch->add_flag("--no-cache", b.no_cache, "Disable texel's SPIR-V and pipeline caches");
    batch->add_flag(
        "--quiet", b.quiet,
        "No progress line (a terminal) or per-job lines (a pipe); failures still print");
    return batch;
}

CLI::App* add_bench_command(CLI::App& app, BenchOptions& bn, CLI::Option*& uv_method) {
    CLI::App* bench = app.add_subcommand(
        "bench",
        "Steady-frame cost: render the scene --warmup times, then --frames times, and print "
        "JSON with the median, min and inter-quartile range of the GPU and wall time per frame");
    uv_method = add_scene_options(bench, bn.render);
    bench->add_option("--frames", bn.frames, "Timed frames")
        ->check(CLI::Range(1u, 100000u))
        ->capture_default_str();
    bench->add_option("--warmup", bn.warmup, "Untimed frames after the first")
        ->check(CLI::Range(0u, 100000u))
        ->capture_default_str();
    bench->add_flag("--floor", bn.floor,
                    "Also time the floor: the same geometry, view, size and MSAA with every "
                    "draw shaded by a constant (no texture, light or environment map), whose "
                    "tonemap pass is the full-screen pass alone; prints \"floor\" and "
                    "\"over_floor\" (texel's medians as multiples of it, frame and pass by "
                    "pass)");
    return bench;
}

CLI::App* add_diff_command(CLI::App& app, DiffOptions& d) {
    CLI::App* diff = app.add_subcommand(
        "diff", "Compare two images; exit 0 when they match within tolerance, 1 when not");
    diff->add_option("a", d.a, "First image")->required();
    diff->add_option("b", d.b, "Second image")->required();
    diff->add_option("--max-abs", d.max_abs,
                     "Largest allowed per-channel difference, 0..1 (1/255 = one 8-bit step)")
        ->check(finite_range(0.0, 1.0))
        ->capture_default_str();
    diff->add_option("--max-fail-fraction", d.max_fail_fraction,
                     "Allowed fraction of pixels above --max-abs")
        ->check(finite_range(0.0, 1.0))
        ->capture_default_str();
    diff->add_option("-o,--output", d.output, "Write a difference image (|a-b| x 8)");
    diff->add_option("--max-memory", d.max_memory,
                     "Memory budget for each image, e.g. 512M (default: half this machine's "
                     "memory), checked from its header before it is read");
    return diff;
}

CLI::App* add_report_command(CLI::App& app, ReportOptions& rep) {
    CLI::App* report = app.add_subcommand(
        "report", "Measure a family of settings and write the figures into a folder");
    report->add_option("name", rep.name, report_names_help())
        ->required()
        ->check(CLI::IsMember(report_names()));
    report->add_option("-o,--output", rep.output, "Folder for the results (created if missing)")
        ->required();
    report->add_option("--size", rep.size, "filtering: image size WIDTHxHEIGHT")
        ->capture_default_str();
    report
        ->add_option("--supersample", rep.supersample,
                     "filtering: reference samples per pixel along each axis")
        ->check(CLI::Range(1u, 32u))
        ->capture_default_str();
    report
        ->add_option("--frames", rep.frames,
                     "filtering: timed renders per setting (median reported)")
        ->check(CLI::Range(1u, 100u))
        ->capture_default_str();
    report
        ->add_option("--msaa", rep.msaa,
                     "filtering: samples per pixel of the measured renders, 1 or 4")
        ->check(CLI::IsMember({1u, 4u}))
        ->capture_default_str();
    report->add_flag("--validate", rep.validate, "enable the Khronos validation layer");
    report->add_flag("--quiet", rep.quiet,
                     "no progress line (a terminal) or per-measurement lines (a pipe)");
    report->add_flag("--quick", rep.quick,
                     "every report: a reduced sweep (small images, few frames; filtering's "
                     "replaces --size, --supersample and --frames)");
    report->add_option("--device", rep.device, "Device index or part of its name");
    return report;
}

void device_from_env(std::string& device) {
    if (device.empty()) {
        if (const char* env = std::getenv("TEXEL_DEVICE")) {
            device = env;
        }
    }
}

}  // namespace

Command parse_command_line(int argc, const char* const* argv) {
    Command cmd;
    CLI::App app{"texel: a texture-focused Vulkan renderer that renders offscreen", "texel"};
    app.footer(
        "Subcommands: render, batch, bench, diff, report, height-to-normal, bake-normals, "
        "devices "
        "(texel SUBCOMMAND --help for each).\nDocumentation: docs/ in texel's source tree, "
        "one page per topic (docs/cli.md: every option), linked from its README.md.");
    app.require_subcommand(1);
    // Options of the program (--verbose) may also follow the subcommand.
    app.fallthrough();
    app.add_flag("-v,--verbose", cmd.verbose, "Print the chosen device and progress to stderr");
    CLI::Option* uv_method = nullptr;
    CLI::Option* bench_uv_method = nullptr;
    CLI::App* render = add_render_command(app, cmd.render, uv_method);
    CLI::App* batch = add_batch_command(app, cmd.batch);
    CLI::App* bench = add_bench_command(app, cmd.bench, bench_uv_method);
    CLI::App* diff = add_diff_command(app, cmd.diff);
    CLI::App* h2n = add_height_to_normal_command(app, cmd.height_to_normal);
    CLI::App* bake = add_bake_normals_command(app, cmd.bake_normals);
    CLI::App* encode = add_encode_command(app, cmd.encode);
    CLI::App* cube = add_cube_command(app, cmd.cube);
    CLI::App* report = add_report_command(app, cmd.report);
    app.add_subcommand("devices", "List usable Vulkan 1.3 devices");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        cmd.kind = Command::Kind::Exit;
        cmd.exit_code = code == 0 ? kExitOk : kExitUsage;
        return cmd;
    }
    if (render->parsed()) {
        cmd.kind = Command::Kind::Render;
        cmd.render.uv_method_given = uv_method->count() > 0;
        record_scene_options(*render, cmd.render);
        device_from_env(cmd.render.device);
    } else if (batch->parsed()) {
        cmd.kind = Command::Kind::Batch;
        device_from_env(cmd.batch.device);
    } else if (bench->parsed()) {
        cmd.kind = Command::Kind::Bench;
        cmd.bench.render.uv_method_given = bench_uv_method->count() > 0;
        record_scene_options(*bench, cmd.bench.render);
        device_from_env(cmd.bench.render.device);
    } else if (diff->parsed()) {
        cmd.kind = Command::Kind::Diff;
    } else if (h2n->parsed()) {
        cmd.kind = Command::Kind::HeightToNormal;
    } else if (bake->parsed()) {
        cmd.kind = Command::Kind::BakeNormals;
    } else if (encode->parsed()) {
        cmd.kind = Command::Kind::Encode;
    } else if (cube->parsed()) {
        cmd.kind = Command::Kind::Cube;
        device_from_env(cmd.cube.device);
    } else if (report->parsed()) {
        cmd.kind = Command::Kind::Report;
        device_from_env(cmd.report.device);
    } else {
        cmd.kind = Command::Kind::Devices;
    }
    return cmd;
}

}  // namespace texel::cli
