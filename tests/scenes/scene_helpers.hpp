#pragma once
// What the test scenes' source files share (test_scenes.cpp, material_scenes.cpp): JSON
// snippets, the front camera, procedural images and textures.

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

#include "image/image.hpp"
#include "scenes/gltf_writer.hpp"
#include "scenes/test_scenes.hpp"

namespace texel::test_scenes {

// "[x, y, z]" with enough digits to read back the same floats.
std::string vec(std::initializer_list<float> v);
// A node of `mesh` at `translation`; `extra` continues the object (", \"rotation\": ...").
std::string node(int mesh, std::initializer_list<float> translation, const std::string& extra = "");
// The rotation turning a node's -z (where cameras look and lights shine) to `dir`.
std::string aim(glm::vec3 dir);
// Camera 0 of every scene: perspective, at (0, 0, distance) looking down -z.
void front_camera(GltfWriter& w, float distance = 3.0f);
// A directional light shining along +z (onto the quads' backs).
void back_light(GltfWriter& w);
// An RGBA8 image whose texel at (u, v) (its centre, 0..1) is f(u, v).
image::Image rgba8(std::uint32_t w, std::uint32_t h,
                   const std::function<glm::vec4(float, float)>& f);
// Tangent-space bumps: one dome per cell, +Y (green) towards the top of the image.
image::Image dome_normal_map(std::uint32_t size, int cells);
// A texture of `img` written as `file`, with a sampler from `sampler`'s JSON (none: default).
Result<int> texture(GltfWriter& w, const std::string& file, const image::Image& img,
                    const std::string& sampler = "");
// A textureInfo of texture `index`; `extra` continues the object.
std::string tex_ref(int index, const std::string& extra = "");

// The material modules' scenes (material_scenes.cpp), part of test_scenes().
std::vector<TestScene> material_test_scenes();

}  // namespace texel::test_scenes
