#pragma once
// The fixture of the tests that render the project's own glTF test scenes
// (tests/scenes): gltf_scene_test.cpp and material_test.cpp.
#include <filesystem>
#include <functional>
#include <string>

#include "gpu/gpu_fixture.hpp"
#include "scene/gltf_loader.hpp"
#include "scenes/test_scenes.hpp"

namespace texel::test {

class GltfScene : public GpuTest {
protected:
    // Writes, loads and renders a test scene with camera `camera`.
    // `adjust` changes the settings last (MSAA, light cubes, ...).
    render::RenderResult render(
        const std::string& name, int camera = 0, bool ibl = false,
        const std::function<void(render::RenderSettings&)>& adjust = nullptr) {
        const test_scenes::TestScene* ts = test_scenes::find_test_scene(name);
        EXPECT_NE(ts, nullptr) << name;
        if (!ts) {
            return {};
        }
        // One folder per test: ctest runs tests in parallel processes.
        auto path = test_scenes::write_test_scene(
            *ts, std::filesystem::path(TEXEL_TEST_OUTPUT_DIR) / "gltf_scenes" /
                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
        EXPECT_TRUE(path.ok()) << path.error().message;
        auto loaded = scene::load_gltf(*path);
        EXPECT_TRUE(loaded.ok()) << loaded.error().message;
        if (!loaded) {
            return {};
        }
        m_scene = std::move(*loaded);
        EXPECT_LT(camera, static_cast<int>(m_scene.cameras.size()));
        m_scene.camera = m_scene.cameras.at(camera);
        render::RenderSettings settings = settings_256();
        settings.exposure_ev = ts->exposure_ev;
        settings.ibl.enabled = ibl;
        if (adjust) {
            adjust(settings);
        }
        auto r = m_renderer->render(m_scene, settings);
        EXPECT_TRUE(r.ok()) << r.error().message;
        if (!r) {
            return {};
        }
        expect_finite(r->hdr);
        return std::move(*r);
    }

    // Pixel of world point p through the scene's camera.
    glm::vec2 pixel(glm::vec3 p) const { return project_to_pixel(m_scene.camera, 256, 256, p); }

    glm::vec3 hdr_at(const render::RenderResult& r, glm::vec3 p) const {
        const glm::vec2 q = glm::clamp(pixel(p), glm::vec2(0.0f), glm::vec2(255.0f));
        EXPECT_EQ(q, pixel(p)) << "the point lies outside the image";
        const auto x = static_cast<std::uint32_t>(q.x), y = static_cast<std::uint32_t>(q.y);
        return {r.hdr.get(x, y, 0), r.hdr.get(x, y, 1), r.hdr.get(x, y, 2)};
    }

    scene::Scene m_scene;
};

inline float luminance(glm::vec3 c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

}  // namespace texel::test
