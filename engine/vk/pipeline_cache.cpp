#include "vk/pipeline_cache.hpp"

#include <cstring>
#include <fstream>
#include <iterator>
#include <vector>

#include "core/file_io.hpp"
#include "core/log.hpp"
#include "vk/check.hpp"
#include "vk/context.hpp"

namespace texel::vk {
namespace fs = std::filesystem;

namespace {

bool header_matches(const std::vector<char>& data, const VkPhysicalDeviceProperties& props) {
    VkPipelineCacheHeaderVersionOne header;
    if (data.size() < sizeof header) {
        return false;
    }
    std::memcpy(&header, data.data(), sizeof header);
    return header.headerVersion == VK_PIPELINE_CACHE_HEADER_VERSION_ONE &&
           header.vendorID == props.vendorID && header.deviceID == props.deviceID &&
           std::memcmp(header.pipelineCacheUUID, props.pipelineCacheUUID, VK_UUID_SIZE) == 0;
}

}  // namespace

PipelineCache::PipelineCache(Context& ctx, fs::path file) : m_ctx(&ctx), m_file(std::move(file)) {
    std::vector<char> data;
    if (!m_file.empty()) {
        std::ifstream in(m_file, std::ios::binary);
        if (in) {
            data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        }
        if (!data.empty() && !header_matches(data, ctx.properties())) {
            log::info("pipeline cache " + m_file.string() +
                      " is for another device or driver; starting empty");
            data.clear();
        }
    }
    m_loaded = !data.empty();
    VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    info.initialDataSize = data.size();
    info.pInitialData = data.empty() ? nullptr : data.data();
    VkPipelineCache cache = VK_NULL_HANDLE;
    VK_CHECK(vkCreatePipelineCache(ctx.device(), &info, nullptr, &cache));
    m_cache = UniquePipelineCache(ctx.device(), cache);
}

PipelineCache::~PipelineCache() {
    save();
}

void PipelineCache::save() const {
    if (m_file.empty() || !m_cache) {
        return;
    }
    std::size_t size = 0;
    VK_CHECK(vkGetPipelineCacheData(m_ctx->device(), m_cache, &size, nullptr));
    std::vector<char> data(size);
    VK_CHECK(vkGetPipelineCacheData(m_ctx->device(), m_cache, &size, data.data()));
    if (auto written = write_file_atomic(m_file, std::as_bytes(std::span(data)), true); !written) {
        log::warn("could not save pipeline cache: " + written.error().message);
    }
}

}  // namespace texel::vk
