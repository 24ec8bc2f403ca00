#include "vk/context.hpp"

#include "vk/buffer.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string_view>

#include "core/assert.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "vk/check.hpp"

namespace texel::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                VkDebugUtilsMessageTypeFlagsEXT types,
                                                const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                void* user) {
    auto* counters = static_cast<Context::MessageCounters*>(user);
    const bool is_error = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    const bool is_warning = severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
    const char* text = data && data->pMessage ? data->pMessage : "(no message)";
    // General messages come from the loader (driver manifests and the like), not from
    // validating texel's API use: they are shown with --verbose and never counted.
    const bool about_api_use = types & (VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                        VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT);
    if (about_api_use && (is_error || is_warning)) {
        (is_error ? counters->errors : counters->warnings)++;
        log::error(std::string("validation ") + (is_error ? "error: " : "warning: ") + text);
    } else {
        log::info(std::string("vulkan: ") + text);
    }
    return VK_FALSE;
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info(Context::MessageCounters* counters) {
    VkDebugUtilsMessengerCreateInfoEXT info{
        VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = on_debug_message;
    info.pUserData = counters;
    return info;
}

bool layer_present(const char* name) {
    std::uint32_t n = 0;
    vkEnumerateInstanceLayerProperties(&n, nullptr);
    std::vector<VkLayerProperties> layers(n);
    vkEnumerateInstanceLayerProperties(&n, layers.data());
    return std::any_of(layers.begin(), layers.end(), [&](const VkLayerProperties& l) {
        return std::strcmp(l.layerName, name) == 0;
    });
}

Result<VkInstance> create_instance(bool validation, bool sync_validation,
                                   Context::MessageCounters* counters) {
    std::uint32_t loader_version = 0;
    vkEnumerateInstanceVersion(&loader_version);
    if (loader_version < VK_API_VERSION_1_3) {
        return make_error(ErrorCode::Unsupported,
                          "the Vulkan loader supports only " +
                              std::to_string(VK_API_VERSION_MAJOR(loader_version)) + "." +
                              std::to_string(VK_API_VERSION_MINOR(loader_version)) +
                              "; texel needs Vulkan 1.3");
    }
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "texel";
    app.pEngineName = "texel";
    app.apiVersion = VK_API_VERSION_1_3;

    std::vector<const char*> layers;
    std::vector<const char*> extensions;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;

    VkDebugUtilsMessengerCreateInfoEXT debug = messenger_info(counters);
    const VkValidationFeatureEnableEXT sync_feature =
        VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    if (validation) {
        if (!layer_present(kValidationLayer)) {
            return make_error(ErrorCode::NotFound,
                              std::string(kValidationLayer) +
                                  " is not installed, so validation cannot run "
                                  "(on Debian: apt-get install vulkan-validationlayers)");
        }
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        info.pNext = &debug;  // also reports problems during vkCreateInstance itself
        if (sync_validation) {
            extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
            features.enabledValidationFeatureCount = 1;
            features.pEnabledValidationFeatures = &sync_feature;
            debug.pNext = &features;
        }
    }
    info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
    info.ppEnabledLayerNames = layers.data();
    info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
    info.ppEnabledExtensionNames = extensions.data();

    VkInstance instance = VK_NULL_HANDLE;
    const VkResult r = vkCreateInstance(&info, nullptr, &instance);
    if (r != VK_SUCCESS) {
        return vk_error(r, "vkCreateInstance (Vulkan 1.3)");
    }
    return instance;
}

struct Candidate {
    VkPhysicalDevice physical;
    DeviceInfo info;
    std::uint32_t queue_family;
};

bool has_extension(VkPhysicalDevice pd, const char* name) {
    std::uint32_t n = 0;
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, nullptr);
    std::vector<VkExtensionProperties> exts(n);
    vkEnumerateDeviceExtensionProperties(pd, nullptr, &n, exts.data());
    return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
        return std::strcmp(e.extensionName, name) == 0;
    });
}

// The optional features texel turns on where `pd` has them (queue family `family`).
EnabledFeatures query_features(VkPhysicalDevice pd, std::uint32_t family) {
    const bool has_border = has_extension(pd, VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
    const bool has_non_seamless = has_extension(pd, VK_EXT_NON_SEAMLESS_CUBE_MAP_EXTENSION_NAME);
    VkPhysicalDeviceCustomBorderColorFeaturesEXT border{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
    VkPhysicalDeviceNonSeamlessCubeMapFeaturesEXT non_seamless{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_NON_SEAMLESS_CUBE_MAP_FEATURES_EXT,
        has_border ? &border : nullptr};
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    f12.pNext = has_non_seamless ? static_cast<void*>(&non_seamless)
                                 : (has_border ? static_cast<void*>(&border) : nullptr);
    VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    vkGetPhysicalDeviceFeatures2(pd, &f2);
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(pd, &props);
    std::uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, nullptr);
    std::vector<VkQueueFamilyProperties> families(qn);
    vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, families.data());

    EnabledFeatures f;
    f.sampler_anisotropy = f2.features.samplerAnisotropy;
    f.max_anisotropy = f.sampler_anisotropy ? props.limits.maxSamplerAnisotropy : 1.0f;
    f.sampler_mirror_clamp_to_edge = f12.samplerMirrorClampToEdge;
    f.custom_border_color =
        has_border && border.customBorderColors && border.customBorderColorWithoutFormat;
    f.timestamps = family < qn && families[family].timestampValidBits > 0 &&
                   props.limits.timestampPeriod > 0.0f;
    f.tessellation_shader = f2.features.tessellationShader;
    f.max_tessellation_level =
        f.tessellation_shader ? props.limits.maxTessellationGenerationLevel : 0;
    f.non_seamless_cube_map = has_non_seamless && non_seamless.nonSeamlessCubeMap;
    f.fill_mode_non_solid = f2.features.fillModeNonSolid;
    f.pipeline_statistics_query = f2.features.pipelineStatisticsQuery;
    return f;
}

std::vector<Candidate> usable_devices(VkInstance instance) {
    std::uint32_t n = 0;
    vkEnumeratePhysicalDevices(instance, &n, nullptr);
    std::vector<VkPhysicalDevice> devices(n);
    vkEnumeratePhysicalDevices(instance, &n, devices.data());

    std::vector<Candidate> out;
    for (VkPhysicalDevice pd : devices) {
        VkPhysicalDeviceProperties props;
        vkGetPhysicalDeviceProperties(pd, &props);
        if (props.apiVersion < VK_API_VERSION_1_3) {
            continue;
        }
        VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
        VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
        vkGetPhysicalDeviceFeatures2(pd, &f2);
        // maintenance4: glslang's SPIR-V 1.6 compute shaders declare their workgroup size
        // with LocalSizeId, which needs it.
        if (!f13.dynamicRendering || !f13.synchronization2 || !f13.maintenance4) {
            continue;
        }
        std::uint32_t qn = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, nullptr);
        std::vector<VkQueueFamilyProperties> families(qn);
        vkGetPhysicalDeviceQueueFamilyProperties(pd, &qn, families.data());
        for (std::uint32_t q = 0; q < qn; ++q) {
            if (families[q].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
                DeviceInfo info;
                info.index = static_cast<std::uint32_t>(out.size());
                info.name = props.deviceName;
                info.type = props.deviceType;
                info.api_version = props.apiVersion;
                info.features = query_features(pd, q);
                out.push_back({pd, info, q});
                break;
            }
        }
    }
    return out;
}

int type_rank(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return 3;
        default:
            return 4;
    }
}

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::string describe(const std::vector<Candidate>& devices) {
    std::string s;
    for (const auto& d : devices) {
        s += "\n  " + std::to_string(d.info.index) + ": " + d.info.name + " (" +
             device_type_name(d.info.type) + ")";
    }
    return s.empty() ? " none" : s;
}

Result<Candidate> choose_device(const std::vector<Candidate>& devices,
                                const std::string& selector) {
    if (devices.empty()) {
        return make_error(ErrorCode::NotFound,
                          "no Vulkan 1.3 device with dynamic rendering, synchronization2 and "
                          "maintenance4 was found "
                          "(for the CPU driver lavapipe: apt-get install mesa-vulkan-drivers)");
    }
    if (selector.empty()) {
        return *std::min_element(devices.begin(), devices.end(),
                                 [](const Candidate& a, const Candidate& b) {
                                     return type_rank(a.info.type) < type_rank(b.info.type);
                                 });
    }
    std::uint32_t index = 0;
    const auto [end, ec] =
        std::from_chars(selector.data(), selector.data() + selector.size(), index);
    if (ec == std::errc() && end == selector.data() + selector.size()) {
        if (index < devices.size()) {
            return devices[index];
        }
        return make_error(ErrorCode::NotFound,
                          "device selector '" + selector +
                              "': no device with that index; devices:" + describe(devices));
    }
    for (const auto& d : devices) {
        if (lower(d.info.name).find(lower(selector)) != std::string::npos) {
            return d;
        }
    }
    return make_error(ErrorCode::NotFound,
                      "device selector '" + selector +
                          "': no device name contains it; devices:" + describe(devices));
}

}  // namespace

const char* device_type_name(VkPhysicalDeviceType type) {
    switch (type) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
            return "discrete GPU";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
            return "integrated GPU";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
            return "virtual GPU";
        case VK_PHYSICAL_DEVICE_TYPE_CPU:
            return "CPU";
        default:
            return "other";
    }
}

std::string describe_features(const EnabledFeatures& f) {
    std::string s;
    // Appends only: GCC 12 reports a false -Wrestrict for `"literal" + std::string&&`.
    auto add = [&](bool on, std::string_view name, const std::string& detail = {}) {
        if (!s.empty()) {
            s += ", ";
        }
        s += name;
        s += detail;
        if (!on) {
            s += " (absent)";
        }
    };
    std::string anisotropy, tessellation;
    if (f.sampler_anisotropy) {
        anisotropy.append(" ").append(std::to_string(static_cast<int>(f.max_anisotropy)));
        anisotropy += 'x';
    }
    if (f.tessellation_shader) {
        tessellation.append(" (level ").append(std::to_string(f.max_tessellation_level));
        tessellation += ')';
    }
    add(f.sampler_anisotropy, "anisotropy", anisotropy);
    add(f.tessellation_shader, "tessellation", tessellation);
    add(f.non_seamless_cube_map, "non-seamless cube maps");
    add(f.fill_mode_non_solid, "wireframe");
    add(f.pipeline_statistics_query, "pipeline statistics");
    add(f.timestamps, "timestamps");
    add(f.custom_border_color, "custom border colours");
    add(f.sampler_mirror_clamp_to_edge, "mirror-clamp-to-edge");
    return s;
}

Result<std::vector<DeviceInfo>> Context::list_devices() {
    MessageCounters unused;
    auto instance = create_instance(false, false, &unused);
    TEXEL_TRY(instance);
    std::vector<DeviceInfo> out;
    for (const auto& c : usable_devices(*instance)) {
        out.push_back(c.info);
    }
    vkDestroyInstance(*instance, nullptr);
    return out;
}

namespace {

// The logical device with one queue of `queue_family`, the Vulkan 1.3 features texel needs
// and the optional ones the device has (`have`), each optional extension chained in front.
Result<VkDevice> create_logical_device(VkPhysicalDevice physical, std::uint32_t queue_family,
                                       const EnabledFeatures& have, const std::string& name) {
    VkPhysicalDeviceCustomBorderColorFeaturesEXT want_border{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_CUSTOM_BORDER_COLOR_FEATURES_EXT};
    want_border.customBorderColors = VK_TRUE;
    want_border.customBorderColorWithoutFormat = VK_TRUE;
    VkPhysicalDeviceNonSeamlessCubeMapFeaturesEXT want_non_seamless{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_NON_SEAMLESS_CUBE_MAP_FEATURES_EXT};
    want_non_seamless.nonSeamlessCubeMap = VK_TRUE;
    VkPhysicalDeviceVulkan13Features want13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    want13.dynamicRendering = VK_TRUE;
    want13.synchronization2 = VK_TRUE;
    want13.maintenance4 = VK_TRUE;
    std::vector<const char*> device_extensions;
    // Chain the optional extension structures in front of the 1.3 features.
    void* chain = nullptr;
    if (have.custom_border_color) {
        want_border.pNext = chain;
        chain = &want_border;
        device_extensions.push_back(VK_EXT_CUSTOM_BORDER_COLOR_EXTENSION_NAME);
    }
    if (have.non_seamless_cube_map) {
        want_non_seamless.pNext = chain;
        chain = &want_non_seamless;
        device_extensions.push_back(VK_EXT_NON_SEAMLESS_CUBE_MAP_EXTENSION_NAME);
    }
    want13.pNext = chain;
    VkPhysicalDeviceVulkan12Features want12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES,
                                            &want13};
    want12.samplerMirrorClampToEdge = have.sampler_mirror_clamp_to_edge;
    VkPhysicalDeviceFeatures2 want{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &want12};
    want.features.samplerAnisotropy = have.sampler_anisotropy;
    want.features.tessellationShader = have.tessellation_shader;
    want.features.fillModeNonSolid = have.fill_mode_non_solid;
    want.features.pipelineStatisticsQuery = have.pipeline_statistics_query;

    const float priority = 1.0f;
    VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue.queueFamilyIndex = queue_family;
    queue.queueCount = 1;
    queue.pQueuePriorities = &priority;
    VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &want};
    info.queueCreateInfoCount = 1;
    info.pQueueCreateInfos = &queue;
    info.enabledExtensionCount = static_cast<std::uint32_t>(device_extensions.size());
    info.ppEnabledExtensionNames = device_extensions.data();
    VkDevice device = VK_NULL_HANDLE;
    const VkResult r = vkCreateDevice(physical, &info, nullptr, &device);
    if (r != VK_SUCCESS) {
        return vk_error(r, "vkCreateDevice on " + name);
    }
    return device;
}

}  // namespace

Result<std::unique_ptr<Context>> Context::create(const ContextDesc& desc) {
    // Mesa creates only the last folder of MESA_SHADER_CACHE_DIR and silently runs without
    // a cache when a parent is missing; make the whole path so the setting takes effect.
    if (const char* mesa_cache = std::getenv("MESA_SHADER_CACHE_DIR"); mesa_cache && *mesa_cache) {
        std::error_code ec;
        std::filesystem::create_directories(mesa_cache, ec);
    }
    std::unique_ptr<Context> ctx(new Context());
    Timer timer;
    auto instance =
        create_instance(desc.validation, desc.synchronization_validation, ctx->m_counters.get());
    TEXEL_TRY(instance);
    ctx->m_instance = *instance;
    if (desc.validation) {
        auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(ctx->m_instance, "vkCreateDebugUtilsMessengerEXT"));
        const VkDebugUtilsMessengerCreateInfoEXT info = messenger_info(ctx->m_counters.get());
        VK_CHECK(create_messenger(ctx->m_instance, &info, nullptr, &ctx->m_messenger));
    }
    ctx->m_instance_ms = timer.elapsed_ms();

    timer.reset();
    auto chosen = choose_device(usable_devices(ctx->m_instance), desc.device);
    TEXEL_TRY(chosen);
    ctx->m_physical = chosen->physical;
    ctx->m_info = chosen->info;
    ctx->m_queue_family = chosen->queue_family;
    vkGetPhysicalDeviceProperties(ctx->m_physical, &ctx->m_properties);

    const EnabledFeatures have = chosen->info.features;
    auto device =
        create_logical_device(ctx->m_physical, ctx->m_queue_family, have, ctx->m_info.name);
    TEXEL_TRY(device);
    ctx->m_device = *device;
    ctx->m_features = have;
    vkGetDeviceQueue(ctx->m_device, ctx->m_queue_family, 0, &ctx->m_queue);

    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.flags =
        VK_COMMAND_POOL_CREATE_TRANSIENT_BIT | VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = ctx->m_queue_family;
    VkCommandPool cmd_pool = VK_NULL_HANDLE;
    VK_CHECK(vkCreateCommandPool(ctx->m_device, &pool, nullptr, &cmd_pool));
    ctx->m_command_pool = UniqueCommandPool(ctx->m_device, cmd_pool);
    ctx->m_allocator = std::make_unique<Allocator>(ctx->m_device, ctx->m_physical);
    ctx->m_device_ms = timer.elapsed_ms();

    log::info("device: " + ctx->m_info.name + " (" + device_type_name(ctx->m_info.type) +
              ", Vulkan " + std::to_string(VK_API_VERSION_MAJOR(ctx->m_info.api_version)) + "." +
              std::to_string(VK_API_VERSION_MINOR(ctx->m_info.api_version)) + "." +
              std::to_string(VK_API_VERSION_PATCH(ctx->m_info.api_version)) + ")" +
              (desc.validation ? ", validation on" : ""));
    return ctx;
}

Result<Buffer*> Context::hold_staging(VkDeviceSize size) {
    TEXEL_ASSERT(!m_staging_held, "the staging buffer has one holder at a time");
    if (!m_staging || m_staging->size() < size) {
        m_staging.reset();  // its last holder's submit has completed: nothing uses it
        auto b = Buffer::create(*this, BufferDesc::staging(size), "staging (shared)");
        TEXEL_TRY(b);
        m_staging = std::make_unique<Buffer>(std::move(*b));
    }
    m_staging_held = true;
    return m_staging.get();
}

Context::~Context() {
    if (m_device != VK_NULL_HANDLE) {
        vkDeviceWaitIdle(m_device);
        m_command_pool = UniqueCommandPool();
        m_staging.reset();
        m_allocator.reset();
        vkDestroyDevice(m_device, nullptr);
    }
    if (m_messenger != VK_NULL_HANDLE) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m_instance, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(m_instance, m_messenger, nullptr);
    }
    if (m_instance != VK_NULL_HANDLE) {
        vkDestroyInstance(m_instance, nullptr);
    }
}

VkFormatProperties Context::format_properties(VkFormat format) const {
    VkFormatProperties props;
    vkGetPhysicalDeviceFormatProperties(m_physical, format, &props);
    return props;
}

ValidationCounts Context::validation_counts() const {
    return {m_counters->errors.load(), m_counters->warnings.load()};
}

}  // namespace texel::vk
