#pragma once
// Camera matrices for Vulkan conventions: right-handed world, clip-space y pointing down,
// depth 0 (near) .. 1 (far). Angles in degrees at the API, radians inside.

#include <glm/glm.hpp>

namespace texel::math {

struct CameraPose {
    glm::vec3 eye{0.0f, 0.0f, 3.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
};

// A pose on a sphere of `distance` around `target`: azimuth about +y from +z toward +x,
// elevation up from the xz-plane. Elevation is clamped to (-89.9, 89.9) so the view
// direction never becomes parallel to `up`.
CameraPose orbit(const glm::vec3& target, float azimuth_deg, float elevation_deg, float distance);

glm::mat4 view_matrix(const CameraPose& pose);

// Perspective projection with vertical field of view `fov_y_deg`; y is flipped so that
// world +y is image-up in Vulkan's y-down clip space. Depth maps near -> 0, far -> 1.
glm::mat4 perspective_vk(float fov_y_deg, float aspect, float near_plane, float far_plane);

// Orthographic projection showing [-xmag, xmag] x [-ymag, ymag] of view space, y flipped
// like perspective_vk, depth near -> 0, far -> 1.
glm::mat4 orthographic_vk(float xmag, float ymag, float near_plane, float far_plane);

// The distance at which a sphere of `radius` fills a vertical field of view `fov_y_deg`
// (and the horizontal one given by `aspect`).
float framing_distance(float radius, float fov_y_deg, float aspect);

}  // namespace texel::math
