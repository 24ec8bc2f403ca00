#pragma once
// A view: what one camera needs to render the scene. The main camera is a view; so is each
// face of a cube map rendered from a probe. Each view gets its own frame uniform block
// (FrameUniforms, bound at a dynamic offset).

#include <vulkan/vulkan.h>

#include <array>
#include <string>

#include <glm/glm.hpp>

#include "render/render_target.hpp"
#include "scene/scene.hpp"

namespace texel::render {

struct View {
    std::string name;
    glm::mat4 view{1.0f};        // world -> view
    glm::mat4 projection{1.0f};  // view -> Vulkan clip space
    glm::vec3 eye{0.0f};
    VkExtent2D extent{1, 1};
    VkFormat color_format = kHdrFormat;
    VkFormat depth_format = kDepthFormat;
    VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;

    glm::mat4 view_projection() const { return projection * view; }
    // True when the view maps the world mirrored: its clip-space x, y and z axes form a
    // left-handed frame (cube faces do), so front faces wind the other way on screen.
    bool mirrored() const;
    // How far in front of the view a world point is, along its direction of sight.
    float depth_of(glm::vec3 world) const;
};

// The scene camera as a view of a width x height target, drawn bottom row first (GL's
// window convention: clip y up is framebuffer y up) so that its multisampled edges
// cover the samples OpenGL and WebGL renderers cover. Vulkan's standard 4x pattern,
// mirrored top to bottom, is the pattern those renderers show in their upright images;
// the Khronos glTF Sample Renderer and three.js draw through it. Whoever reads the target
// reads its rows in reverse (the tonemap pass, the HDR readback). The view is mirrored()
// in clip space.
View camera_view(const scene::Camera& camera, std::uint32_t width, std::uint32_t height,
                 VkSampleCountFlagBits samples);

// The six faces of a cube map seen from `centre`, in Vulkan's layer order +X, -X, +Y, -Y,
// +Z, -Z. Face i's image has the axes Vulkan's cube sampling gives it (Vulkan spec,
// "Cube Map Face Selection"): direction d lands on face i at s = (sc / |ma| + 1) / 2
// (left to right), t = (tc / |ma| + 1) / 2 (top to bottom), with (ma, sc, tc) =
// (+x, -z, -y), (-x, +z, -y), (+y, +x, +z), (-y, +x, -z), (+z, +x, -y), (-z, -x, -y).
std::array<View, 6> cube_face_views(glm::vec3 centre, std::uint32_t size, float near_plane,
                                    float far_plane);
// "+X", "-X", ... in layer order.
const char* cube_face_name(std::uint32_t face);

// std140 layout of the Frame block in shaders/include/frame.glsl.
struct LightUniforms {
    glm::vec4 position;   // xyz, w = type (0 directional, 1 point, 2 spot)
    glm::vec4 direction;  // xyz towards the light, normalised; w = range (0 = unlimited)
    glm::vec4 color;      // rgb * intensity
    glm::vec4 cone;       // spot: x = 1 / (cos inner - cos outer), y = -cos outer * x
};
struct FrameUniforms {
    glm::mat4 view_proj;
    glm::vec4 camera_position;
    glm::vec4 ambient;
    glm::ivec4 light_count;
    LightUniforms lights[scene::kMaxLights];
    glm::mat4 inv_view_proj;
    glm::mat4 world_to_eye;
    glm::vec4 proxy_min;  // w = 1: the scene has a box proxy
    glm::vec4 proxy_max;
    glm::vec4 capture;
    glm::vec4 extent;
    glm::mat4 projector_view_proj;  // the slide projector's world -> clip
    glm::vec4 projector_position;   // xyz, w = intensity
    glm::vec4 omni_position;        // xyz, w = intensity
    glm::vec4 triplanar;            // x: the blend sharpness (scene::Scene::triplanar)
};
static_assert(sizeof(FrameUniforms) == 112 + 64 * scene::kMaxLights + 128 + 64 + 112);

LightUniforms light_uniforms(const scene::Light& light);
// The view's matrices and eye with the scene's ambient light and first kMaxLights lights,
// and the scene's environment proxy and capture point.
FrameUniforms frame_uniforms(const View& view, const scene::Scene& scene);

}  // namespace texel::render
