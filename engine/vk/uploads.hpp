#pragma once
// Uploads gathered into as few submits as the staging memory allows.
//
// A batch records uploads (device-local buffers, textures with their mip chains) as passes
// that read from the context's staging buffer: each upload writes its bytes there when it
// is staged, and the batch runs its passes in one submit (vk::run_passes) when submitted,
// or earlier, when the next upload would not fit in the bound. So the uploads of a scene
// that fit in the bound are one submit, and staging memory never exceeds the bound or the
// largest single upload, whichever is larger. Passes still pending when the batch is
// destroyed are dropped (the caller failed and drops what it uploaded).

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "vk/buffer.hpp"
#include "vk/pass.hpp"

namespace texel::vk {

class Context;

class Uploads {
public:
    // The default bound. Each staged byte lands in a page the process touches once (on
    // lavapipe a fresh page costs about 3 ms per MB, Context::hold_staging) and keeps, so a
    // bound far above the largest texture buys fewer submits (about 0.1 ms each there) with
    // page faults and resident memory: at 64 MiB DamagedHelmet's cold render peaked 20-40 MB
    // higher. 32 MiB holds a 2048^2 RGBA8 texture with its chain (22.4 MB) and the small
    // textures and meshes of most scenes at once.
    static constexpr VkDeviceSize kDefaultBound = VkDeviceSize{32} << 20;

    explicit Uploads(Context& ctx, VkDeviceSize bound = kDefaultBound);
    Uploads(const Uploads&) = delete;
    Uploads& operator=(const Uploads&) = delete;
    ~Uploads();

    Context& context() { return m_ctx; }

    // Room for `bytes` in the staging buffer, at an offset aligned for any texel block.
    // Submits what is pending first when the room would pass the bound.
    struct Room {
        Buffer* buffer = nullptr;
        VkDeviceSize offset = 0;
    };
    Result<Room> stage(VkDeviceSize bytes);

    // Appends passes that read what was staged. Once they ran, `done` gets their timings
    // and the wall time of the submit that ran them.
    using Done = std::function<void(std::span<const PassTime>, double submit_ms)>;
    void add(std::vector<Pass> passes, Done done = {});

    // A device-local buffer of `usage` holding `bytes` of `data` once the batch ran.
    Result<Buffer> buffer(const void* data, VkDeviceSize bytes, VkBufferUsageFlags usage,
                          const std::string& name);

    // Runs what is pending in one submit and waits for it (nothing pending: no submit).
    Status submit();

    std::uint32_t submits() const { return m_submits; }
    double submit_ms() const { return m_submit_ms; }  // wall time of every submit so far

private:
    struct Group {
        std::size_t first = 0;
        std::size_t count = 0;
        Done done;
    };
    void release();

    Context& m_ctx;
    VkDeviceSize m_bound;
    Buffer* m_staging = nullptr;  // held from the first staged byte until the submit ran
    VkDeviceSize m_used = 0;
    std::vector<Pass> m_passes;
    std::vector<Group> m_groups;
    std::uint32_t m_submits = 0;
    double m_submit_ms = 0.0;
};

}  // namespace texel::vk
