#include "render/frame.hpp"

#include <algorithm>
#include <span>

#include "core/assert.hpp"

namespace texel::render {

Frame::~Frame() {
    if (m_ran) {
        return;
    }
    for (auto it = m_undo.rbegin(); it != m_undo.rend(); ++it) {
        (*it)();
    }
}

std::uint32_t Frame::add_views(std::span<const View> views) {
    const auto first = static_cast<std::uint32_t>(m_views.size());
    m_views.insert(m_views.end(), views.begin(), views.end());
    return first;
}

std::size_t Frame::add(vk::Pass pass) {
    m_passes.push_back(std::move(pass));
    return m_passes.size() - 1;
}

void Frame::publish(std::string name, const vk::Image& image) {
    m_board[std::move(name)] = &image;
}

const vk::Image* Frame::find(std::string_view name) const {
    const auto it = m_board.find(name);
    return it == m_board.end() ? nullptr : it->second;
}

void Frame::read(vk::Pass& pass, std::string_view name) const {
    const vk::Image* image = find(name);
    TEXEL_ASSERT(image != nullptr, "a pass reads an image the frame has not published");
    pass.images.push_back({image, vk::Access::Sampled});
}

void Frame::on_done(std::function<void(const vk::PassRun&)> done) {
    m_done.push_back(std::move(done));
}

void Frame::on_undo(std::function<void()> undo) {
    m_undo.push_back(std::move(undo));
}

Result<vk::PassRun> Frame::run(vk::Context& ctx) {
    auto ran = vk::run_passes(ctx, m_passes);
    TEXEL_TRY(ran);
    m_ran = true;
    for (const auto& done : m_done) {
        done(*ran);
    }
    return ran;
}

std::optional<double> Frame::gpu_ms(const vk::PassRun& run, std::size_t begin, std::size_t end) {
    end = std::min(end, run.timings.size());
    begin = std::min(begin, end);
    return total_gpu_ms(std::span(run.timings).subspan(begin, end - begin));
}

}  // namespace texel::render
