#pragma once
// A scene's data on the GPU: vertex and index buffers per mesh, textures with mips and
// samplers, and one uniform block per material. Only what some instance uses goes up:
// meshes and materials no instance references, and textures no such material samples,
// are skipped.

#include <vulkan/vulkan.h>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "render/material_features.hpp"
#include "render/render_stats.hpp"
#include "scene/scene.hpp"
#include "vk/buffer.hpp"
#include "vk/sampler.hpp"
#include "vk/texture.hpp"

namespace texel::render {

inline constexpr std::size_t kVertexStreamCount = 3;  // kVertexStreams below

struct GpuMesh {
    vk::Buffer vertices;
    vk::Buffer indices;
    // The optional streams, indexed like kVertexStreams; each only when a drawn variant
    // reads it (tangents for normal maps, vertex colours, TEXCOORD_1).
    std::array<std::optional<vk::Buffer>, kVertexStreamCount> streams;
    // Two floats per vertex for displaced draws (scene::displacement_weights).
    std::optional<vk::Buffer> displacement_weights;
    std::uint32_t index_count = 0;
    // Triplanar draws: the box fitted around the mesh (math::TwoPartMapping's), as its
    // centre and the inverse of its half extents, which the draw's push constants carry.
    glm::vec3 box_centre{0.0f};
    glm::vec3 box_inverse_half{1.0f};
};

// The optional per-vertex streams of shaders/basic/lit.vert, in one table: the upload, the
// pipelines' vertex input and the draws all read it. Binding 0 is scene::Vertex.
struct VertexStream {
    FeatureMask feature;  // a draw with any of these features reads the stream
    std::uint32_t binding;
    std::uint32_t location;
    std::uint32_t stride;
    VkFormat format;
    const char* what;  // for messages: "tangent (for its normal-mapped material)"
    // The mesh's values: their address and count (one per vertex when present).
    std::pair<const void*, std::size_t> (*values)(const scene::Mesh&);
};
extern const VertexStream kVertexStreams[kVertexStreamCount];

struct GpuTexture {
    std::shared_ptr<const vk::Texture>
        texture;                         // shared by scene textures with one Texture::shared_key
    VkSampler sampler = VK_NULL_HANDLE;  // owned by the SamplerCache
    int ripmap_table = -1;  // rip-map textures: index of the level table in GpuScene::ripmap_tables
};

// std430 layout of RipTable in shaders/include/ripmap.glsl: 15 levels per axis cover
// sides up to 16384 texels.
inline constexpr std::uint32_t kMaxRipLevels = 15;
struct RipTable {
    std::int32_t info[4];  // levels in s, levels in t, ratio limit, unused
    std::int32_t wrap[4];  // wrap mode along s and t (kRip* in ripmap.glsl)
    float sizes[4];        // atlas width, height, base width, height
    float rects[kMaxRipLevels * kMaxRipLevels][4];
};
static_assert(sizeof(RipTable) == 48 + 16 * kMaxRipLevels * kMaxRipLevels);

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
    float chrome;  // environment mirror factor
    // Per slot two rows; row 0's w = coordinate set, row 1's w = rip-map table index.
    float uv_transform[2 * scene::kSlotCount][4];
    // Per slot: the footprint filter's most taps (0: the slot's sampler alone), in whole
    // vec4s (material.glsl sizes it the same way from TEXEL_SLOT_COUNT).
    float footprint_taps[4 * ((scene::kSlotCount + 3) / 4)];
    // Surface detail: height scale (world units), parallax min and max steps, relief
    // refinement steps.
    float surface[4];
    // Two vec4s per material module (scene::MaterialModule::params, row order).
    scene::ModuleParams modules[scene::kMaterialModuleCount];
};
static_assert(sizeof(MaterialUniforms) % 16 == 0, "std140: the block is whole vec4s");
// `ripmap_table(texture index)` gives a texture's rip-map table index (or -1); `textures`
// are the scene's (for each slot's footprint tap count).
MaterialUniforms material_uniforms(const scene::Material& material,
                                   const std::vector<scene::Texture>& textures,
                                   const std::function<int(int)>& ripmap_table);

// The scene textures a draw with `features` samples (-1 where a slot is unused).
std::vector<int> sampled_textures(const scene::Material& material, const ShaderVariant& features);

struct GpuScene {
    std::vector<std::optional<GpuMesh>> meshes;       // indexed like Scene::meshes
    std::vector<std::optional<GpuTexture>> textures;  // indexed like Scene::textures
    vk::Buffer material_uniforms;                     // one aligned block per material
    std::optional<vk::Buffer>
        ripmap_tables;  // storage buffer of RipTable, when any texture is a rip-map
    VkDeviceSize material_stride = 0;
    std::uint64_t texture_bytes = 0;
    std::uint64_t texture_base_bytes = 0;
    std::uint64_t buffer_bytes = 0;
    std::uint32_t texture_count = 0;
    std::string mip_paths;
    std::vector<TextureStats> texture_list;
    std::vector<std::string> sampler_list;  // per texture used: describe_sampler
    // Wall times: staging the vertex and index buffers; staging the textures, their CPU mips
    // and transcodes included; and the batch's submits (copies, blits).
    double mesh_upload_ms = 0.0;
    double texture_upload_ms = 0.0;
    double upload_submit_ms = 0.0;
    std::uint32_t upload_submits = 0;
    double mip_gpu_ms = 0.0;  // GPU time of blit mip chains (sum)

    // `default_anisotropy` applies to samplers with Sampler::default_filter.
    static Result<GpuScene> upload(vk::Context& ctx, vk::SamplerCache& samplers,
                                   const scene::Scene& scene, float default_anisotropy);
};

// The Vulkan sampler state for `sampler`. A sampler without mipmaps (MipFilter::None) gets
// maxLod 0.25 with NEAREST mip selection: level 0 is always read, and a minified footprint
// (lambda > 0) still selects the minification filter. (maxLod 0 would clamp lambda to 0,
// where Vulkan picks the magnification filter everywhere.)
vk::SamplerKey sampler_key(const scene::Sampler& sampler, float default_anisotropy);

// "linear/linear/linear-mip, repeat/clamp-to-edge, anisotropy 16 (default)": what a
// sampler got, for --stats.
std::string describe_sampler(const scene::Sampler& sampler, float default_anisotropy,
                             float device_max_anisotropy);

}  // namespace texel::render
