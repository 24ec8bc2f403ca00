#include "session/scene_policy.hpp"

#include <memory>
#include <string>

#include "core/log.hpp"
#include "core/memory_budget.hpp"
#include "image/environment_image.hpp"

namespace texel::session {

Status add_stand_in_sky(scene::Scene& scene) {
    if (scene.environment.image || !scene.has_reflections()) {
        return ok_status();
    }
    for (const scene::Instance& inst : scene.instances) {
        if (scene.materials[inst.material].chrome <= 0.0f) {
            return ok_status();  // its own surroundings to reflect
        }
    }
    auto sky = image::load_environment("builtin:sky");
    TEXEL_TRY(sky);
    scene.environment.image = std::make_shared<const image::EnvironmentImage>(std::move(*sky));
    return ok_status();
}

void fit_environment_to_budget(scene::Scene& scene, std::uint64_t max_memory) {
    scene::Environment& env = scene.environment;
    if (!env.image || env.face_size != 0 || max_memory == 0) {
        return;
    }
    const std::uint32_t natural = env.resolved_face_size();
    std::uint32_t side = natural;
    auto cube_bytes = [](std::uint64_t n) { return 6ull * n * n * 8ull * 4ull / 3ull; };
    while (side > 16 && cube_bytes(side) > max_memory / 4) {
        side /= 2;
    }
    if (side != natural) {
        log::warn("environment " + env.image->name + ": a " + std::to_string(natural) +
                  "^2 cube would hold the source's detail; " + std::to_string(side) +
                  "^2 fits a quarter of the memory budget (" + format_bytes(max_memory) + ")");
        env.face_size = side;
    }
}

}  // namespace texel::session
