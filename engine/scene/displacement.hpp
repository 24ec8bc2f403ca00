#pragma once
// Crack-free displacement: two weights per vertex. x fades the displacement to 0 where two
// charts meet: a vertex whose position is shared by another vertex with a different
// texture coordinate (a UV seam) or normal (a hard edge) gets 0, every other vertex 1.
// Both sides of a seam then stay on the undisplaced surface, whatever their height maps
// read there, so the tessellated surface has no cracks; inside each chart the weight rises
// over one triangle. y fades the curved surfaces (scene::TessSurface) the same way, but on
// hard edges only: across a UV seam both sides have the same corners and normals, so they
// curve alike. Normals within 1e-4 of each other (|a - b|, about 0.006 degrees) are the
// same normal: primitives that compute a seam's normals twice may differ in the last bit.

#include <vector>

#include "scene/scene.hpp"

namespace texel::scene {

std::vector<glm::vec2> displacement_weights(const Mesh& mesh);

// The references surface detail is measured against (texel report surface, the GPU tests):
// A height map's R channel at uv, bilinear at level 0 with the texture repeating, as the
// GPU's default sampler reads it.
double height_bilinear(const image::Image& height, glm::dvec2 uv);
// A 2x2 quad in the xz plane facing +y (uv 0..1 from (-x, -z) to (+x, +z), like
// make_quad(2, ...)) as n x n vertices displaced by scale * (h - 1) along +y (the field
// below the surface, as the parallax modes and displacement place it), or left flat with
// `displace` false; normals from the field's central differences either way.
Mesh displaced_quad(const image::Image& height, float scale, std::uint32_t n, bool displace = true);

}  // namespace texel::scene
