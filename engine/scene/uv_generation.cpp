#include "scene/uv_generation.hpp"
#include "scene/material_modules.hpp"

#include "scene/tangents.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>

#include <glm/gtc/constants.hpp>

namespace texel::scene {
namespace {

glm::dvec3 to_d(const glm::vec3& v) {
    return glm::dvec3(v);
}

// Circular mean of values on [0, 1) with period 1.
double circular_mean(const std::vector<double>& values) {
    double sx = 0.0;
    double sy = 0.0;
    for (double v : values) {
        sx += std::cos(v * glm::two_pi<double>());
        sy += std::sin(v * glm::two_pi<double>());
    }
    if (std::hypot(sx, sy) < 1e-12) {
        return values.empty() ? 0.0 : values.front();
    }
    double m = std::atan2(sy, sx) / (glm::two_pi<double>());
    return m < 0.0 ? m + 1.0 : m;
}

std::uint64_t bits(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

}  // namespace

math::TwoPartMapping fit_mapping(const Mesh& mesh, math::Intermediate intermediate,
                                 math::ProjectionMethod method) {
    glm::dvec3 lo(std::numeric_limits<double>::max());
    glm::dvec3 hi(-std::numeric_limits<double>::max());
    for (const Vertex& v : mesh.vertices) {
        lo = glm::min(lo, to_d(v.position));
        hi = glm::max(hi, to_d(v.position));
    }
    if (mesh.vertices.empty()) {
        lo = hi = glm::dvec3(0.0);
    }
    const glm::dvec3 centre = (lo + hi) * 0.5;
    double max_radius = 0.0;
    double max_axis = 0.0;
    for (const Vertex& v : mesh.vertices) {
        const glm::dvec3 d = to_d(v.position) - centre;
        max_radius = std::max(max_radius, glm::length(d));
        max_axis = std::max(max_axis, std::hypot(d.x, d.z));
    }
    return math::TwoPartMapping::fitted(intermediate, method, lo, hi, max_radius, max_axis);
}

namespace {

// Box: a triangle whose corners fall on different faces is mapped on the face its centroid
// (and summed normal) picks; true when a corner moved.
bool keep_on_one_face(const Mesh& mesh, const math::TwoPartMapping& mapping,
                      const std::vector<math::MapResult>& samples, const std::uint32_t* idx,
                      glm::dvec2* uv) {
    const glm::dvec3 centroid =
        (to_d(mesh.vertices[idx[0]].position) + to_d(mesh.vertices[idx[1]].position) +
         to_d(mesh.vertices[idx[2]].position)) /
        3.0;
    const glm::dvec3 normal = to_d(mesh.vertices[idx[0]].normal) +
                              to_d(mesh.vertices[idx[1]].normal) +
                              to_d(mesh.vertices[idx[2]].normal);
    const int face = mapping.map(centroid, normal).face;
    bool moved = false;
    for (int k = 0; k < 3; ++k) {
        if (samples[idx[k]].face != face) {
            uv[k] = mapping
                        .map_on_face(to_d(mesh.vertices[idx[k]].position),
                                     to_d(mesh.vertices[idx[k]].normal), face)
                        .uv;
            moved = true;
        }
    }
    return moved;
}

// Cylinder and sphere: corners where the periodic coordinate is undefined (the poles) take
// the others' circular mean, and the triangle is unwrapped so no edge spans more than half
// a period, kept in [0, 1 + span).
void unwrap_periodic(const std::vector<math::MapResult>& samples, const std::uint32_t* idx, int c,
                     glm::dvec2* uv, UvGenerationStats& stats) {
    std::vector<double> defined;
    for (int k = 0; k < 3; ++k) {
        if (!samples[idx[k]].periodic_undefined) {
            defined.push_back(uv[k][c]);
        }
    }
    if (defined.size() < 3) {
        const double mean = circular_mean(defined);
        for (int k = 0; k < 3; ++k) {
            if (samples[idx[k]].periodic_undefined) {
                uv[k][c] = mean;
            }
        }
        ++stats.pole_triangles;
    }
    // Unwrap relative to the first vertex so no edge spans more than half a period.
    bool shifted = false;
    for (int k = 1; k < 3; ++k) {
        const double d = uv[k][c] - uv[0][c];
        if (d > 0.5) {
            uv[k][c] -= 1.0;
            shifted = true;
        } else if (d < -0.5) {
            uv[k][c] += 1.0;
            shifted = true;
        }
    }
    if (shifted) {
        ++stats.seam_triangles;
        // Keep the triangle in [0, 1 + span) rather than going negative.
        if (std::min({uv[0][c], uv[1][c], uv[2][c]}) < 0.0) {
            for (int k = 0; k < 3; ++k) {
                uv[k][c] += 1.0;
            }
        }
    }
}

}  // namespace

Mesh generate_uvs(const Mesh& mesh, math::Intermediate intermediate, math::ProjectionMethod method,
                  UvGenerationStats* stats_out) {
    const math::TwoPartMapping mapping = fit_mapping(mesh, intermediate, method);
    UvGenerationStats stats;
    std::vector<math::MapResult> samples;
    samples.reserve(mesh.vertices.size());
    for (const Vertex& v : mesh.vertices) {
        samples.push_back(mapping.map(to_d(v.position), to_d(v.normal)));
        stats.fallback_vertices += samples.back().status != math::MapStatus::Ok;
    }
    const std::optional<int> periodic = mapping.periodic_coordinate();

    Mesh out;
    out.name = mesh.name;
    std::map<std::tuple<std::uint32_t, std::uint64_t, std::uint64_t>, std::uint32_t> emitted;
    auto emit = [&](std::uint32_t original, glm::dvec2 uv) {
        Vertex v = mesh.vertices[original];
        v.uv = glm::vec2(uv);
        const auto key = std::make_tuple(original, bits(v.uv.x), bits(v.uv.y));
        auto [it, inserted] = emitted.emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
        if (inserted) {
            out.vertices.push_back(v);
            // The optional streams follow their vertex (a duplicate copies them).
            if (mesh.uv1.size() == mesh.vertices.size()) {
                out.uv1.push_back(mesh.uv1[original]);
            }
            if (mesh.colors.size() == mesh.vertices.size()) {
                out.colors.push_back(mesh.colors[original]);
            }
            if (mesh.tangents.size() == mesh.vertices.size()) {
                out.tangents.push_back(mesh.tangents[original]);
            }
        }
        out.indices.push_back(it->second);
    };

    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
        const std::uint32_t idx[3] = {mesh.indices[i], mesh.indices[i + 1], mesh.indices[i + 2]};
        glm::dvec2 uv[3];
        for (int k = 0; k < 3; ++k) {
            uv[k] = samples[idx[k]].uv;
        }
        if (intermediate == math::Intermediate::Box) {
            stats.face_triangles += keep_on_one_face(mesh, mapping, samples, idx, uv);
        } else if (periodic) {
            unwrap_periodic(samples, idx, *periodic, uv, stats);
        }
        for (int k = 0; k < 3; ++k) {
            emit(idx[k], uv[k]);
        }
    }
    stats.added_vertices =
        out.vertices.size() > mesh.vertices.size() ? out.vertices.size() - mesh.vertices.size() : 0;
    if (stats_out) {
        *stats_out = stats;
    }
    return out;
}

void apply_uv_mapping(Scene& scene, math::Intermediate intermediate,
                      math::ProjectionMethod method) {
    // Meshes drawn with a normal map on TEXCOORD_0: their tangents follow the new
    // coordinates (the old ones belong to the file's).
    std::vector<bool> retangent(scene.meshes.size(), false);
    for (const Instance& inst : scene.instances) {
        const Material& m = scene.materials[inst.material];
        if (needs_tangents(m) && m.texcoords[kSlotNormal].set == 0 &&
            m.texcoords[kSlotClearcoatNormal].set == 0) {
            retangent[inst.mesh] = true;
        }
    }
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        scene.meshes[i] = generate_uvs(scene.meshes[i], intermediate, method);
        if (retangent[i]) {
            scene.meshes[i] = generate_tangents(scene.meshes[i]);
        }
    }
    const bool s_periodic = intermediate == math::Intermediate::Cylinder;
    const bool t_periodic = intermediate == math::Intermediate::Sphere;
    for (Texture& t : scene.textures) {
        if (!s_periodic) {
            t.sampler.wrap_s = Wrap::ClampToEdge;
        }
        if (!t_periodic) {
            t.sampler.wrap_t = Wrap::ClampToEdge;
        }
    }
}

}  // namespace texel::scene
