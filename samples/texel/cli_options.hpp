#pragma once
// Command-line grammar of the `texel` program, parsed into plain option structs. No GPU
// work happens here, so unit tests check every rule.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/exit_codes.hpp"
#include "core/result.hpp"
#include "math/two_part_mapping.hpp"
#include "render/ibl.hpp"
#include "render/tonemap.hpp"

namespace CLI {
class App;
class Option;
class Validator;
}  // namespace CLI

namespace texel::cli {

struct Size {
    std::uint32_t width = 0;
    std::uint32_t height = 0;
};

// "WxH" with positive decimal integers (e.g. 256x256). The device limit is checked later,
// when a device is known.
Result<Size> parse_size(const std::string& text);

struct CameraSpec {
    enum class Kind { SceneDefault, Orbit, LookAt, Index } kind = Kind::SceneDefault;
    int index = -1;  // Index: the glTF file's cameras[index]
    float azimuth_deg = 0.0f;
    float elevation_deg = 0.0f;
    std::optional<float> distance;  // orbit: world units; default frames the scene
    float eye[3] = {0, 0, 0};
    float target[3] = {0, 0, 0};
};

// "default" | "orbit:AZ,EL[,DIST]" (degrees, degrees, world units around the scene's
// bounding-box centre) | "lookat:EX,EY,EZ,TX,TY,TZ" | N (a glTF file's cameras[N]).
// Numbers must be finite.
Result<CameraSpec> parse_camera(const std::string& text);

// --background: "R,G,B" or "R,G,B,A" (linear, 0..1), "#rrggbb" or "#rrggbbaa" (sRGB-encoded
// hex colour, as a colour picker shows it; alpha linear), or "transparent" (0,0,0,0).
// Returns linear RGBA with straight alpha.
Result<std::array<float, 4>> parse_background(const std::string& text);

// "builtin:NAME" for a built-in scene (the name itself is checked when the scene is made),
// or a path ending in .gltf or .glb.
struct SceneRef {
    std::string builtin;  // name after "builtin:", or empty for a file
    std::string file;     // a .gltf or .glb path
};
Result<SceneRef> parse_scene(const std::string& text);

// --uv-map / --uv-method: both parsed, or an error naming the option. An empty map means
// "keep the mesh's coordinates"; a method given without a map is an error.
struct UvMapSpec {
    bool enabled = false;
    math::Intermediate intermediate = math::Intermediate::Sphere;
    math::ProjectionMethod method = math::ProjectionMethod::IntermediateNormal;
    float triplanar = 0.0f;  // --uv-method triplanar[:SHARPNESS] (box only): the sharpness
};
Result<UvMapSpec> parse_uv_mapping(const std::string& map, const std::string& method,
                                   bool method_given);

struct RenderOptions {
    std::string scene = "builtin:sphere";
    std::string output;
    // texel batch: the job list the job came from, an input its output may not name.
    std::string job_list;
    std::string size = "256x256";
    std::uint32_t msaa = 1;
    std::string camera = "default";
    // The automatic camera (glTF files without --camera N; built-in scenes when one is given).
    std::optional<float> azimuth;         // degrees about +y, default 30
    std::optional<float> elevation;       // degrees, default 20
    std::optional<float> distance_scale;  // times the framing distance, default 1.1
    std::optional<float> fov;             // vertical, degrees, default 45
    std::string tonemap = "aces";
    float exposure = 0.0f;
    bool stats = false;
    std::string device;  // default: $TEXEL_DEVICE, else automatic
    bool validate = false;
    bool quiet = false;  // --turntable: no progress line or per-view lines
    bool no_cache = false;
    int gltf_scene = -1;               // --scene N; -1: the file's default scene
    std::string variant;               // --variant NAME (KHR_materials_variants); "": the defaults
    std::string basis_target = "bc7";  // --basis-target: Basis Universal textures' GPU format
    // --max-memory: the job's memory budget ("4G", "512M"); "": half the physical memory.
    std::string max_memory;
    // glTF samplers that name no filter: trilinear + this anisotropy (1 = off); unset: the
    // device's default (render::default_anisotropy).
    std::optional<float> default_anisotropy;
    // Texture levels: "view" uploads only the mip levels the camera can sample
    // (render::sampled_levels), "all" the whole chain.
    std::string texture_levels = "view";
    // Mip chains of file textures: "cpu" (made while decoding, kept in the texture cache),
    // "blit" (vkCmdBlitImage on the device).
    std::string mips = "cpu";
    std::string texture;  // replaces every base-colour texture (colour use: sRGB)
    std::string filter;   // a minification preset name (scene::minification_presets)
    std::string uv_map;   // "" keeps the meshes' own texture coordinates
    std::string uv_method = "intermediate-normal";
    std::string background;        // "" keeps the scene's background (lit and tonemapped)
    bool uv_method_given = false;  // --uv-method appeared (it needs --uv-map)
    // Every option given that is not view-only (add_scene_options marks those where it
    // declares them), "--name=value" one per line in declaration order: what the loaded
    // scene is made with besides its file (the scene cache's key; record_scene_options).
    std::string scene_options;
    // Environment mapping (texel/environment_options.hpp).
    std::string environment;  // a file, folder, %s pattern or builtin:sky / builtin:faces
    std::uint32_t environment_size = 0;  // cube face side; 0: from the source's resolution
    float environment_rotation = 0.0f;   // degrees about +Y
    float environment_intensity = 1.0f;
    std::string cube_seams = "on";    // on: seamless cube filtering; off: face by face
    std::string material;             // "" keeps the scene's; "mirror"
    std::optional<float> chrome;      // the mirror factor --material mirror gives (default 1)
    std::string env_method = "cube";  // cube, sphere, paraboloid, dynamic, traced
    std::string env_proxy;            // box:MINX,MINY,MINZ,MAXX,MAXY,MAXZ
    std::uint32_t trace_samples = 1;  // --env-method traced: samples^2 rays per pixel
    // The other cube-map uses (texel/environment_options.hpp): highlights from a light cube
    // map ("cube[:SIZE]") or per light ("direct"); projection-texture lights
    // ("spot:FILE,EX,EY,EZ,TX,TY,TZ,FOV_DEG" or "omni:FILE,X,Y,Z", at most one of each) and
    // the slide projector's wrap mode.
    std::string highlights = "direct";
    std::vector<std::string> projectors;
    std::string projector_wrap = "border";
    // Image-based lighting (render::IblSettings).
    std::string ibl = "on";  // on, off
    std::uint32_t ibl_samples = render::IblSettings{}.samples;
    std::uint32_t ibl_size = render::IblSettings{}.size;
    float ibl_clamp = render::IblSettings{}.clamp;
    std::string ibl_maps;  // --ibl-maps: maps texel cube --prefiltered wrote, used as they are
    // Surface detail (texel/surface_options.hpp).
    std::string surface;                           // "" keeps the scene's; flat, bump, parallax-...
    std::string height;                            // a height map replacing every material's
    std::optional<float> height_scale;             // world units
    std::optional<std::uint32_t> parallax_steps;   // the most steps (grazing); a quarter head-on
    std::optional<std::uint32_t> parallax_refine;  // relief's binary steps
    std::string normal_filter = "none";            // none | toksvig
    bool parallax_shadows = false;
    bool parallax_depth = false;
    std::optional<float> tess_pixels;  // displacement
    std::optional<std::uint32_t> tess_max_level;
    std::string tess_spacing;  // "" | equal | fractional
    std::string tess_surface;  // "" | flat | phong | pn
    // --turntable N: N renders evenly spaced in azimuth, `output` a printf pattern with one
    // integer conversion (out_%03d.png); 0 = one render.
    std::uint32_t turntable = 0;
};

// One key of a texel batch job, as text: each value as the command line would give it
// (a list gives several), and whether the JSON value was true/false (a flag's).
struct JobKey {
    std::string key;
    std::vector<std::string> values;
    bool boolean = false;
};
// A job's keys parsed with texel render's own option declarations (add_scene_options and
// -o): the same names without dashes, the same types, ranges and choices, the same
// defaults. `where` ("job 3") starts each message.
// (job_list.cpp)
Result<RenderOptions> parse_job_options(const std::vector<JobKey>& keys, const std::string& where);
// texel render's scene options, every one a batch job may carry too, added to `app` (render,
// bench and a job each call it); returns the --uv-method option (whether it was given).
CLI::Option* add_scene_options(CLI::App* app, RenderOptions& r);
// After `app` parsed into `r`: every option given that changes the loaded scene (all but
// the positional scene, -o and the options add_scene_options declares view-only: the
// camera, size, samples, display and lighting settings a render applies to a loaded
// scene) into r.scene_options. An option declared without a mark is in the key: a new
// option can cost a reload, never a wrong scene.
void record_scene_options(const CLI::App& app, RenderOptions& r);
// Whether add_scene_options declared the option `name` ("--camera") view-only.
bool is_view_option(const std::string& name);

// `texel batch JOBS.json`: process-wide options; each job's options come from the file.
struct BatchOptions {
    std::string jobs;  // the JSON file
    bool stats = false;
    std::string device;
    bool validate = false;
    bool quiet = false;  // no progress line or per-job lines (failures still print)
    bool no_cache = false;
};

// `texel bench SCENE`: the scene options of `texel render` (no output) and the frame counts.
struct BenchOptions {
    RenderOptions render;
    std::uint32_t frames = 30;
    std::uint32_t warmup = 3;
    // Also time the floor (render::DebugView::Floor) and print texel's frame as a multiple.
    bool floor = false;
};

struct DiffOptions {
    std::string a;
    std::string b;
    float max_abs = 0.0f;
    double max_fail_fraction = 0.0;
    std::string output;      // difference image, optional
    std::string max_memory;  // "" : half this machine's memory
};

// `texel height-to-normal IN OUT --scale S`.
struct HeightToNormalOptions {
    std::string input;
    std::string output;
    float scale = 1.0f;      // height of white in texture-coordinate units
    std::string max_memory;  // "" : half this machine's memory
};

// `texel bake-normals HIGH LOW -o OUT.png`.
struct BakeNormalsOptions {
    std::string high;
    std::string low;
    std::string output;
    std::uint32_t size = 1024;
    double cage = 0.0;  // 0: 5 % of LOW's bounding-box diagonal
    int uv_set = 0;
    std::uint32_t padding = 16;
    std::uint32_t bits = 8;
    std::string max_memory;  // "" : half this machine's memory
};

// `texel encode IN -o OUT.ktx2`.
struct EncodeOptions {
    std::string input;
    std::string output;
    std::string format;  // "" : rgba16f for a float source, rgba8 otherwise
    bool mips = false;
    bool srgb = false;
    bool linear = false;
    int zstd = 0;            // 0: no supercompression
    std::string max_memory;  // "" : half this machine's memory
};

// `texel cube ENV -o OUT`.
struct CubeOptions {
    std::string environment;
    std::string output;
    std::uint32_t size = 0;  // 0: the renderer's face size
    bool prefiltered = false;
    render::IblSettings ibl;
    bool validate = false;
    std::string device;
    std::string max_memory;  // "" : half this machine's memory
};

struct ReportOptions {
    std::string name;                // which report: filtering, uv-distortion, stability, all
    bool quick = false;              // the reduced sweep
    std::string output;              // folder
    std::string size = "512x320";    // filtering: image size
    std::uint32_t supersample = 16;  // filtering: reference samples per pixel side
    std::uint32_t frames = 15;       // filtering: timed renders per setting
    std::uint32_t msaa = 1;          // filtering: samples per pixel
    bool validate = false;
    std::string device;
    bool quiet = false;  // no progress line or per-measurement lines
};

struct Command {
    enum class Kind {
        Render,
        Batch,
        Bench,
        Diff,
        Report,
        Devices,
        HeightToNormal,
        BakeNormals,
        Encode,
        Cube,
        Exit
    } kind = Kind::Exit;
    int exit_code = kExitOk;  // for Kind::Exit (help printed, or a usage error)
    bool verbose = false;
    RenderOptions render;
    BatchOptions batch;
    BenchOptions bench;
    DiffOptions diff;
    HeightToNormalOptions height_to_normal;
    BakeNormalsOptions bake_normals;
    EncodeOptions encode;
    CubeOptions cube;
    ReportOptions report;
};

// CLI11's check for a finite number in [lo, hi] (a plain range lets NaN through).
CLI::Validator finite_range(double lo, double hi);

// The texture tools' subcommands (tool_commands.cpp).
CLI::App* add_height_to_normal_command(CLI::App& app, HeightToNormalOptions& options);
CLI::App* add_bake_normals_command(CLI::App& app, BakeNormalsOptions& options);
CLI::App* add_encode_command(CLI::App& app, EncodeOptions& options);  // encode_command.cpp
CLI::App* add_cube_command(CLI::App& app, CubeOptions& options);      // cube_command.cpp

// Parses argv. Help and usage errors are printed here (help to stdout, errors to stderr)
// and come back as Kind::Exit with the exit code to use.
Command parse_command_line(int argc, const char* const* argv);

}  // namespace texel::cli
