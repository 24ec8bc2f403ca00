#pragma once
// Crack-free displacement: a weight per vertex that fades the displacement to 0 where two
// charts meet. A vertex whose position is shared by another vertex with a different
// texture coordinate (a UV seam) or normal (a hard edge) gets 0, every other vertex 1.
// Both sides of a seam then stay on the undisplaced surface, whatever their height maps
// read there, so the tessellated surface has no cracks; inside each chart the weight rises
// over one triangle.

#include <vector>

#include "scene/scene.hpp"

namespace texel::scene {

std::vector<float> displacement_weights(const Mesh& mesh);

}  // namespace texel::scene
