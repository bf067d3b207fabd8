// SPDX-License-Identifier: GPL-3.0-or-later
// Progress: the progress line, its rate limit and the ETA.
#include "TestSupport.hpp"

#include "core/Progress.hpp"

#include <cstdio>
#include <limits>
#include <sstream>

#include <unistd.h>

using namespace conflux;
using conflux::test::contains;

TEST(Progress, FormatsTimePercentAndEta) {
    // 0.512 of 1 s done after 77 s: 0.488 s left at 0.00665 s/s → 73 s
    EXPECT_EQ(Progress::line(0.512, 0, 1, 77), "  t = 0.512 s  [ 51 %]  ETA 1m 13s");
    EXPECT_EQ(Progress::line(0, 0, 1, 5), "  t = 0 s  [  0 %]  ETA --");
    EXPECT_EQ(Progress::line(2, 0, 2, 10), "  t = 2 s  [100 %]  ETA 0s");
    EXPECT_EQ(Progress::line(1.25, 1, 1.5, 3600), "  t = 1.25 s  [ 50 %]  ETA 1h 00m");
}

TEST(Progress, FormatsDurations) {
    EXPECT_EQ(Progress::duration(12.4), "12s");
    EXPECT_EQ(Progress::duration(72), "1m 12s");
    EXPECT_EQ(Progress::duration(2 * 3600 + 5 * 60 + 3), "2h 05m");
    EXPECT_EQ(Progress::duration(-1), "--");
    EXPECT_EQ(Progress::duration(std::numeric_limits<double>::infinity()), "--");
}

TEST(Progress, RedrawsAtMostFourTimesASecond) {
    std::ostringstream out;
    Progress progress(0, 1, true, out);
    for (int i = 1; i <= 1000; ++i)
        progress.update(i * 1e-3); // far faster than 4 per second
    EXPECT_GE(progress.redraws(), 1);
    EXPECT_LE(progress.redraws(), 2); // the first, and one more only if the loop took over 0.25 s
    progress.finish();
    const std::string text = out.str();
    EXPECT_EQ(text.front(), '\r');
    EXPECT_EQ(text.back(), '\n');
    EXPECT_TRUE(contains(text, "t = 1 s  [100 %]")) << text; // finish() draws the last time
    progress.finish();                                       // once only
    EXPECT_EQ(out.str(), text);
}

TEST(Progress, PadsAShorterLineOverALongerOne) {
    std::ostringstream out;
    Progress progress(0, 100, true, out);
    progress.update(12.3456);
    const std::size_t first = out.str().size() - 1; // without the \r
    progress.update(1);                             // within 0.25 s: not drawn, but finish() draws it
    progress.finish();
    const std::string text = out.str();
    const std::string last = text.substr(text.rfind('\r') + 1);
    EXPECT_TRUE(contains(last, "t = 1 s")) << last;
    EXPECT_EQ(last.size() - 1, first) << "'" << last << "'"; // blanks cover the rest of the longer line
}

TEST(Progress, WritesNothingWhenDisabled) {
    std::ostringstream out;
    {
        Progress progress(0, 1, false, out);
        progress.update(0.5);
        progress.finish();
        EXPECT_FALSE(progress.enabled());
        EXPECT_EQ(progress.redraws(), 0);
    }
    EXPECT_EQ(out.str(), "");
}

TEST(Progress, EndsTheLineWhenDestroyedUnfinished) {
    std::ostringstream out;
    { Progress(0, 1, true, out).update(0.25); }
    EXPECT_EQ(out.str().back(), '\n');
}

TEST(Progress, IsOffWhenStdoutIsNotATerminal) {
    // ctest and CI capture stdout; a tty run of this test prints its state instead of failing.
    if (::isatty(::fileno(stdout)) == 1) GTEST_SKIP() << "stdout is a terminal here";
    EXPECT_FALSE(Progress::terminal());
}
