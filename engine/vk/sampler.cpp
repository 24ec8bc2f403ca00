#include "vk/sampler.hpp"

#include <algorithm>
#include <cstring>

#include "core/hash.hpp"
#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::vk {

std::size_t SamplerKeyHash::operator()(const SamplerKey& key) const {
    // Floats are hashed as bytes: -0.0 and 0.0 hash differently, which only costs a
    // duplicate sampler, never a wrong one (operator== compares values).
    return static_cast<std::size_t>(hash_bytes(&key, sizeof key));
}

Result<VkSampler> SamplerCache::get(const SamplerKey& key) {
    if (auto it = m_samplers.find(key); it != m_samplers.end()) {
        return it->second.get();
    }
    const EnabledFeatures& features = m_ctx->features();
    VkSamplerCreateInfo info{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
    info.magFilter = key.mag_filter;
    info.minFilter = key.min_filter;
    info.mipmapMode = key.mipmap_mode;
    info.addressModeU = key.address_u;
    info.addressModeV = key.address_v;
    info.addressModeW = key.address_w;
    info.mipLodBias = key.mip_lod_bias;
    info.anisotropyEnable = features.sampler_anisotropy && key.max_anisotropy > 1.0f;
    info.maxAnisotropy =
        info.anisotropyEnable ? std::min(key.max_anisotropy, features.max_anisotropy) : 1.0f;
    info.minLod = key.min_lod;
    info.maxLod = key.max_lod;
    info.borderColor = key.border;
    for (VkSamplerAddressMode mode : {key.address_u, key.address_v, key.address_w}) {
        if (mode == VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE &&
            !features.sampler_mirror_clamp_to_edge) {
            return make_error(
                ErrorCode::Unsupported,
                "sampler: MIRROR_CLAMP_TO_EDGE is not supported on " + m_ctx->device_info().name);
        }
    }
    if (key.non_seamless_cube) {
        if (!features.non_seamless_cube_map) {
            return make_error(ErrorCode::Unsupported,
                              "sampler: non-seamless cube filtering (VK_EXT_non_seamless_cube_map) "
                              "is not supported on " +
                                  m_ctx->device_info().name);
        }
        info.flags |= VK_SAMPLER_CREATE_NON_SEAMLESS_CUBE_MAP_BIT_EXT;
    }
    VkSamplerCustomBorderColorCreateInfoEXT custom{
        VK_STRUCTURE_TYPE_SAMPLER_CUSTOM_BORDER_COLOR_CREATE_INFO_EXT};
    if (key.border == VK_BORDER_COLOR_FLOAT_CUSTOM_EXT) {
        if (!features.custom_border_color) {
            return make_error(
                ErrorCode::Unsupported,
                "sampler: custom border colours are not supported on " + m_ctx->device_info().name);
        }
        for (int i = 0; i < 4; ++i) {
            custom.customBorderColor.float32[i] = key.custom_border[i];
        }
        custom.format = VK_FORMAT_UNDEFINED;  // customBorderColorWithoutFormat is required for this
        info.pNext = &custom;
    }
    VkSampler sampler = VK_NULL_HANDLE;
    const VkResult r = vkCreateSampler(m_ctx->device(), &info, nullptr, &sampler);
    if (r != VK_SUCCESS) {
        return vk_error(r, "vkCreateSampler");
    }
    m_samplers.emplace(key, UniqueSampler(m_ctx->device(), sampler));
    return sampler;
}

}  // namespace texel::vk
