#pragma once
// Progress of long work over a known number of items (texel batch, --turntable, texel
// report ...). On a terminal: one status line, "[3/10] 12 s, ~28 s left: NAME", redrawn in
// place, with each item's outcome printed above it. Elsewhere (a pipe, a file, CI): the
// outcomes alone, one plain line each; work whose items have no outcome of their own (a
// report's measurements) ends each item with end(), which prints the status as that line.
// Quiet: nothing but the outcomes marked as failures. Not thread-safe: the main thread
// reports.

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

#include "core/timer.hpp"

namespace texel {

class Progress {
public:
    enum class Style { Terminal, Lines, Quiet };
    // How a piece of work shows its progress. `label` goes before the status: where the
    // work runs inside a larger one (texel report all), it names its place there.
    struct Settings {
        Style style = Style::Lines;
        std::string label;
    };
    // Terminal when `out` is a terminal (and TERM is not "dumb"), else Lines; Quiet when
    // asked.
    static Style style_for(std::FILE* out, bool quiet);

    Progress(std::size_t total, Style style, std::FILE* out = stderr);
    Progress(std::size_t total, Settings settings, std::FILE* out = stderr);
    ~Progress();  // clears the status line
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // Item `index` (from 0) begins: the status line names it.
    void begin(std::size_t index, std::string_view item);
    // An item's one-line outcome (no newline): a line of its own.
    void outcome(std::string_view line, bool failure = false);
    // The current item ends without an outcome line of its own: on a pipe, the status (now
    // counting it done) is the line; on a terminal, the status line is redrawn.
    void end();
    // The next item begins, the one before it (if one is open) having ended as by end():
    // for loops that name their items as they reach them.
    void next(std::string_view item);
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
    std::string m_label;
    std::FILE* m_out;
    Timer m_clock;
    std::string m_item;
    bool m_drawn = false;
    bool m_open = false;  // an item has begun and not yet ended
};

}  // namespace texel
