// Hostile glTF input loaded in process (issue 16): each case is refused with a message
// naming the file and the element, and no case makes the loader take memory for what the
// file only claims (the process's peak resident size, which only grows, is read after
// each case).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/log.hpp"
#include "scene/gltf_loader.hpp"
#include "scenes/hostile_inputs.hpp"
#include "scenes/test_scenes.hpp"

namespace texel::scene {
namespace {

using test_scenes::peak_rss_kib;

TEST(GltfHostile, EveryCaseIsRefusedByNameWithinBoundedMemory) {
    const auto folder = std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "gltf_hostile";
    std::filesystem::remove_all(folder);
    const auto cases = test_scenes::write_hostile_gltf_cases(folder);
    ASSERT_GT(cases.size(), 60u);
    // The most one case may add to the peak: a triangle scene takes a few MiB; the cases
    // that once allocated what they claimed took 1-2.5 GiB.
    constexpr long kMaxGrowthKib = 64 * 1024;
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        const long before = peak_rss_kib();
        std::string warnings;
        log::capture(&warnings);
        auto scene = load_gltf(c.file);
        log::capture(nullptr);
        EXPECT_LE(peak_rss_kib() - before, kMaxGrowthKib) << "peak memory grew";
        if (c.warning_only) {
            ASSERT_TRUE(scene) << scene.error().message;
            EXPECT_NE(warnings.find(c.message), std::string::npos) << "warnings: " << warnings;
            continue;
        }
        ASSERT_FALSE(scene) << "loaded";
        const std::string& m = scene.error().message;
        EXPECT_NE(m.find(c.message), std::string::npos) << m;
        EXPECT_NE(m.find(c.file.filename().string()), std::string::npos)
            << "the message does not name the file: " << m;
        EXPECT_EQ(m.find('\n'), std::string::npos) << "one line: " << m;
    }
}

}  // namespace
}  // namespace texel::scene
