// core/progress.hpp: the status text, and what each style writes (a terminal's redrawn
// line; a pipe's plain lines, as texel batch and --turntable printed them before; quiet).

#include "core/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

namespace texel {
namespace {

// Everything a Progress with `settings` wrote into a temporary file.
template <typename F>
std::string written(Progress::Settings settings, std::size_t total, F&& work) {
    std::FILE* f = std::tmpfile();
    EXPECT_NE(f, nullptr);
    {
        Progress p(total, std::move(settings), f);
        work(p);
    }
    std::string s;
    std::rewind(f);
    for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) {
        s += static_cast<char>(c);
    }
    std::fclose(f);
    return s;
}

template <typename F>
std::string written(Progress::Style style, std::size_t total, F&& work) {
    return written(Progress::Settings{style, {}}, total, std::forward<F>(work));
}

TEST(Progress, StatusNamesDoneTotalTimeEstimateAndItem) {
    EXPECT_EQ(Progress::status(0, 10, 0.2, "a.gltf"), "[0/10] 0 s: a.gltf");
    // Two done in 4 s: 2 s each, 8 left.
    EXPECT_EQ(Progress::status(2, 10, 4.0, "b"), "[2/10] 4 s, ~16 s left: b");
    EXPECT_EQ(Progress::status(10, 10, 31.4, ""), "[10/10] 31 s");
}

TEST(Progress, APipeGetsThePlainLinesOnly) {
    const std::string s = written(Progress::Style::Lines, 2, [](Progress& p) {
        p.begin(0, "one");
        p.outcome("[1/2] job 0 (one) -> one.png, 5 ms");
        p.begin(1, "two");
        p.outcome("[2/2] job 1 (two) failed: no such file", true);
    });
    EXPECT_EQ(s, "[1/2] job 0 (one) -> one.png, 5 ms\n[2/2] job 1 (two) failed: no such file\n");
}

TEST(Progress, QuietKeepsOnlyFailures) {
    const std::string s = written(Progress::Style::Quiet, 2, [](Progress& p) {
        p.begin(0, "one");
        p.outcome("fine");
        p.begin(1, "two");
        p.outcome("broken", true);
    });
    EXPECT_EQ(s, "broken\n");
}

TEST(Progress, ATerminalRedrawsOneLineAndClearsItAtTheEnd) {
    const std::string s = written(Progress::Style::Terminal, 2, [](Progress& p) {
        p.begin(0, "one");
        p.outcome("done one");
        p.begin(1, "two");
    });
    // The status line, erased before each outcome and redrawn after it.
    EXPECT_EQ(s.rfind("[0/2] 0 s: one", 0), 0u) << s;
    EXPECT_NE(s.find("\r\x1b[Kdone one\n"), std::string::npos) << s;
    EXPECT_NE(s.find(": two"), std::string::npos) << s;
    // Left clean: the last thing written erases the status line.
    ASSERT_GE(s.size(), 4u);
    EXPECT_EQ(s.substr(s.size() - 4), "\r\x1b[K");
}

// A report's measurements have no outcome lines: on a pipe, each item's end prints the
// status, after the label that names the report's place in `texel report all`.
TEST(Progress, ItemsWithoutOutcomesPrintTheirStatusOnAPipe) {
    const std::string s = written({Progress::Style::Lines, "surface "}, 3, [](Progress& p) {
        p.next("bump");
        p.next("relief 8");
        p.end();
        p.begin(2, "relief 16");
        p.end();
        p.end();  // nothing open: nothing printed
    });
    // Three lines, counts 1 to 3, each naming its item (times vary: compare the shape).
    ASSERT_EQ(std::count(s.begin(), s.end(), '\n'), 3) << s;
    EXPECT_EQ(s.rfind("surface [1/3] 0 s, ~0 s left: bump\n", 0), 0u) << s;
    EXPECT_NE(s.find("surface [2/3] "), std::string::npos) << s;
    EXPECT_NE(s.find(": relief 8\n"), std::string::npos) << s;
    EXPECT_NE(s.find("surface [3/3] 0 s: relief 16\n"), std::string::npos) << s;
}

TEST(Progress, QuietItemsPrintNothing) {
    const std::string s = written(Progress::Style::Quiet, 2, [](Progress& p) {
        p.next("one");
        p.next("two");
        p.end();
    });
    EXPECT_EQ(s, "");
}

TEST(Progress, ATerminalLabelsItsStatusLine) {
    const std::string s = written({Progress::Style::Terminal, "report 4/7, surface "}, 2,
                                  [](Progress& p) { p.next("bump"); });
    EXPECT_EQ(s.rfind("report 4/7, surface [0/2] 0 s: bump", 0), 0u) << s;
    EXPECT_EQ(s.find('\n'), std::string::npos) << s;
}

TEST(Progress, AFileIsNoTerminal) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(Progress::style_for(f, false), Progress::Style::Lines);
    EXPECT_EQ(Progress::style_for(f, true), Progress::Style::Quiet);
    std::fclose(f);
}

}  // namespace
}  // namespace texel
