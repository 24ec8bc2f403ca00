#pragma once
// Procedural meshes. All are centred on the origin, counter-clockwise front faces seen
// from outside, normals of unit length, texture coordinates with t growing downwards in
// the image (t = 0 is the top row).

#include <cstdint>

#include "scene/scene.hpp"

namespace texel::scene {

// UV sphere: `slices` around +y, `stacks` from the north pole (t = 0) to the south pole
// (t = 1). The seam column at s = 0 and s = 1 is duplicated, and each pole is a row of
// `slices + 1` vertices, so every triangle has texture coordinates of its own.
// s grows with longitude phi (position = (sin(theta) sin(phi), cos(theta), sin(theta) cos(phi))).
Mesh make_uv_sphere(float radius, std::uint32_t slices, std::uint32_t stacks);

// Square in the xz-plane facing +y, side `size`, texture repeated `uv_repeat` times.
Mesh make_plane(float size, float uv_repeat);

// Square in the xz-plane facing +y, side `size`, texture coordinates from `uv_min` at the
// (-x, -z) corner to `uv_max` at (+x, +z) (for wrap-mode views: e.g. -1 .. 2).
Mesh make_quad(float size, glm::vec2 uv_min, glm::vec2 uv_max);

// Axis-aligned cube of side `size`; 24 vertices, each face mapped to the full [0,1]^2.
Mesh make_cube(float size);

// Torus around +y: ring radius `major`, tube radius `minor`. s runs around the ring, t
// around the tube; both seams duplicated.
Mesh make_torus(float major, float minor, std::uint32_t segments, std::uint32_t sides);

// A non-convex, star-shaped blob: a UV sphere whose radius varies with direction,
// r = 1 + 0.3 sin^2(theta) cos(3 phi) + 0.15 cos(2 theta), three lobes with concave valleys
// between them. Texture coordinates are the sphere's; normals are recomputed.
Mesh make_blob(std::uint32_t slices, std::uint32_t stacks);

// Geodesic sphere: an icosahedron inscribed in the sphere of `radius`, each triangle split
// into four `subdivisions` times (20 x 4^subdivisions triangles), new vertices pushed onto
// the sphere; shared vertices, normals exactly radial, texture coordinates (0, 0).
Mesh make_icosphere(float radius, std::uint32_t subdivisions);

// `mesh` with every triangle an island of its own in one texture atlas: vertices unshared
// (normals and positions kept), the triangles in pairs in the cells of a square grid, each
// pair the two halves of its cell, moved `gutter` (a fraction of the cell side) away from
// the cell's edges and from each other.
Mesh make_triangle_atlas(const Mesh& mesh, float gutter);

// Every corner of every triangle takes the triangle's own normal: flat shading for a mesh
// whose triangles share no vertex (make_triangle_atlas); zero-area triangles keep theirs.
void set_face_normals(Mesh& mesh);

// Smooth vertex normals: area-weighted face normals summed over every vertex at the same
// position (so seam and pole duplicates agree), normalised; zero sums get +y.
void compute_smooth_normals(Mesh& mesh);

}  // namespace texel::scene
