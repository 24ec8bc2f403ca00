#include "core/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace texel {

Progress::Style Progress::style_for(std::FILE* out, bool quiet) {
    if (quiet) {
        return Style::Quiet;
    }
    const char* term = std::getenv("TERM");
    const bool dumb = term && std::strcmp(term, "dumb") == 0;
    return ::isatty(::fileno(out)) && !dumb ? Style::Terminal : Style::Lines;
}

Progress::Progress(std::size_t total, Style style, std::FILE* out)
    : m_total(total), m_style(style), m_out(out) {}

Progress::Progress(std::size_t total, Settings settings, std::FILE* out)
    : m_total(total), m_style(settings.style), m_label(std::move(settings.label)), m_out(out) {}

Progress::~Progress() {
    clear();
}

std::string Progress::status(std::size_t done, std::size_t total, double elapsed_s,
                             std::string_view item) {
    // Appends only: GCC 12 reports a false -Wrestrict for `"literal" + std::string&&`.
    std::string s = "[";
    s.append(std::to_string(done)).append("/").append(std::to_string(total)).append("] ");
    s += std::to_string(static_cast<long long>(std::lround(elapsed_s)));
    s += " s";
    if (done > 0 && done < total) {
        const double left =
            elapsed_s / static_cast<double>(done) * static_cast<double>(total - done);
        s += ", ~";
        s += std::to_string(static_cast<long long>(std::lround(left)));
        s += " s left";
    }
    if (!item.empty()) {
        s += ": ";
        s += item;
    }
    return s;
}

void Progress::clear() {
    if (m_drawn) {
        std::fputs("\r\x1b[K", m_out);  // to the line's start, erase to its end
        std::fflush(m_out);
        m_drawn = false;
    }
}

void Progress::draw() {
    if (m_style != Style::Terminal) {
        return;
    }
    clear();
    std::fputs(m_label.c_str(), m_out);
    std::fputs(status(m_done, m_total, m_clock.elapsed_ms() / 1000.0, m_item).c_str(), m_out);
    std::fflush(m_out);
    m_drawn = true;
}

void Progress::begin(std::size_t index, std::string_view item) {
    m_done = index;
    m_item = item;
    m_open = true;
    draw();
}

void Progress::outcome(std::string_view line, bool failure) {
    m_done = m_done < m_total ? m_done + 1 : m_total;
    m_open = false;
    if (m_style == Style::Quiet && !failure) {
        return;
    }
    clear();
    std::fwrite(line.data(), 1, line.size(), m_out);
    std::fputc('\n', m_out);
    std::fflush(m_out);
    draw();
}

void Progress::end() {
    if (!m_open) {
        return;
    }
    m_open = false;
    m_done = m_done < m_total ? m_done + 1 : m_total;
    if (m_style == Style::Lines) {
        const std::string line =
            m_label + status(m_done, m_total, m_clock.elapsed_ms() / 1000.0, m_item);
        std::fputs(line.c_str(), m_out);
        std::fputc('\n', m_out);
        std::fflush(m_out);
    }
    draw();
}

void Progress::next(std::string_view item) {
    end();
    begin(m_done, item);
}

}  // namespace texel
