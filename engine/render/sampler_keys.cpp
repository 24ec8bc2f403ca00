// A scene sampler as the device's sampler key, and in words for --stats (declared in
// render/gpu_scene.hpp).
#include <cstdio>
#include <string>

#include "render/gpu_scene.hpp"
#include "vk/context.hpp"

namespace texel::render {
namespace {

VkFilter to_vk(scene::Filter f) {
    return f == scene::Filter::Nearest ? VK_FILTER_NEAREST : VK_FILTER_LINEAR;
}

VkSamplerAddressMode to_vk(scene::Wrap w) {
    switch (w) {
        case scene::Wrap::Repeat:
            return VK_SAMPLER_ADDRESS_MODE_REPEAT;
        case scene::Wrap::MirroredRepeat:
            return VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT;
        case scene::Wrap::ClampToEdge:
            return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
        case scene::Wrap::ClampToBorder:
            return VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
        case scene::Wrap::MirrorClampToEdge:
            return VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE;
    }
    return VK_SAMPLER_ADDRESS_MODE_REPEAT;
}

VkBorderColor to_vk(scene::Border b) {
    switch (b) {
        case scene::Border::TransparentBlack:
            return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
        case scene::Border::OpaqueBlack:
            return VK_BORDER_COLOR_FLOAT_OPAQUE_BLACK;
        case scene::Border::OpaqueWhite:
            return VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
        case scene::Border::Custom:
            return VK_BORDER_COLOR_FLOAT_CUSTOM_EXT;
    }
    return VK_BORDER_COLOR_FLOAT_TRANSPARENT_BLACK;
}

}  // namespace

vk::SamplerKey sampler_key(const scene::Sampler& s, float default_anisotropy) {
    vk::SamplerKey key;
    key.mag_filter = to_vk(s.mag);
    key.min_filter = to_vk(s.min);
    key.mipmap_mode = s.mip == scene::MipFilter::Linear ? VK_SAMPLER_MIPMAP_MODE_LINEAR
                                                        : VK_SAMPLER_MIPMAP_MODE_NEAREST;
    key.address_u = to_vk(s.wrap_s);
    key.address_v = to_vk(s.wrap_t);
    key.address_w = VK_SAMPLER_ADDRESS_MODE_REPEAT;
    key.border = to_vk(s.border);
    if (s.border == scene::Border::Custom) {
        for (int i = 0; i < 4; ++i) {
            key.custom_border[i] = s.border_color[i];
        }
    }
    key.max_anisotropy = s.default_filter ? default_anisotropy : s.max_anisotropy;
    key.mip_lod_bias = s.lod_bias;
    key.min_lod = s.min_lod;
    // Vulkan has no "mipmapping off". Vulkan clamps lambda into [minLod, maxLod] before it
    // chooses between magFilter (lambda <= 0) and minFilter, so maxLod = 0 would magnify
    // everywhere. 0.25 with NEAREST mip selection rounds to level 0 and keeps minFilter
    // (the value GL-on-Vulkan layers use for GL's non-mipmapped NEAREST / LINEAR).
    if (s.mip == scene::MipFilter::None) {
        key.min_lod = 0.0f;
        key.max_lod = 0.25f;
    }
    return key;
}

std::string describe_sampler(const scene::Sampler& s, float default_anisotropy,
                             float device_max_anisotropy) {
    auto filter = [](scene::Filter f) {
        return f == scene::Filter::Nearest ? "nearest" : "linear";
    };
    auto wrap = [](scene::Wrap w) {
        switch (w) {
            case scene::Wrap::Repeat:
                return "repeat";
            case scene::Wrap::MirroredRepeat:
                return "mirrored-repeat";
            case scene::Wrap::ClampToEdge:
                return "clamp-to-edge";
            case scene::Wrap::ClampToBorder:
                return "clamp-to-border";
            case scene::Wrap::MirrorClampToEdge:
                return "mirror-clamp-to-edge";
        }
        return "?";
    };
    std::string d = std::string("mag ") + filter(s.mag) + ", min " + filter(s.min) + ", mip " +
                    (s.mip == scene::MipFilter::None      ? "none"
                     : s.mip == scene::MipFilter::Nearest ? "nearest"
                                                          : "linear") +
                    ", " + wrap(s.wrap_s) + "/" + wrap(s.wrap_t);
    switch (sampler_slot_filter(s)) {
        case SlotFilter::Hardware:
            break;
        case SlotFilter::BicubicBSpline:
            d += ", bicubic B-spline magnification";
            break;
        case SlotFilter::CatmullRom:
            d += ", Catmull-Rom magnification";
            break;
        case SlotFilter::Ripmap:
            d += s.ripmap == scene::RipMap::Ratio2   ? ", rip-map 2:1"
                 : s.ripmap == scene::RipMap::Ratio4 ? ", rip-map 4:1"
                                                     : ", rip-map";
            return d;  // the atlas is read bilinearly: no anisotropy
    }
    const float requested = s.default_filter ? default_anisotropy : s.max_anisotropy;
    const float used = requested > 1.0f ? std::min(requested, device_max_anisotropy) : 1.0f;
    char buf[64];
    std::snprintf(buf, sizeof buf, ", anisotropy %g", static_cast<double>(used));
    d += buf;
    if (s.default_filter) {
        d += " (default)";
    }
    return d;
}

}  // namespace texel::render
