#include "vk/uploads.hpp"

#include <algorithm>
#include <utility>

#include "vk/context.hpp"

namespace texel::vk {

namespace {

// Every buffer-to-image copy offset is a multiple of the texel block size (at most 16
// bytes: RGBA32F, BC2-BC7) and of 4.
constexpr VkDeviceSize kAlignment = 16;

VkDeviceSize aligned(VkDeviceSize offset) {
    return (offset + kAlignment - 1) / kAlignment * kAlignment;
}

}  // namespace

Uploads::Uploads(Context& ctx, VkDeviceSize bound) : m_ctx(ctx), m_bound(bound) {}

Uploads::~Uploads() {
    release();
}

void Uploads::release() {
    if (m_staging != nullptr) {
        m_ctx.release_staging();
        m_staging = nullptr;
    }
    m_used = 0;
    m_passes.clear();
    m_groups.clear();
}

Result<Uploads::Room> Uploads::stage(VkDeviceSize bytes) {
    if (m_staging != nullptr && aligned(m_used) + bytes > m_staging->size()) {
        TEXEL_TRY(submit());  // gives the staging back, emptied
    }
    if (m_staging == nullptr) {
        auto held = m_ctx.hold_staging(std::max(bytes, m_bound));
        TEXEL_TRY(held);
        m_staging = *held;
    }
    const VkDeviceSize at = aligned(m_used);
    m_used = at + bytes;
    return Room{m_staging, at};
}

void Uploads::add(std::vector<Pass> passes, Done done) {
    m_groups.push_back({m_passes.size(), passes.size(), std::move(done)});
    for (Pass& pass : passes) {
        m_passes.push_back(std::move(pass));
    }
}

Result<Buffer> Uploads::buffer(const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage,
                               const std::string& name) {
    auto buffer = Buffer::create(m_ctx, BufferDesc::device_local(bytes, usage), name);
    TEXEL_TRY(buffer);
    auto room = stage(bytes);
    TEXEL_TRY(room);
    room->buffer->write(data, bytes, room->offset);
    const VkBuffer source = room->buffer->handle();
    const VkBuffer target = buffer->handle();
    const VkBufferCopy copy{room->offset, 0, bytes};
    // The fence wait ends the submit before anything reads the buffer (the draws are
    // submitted later), so a copy needs no barrier of its own.
    std::vector<Pass> passes;
    passes.push_back({"copy to " + name, {}, [source, target, copy](VkCommandBuffer cmd) {
                          vkCmdCopyBuffer(cmd, source, target, 1, &copy);
                      }});
    add(std::move(passes));
    return buffer;
}

Status Uploads::submit() {
    if (m_passes.empty()) {
        release();
        return ok_status();
    }
    auto run = run_passes(m_ctx, m_passes);
    if (!run) {
        release();
        return run.error();
    }
    ++m_submits;
    m_submit_ms += run->submit_ms;
    std::vector<Group> groups = std::move(m_groups);
    release();
    for (const Group& g : groups) {
        if (g.done) {
            g.done(std::span<const PassTime>(run->timings).subspan(g.first, g.count),
                   run->submit_ms);
        }
    }
    return ok_status();
}

}  // namespace texel::vk
