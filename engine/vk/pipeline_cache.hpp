#pragma once
// A VkPipelineCache persisted to disk. The file is used only when its header matches this
// device (vendor, device id, pipelineCacheUUID); otherwise the cache starts empty.
// On lavapipe the data is only a header (Mesa's own shader cache does the work there),
// on real GPUs it saves the driver's compile at pipeline creation.

#include <vulkan/vulkan.h>

#include <filesystem>

#include "vk/handle.hpp"

namespace texel::vk {

class Context;

class PipelineCache {
public:
    // An empty `file` keeps the cache in memory only (--no-cache).
    PipelineCache(Context& ctx, std::filesystem::path file);
    PipelineCache(const PipelineCache&) = delete;
    PipelineCache& operator=(const PipelineCache&) = delete;
    ~PipelineCache();  // saves

    VkPipelineCache handle() const { return m_cache; }
    bool loaded_from_disk() const { return m_loaded; }
    void save() const;  // atomic: temporary file + rename; failures only log a warning

private:
    Context* m_ctx;
    std::filesystem::path m_file;
    bool m_loaded = false;
    UniquePipelineCache m_cache;
};

}  // namespace texel::vk
