#include "gpu/cli_fixture.hpp"

#include <sstream>

#include "scenes/test_scenes.hpp"

namespace texel::test {

std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

fs::path write_scene(const fs::path& m_dir, const std::string& name) {
    auto path = test_scenes::write_test_scene(
        *test_scenes::find_test_scene(name),
        m_dir.parent_path() / ("scenes_" + m_dir.filename().string()));
    EXPECT_TRUE(path.ok()) << path.error().message;
    return *path;
}

}  // namespace texel::test
