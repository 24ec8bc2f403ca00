#include "math/camera.hpp"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace texel::math {

CameraPose orbit(const glm::vec3& target, float azimuth_deg, float elevation_deg, float distance) {
    const float az = glm::radians(azimuth_deg);
    const float el = glm::radians(std::clamp(elevation_deg, -89.9f, 89.9f));
    const glm::vec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    return {target + dir * distance, target, {0.0f, 1.0f, 0.0f}};
}

glm::mat4 view_matrix(const CameraPose& pose) {
    return glm::lookAtRH(pose.eye, pose.target, pose.up);
}

glm::mat4 perspective_vk(float fov_y_deg, float aspect, float near_plane, float far_plane) {
    glm::mat4 p = glm::perspectiveRH_ZO(glm::radians(fov_y_deg), aspect, near_plane, far_plane);
    p[1][1] = -p[1][1];
    return p;
}

glm::mat4 orthographic_vk(float xmag, float ymag, float near_plane, float far_plane) {
    glm::mat4 p = glm::orthoRH_ZO(-xmag, xmag, -ymag, ymag, near_plane, far_plane);
    p[1][1] = -p[1][1];
    return p;
}

float framing_distance(float radius, float fov_y_deg, float aspect) {
    const float half_y = glm::radians(fov_y_deg) * 0.5f;
    const float half_x = std::atan(std::tan(half_y) * aspect);
    const float half = std::min(half_x, half_y);
    return radius / std::sin(half);
}

}  // namespace texel::math
