#include "scene/displacement.hpp"

#include <cstring>
#include <map>
#include <tuple>

namespace texel::scene {

std::vector<float> displacement_weights(const Mesh& mesh) {
    // Positions compared bit for bit: duplicates made for seams copy the position exactly.
    using Key = std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>;
    auto key = [](const glm::vec3& p) {
        std::uint32_t b[3];
        std::memcpy(b, &p, sizeof b);
        return Key{b[0], b[1], b[2]};
    };
    std::map<Key, std::size_t> first;  // position -> the first vertex there
    std::vector<float> w(mesh.vertices.size(), 1.0f);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        const Vertex& v = mesh.vertices[i];
        const auto [it, inserted] = first.emplace(key(v.position), i);
        if (inserted) {
            continue;
        }
        const Vertex& o = mesh.vertices[it->second];
        if (o.uv != v.uv || o.normal != v.normal) {
            w[i] = 0.0f;
            w[it->second] = 0.0f;
        }
    }
    // A third vertex at a seam may match the first in everything but differ from another:
    // every vertex at a seam position gets 0.
    std::map<Key, bool> seam;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        if (w[i] == 0.0f) {
            seam[key(mesh.vertices[i].position)] = true;
        }
    }
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        if (seam.count(key(mesh.vertices[i].position))) {
            w[i] = 0.0f;
        }
    }
    return w;
}

}  // namespace texel::scene
