// core/progress.hpp: the status text, and what each style writes (a terminal's redrawn
// line; a pipe's plain lines, as texel batch and --turntable printed them before; quiet).

#include "core/progress.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace texel {
namespace {

// Everything a Progress of `style` wrote into a temporary file.
template <typename F>
std::string written(Progress::Style style, std::size_t total, F&& work) {
    std::FILE* f = std::tmpfile();
    EXPECT_NE(f, nullptr);
    {
        Progress p(total, style, f);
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

TEST(Progress, AFileIsNoTerminal) {
    std::FILE* f = std::tmpfile();
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(Progress::style_for(f, false), Progress::Style::Lines);
    EXPECT_EQ(Progress::style_for(f, true), Progress::Style::Quiet);
    std::fclose(f);
}

}  // namespace
}  // namespace texel
