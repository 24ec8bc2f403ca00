#pragma once
// A scene's data on the GPU: vertex and index buffers per mesh, textures with mips and
// samplers, and one uniform block per material. Only what some instance uses goes up:
// meshes and materials no instance references, and textures no such material samples,
// are skipped.

#include <vulkan/vulkan.h>

#include <memory>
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
    std::optional<vk::Buffer> colors;    // only when the mesh has vertex colours and a lit or unlit variant reads them
    std::optional<vk::Buffer> uv1;       // only when some material draws the mesh with TEXCOORD_1
    std::uint32_t index_count = 0;
};

struct GpuTexture {
    std::shared_ptr<const vk::Texture> texture;  // shared by scene textures with one Texture::shared_key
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
    float emissive[4];
    float specular;
    float shininess;
    float metallic;
    float roughness;
    float normal_scale;
    float occlusion_strength;
    float alpha_cutoff;
    float pad;
    float uv_transform[2 * scene::kSlotCount][4];  // per slot two rows; row 0's w = coordinate set
};
static_assert(sizeof(MaterialUniforms) == 224);
MaterialUniforms material_uniforms(const scene::Material& material);

// The scene textures a draw with `features` samples (-1 where a slot is unused).
std::vector<int> sampled_textures(const scene::Material& material, std::uint32_t features);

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
