// texel-test-scenes DIR: writes every project test scene (tests/scenes/test_scenes.hpp)
// into DIR/NAME/NAME.gltf and prints what each one tests. With --hostile, the hostile glTF
// cases instead (tests/scenes/hostile_inputs.hpp).
#include <cstdio>
#include <filesystem>
#include <string>

#include "scenes/hostile_inputs.hpp"
#include "scenes/test_scenes.hpp"

int main(int argc, char** argv) {
    if (argc == 3 && std::string(argv[1]) == "--hostile") {
        // The hostile glTF cases (tests/scenes/hostile_inputs.hpp): file, then what texel
        // must say, tab-separated.
        for (const auto& c : texel::test_scenes::write_hostile_gltf_cases(argv[2])) {
            std::printf("%s\t%s\t%s\n", c.file.string().c_str(),
                        c.warning_only ? "warns" : "refuses", c.message.c_str());
        }
        return 0;
    }
    if (argc != 2) {
        std::fprintf(stderr, "usage: texel-test-scenes DIR | --hostile DIR\n");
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
