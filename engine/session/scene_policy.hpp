#pragma once
// What a session does to every scene it loads, after the caller's own adjustment
// (SceneSource::adjust), so that every program using texel::session renders a scene alike:
//   - mirrors with nothing else to reflect get a sky: a scene whose every drawn material is
//     a mirror (chrome > 0) and which has no environment is given builtin:sky; a scene with
//     its own surroundings (builtin:room's walls) is captured as it is;
//   - an environment whose natural cube (Environment::resolved_face_size) would take more
//     than a quarter of the memory budget is given a smaller face, said in a warning.

#include <cstdint>

#include "core/result.hpp"
#include "scene/scene.hpp"

namespace texel::session {

// The sky for a mirror-only scene without an environment; nothing for any other scene.
Status add_stand_in_sky(scene::Scene& scene);

// Halves the environment's face (down to 16^2) until its cube with mips fits a quarter of
// `max_memory`; nothing when the face size was chosen, or there is no environment.
void fit_environment_to_budget(scene::Scene& scene, std::uint64_t max_memory);

}  // namespace texel::session
