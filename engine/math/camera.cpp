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
    const glm::vec3 d = pose.target - pose.eye;
    const float scale = std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    if (!(scale > 0.0f) || !std::isfinite(scale)) {
        return glm::lookAtRH(pose.eye, pose.target, pose.up);  // no direction to look along
    }
    // The direction at unit scale: squaring 1e19-unit distances overflows float.
    const glm::vec3 f = glm::normalize(d / scale);
    glm::vec3 up = pose.up;
    const float up_len = glm::length(up);
    if (!(up_len > 0.0f) || glm::length(glm::cross(f, up / up_len)) < 1e-6f) {
        // Up along the view direction (looking straight down or up): the world axis least
        // aligned with the view is up instead, so the image is never blank.
        const glm::vec3 a = glm::abs(f);
        up = a.x <= a.y && a.x <= a.z ? glm::vec3(1, 0, 0)
                                      : (a.y <= a.z ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, -1));
    } else if (scale <= 1e18f) {
        return glm::lookAtRH(pose.eye, pose.target, pose.up);  // the usual case, unchanged
    }
    // The rotation from the unit-scale direction, the translation from the eye itself.
    glm::mat4 v = glm::lookAtRH(glm::vec3(0.0f), f, up);
    const glm::mat3 r(v);
    v[3] = glm::vec4(-(r * pose.eye), 1.0f);
    return v;
}

glm::mat4 perspective_vk(float fov_y_deg, float aspect, float near_plane, float far_plane) {
    glm::mat4 p = glm::perspectiveRH_ZO(glm::radians(fov_y_deg), aspect, near_plane, far_plane);
    p[1][1] = -p[1][1];
    if (!std::isfinite(p[3][2])) {
        // far * near overflows float beyond about 1e19 units: the same term, divided first.
        p[3][2] = -far_plane * (near_plane / (far_plane - near_plane));
    }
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
