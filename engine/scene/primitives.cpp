#include "scene/primitives.hpp"

#include <cmath>

#include <glm/gtc/constants.hpp>

#include "core/assert.hpp"

namespace texel::scene {

Mesh make_uv_sphere(float radius, std::uint32_t slices, std::uint32_t stacks) {
    TEXEL_ASSERT(slices >= 3 && stacks >= 2, "a sphere needs at least 3 slices and 2 stacks");
    Mesh m;
    m.name = "uv_sphere";
    for (std::uint32_t i = 0; i <= stacks; ++i) {
        const float t = static_cast<float>(i) / static_cast<float>(stacks);
        const float theta = t * glm::pi<float>();
        for (std::uint32_t j = 0; j <= slices; ++j) {
            const float s = static_cast<float>(j) / static_cast<float>(slices);
            const float phi = s * glm::two_pi<float>();
            // Exact poles and seam: sin(pi) is not exactly 0 in float.
            const float st = (i == 0 || i == stacks) ? 0.0f : std::sin(theta);
            const float ct = i == 0 ? 1.0f : (i == stacks ? -1.0f : std::cos(theta));
            const float sp = (j == 0 || j == slices) ? 0.0f : std::sin(phi);
            const float cp = (j == 0 || j == slices) ? 1.0f : std::cos(phi);
            const glm::vec3 n{st * sp, ct, st * cp};
            m.vertices.push_back({n * radius, n, {s, t}});
        }
    }
    const std::uint32_t row = slices + 1;
    for (std::uint32_t i = 0; i < stacks; ++i) {
        for (std::uint32_t j = 0; j < slices; ++j) {
            const std::uint32_t a = i * row + j;
            const std::uint32_t b = a + row;
            // Triangles that collapse at a pole are skipped.
            if (i != 0) {
                m.indices.insert(m.indices.end(), {a, b, a + 1});
            }
            if (i != stacks - 1) {
                m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
            }
        }
    }
    return m;
}

Mesh make_plane(float size, float uv_repeat) {
    const float h = size * 0.5f;
    Mesh m;
    m.name = "plane";
    const glm::vec3 n{0.0f, 1.0f, 0.0f};
    m.vertices = {{{-h, 0.0f, -h}, n, {0.0f, 0.0f}},
                  {{-h, 0.0f, h}, n, {0.0f, uv_repeat}},
                  {{h, 0.0f, h}, n, {uv_repeat, uv_repeat}},
                  {{h, 0.0f, -h}, n, {uv_repeat, 0.0f}}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Mesh make_cube(float size) {
    const float h = size * 0.5f;
    Mesh m;
    m.name = "cube";
    // Each face: normal, and the axes that s and t run along (seen from outside, s to the
    // right and t downwards, so the texture is upright on the side faces).
    struct Face {
        glm::vec3 n, right, down;
    };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},    {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
    };
    for (const Face& f : faces) {
        const auto base = static_cast<std::uint32_t>(m.vertices.size());
        const glm::vec2 corners[4] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
        for (const glm::vec2& uv : corners) {
            const glm::vec3 p = (f.n + f.right * (uv.x * 2.0f - 1.0f) + f.down * (uv.y * 2.0f - 1.0f)) * h;
            m.vertices.push_back({p, f.n, uv});
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return m;
}

}  // namespace texel::scene
