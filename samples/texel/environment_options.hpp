#pragma once
// The environment-mapping options of `texel render` (--environment, --environment-size,
// --environment-rotation, --environment-intensity, --background environment,
// --cube-seams, --material mirror, --chrome, --env-method, --env-proxy): checked without a
// file or device, applied to a loaded scene, and turned into render settings.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/result.hpp"
#include "render/renderer.hpp"
#include "scene/scene.hpp"
#include "texel/cli_options.hpp"

namespace texel::cli {

// --env-method's values: the renderer's methods (render::kEnvMethodNames) and "traced", the
// CPU ray-traced reference the CLI runs instead of the renderer.
inline constexpr const char* kTracedMethod = "traced";
std::vector<std::string> env_method_choices();

struct EnvironmentPlan {
    std::string environment;  // "" none given
    std::uint32_t face_size = 0;
    float rotation_deg = 0.0f;
    float intensity = 1.0f;
    bool background = false;  // --background environment
    bool seamless = true;
    std::optional<float> chrome;  // --material mirror
    render::EnvMethod method = render::EnvMethod::Cube;
    bool traced = false;
    std::uint32_t trace_samples = 1;
    std::optional<scene::Bounds> proxy;
    render::IblSettings ibl;  // cache_dir set by the job runner
    render::Highlights highlights = render::Highlights::Direct;
    std::uint32_t highlight_size = 128;
    std::vector<scene::Projector> projectors;  // images not loaded yet
    std::uint64_t max_memory = 0;              // the job's --max-memory (0: unchecked)
};

// An image file a side option reads (--texture, --environment, --projector): what its
// header says decoding takes (codecs::decoded_claim), against `budget` before anything is
// read further. Formats whose header is not read here pass (their decoders check sides).
Status claim_image_file(const std::string& path, const std::string& option, std::uint64_t budget);

// Usage errors name the option.
Result<EnvironmentPlan> plan_environment(const RenderOptions& o);
// "box:MINX,MINY,MINZ,MAXX,MAXY,MAXZ" with min < max on every axis.
Result<scene::Bounds> parse_env_proxy(const std::string& text);
// "direct" | "cube" | "cube:SIZE" (SIZE 1..1024: a 1024^2 RGBA32F map is 96 MiB, and its
// bake costs lights x 6 x SIZE^2 lobe evaluations, twice).
Result<std::pair<render::Highlights, std::uint32_t>> parse_highlights(const std::string& text);
// "spot:FILE,EX,EY,EZ,TX,TY,TZ,FOV_DEG[,INTENSITY]" | "omni:FILE,X,Y,Z[,INTENSITY]": the
// projector without its image (FILE may hold commas: the numbers are taken from the end).
Result<scene::Projector> parse_projector(const std::string& text);

// Mirror materials, the proxy, and the environment image (loaded here: errors name the
// file). A scene whose every instance is a mirror and that has no --environment gets
// builtin:sky (with other surfaces, those are what the mirrors show).
Status apply_environment(const EnvironmentPlan& plan, scene::Scene& scene);
void apply_environment_settings(const EnvironmentPlan& plan, render::RenderSettings& settings);

}  // namespace texel::cli
