// texel-test-scenes DIR: writes every project test scene (tests/scenes/test_scenes.hpp)
// into DIR/NAME/NAME.gltf and prints what each one tests.
#include <cstdio>
#include <filesystem>

#include "scenes/test_scenes.hpp"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: texel-test-scenes DIR\n");
        return 2;
    }
    for (const auto& scene : texel::test_scenes::test_scenes()) {
        auto path = texel::test_scenes::write_test_scene(scene, argv[1]);
        if (!path) {
            std::fprintf(stderr, "texel-test-scenes: %s\n", path.error().message.c_str());
            return 1;
        }
        std::printf("%s: %s\n", path->string().c_str(), scene.description.c_str());
    }
    return 0;
}
