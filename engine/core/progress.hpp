#pragma once
// Progress of long work over a known number of items (texel batch, --turntable, texel
// report all). On a terminal: one status line, "[3/10] 12 s, ~28 s left: NAME", redrawn in
// place, with each item's outcome printed above it. Elsewhere (a pipe, a file, CI): the
// outcomes alone, one plain line each. Quiet: nothing but the outcomes marked as failures.
// Not thread-safe: the main thread reports.

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

#include "core/timer.hpp"

namespace texel {

class Progress {
public:
    enum class Style { Terminal, Lines, Quiet };
    // Terminal when `out` is a terminal (and TERM is not "dumb"), else Lines; Quiet when
    // asked.
    static Style style_for(std::FILE* out, bool quiet);

    Progress(std::size_t total, Style style, std::FILE* out = stderr);
    ~Progress();  // clears the status line
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // Item `index` (from 0) begins: the status line names it.
    void begin(std::size_t index, std::string_view item);
    // An item's one-line outcome (no newline): a line of its own.
    void outcome(std::string_view line, bool failure = false);
    // The status text: items done of total, time so far, the estimate from the mean time
    // per finished item (none before the first), the current item.
    static std::string status(std::size_t done, std::size_t total, double elapsed_s,
                              std::string_view item);

private:
    void clear();
    void draw();

    std::size_t m_total;
    std::size_t m_done = 0;
    Style m_style;
    std::FILE* m_out;
    Timer m_clock;
    std::string m_item;
    bool m_drawn = false;
};

}  // namespace texel
