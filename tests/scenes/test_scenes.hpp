#pragma once
// The project's own glTF test scenes, written from code with procedural textures: each
// material feature on its own, the four mipmapped min filters, the three glTF wrap modes,
// a mirrored-UV normal-mapped quad, vertex colours, texture transforms, alpha modes,
// punctual lights and cameras. Every scene has a perspective camera 0 looking at it from
// +z; tests render with it at 256x256 (tests/gpu/gltf_scene_test.cpp).
//
// `texel-test-scenes DIR` writes them all for a look (DIR/NAME/NAME.gltf).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "scenes/gltf_writer.hpp"

namespace texel::test_scenes {

struct TestScene {
    std::string name;
    std::string description;
    float exposure_ev = 0.0f;  // for the golden render
    std::function<Status(GltfWriter&)> build;
};

const std::vector<TestScene>& test_scenes();

// This process's peak resident size so far, in KiB (getrusage): tests that a hostile file
// does not make the loader take what it only claims read it before and after.
long peak_rss_kib();
const TestScene* find_test_scene(const std::string& name);

// Writes `scene` into root/NAME/ and returns the .gltf path.
Result<std::filesystem::path> write_test_scene(const TestScene& scene,
                                               const std::filesystem::path& root);

}  // namespace texel::test_scenes
