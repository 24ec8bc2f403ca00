#include "scene/primitives.hpp"

#include <cmath>
#include <cstring>
#include <map>
#include <tuple>

#include <glm/gtc/constants.hpp>

#include <algorithm>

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

Mesh make_quad(float size, glm::vec2 uv_min, glm::vec2 uv_max) {
    Mesh m = make_plane(size, 1.0f);
    m.name = "quad";
    for (Vertex& v : m.vertices) {
        v.uv = uv_min + v.uv * (uv_max - uv_min);
    }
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
        {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
        {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
    };
    for (const Face& f : faces) {
        const auto base = static_cast<std::uint32_t>(m.vertices.size());
        const glm::vec2 corners[4] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
        for (const glm::vec2& uv : corners) {
            const glm::vec3 p =
                (f.n + f.right * (uv.x * 2.0f - 1.0f) + f.down * (uv.y * 2.0f - 1.0f)) * h;
            m.vertices.push_back({p, f.n, uv});
        }
        m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
    }
    return m;
}

Mesh make_torus(float major, float minor, std::uint32_t segments, std::uint32_t sides) {
    TEXEL_ASSERT(segments >= 3 && sides >= 3, "a torus needs at least 3 segments and 3 sides");
    Mesh m;
    m.name = "torus";
    for (std::uint32_t i = 0; i <= segments; ++i) {
        const float s = static_cast<float>(i) / static_cast<float>(segments);
        const float a = s * glm::two_pi<float>();
        const float ca = (i == 0 || i == segments) ? 1.0f : std::cos(a);
        const float sa = (i == 0 || i == segments) ? 0.0f : std::sin(a);
        for (std::uint32_t j = 0; j <= sides; ++j) {
            const float t = static_cast<float>(j) / static_cast<float>(sides);
            const float b = t * glm::two_pi<float>();
            const float cb = (j == 0 || j == sides) ? 1.0f : std::cos(b);
            const float sb = (j == 0 || j == sides) ? 0.0f : std::sin(b);
            // Ring in the xz-plane; the tube angle b = 0 is the outer equator, b grows upwards.
            const glm::vec3 n{ca * cb, sb, sa * cb};
            const glm::vec3 p{ca * (major + minor * cb), minor * sb, sa * (major + minor * cb)};
            m.vertices.push_back({p, n, {s, t}});
        }
    }
    const std::uint32_t row = sides + 1;
    for (std::uint32_t i = 0; i < segments; ++i) {
        for (std::uint32_t j = 0; j < sides; ++j) {
            const std::uint32_t a = i * row + j;
            const std::uint32_t b = a + row;
            m.indices.insert(m.indices.end(), {a, a + 1, b, b, a + 1, b + 1});
        }
    }
    return m;
}

Mesh make_blob(std::uint32_t slices, std::uint32_t stacks) {
    Mesh m = make_uv_sphere(1.0f, slices, stacks);
    m.name = "blob";
    for (Vertex& v : m.vertices) {
        const glm::vec3 d = v.normal;
        const float theta = std::acos(std::clamp(d.y, -1.0f, 1.0f));
        const float phi = std::atan2(d.x, d.z);
        const float st = std::sin(theta);
        const float r =
            1.0f + 0.3f * st * st * std::cos(3.0f * phi) + 0.15f * std::cos(2.0f * theta);
        v.position = d * r;
    }
    compute_smooth_normals(m);
    return m;
}

Mesh make_icosphere(float radius, std::uint32_t subdivisions) {
    const float g = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<glm::vec3> points = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                     {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                     {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
    std::vector<std::uint32_t> tris = {0, 11, 5, 0, 5,  1,  0,  1,  7,  0,  7, 10, 0, 10, 11,
                                       1, 5,  9, 5, 11, 4,  11, 10, 2,  10, 7, 6,  7, 1,  8,
                                       3, 9,  4, 3, 4,  2,  3,  2,  6,  3,  6, 8,  3, 8,  9,
                                       4, 9,  5, 2, 4,  11, 6,  2,  10, 8,  6, 7,  9, 8,  1};
    for (glm::vec3& p : points) {
        p = glm::normalize(p);
    }
    for (std::uint32_t level = 0; level < subdivisions; ++level) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> middles;
        auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto [it, added] = middles.try_emplace(key, static_cast<std::uint32_t>(points.size()));
            if (added) {
                points.push_back(glm::normalize(points[a] + points[b]));
            }
            return it->second;
        };
        std::vector<std::uint32_t> finer;
        finer.reserve(tris.size() * 4);
        for (std::size_t t = 0; t + 2 < tris.size(); t += 3) {
            const std::uint32_t a = tris[t], b = tris[t + 1], c = tris[t + 2];
            const std::uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            finer.insert(finer.end(), {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca});
        }
        tris = std::move(finer);
    }
    Mesh m;
    m.name = "icosphere";
    m.vertices.reserve(points.size());
    for (const glm::vec3& p : points) {
        m.vertices.push_back({p * radius, p, glm::vec2(0.0f)});
    }
    m.indices = std::move(tris);
    return m;
}

Mesh make_triangle_atlas(const Mesh& mesh, float gutter) {
    const std::size_t triangles = mesh.indices.size() / 3;
    const std::size_t cells = (triangles + 1) / 2;
    const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(cells))));
    const std::size_t rows = columns == 0 ? 0 : (cells + columns - 1) / columns;
    // The lower-left half of a unit cell, its long edge and its legs `gutter` inside.
    const float far = 1.0f - gutter * (1.0f + std::sqrt(2.0f));
    const glm::vec2 half[3] = {{gutter, gutter}, {far, gutter}, {gutter, far}};
    Mesh m;
    m.name = mesh.name + " atlas";
    m.vertices.reserve(triangles * 3);
    m.indices.reserve(triangles * 3);
    for (std::size_t t = 0; t < triangles; ++t) {
        const std::size_t cell = t / 2;
        const glm::vec2 origin(static_cast<float>(cell % columns),
                               static_cast<float>(cell / columns));
        for (int k = 0; k < 3; ++k) {
            Vertex v = mesh.vertices[mesh.indices[t * 3 + k]];
            // The second triangle of a pair takes the other half, turned by half a turn.
            const glm::vec2 local = t % 2 == 0 ? half[k] : glm::vec2(1.0f) - half[k];
            v.uv =
                (origin + local) / glm::vec2(static_cast<float>(columns), static_cast<float>(rows));
            m.indices.push_back(static_cast<std::uint32_t>(m.vertices.size()));
            m.vertices.push_back(v);
        }
    }
    return m;
}

void set_face_normals(Mesh& mesh) {
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        Vertex* v[3] = {&mesh.vertices[mesh.indices[t]], &mesh.vertices[mesh.indices[t + 1]],
                        &mesh.vertices[mesh.indices[t + 2]]};
        const glm::vec3 n =
            glm::cross(v[1]->position - v[0]->position, v[2]->position - v[0]->position);
        const float len = glm::length(n);
        if (len > 0.0f) {
            for (Vertex* corner : v) {
                corner->normal = n / len;
            }
        }
    }
}

void compute_smooth_normals(Mesh& mesh) {
    auto key = [](const glm::vec3& p) {
        std::uint32_t k[3];
        std::memcpy(k, &p, sizeof k);
        return std::make_tuple(k[0], k[1], k[2]);
    };
    std::map<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>, glm::dvec3> sums;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const glm::dvec3 a(mesh.vertices[mesh.indices[i]].position);
        const glm::dvec3 b(mesh.vertices[mesh.indices[i + 1]].position);
        const glm::dvec3 c(mesh.vertices[mesh.indices[i + 2]].position);
        const glm::dvec3 n = glm::cross(b - a, c - a);  // length = twice the area
        for (int k = 0; k < 3; ++k) {
            sums[key(mesh.vertices[mesh.indices[i + k]].position)] += n;
        }
    }
    for (Vertex& v : mesh.vertices) {
        const glm::dvec3 n = sums[key(v.position)];
        const double len = glm::length(n);
        v.normal = len > 1e-20 ? glm::vec3(n / len) : glm::vec3(0.0f, 1.0f, 0.0f);
    }
}

}  // namespace texel::scene
