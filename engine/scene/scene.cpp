#include "scene/scene.hpp"

#include <limits>

namespace texel::scene {

Bounds Scene::bounds() const {
    glm::vec3 lo(std::numeric_limits<float>::max());
    glm::vec3 hi(-std::numeric_limits<float>::max());
    for (const Instance& inst : instances) {
        for (const Vertex& v : meshes[inst.mesh].vertices) {
            const glm::vec3 p = glm::vec3(inst.transform * glm::vec4(v.position, 1.0f));
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
    }
    if (lo.x > hi.x) {
        return {};
    }
    return {lo, hi};
}

}  // namespace texel::scene
