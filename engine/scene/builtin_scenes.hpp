#pragma once
// Scenes built into texel, selected as builtin:NAME on the command line.
//   sphere  textured, lit UV sphere (the default scene)
//   plane   large textured ground plane seen at a grazing angle (filtering studies)
//   cube    textured cube seen from above a corner
//   torus   checker-textured torus (its own ring/tube parameterisation)
//   blob    checker-textured non-convex blob (sphere parameterisation)
//   room    a mirror sphere and a mirror torus in a closed room of unlit textured walls,
//           each wall tinted (environment mapping; the walls are the box kRoomMin..kRoomMax)
//   stage   the same box with plain light-grey lit walls, no lights and almost no ambient
//           light, for projection textures (--projector)

#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "scene/scene.hpp"

namespace texel::scene {

std::vector<std::string> builtin_scene_names();

// The walls of builtin:room (its box proxy for parallax correction).
inline constexpr glm::vec3 kRoomMin{-2.0f, -1.0f, -2.0f};
inline constexpr glm::vec3 kRoomMax{2.0f, 1.5f, 2.0f};

// `name` without the "builtin:" prefix. Unknown names list the known ones.
Result<Scene> make_builtin_scene(std::string_view name);

}  // namespace texel::scene
