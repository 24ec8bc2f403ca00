#pragma once
// Samplers, created once per distinct state and shared.

#include <vulkan/vulkan.h>

#include <cstdint>
#include <type_traits>
#include <unordered_map>

#include "core/result.hpp"
#include "vk/handle.hpp"

namespace texel::vk {

class Context;

// The complete sampler state, laid out with no padding so it hashes as bytes.
struct SamplerKey {
    VkFilter mag_filter = VK_FILTER_LINEAR;
    VkFilter min_filter = VK_FILTER_LINEAR;
    VkSamplerMipmapMode mipmap_mode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
    VkSamplerAddressMode address_u = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VkSamplerAddressMode address_v = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VkSamplerAddressMode address_w = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    VkBorderColor border = VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
    float mip_lod_bias = 0.0f;
    float max_anisotropy = 1.0f;  // 1 = off; clamped to the device limit at creation
    float min_lod = 0.0f;
    float max_lod = VK_LOD_CLAMP_NONE;
    float custom_border[4] = {0, 0, 0, 0};  // border == VK_BORDER_COLOR_FLOAT_CUSTOM_EXT only
    // Cube maps filtered face by face, each face clamped at its edges
    // (VK_EXT_non_seamless_cube_map), instead of across the seams.
    VkBool32 non_seamless_cube = VK_FALSE;

    bool operator==(const SamplerKey&) const = default;
};
static_assert(std::has_unique_object_representations_v<VkFilter>);
static_assert(sizeof(SamplerKey) == 16 * 4, "SamplerKey must have no padding");

struct SamplerKeyHash {
    std::size_t operator()(const SamplerKey& key) const;
};

class SamplerCache {
public:
    explicit SamplerCache(Context& ctx) : m_ctx(&ctx) {}
    // The sampler for `key`, created on first use. Anisotropy above 1 is used only when
    // the device feature is on, and clamped to maxSamplerAnisotropy. A custom border colour
    // MIRROR_CLAMP_TO_EDGE or non-seamless cube filtering on a device without them is an
    // Unsupported error.
    Result<VkSampler> get(const SamplerKey& key);
    std::size_t size() const { return m_samplers.size(); }

private:
    Context* m_ctx;
    std::unordered_map<SamplerKey, UniqueSampler, SamplerKeyHash> m_samplers;
};

}  // namespace texel::vk
