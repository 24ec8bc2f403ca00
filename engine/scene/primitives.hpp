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

// Axis-aligned cube of side `size`; 24 vertices, each face mapped to the full [0,1]^2.
Mesh make_cube(float size);

}  // namespace texel::scene
