#include "render/view.hpp"

#include <algorithm>
#include <cmath>

#include "math/camera.hpp"

namespace texel::render {
namespace {

struct FaceAxes {
    glm::vec3 major;  // ma: the face's direction
    glm::vec3 s;      // sc: image x, left to right
    glm::vec3 t;      // tc: image y, top to bottom
};
constexpr FaceAxes kFaces[6] = {
    {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, -1, 0}},
    {{0, 1, 0}, {1, 0, 0}, {0, 0, 1}},   {{0, -1, 0}, {1, 0, 0}, {0, 0, -1}},
    {{0, 0, 1}, {1, 0, 0}, {0, -1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, -1, 0}},
};
constexpr const char* kFaceNames[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

}  // namespace

bool View::mirrored() const {
    const glm::mat4 vp = view_projection();
    // Rows x, y and z of the clip transform, without translation (glm is column-major).
    const glm::mat3 axes(glm::vec3(vp[0][0], vp[1][0], vp[2][0]),
                         glm::vec3(vp[0][1], vp[1][1], vp[2][1]),
                         glm::vec3(vp[0][2], vp[1][2], vp[2][2]));
    return glm::determinant(axes) < 0.0f;
}

float View::depth_of(glm::vec3 world) const {
    const glm::vec4 v = view * glm::vec4(world, 1.0f);
    // Depth grows with distance: a camera looks down -z (its projection's depth row
    // falls with z); a cube face looks down +z.
    return projection[2][2] > 0.0f ? v.z : -v.z;
}

View camera_view(const scene::Camera& camera, std::uint32_t width, std::uint32_t height,
                 VkSampleCountFlagBits samples) {
    View v;
    v.name = "camera";
    v.view = math::view_matrix(camera.pose);
    v.projection = camera.projection_matrix(static_cast<float>(width) / static_cast<float>(height));
    for (int column = 0; column < 4; ++column) {
        // Clip y negated: the picture's top row is the framebuffer's last (see view.hpp).
        v.projection[column][1] = -v.projection[column][1];
    }
    v.eye = camera.pose.eye;
    v.extent = {width, height};
    v.samples = samples;
    return v;
}

std::array<View, 6> cube_face_views(glm::vec3 centre, std::uint32_t size, float near_plane,
                                    float far_plane) {
    // Clip = (sc, tc, depth, ma) in face coordinates: x / w and y / w are the face's s and t
    // mapped to [-1, 1]; depth goes near -> 0, far -> 1.
    const float a = far_plane / (far_plane - near_plane);
    const float b = -far_plane * near_plane / (far_plane - near_plane);
    glm::mat4 projection(0.0f);
    projection[0][0] = 1.0f;
    projection[1][1] = 1.0f;
    projection[2][2] = a;
    projection[2][3] = 1.0f;
    projection[3][2] = b;
    std::array<View, 6> views;
    for (std::uint32_t i = 0; i < 6; ++i) {
        const FaceAxes& f = kFaces[i];
        glm::mat4 view(1.0f);
        for (int c = 0; c < 3; ++c) {
            view[c][0] = f.s[c];
            view[c][1] = f.t[c];
            view[c][2] = f.major[c];
        }
        view[3] = glm::vec4(-glm::dot(f.s, centre), -glm::dot(f.t, centre),
                            -glm::dot(f.major, centre), 1.0f);
        View& v = views[i];
        v.name = std::string("cube ") + kFaceNames[i];
        v.view = view;
        v.projection = projection;
        v.eye = centre;
        v.extent = {size, size};
    }
    return views;
}

const char* cube_face_name(std::uint32_t face) {
    return face < 6 ? kFaceNames[face] : "?";
}

LightUniforms light_uniforms(const scene::Light& light) {
    LightUniforms u{};
    const float len = glm::length(light.direction);
    const glm::vec3 dir =
        len > 0.0f && std::isfinite(len) ? light.direction / len : glm::vec3(0.0f, 1.0f, 0.0f);
    u.position = glm::vec4(light.position, static_cast<float>(light.type));
    u.direction = glm::vec4(dir, std::max(light.range, 0.0f));
    u.color = glm::vec4(light.color * light.intensity, 0.0f);
    if (light.type == scene::LightType::Spot) {
        // Outer within (0, pi/2], inner below it; the window never divides by zero.
        const float outer = std::clamp(light.outer_cone, 1e-4f, 1.5707963f);
        const float inner = std::clamp(light.inner_cone, 0.0f, outer);
        const float cos_outer = std::cos(outer);
        const float scale = 1.0f / std::max(std::cos(inner) - cos_outer, 1e-4f);
        u.cone = glm::vec4(scale, -cos_outer * scale, 0.0f, 0.0f);
    }
    return u;
}

FrameUniforms frame_uniforms(const View& view, const scene::Scene& scene) {
    FrameUniforms frame{};
    frame.view_proj = view.view_projection();
    frame.camera_position = glm::vec4(view.eye, 1.0f);
    frame.ambient = glm::vec4(scene.ambient, 0.0f);
    const std::size_t light_count = std::min(scene.lights.size(), scene::kMaxLights);
    frame.light_count = glm::ivec4(static_cast<int>(light_count), 0, 0, 0);
    for (std::size_t i = 0; i < light_count; ++i) {
        frame.lights[i] = light_uniforms(scene.lights[i]);
    }
    frame.inv_view_proj = glm::inverse(frame.view_proj);
    frame.world_to_eye = view.view;
    if (scene.environment_proxy) {
        frame.proxy_min = glm::vec4(scene.environment_proxy->min, 1.0f);
        frame.proxy_max = glm::vec4(scene.environment_proxy->max, 1.0f);
    }
    frame.capture = glm::vec4(scene.capture_point(), 1.0f);
    frame.extent = glm::vec4(static_cast<float>(view.extent.width),
                             static_cast<float>(view.extent.height), 0.0f, 0.0f);
    if (const scene::Projector* spot = scene.projector(scene::ProjectorKind::Spot)) {
        frame.projector_view_proj = spot->view_projection();
        frame.projector_position = glm::vec4(spot->position, spot->resolved_intensity());
    }
    if (const scene::Projector* omni = scene.projector(scene::ProjectorKind::Omni)) {
        frame.omni_position = glm::vec4(omni->position, omni->resolved_intensity());
    }
    frame.triplanar = glm::vec4(scene.triplanar, 0.0f, 0.0f, 0.0f);
    return frame;
}

}  // namespace texel::render
