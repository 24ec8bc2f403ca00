#include "texel/environment_options.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <vector>

#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "image/codecs.hpp"
#include "image/environment_image.hpp"
#include "image/image_io.hpp"
#include "image/texture_load.hpp"

namespace texel::cli {

Result<scene::Bounds> parse_env_proxy(const std::string& text) {
    const std::string bad = "--env-proxy " + text + ": expected box:MINX,MINY,MINZ,MAXX,MAXY,MAXZ";
    if (text.rfind("box:", 0) != 0) {
        return make_error(ErrorCode::InvalidArgument, bad);
    }
    std::stringstream in(text.substr(4));
    float v[6];
    for (int i = 0; i < 6; ++i) {
        std::string item;
        if (!std::getline(in, item, ',')) {
            return make_error(ErrorCode::InvalidArgument, bad);
        }
        char* end = nullptr;
        v[i] = std::strtof(item.c_str(), &end);
        if (item.empty() || *end != '\0' || !std::isfinite(v[i])) {
            return make_error(ErrorCode::InvalidArgument,
                              bad + " (\"" + item + "\" is not a finite number)");
        }
    }
    std::string rest;
    if (std::getline(in, rest, ',')) {
        return make_error(ErrorCode::InvalidArgument, bad + " (more than six numbers)");
    }
    scene::Bounds b{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
    if (!(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z)) {
        return make_error(ErrorCode::InvalidArgument, bad + " (each minimum below its maximum)");
    }
    return b;
}

Result<std::pair<render::Highlights, std::uint32_t>> parse_highlights(const std::string& text) {
    const std::string bad =
        "--highlights " + text + ": expected direct, cube or cube:SIZE (1..1024)";
    if (text == "direct") {
        return std::pair{render::Highlights::Direct, 128u};
    }
    if (text == "cube") {
        return std::pair{render::Highlights::Cube, 128u};
    }
    if (text.rfind("cube:", 0) != 0) {
        return make_error(ErrorCode::InvalidArgument, bad);
    }
    const std::string digits = text.substr(5);
    if (digits.empty() || digits.size() > 4 ||
        digits.find_first_not_of("0123456789") != std::string::npos) {
        return make_error(ErrorCode::InvalidArgument, bad);
    }
    const unsigned long size = std::stoul(digits);
    if (size < 1 || size > 1024) {
        return make_error(ErrorCode::InvalidArgument, bad);
    }
    return std::pair{render::Highlights::Cube, static_cast<std::uint32_t>(size)};
}

Result<scene::Projector> parse_projector(const std::string& text) {
    const bool spot = text.rfind("spot:", 0) == 0;
    const bool omni = text.rfind("omni:", 0) == 0;
    const std::string bad = "--projector " + text + ": expected " +
                            (omni   ? std::string("omni:FILE,X,Y,Z[,INTENSITY]")
                             : spot ? std::string("spot:FILE,EX,EY,EZ,TX,TY,TZ,FOV_DEG[,INTENSITY]")
                                    : std::string("spot:FILE,EX,EY,EZ,TX,TY,TZ,FOV_DEG[,INTENSITY] "
                                                  "or omni:FILE,X,Y,Z[,INTENSITY]"));
    if (!spot && !omni) {
        return make_error(ErrorCode::InvalidArgument, bad);
    }
    // Items after the file, taken from the end: a file name may hold commas.
    std::vector<std::string> items;
    std::stringstream in(text.substr(5));
    for (std::string item; std::getline(in, item, ',');) {
        items.push_back(item);
    }
    if (!text.empty() && text.back() == ',') {
        items.emplace_back();
    }
    auto is_number = [](const std::string& item) {
        char* end = nullptr;
        const float v = std::strtof(item.c_str(), &end);
        return !item.empty() && *end == '\0' && std::isfinite(v);
    };
    const std::size_t numbers = spot ? 7 : 3;
    // With one more number than needed at the end, the last is the intensity.
    std::size_t count = numbers;
    if (items.size() >= numbers + 2 && is_number(items[items.size() - numbers - 1])) {
        bool all = true;
        for (std::size_t i = items.size() - numbers - 1; i < items.size(); ++i) {
            all = all && is_number(items[i]);
        }
        count = all ? numbers + 1 : numbers;
    }
    if (items.size() < count + 1) {
        return make_error(ErrorCode::InvalidArgument, bad);
    }
    std::vector<float> v;
    for (std::size_t i = items.size() - count; i < items.size(); ++i) {
        if (!is_number(items[i])) {
            return make_error(ErrorCode::InvalidArgument,
                              bad + " (\"" + items[i] + "\" is not a finite number)");
        }
        v.push_back(std::strtof(items[i].c_str(), nullptr));
    }
    scene::Projector p;
    p.kind = spot ? scene::ProjectorKind::Spot : scene::ProjectorKind::Omni;
    for (std::size_t i = 0; i + count < items.size(); ++i) {
        p.file += (i ? "," : "") + items[i];
    }
    if (p.file.empty()) {
        return make_error(ErrorCode::InvalidArgument, bad + " (no FILE)");
    }
    p.position = {v[0], v[1], v[2]};
    if (spot) {
        p.target = {v[3], v[4], v[5]};
        p.fov_deg = v[6];
        if (glm::length(p.target - p.position) < 1e-6f) {
            return make_error(ErrorCode::InvalidArgument, bad + " (the target is the eye)");
        }
        if (!(p.fov_deg > 0.0f && p.fov_deg < 179.0f)) {
            return make_error(ErrorCode::InvalidArgument,
                              bad + " (FOV_DEG must be between 0 and 179 degrees)");
        }
    }
    if (count > numbers) {
        p.intensity = v.back();
        if (!(p.intensity > 0.0f)) {
            return make_error(ErrorCode::InvalidArgument, bad + " (INTENSITY must be above 0)");
        }
    }
    return p;
}

std::vector<std::string> env_method_choices() {
    std::vector<std::string> choices = names_of(render::kEnvMethodNames);
    choices.emplace_back(kTracedMethod);
    return choices;
}

namespace {

// --projector (one of each kind) with --projector-wrap.
Result<std::vector<scene::Projector>> plan_projectors(const RenderOptions& o) {
    std::vector<scene::Projector> projectors;
    scene::Wrap wrap = scene::Wrap::ClampToBorder;
    if (o.projector_wrap == "edge") {
        wrap = scene::Wrap::ClampToEdge;
    } else if (o.projector_wrap == "repeat") {
        wrap = scene::Wrap::Repeat;
    } else if (o.projector_wrap == "mirror") {
        wrap = scene::Wrap::MirroredRepeat;
    } else if (o.projector_wrap != "border") {
        return make_error(ErrorCode::InvalidArgument, "--projector-wrap " + o.projector_wrap +
                                                          ": border, edge, repeat or mirror");
    }
    for (const std::string& text : o.projectors) {
        auto p = parse_projector(text);
        TEXEL_TRY(p);
        for (const scene::Projector& other : projectors) {
            if (other.kind == p->kind) {
                return make_error(ErrorCode::InvalidArgument,
                                  "--projector " + text + ": a second " +
                                      (p->kind == scene::ProjectorKind::Spot ? "spot" : "omni") +
                                      " projector (one of each kind)");
            }
        }
        p->wrap = wrap;
        projectors.push_back(*p);
    }
    return projectors;
}

}  // namespace

Result<EnvironmentPlan> plan_environment(const RenderOptions& o) {
    EnvironmentPlan plan;
    plan.environment = o.environment;
    plan.face_size = o.environment_size;
    plan.rotation_deg = o.environment_rotation;
    plan.intensity = o.environment_intensity;
    plan.background = o.background == "environment";
    plan.seamless = o.cube_seams != "off";
    if (o.ibl != "on" && o.ibl != "off") {
        return make_error(ErrorCode::InvalidArgument, "--ibl " + o.ibl + ": expected on or off");
    }
    if (!(o.ibl_clamp >= 0.0f) || !std::isfinite(o.ibl_clamp)) {
        return make_error(ErrorCode::InvalidArgument, "--ibl-clamp: expected a finite value >= 0");
    }
    plan.ibl.enabled = o.ibl == "on";
    plan.ibl.samples = o.ibl_samples;
    plan.ibl.size = o.ibl_size;
    plan.ibl.clamp = o.ibl_clamp;
    if (o.material == "mirror") {
        plan.chrome = o.chrome.value_or(1.0f);
    } else if (o.chrome) {
        return make_error(ErrorCode::InvalidArgument, "--chrome needs --material mirror");
    }
    if (auto method = from_name(render::kEnvMethodNames, o.env_method)) {
        plan.method = *method;
    } else if (o.env_method == kTracedMethod) {
        plan.traced = true;
    } else {
        return make_error(ErrorCode::InvalidArgument,
                          "--env-method " + o.env_method + ": " +
                              names_list(render::kEnvMethodNames, ", ") + " or " + kTracedMethod);
    }
    plan.trace_samples = o.trace_samples;
    auto highlights = parse_highlights(o.highlights);
    TEXEL_TRY(highlights);
    plan.highlights = highlights->first;
    plan.highlight_size = highlights->second;
    auto projectors = plan_projectors(o);
    TEXEL_TRY(projectors);
    plan.projectors = std::move(*projectors);
    if (o.trace_samples != 1 && !plan.traced) {
        return make_error(ErrorCode::InvalidArgument, "--trace-samples needs --env-method traced");
    }
    if (!o.env_proxy.empty()) {
        auto proxy = parse_env_proxy(o.env_proxy);
        TEXEL_TRY(proxy);
        plan.proxy = *proxy;
    }
    if (plan.background && o.environment.empty()) {
        return make_error(ErrorCode::InvalidArgument,
                          "--background environment needs --environment FILE");
    }
    if (plan.traced && o.msaa != 1) {
        return make_error(ErrorCode::InvalidArgument,
                          "--env-method traced traces one ray per pixel centre: use --msaa 1");
    }
    const bool env_options =
        o.environment_size || o.environment_rotation != 0.0f || o.environment_intensity != 1.0f;
    if (env_options && o.environment.empty()) {
        return make_error(ErrorCode::InvalidArgument,
                          "--environment-size, --environment-rotation and "
                          "--environment-intensity need --environment FILE");
    }
    return plan;
}

Status claim_image_file(const std::string& path, const std::string& option, std::uint64_t budget) {
    std::error_code ec;
    if (budget == 0 || !std::filesystem::is_regular_file(path, ec)) {
        return ok_status();  // a folder of faces, a pattern, builtin:NAME, or missing
    }
    // The header is in the first bytes (an EXR's attributes may run to some KB). TGA has
    // no signature: sniff_file knows it by its extension, as the reader does.
    const std::vector<unsigned char> head = image::file_head(path, 64 * 1024);
    const auto format = image::sniff_file(path);
    const auto size = format && *format == image::FileFormat::Targa
                          ? image::codecs::peek_tga(head)
                          : image::codecs::peek_size(head);
    if (!size) {
        return ok_status();
    }
    const std::uint64_t claim = image::codecs::decoded_claim(*size, true);
    if (claim > budget) {
        return make_error(
            ErrorCode::InvalidArgument,
            option + " " + path + ": its " + std::to_string(size->width) + "x" +
                std::to_string(size->height) + " texels" +
                (size->images > 1 ? " (" + std::to_string(size->images) + " layers and faces)"
                                  : std::string()) +
                " take " + format_bytes(claim) + " decoded, more than the memory budget of " +
                format_bytes(budget) + " (--max-memory)");
    }
    return ok_status();
}

Status apply_environment(const EnvironmentPlan& plan, scene::Scene& scene) {
    if (plan.chrome) {
        for (scene::Material& m : scene.materials) {
            if (!m.unlit) {
                m.chrome = *plan.chrome;
            }
        }
    }
    if (plan.proxy) {
        scene.environment_proxy = plan.proxy;
    }
    // Mirrors with nothing else to reflect get a sky from the session that loads the scene
    // (session/scene_policy.hpp).
    const std::string& spec = plan.environment;
    if (!spec.empty()) {
        TEXEL_TRY(claim_image_file(spec, "--environment", plan.max_memory));
        auto env = image::load_environment(spec);
        if (!env.ok()) {
            return make_error(env.error().code, "--environment " + env.error().message);
        }
        if (const std::string report = env->sanitise_report(); !report.empty()) {
            log::warn(report);
        }
        scene.environment.image = std::make_shared<const image::EnvironmentImage>(std::move(*env));
    }
    for (const scene::Projector& planned : plan.projectors) {
        scene::Projector p = planned;
        TEXEL_TRY(claim_image_file(p.file, "--projector", plan.max_memory));
        if (p.kind == scene::ProjectorKind::Spot) {
            auto tex = image::load_texture(p.file, image::TextureUsage::Color, 16384);
            if (!tex.ok()) {
                return make_error(tex.error().code, "--projector " + tex.error().message);
            }
            p.image = std::move(tex->pixels);
            p.format = tex->format;
        } else {
            auto env = image::load_environment(p.file);
            if (!env.ok()) {
                return make_error(env.error().code, "--projector " + env.error().message);
            }
            if (const std::string report = env->sanitise_report(); !report.empty()) {
                log::warn(report);
            }
            p.cube = std::make_shared<const image::EnvironmentImage>(std::move(*env));
        }
        if (p.file.rfind("builtin:", 0) != 0) {
            scene.source_files.emplace_back(p.file);
        }
        scene.projectors.push_back(std::move(p));
    }
    scene.environment.face_size = plan.face_size;
    scene.environment.rotation_deg = plan.rotation_deg;
    scene.environment.intensity = plan.intensity;
    return ok_status();
}

void apply_environment_settings(const EnvironmentPlan& plan, render::RenderSettings& settings) {
    settings.env_method = plan.method;
    settings.background_environment = plan.background;
    settings.seamless_cube = plan.seamless;
    settings.highlights = plan.highlights;
    settings.highlight_size = plan.highlight_size;
    const std::filesystem::path cache_dir = settings.ibl.cache_dir;
    settings.ibl = plan.ibl;
    settings.ibl.cache_dir = cache_dir;
}

}  // namespace texel::cli
