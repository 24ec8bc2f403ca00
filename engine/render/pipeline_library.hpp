#pragma once
// Pipelines keyed by everything that makes them differ, kept for the life of the library
// (one per Renderer: every render, view and job in a process reuses them).

#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "core/result.hpp"
#include "render/material_features.hpp"
#include "vk/handle.hpp"

namespace texel::render {

// Plain, padding-free, hashed and compared as bytes. `program` identifies the shader
// modules (program_id of their files and defines); the rest is fixed-function state.
struct PipelineKey {
    std::uint64_t program = 0;
    ShaderVariant variant;           // the scene pipelines' shader variant
    std::uint32_t stages = 0;        // VkShaderStageFlags, tessellation included
    std::uint32_t vertex_input = 0;  // PipelineKey::kNoVertices or kSceneVertices
    std::uint32_t topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    std::uint32_t patch_control_points = 0;
    std::uint32_t color_format = VK_FORMAT_UNDEFINED;
    std::uint32_t depth_format = VK_FORMAT_UNDEFINED;
    std::uint32_t samples = VK_SAMPLE_COUNT_1_BIT;
    std::uint32_t depth_compare = VK_COMPARE_OP_LESS;
    std::uint32_t depth_test = 1;
    std::uint32_t depth_write = 1;
    std::uint32_t cull = VK_CULL_MODE_BACK_BIT;  // the default; scene draws set it per draw
    std::uint32_t blend = 0;                     // 0 none, 1 "over"
    std::uint32_t polygon_mode = VK_POLYGON_MODE_FILL;
    std::uint32_t reserved = 0;  // keeps the size a multiple of 8 (no tail padding)

    static constexpr std::uint32_t kNoVertices = 0;
    static constexpr std::uint32_t kSceneVertices = 1;  // scene::Vertex + optional streams

    bool operator==(const PipelineKey&) const = default;
};
static_assert(std::has_unique_object_representations_v<PipelineKey>,
              "PipelineKey is hashed as bytes: no padding");

// The shader files and defines of a program, as one number for PipelineKey::program.
struct ShaderStageSource {
    std::string file;
    std::vector<std::pair<std::string, std::string>> defines;
};
std::uint64_t program_id(const std::vector<ShaderStageSource>& stages);

struct PipelineEntry {
    std::vector<vk::UniqueDescriptorSetLayout> set_layouts;  // set 0, 1, ...
    vk::UniquePipelineLayout layout;
    vk::UniquePipeline pipeline;
};

class PipelineLibrary {
public:
    // The pipeline for `key`, made by `build` the first time it is asked for.
    Result<const PipelineEntry*> get(const PipelineKey& key,
                                     const std::function<Result<PipelineEntry>()>& build);
    std::uint32_t built() const { return m_built; }
    std::uint32_t size() const { return static_cast<std::uint32_t>(m_entries.size()); }

private:
    struct KeyHash {
        std::size_t operator()(const PipelineKey& key) const;
    };
    std::unordered_map<PipelineKey, std::unique_ptr<PipelineEntry>, KeyHash> m_entries;
    std::uint32_t m_built = 0;
};

}  // namespace texel::render
