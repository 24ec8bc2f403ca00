#pragma once
// Hostile and broken glTF inputs (issue 16), generated at test time: every fault class the
// loader must refuse with one message naming the file and the element. The unit tests load
// each in process (and bound the memory it takes); the CLI tests run texel on each.

#include <filesystem>
#include <string>
#include <vector>

namespace texel::test_scenes {

struct HostileCase {
    std::string name;            // what is wrong, for test output
    std::filesystem::path file;  // the .gltf or .glb to load
    std::string message;         // a part of the error texel must give
    bool warning_only = false;   // loads, with `message` as a warning on stderr
};

// Writes every case into `folder` (created) and returns them.
std::vector<HostileCase> write_hostile_gltf_cases(const std::filesystem::path& folder);

}  // namespace texel::test_scenes
