#include "gpu/golden.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "image/image_io.hpp"

namespace texel::test {
namespace fs = std::filesystem;

namespace {
bool g_update = false;
}

void set_update_goldens(bool update) {
    g_update = update;
}

bool update_goldens() {
    const char* env = std::getenv("TEXEL_UPDATE_GOLDENS");
    return g_update || (env && std::string(env) == "1");
}

void expect_image_matches(const image::Image& actual, const std::string& suite_and_name,
                          const image::DiffTolerance& tolerance) {
    ASSERT_EQ(actual.type(), image::PixelType::U8) << "goldens are 8-bit";
    const image::Image rgb =
        actual.channels() == 3 ? actual : actual.converted(image::PixelType::U8, 3);
    const fs::path golden = fs::path(TEXEL_GOLDEN_DIR) / (suite_and_name + ".png");

    if (update_goldens()) {
        fs::create_directories(golden.parent_path());
        const Status s = image::save_image(golden, rgb);
        ASSERT_TRUE(s.ok()) << s.error().message;
        std::printf("[golden] updated %s: look at it before committing\n", golden.c_str());
        return;
    }
    auto expected = image::load_image(golden);
    ASSERT_TRUE(expected.ok())
        << expected.error().message
        << "\n(render it with --update-goldens or TEXEL_UPDATE_GOLDENS=1, then look at it)";
    const image::Image expected_rgb =
        expected->channels() == 3 ? *expected : expected->converted(image::PixelType::U8, 3);
    auto diff = image::compare_images(rgb, expected_rgb, tolerance);
    ASSERT_TRUE(diff.ok()) << suite_and_name << ": " << diff.error().message;
    if (diff->passed) {
        return;
    }
    const fs::path out_dir =
        fs::path(TEXEL_TEST_OUTPUT_DIR) / fs::path(suite_and_name).parent_path();
    fs::create_directories(out_dir);
    const std::string stem = fs::path(suite_and_name).filename().string();
    const fs::path actual_path = out_dir / (stem + ".actual.png");
    const fs::path diff_path = out_dir / (stem + ".diff.png");
    (void)image::save_image(actual_path, rgb);
    (void)image::save_image(diff_path, image::difference_image(rgb, expected_rgb));
    ADD_FAILURE() << "image " << suite_and_name << " differs from " << golden.string()
                  << ":\n  max abs " << diff->max_abs * 255.0 << "/255 at (" << diff->max_x << ", "
                  << diff->max_y << "), RMSE " << diff->rmse * 255.0 << "/255, PSNR " << diff->psnr
                  << " dB\n  " << diff->failing_pixels << " pixels (" << diff->fail_fraction * 100.0
                  << "%) above " << tolerance.max_abs * 255.0 << "/255; allowed "
                  << tolerance.max_fail_fraction * 100.0 << "%\n  actual: " << actual_path.string()
                  << "\n  diff:   " << diff_path.string();
}

}  // namespace texel::test
