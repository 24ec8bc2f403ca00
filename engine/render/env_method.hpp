#pragma once
// The environment technique's methods and their names (render/environment_module.hpp
// implements them). Vulkan-free: RenderSettings names one, and the CLI, the job lists, the
// reports and the samples read the table.

#include <cstdint>

#include "core/names.hpp"

namespace texel::render {

// How mirror materials (scene::Material::chrome) look the environment up:
//   Cube: the static cube map: the scene's environment, or, where the scene has
//     surroundings (instances that are not mirrors), those captured once from the capture
//     point (scene::Scene::capture_point) with the environment behind them; parallax-
//     corrected when the scene has a box proxy (scene::Scene::environment_proxy).
//   Sphere: a sphere map of the static cube made for the current view (the lecture's
//     formula; remade whenever the view turns).
//   Paraboloid: dual-paraboloid maps of the static cube (view-independent).
//   Dynamic: per mirror instance, a cube rendered from its centre of everything else
//     (other mirrors shaded from the static cube), rendered again only when something it
//     sees changed.
enum class EnvMethod : std::uint8_t { Cube, Sphere, Paraboloid, Dynamic };
// Its names (--env-method, job lists, reports).
inline constexpr Named<EnvMethod> kEnvMethodNames[] = {
    {"cube", EnvMethod::Cube},
    {"sphere", EnvMethod::Sphere},
    {"paraboloid", EnvMethod::Paraboloid},
    {"dynamic", EnvMethod::Dynamic},
};
const char* env_method_name(EnvMethod m);

}  // namespace texel::render
