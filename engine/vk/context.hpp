#pragma once
// The Vulkan 1.3 instance, physical device choice, logical device and graphics queue.
// Dynamic rendering, synchronization2 and maintenance4 are required; texel creates no
// render passes.
//
// Thread-safety: one Context is used from one thread at a time.

#include <vulkan/vulkan.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "vk/handle.hpp"
#include "vk/memory.hpp"

namespace texel::vk {

struct ContextDesc {
    bool validation = false;  // VK_LAYER_KHRONOS_validation + messenger; an error if absent
    bool synchronization_validation = true;  // only with validation
    // "" picks a discrete GPU, then integrated, virtual, then a CPU device (lavapipe).
    // Otherwise an index into the list of usable devices or a case-insensitive part of a name.
    std::string device;
};

// Optional device features texel turns on when the device has them.
struct EnabledFeatures {
    bool sampler_anisotropy = false;
    float max_anisotropy = 1.0f;
    bool sampler_mirror_clamp_to_edge = false;
    bool timestamps = false;           // graphics queue writes timestamps
    bool custom_border_color = false;  // VK_EXT_custom_border_color, without a format
    bool tessellation_shader = false;
    std::uint32_t max_tessellation_level = 0;
    bool non_seamless_cube_map = false;  // VK_EXT_non_seamless_cube_map
    bool fill_mode_non_solid = false;    // wireframe (debug views, tessellation pictures)
    bool pipeline_statistics_query = false;
};

struct DeviceInfo {
    std::uint32_t index = 0;  // among usable (Vulkan 1.3) devices
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::uint32_t api_version = 0;
    EnabledFeatures features;  // what texel would turn on for this device
};

const char* device_type_name(VkPhysicalDeviceType type);
// "anisotropy 16x, tessellation (level 64), ...": the optional features, for `texel devices`.
std::string describe_features(const EnabledFeatures& features);

struct ValidationCounts {
    std::uint32_t errors = 0;
    std::uint32_t warnings = 0;
    std::uint32_t total() const { return errors + warnings; }
};

class Buffer;

class Context {
public:
    static Result<std::unique_ptr<Context>> create(const ContextDesc& desc);
    // Usable devices on this machine (creates a throwaway instance).
    static Result<std::vector<DeviceInfo>> list_devices();

    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
    ~Context();

    VkInstance instance() const { return m_instance; }
    VkPhysicalDevice physical_device() const { return m_physical; }
    VkDevice device() const { return m_device; }
    VkQueue queue() const { return m_queue; }
    std::uint32_t queue_family() const { return m_queue_family; }
    VkCommandPool command_pool() const { return m_command_pool; }

    const DeviceInfo& device_info() const { return m_info; }
    const VkPhysicalDeviceProperties& properties() const { return m_properties; }
    const VkPhysicalDeviceLimits& limits() const { return m_properties.limits; }
    const EnabledFeatures& features() const { return m_features; }
    VkFormatProperties format_properties(VkFormat format) const;

    Allocator& allocator() { return *m_allocator; }

    // The host-visible staging buffer, of at least `size` bytes, kept and reused by every
    // batch of uploads (vk::Uploads) in turn: each batch holds it from its first staged byte
    // until its submit has completed, so one buffer serves them all, and its pages are
    // touched once instead of once per upload (a fresh 16 MB buffer cost about 45 ms on
    // lavapipe, mostly page faults). Grows when a larger one is needed. One holder at a
    // time: holding it twice is a programming error.
    Result<Buffer*> hold_staging(VkDeviceSize size);
    void release_staging() { m_staging_held = false; }

    bool validation_enabled() const { return m_messenger != VK_NULL_HANDLE; }
    // Warnings and errors the validation layer reported since creation.
    ValidationCounts validation_counts() const;

    // Wall time of instance and device creation, for --stats.
    double instance_ms() const { return m_instance_ms; }
    double device_ms() const { return m_device_ms; }

    struct MessageCounters {
        std::atomic<std::uint32_t> errors{0};
        std::atomic<std::uint32_t> warnings{0};
    };

private:
    Context() = default;

    VkInstance m_instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
    VkPhysicalDevice m_physical = VK_NULL_HANDLE;
    VkDevice m_device = VK_NULL_HANDLE;
    VkQueue m_queue = VK_NULL_HANDLE;
    std::uint32_t m_queue_family = 0;
    UniqueCommandPool m_command_pool;
    DeviceInfo m_info;
    VkPhysicalDeviceProperties m_properties{};
    EnabledFeatures m_features;
    std::unique_ptr<Allocator> m_allocator;
    std::unique_ptr<Buffer> m_staging;
    bool m_staging_held = false;
    std::unique_ptr<MessageCounters> m_counters = std::make_unique<MessageCounters>();
    double m_instance_ms = 0.0;
    double m_device_ms = 0.0;
};

}  // namespace texel::vk
