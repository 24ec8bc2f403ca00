#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "math/camera.hpp"

namespace texel::math {
namespace {

glm::vec3 project(const glm::mat4& m, glm::vec3 p) {
    const glm::vec4 c = m * glm::vec4(p, 1.0f);
    return glm::vec3(c) / c.w;
}

TEST(Camera, PerspectiveMapsNearToZeroFarToOneAndFlipsY) {
    const glm::mat4 p = perspective_vk(60.0f, 1.0f, 0.5f, 50.0f);
    EXPECT_NEAR(project(p, {0, 0, -0.5f}).z, 0.0f, 1e-6f);
    EXPECT_NEAR(project(p, {0, 0, -50.0f}).z, 1.0f, 1e-5f);
    // World +y is up in the image: Vulkan clip y points down, so it becomes negative.
    EXPECT_LT(project(p, {0, 1, -5.0f}).y, 0.0f);
    EXPECT_GT(project(p, {1, 0, -5.0f}).x, 0.0f);
    // The top edge of the frustum lands on y = -1.
    const float top = 5.0f * std::tan(glm::radians(30.0f));
    EXPECT_NEAR(project(p, {0, top, -5.0f}).y, -1.0f, 1e-5f);
}

TEST(Camera, OrbitPlacesEyeAtDistance) {
    const CameraPose pose = orbit({1, 2, 3}, 90.0f, 0.0f, 4.0f);
    EXPECT_NEAR(pose.eye.x, 5.0f, 1e-5f);
    EXPECT_NEAR(pose.eye.y, 2.0f, 1e-5f);
    EXPECT_NEAR(pose.eye.z, 3.0f, 1e-5f);
    EXPECT_NEAR(glm::length(pose.eye - pose.target), 4.0f, 1e-5f);
}

TEST(Camera, OrbitAtThePoleStaysFinite) {
    // Elevation 90 would make the view direction parallel to up; it is clamped.
    const glm::mat4 v = view_matrix(orbit({0, 0, 0}, 0.0f, 90.0f, 2.0f));
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            EXPECT_TRUE(std::isfinite(v[c][r]));
        }
    }
}

TEST(Camera, ViewMatrixLooksDownMinusZ) {
    const CameraPose pose{{0, 0, 5}, {0, 0, 0}, {0, 1, 0}};
    const glm::vec3 target_in_view = glm::vec3(view_matrix(pose) * glm::vec4(0, 0, 0, 1));
    EXPECT_NEAR(target_in_view.z, -5.0f, 1e-5f);
}

TEST(Camera, FramingDistanceFitsTheSphere) {
    const float d = framing_distance(1.0f, 90.0f, 1.0f);
    EXPECT_NEAR(d, std::sqrt(2.0f), 1e-5f);  // sin(45 deg) = 1/sqrt(2)
    // A narrow image is limited by its horizontal field of view.
    EXPECT_GT(framing_distance(1.0f, 90.0f, 0.5f), d);
}

}  // namespace
}  // namespace texel::math

namespace texel::math {
namespace {

bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) {
                return false;
            }
        }
    }
    return true;
}

// Looking straight down with +y up made lookAt's frame degenerate (a blank image): another
// up is chosen, and the target still lies ahead on the view axis.
TEST(Camera, UpAlongTheViewDirectionStillGivesAView) {
    const CameraPose down{{0.0f, 5.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    const glm::mat4 v = view_matrix(down);
    ASSERT_TRUE(finite(v));
    const glm::vec4 target = v * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
    EXPECT_NEAR(target.x, 0.0f, 1e-5f);
    EXPECT_NEAR(target.y, 0.0f, 1e-5f);
    EXPECT_NEAR(target.z, -5.0f, 1e-5f);
    // An ordinary pose is exactly glm's.
    const CameraPose side{{0.0f, 1.0f, 5.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    EXPECT_EQ(view_matrix(side), glm::lookAtRH(side.eye, side.target, side.up));
}

// Scenes around 1e19 units: squaring their distances (normalize, far * near) overflowed
// float and the picture came out blank.
TEST(Camera, ViewAndProjectionStayFiniteAt1e19Units) {
    const CameraPose far_away{{0.0f, 0.0f, 3e19f}, {0.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    const glm::mat4 v = view_matrix(far_away);
    ASSERT_TRUE(finite(v));
    EXPECT_NEAR((v * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)).z / 3e19f, -1.0f, 1e-6f);
    const glm::mat4 p = perspective_vk(45.0f, 1.0f, 1e19f, 7e19f);
    ASSERT_TRUE(finite(p));
    // The near plane maps to depth 0 and the far plane to 1.
    const glm::vec4 n = p * glm::vec4(0.0f, 0.0f, -1e19f, 1.0f);
    const glm::vec4 f = p * glm::vec4(0.0f, 0.0f, -7e19f, 1.0f);
    EXPECT_NEAR(n.z / n.w, 0.0f, 1e-5f);
    EXPECT_NEAR(f.z / f.w, 1.0f, 1e-5f);
}

}  // namespace
}  // namespace texel::math
