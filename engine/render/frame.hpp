#pragma once
// One render's work, submitted once.
//
// A frame holds its passes in order, the views its scene passes draw (each view gets a
// frame uniform block; add_views says at which index), a blackboard of named images, and
// what the recorded passes refer to until they ran. A producer publishes the image it made
// or imported (a cached cube, the IBL maps) under a name; a consumer declares its read by
// that name, so the dependency is written where the image is used. The images keep their
// subresource states from one frame to the next (vk::Image), so an imported image is read
// with the barrier its last use needs and no other. Precomputations cached across renders
// (the environment cube, the IBL maps, uploads) run their own passes when first made; what
// a render makes for itself (probe captures, the sphere and paraboloid maps) goes into its
// frame.
//
// Work recorded into a frame but never run (the frame failed, or was dropped after an
// error) is undone: each producer registers what must be forgotten (on_undo), and its
// figures are filled in from the pass timings once the frame ran (on_done).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "render/view.hpp"
#include "vk/pass.hpp"

namespace texel::vk {
class Context;
class Image;
}  // namespace texel::vk

namespace texel::render {

class Frame {
public:
    Frame() = default;
    Frame(const Frame&) = delete;
    Frame& operator=(const Frame&) = delete;
    // Undoes what was recorded when the frame did not run to completion.
    ~Frame();

    // Views drawn by this frame's passes, kept at stable addresses; returns the frame-block
    // index of the first.
    std::uint32_t add_views(std::span<const View> views);
    const View& view(std::uint32_t index) const { return m_views[index]; }
    std::uint32_t view_count() const { return static_cast<std::uint32_t>(m_views.size()); }

    // Appends a pass; returns its index in the frame (and in the run's timings).
    std::size_t add(vk::Pass pass);
    std::size_t pass_count() const { return m_passes.size(); }

    // The blackboard. publish() names an image for the rest of the frame (a later publish of
    // the name replaces it: a probe captured again); read() declares, in `pass`, a sampled
    // read of the image published as `name` (which must have been).
    void publish(std::string name, const vk::Image& image);
    const vk::Image* find(std::string_view name) const;
    void read(vk::Pass& pass, std::string_view name) const;

    // Keeps `value` alive until the frame is destroyed; returns it at its stable address.
    template <class T>
    T& keep(T value) {
        auto kept = std::make_shared<T>(std::move(value));
        T& ref = *kept;
        m_kept.push_back(std::move(kept));
        return ref;
    }

    // `done` runs, in the order registered, after the passes ran; `undo` runs, in reverse
    // order, when they did not.
    void on_done(std::function<void(const vk::PassRun&)> done);
    void on_undo(std::function<void()> undo);

    // Records every pass into one command buffer and submits it (vk::run_passes). The
    // caller has written the views' frame blocks.
    Result<vk::PassRun> run(vk::Context& ctx);

    // The GPU time of passes [begin, end) of `run`; empty without timestamps.
    static std::optional<double> gpu_ms(const vk::PassRun& run, std::size_t begin, std::size_t end);

private:
    std::deque<View> m_views;
    std::vector<vk::Pass> m_passes;
    std::map<std::string, const vk::Image*, std::less<>> m_board;
    std::vector<std::shared_ptr<void>> m_kept;
    std::vector<std::function<void(const vk::PassRun&)>> m_done;
    std::vector<std::function<void()>> m_undo;
    bool m_ran = false;
};

}  // namespace texel::render
