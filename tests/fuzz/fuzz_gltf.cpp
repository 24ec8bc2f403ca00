// libFuzzer target: glTF JSON and the GLB container through the whole loader
// (scene::load_gltf: container and structure checks, tinygltf, accessors, images, nodes).
// The input is written to a file, as texel reads it; "glTF" at the start makes it a .glb.
// Beside it lies tex.png, so that image references in the seeds decode.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/log.hpp"
#include "fuzz_common.hpp"
#include "scene/gltf_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path dir = texel::fuzz::work_folder("gltf");
    static std::string sink;
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const auto file = dir / (glb ? "in.glb" : "in.gltf");
    texel::fuzz::write_file(file, data, size);
    texel::log::capture(&sink);  // warnings are not the fuzzer's output
    auto scene = texel::scene::load_gltf(file);
    texel::log::capture(nullptr);
    sink.clear();
    return 0;
}
