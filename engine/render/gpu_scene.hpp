#pragma once
// A scene's data on the GPU: vertex and index buffers per mesh, textures with mips and
// samplers, and one uniform block per material. Only what some instance uses goes up:
// meshes and materials no instance references, and textures no such material samples,
// are skipped.

#include <vulkan/vulkan.h>

#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/render_stats.hpp"
#include "scene/scene.hpp"
#include "vk/buffer.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::render {

struct GpuMesh {
    vk::Buffer vertices;
    vk::Buffer indices;
    std::optional<vk::Buffer> tangents;  // only when a normal-mapped material draws the mesh
    std::uint32_t index_count = 0;
};

struct GpuTexture {
    vk::Texture texture;
    VkSampler sampler = VK_NULL_HANDLE;  // owned by the SamplerCache
    std::optional<vk::Buffer> ripmap_table;  // rip-map textures: the level table (shaders/include/ripmap.glsl)
};

// std140 layout of the Ripmap block in shaders/include/ripmap.glsl.
inline constexpr std::uint32_t kMaxRipLevels = 13;
struct RipmapUniforms {
    std::int32_t info[4];
    float sizes[4];
    float rects[kMaxRipLevels * kMaxRipLevels][4];
};

// std140 layout of the Material block in shaders/include/material.glsl.
struct MaterialUniforms {
    float base_color[4];
    float specular;
    float shininess;
    float metallic;
    float roughness;
    float normal_scale;
    float pad[3];
};
static_assert(sizeof(MaterialUniforms) == 48);

struct GpuScene {
    std::vector<std::optional<GpuMesh>> meshes;        // indexed like Scene::meshes
    std::vector<std::optional<GpuTexture>> textures;   // indexed like Scene::textures
    vk::Buffer material_uniforms;                      // one aligned block per material
    VkDeviceSize material_stride = 0;
    std::uint64_t texture_bytes = 0;
    std::uint64_t texture_base_bytes = 0;
    std::uint64_t buffer_bytes = 0;
    std::uint32_t texture_count = 0;
    std::string mip_paths;
    std::vector<TextureStats> texture_list;
    double mesh_upload_ms = 0.0;     // wall time, vertex + index buffers
    double texture_upload_ms = 0.0;  // wall time, textures including mips
    double mip_gpu_ms = 0.0;         // GPU time of blit mip chains (sum)

    static Result<GpuScene> upload(vk::Context& ctx, vk::SamplerCache& samplers, const scene::Scene& scene);
};

vk::SamplerKey sampler_key(const scene::Sampler& sampler);

}  // namespace texel::render
