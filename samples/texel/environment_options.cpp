#include "texel/environment_options.hpp"

#include <cmath>
#include <memory>
#include <sstream>

#include "core/log.hpp"
#include "image/environment_image.hpp"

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
    if (o.env_method == "cube") {
        plan.method = render::EnvMethod::Cube;
    } else if (o.env_method == "sphere") {
        plan.method = render::EnvMethod::Sphere;
    } else if (o.env_method == "paraboloid") {
        plan.method = render::EnvMethod::Paraboloid;
    } else if (o.env_method == "dynamic") {
        plan.method = render::EnvMethod::Dynamic;
    } else if (o.env_method == "traced") {
        plan.traced = true;
    } else {
        return make_error(
            ErrorCode::InvalidArgument,
            "--env-method " + o.env_method + ": cube, sphere, paraboloid, dynamic or traced");
    }
    plan.trace_samples = o.trace_samples;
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

std::string environment_scene_key(const RenderOptions& o) {
    std::ostringstream key;
    key << o.environment << '\n'
        << o.environment_size << '\n'
        << o.environment_rotation << '\n'
        << o.environment_intensity << '\n'
        << o.material << '\n'
        << o.chrome.value_or(-1.0f) << '\n'
        << o.env_proxy;
    return key.str();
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
    // Mirrors with nothing else to reflect get a sky; a scene with its own surroundings
    // (builtin:room's walls) is captured as it is, without an environment it would not show.
    std::string spec = plan.environment;
    if (spec.empty() && scene.has_reflections() && !scene.environment.image) {
        bool surroundings = false;
        for (const scene::Instance& inst : scene.instances) {
            surroundings = surroundings || scene.materials[inst.material].chrome <= 0.0f;
        }
        if (!surroundings) {
            spec = "builtin:sky";
        }
    }
    if (!spec.empty()) {
        auto env = image::load_environment(spec);
        if (!env.ok()) {
            return make_error(env.error().code, "--environment " + env.error().message);
        }
        if (const std::string report = env->sanitise_report(); !report.empty()) {
            log::warn(report);
        }
        scene.environment.image = std::make_shared<const image::EnvironmentImage>(std::move(*env));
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
    const std::filesystem::path cache_dir = settings.ibl.cache_dir;
    settings.ibl = plan.ibl;
    settings.ibl.cache_dir = cache_dir;
}

}  // namespace texel::cli
