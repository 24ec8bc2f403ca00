#pragma once
// Per-vertex tangents for tangent-space normal mapping, in the manner of MikkTSpace (the
// glTF reference): each triangle's tangent and bitangent come from its position and
// texture-coordinate differences; they are summed per vertex weighted by the corner
// angle; the tangent is made orthogonal to the vertex normal; w is the handedness: +1 when
// cross(N, T) points along -dP/dt, the direction of the image's top (glTF's t grows down
// the image and a normal map's +Y, green, points up it), -1 for mirrored coordinates.
// Where the triangles around a vertex disagree on handedness (a mirror seam), the vertex
// is split so each side keeps its own tangent. Triangles whose texture coordinates are
// degenerate contribute nothing; a vertex left without a tangent gets a stable
// perpendicular of its normal (w = +1). No NaN in any case.
//
// Not MikkTSpace bit for bit (it also splits by angle thresholds and welds by position);
// results agree on smooth meshes and on the cases in tests/unit/tangents_test.cpp.

#include "scene/scene.hpp"

namespace texel::scene {

struct TangentStats {
    std::size_t split_vertices = 0;        // duplicated on mirror seams
    std::size_t degenerate_triangles = 0;  // no usable texture-coordinate area
    std::size_t fallback_vertices = 0;     // no tangent from any triangle
};

// A copy of `mesh` with `tangents` filled (vertices added where seams split them; the
// optional streams uv1 and colors follow). `uv_set` 1 takes the texture coordinates
// from Mesh::uv1 (a normal map on TEXCOORD_1).
Mesh generate_tangents(const Mesh& mesh, TangentStats* stats = nullptr, int uv_set = 0);

}  // namespace texel::scene
