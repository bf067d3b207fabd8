// SPDX-License-Identifier: GPL-3.0-or-later
// PhaseTimers: exclusive time per phase, point-step costs, and the table.
#include "TestSupport.hpp"

#include "core/PhaseTimers.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

using namespace conflux;
using conflux::test::contains;

namespace {

/// Busy work for at least `seconds` of wall time (no sleeping: the clock must see running code).
double busy(double seconds) {
    const auto start = std::chrono::steady_clock::now();
    volatile double x = 0;
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds)
        for (int i = 0; i < 1000; ++i)
            x = x + std::sqrt(static_cast<double>(i));
    return x;
}

/// The numbers of one table line, after its name.
std::vector<std::string> columns(const std::string& table, const std::string& name) {
    std::istringstream lines(table);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::string first;
        words >> first;
        if (first != name) continue;
        std::vector<std::string> out;
        for (std::string w; words >> w;)
            out.push_back(w);
        return out;
    }
    return {};
}

} // namespace

TEST(PhaseTimers, TabulatesBookedSecondsPerPointStep) {
    PhaseTimers timers;
    timers.add("move points", 1.0);
    timers.add("pressure", 3.0);
    timers.add("move points", 1.0); // accumulates
    timers.addPointSteps(1000);
    timers.addPointSteps(1000);
    EXPECT_EQ(timers.phases(), (std::vector<std::string>{"move points", "pressure"}));
    EXPECT_DOUBLE_EQ(timers.seconds("move points"), 2.0);
    EXPECT_DOUBLE_EQ(timers.total(), 5.0);
    EXPECT_EQ(timers.pointSteps(), 2000);
    EXPECT_EQ(timers.seconds("never"), 0);

    const std::string table = timers.table();
    // "pressure 3.0000 60.0 1500": 3 s over 2000 point-steps is 1500 µs each
    EXPECT_EQ(columns(table, "pressure"), (std::vector<std::string>{"3.0000", "60.0", "1500"})) << table;
    EXPECT_EQ(columns(table, "move"), (std::vector<std::string>{"points", "2.0000", "40.0", "1000"})) << table;
    EXPECT_EQ(columns(table, "total"), (std::vector<std::string>{"5.0000", "100.0", "2500"})) << table;
    EXPECT_LT(table.find("move points"), table.find("pressure")); // order of first appearance
    EXPECT_TRUE(contains(table, "(2000 point-steps)")) << table;
}

TEST(PhaseTimers, ShowsNoPerPointCostBeforePointStepsAreCounted) {
    PhaseTimers timers;
    timers.add("volumes", 0.5);
    EXPECT_EQ(columns(timers.table(), "volumes"), (std::vector<std::string>{"0.5000", "100.0", "-"}));
}

TEST(PhaseTimers, TimesNestedPhasesExclusivelySoTheyAddUp) {
    PhaseTimers timers;
    {
        ScopedPhase outer(timers, "flow step");
        busy(0.02);
        {
            ScopedPhase inner(timers, "pressure solve");
            busy(0.03);
            EXPECT_EQ(timers.running(), (std::vector<std::string>{"flow step", "pressure solve"}));
        }
        busy(0.01);
    }
    timers.start("output");
    busy(0.01);
    timers.stop("output");
    const double flow = timers.seconds("flow step"), pressure = timers.seconds("pressure solve");
    const double output = timers.seconds("output");
    // busy() overshoots by a loop of 1000 square roots at most (microseconds); a loaded machine may stretch it.
    EXPECT_GE(flow, 0.03);
    EXPECT_LT(flow, 0.03 + 0.02);
    EXPECT_GE(pressure, 0.03);
    EXPECT_LT(pressure, 0.03 + 0.02);
    EXPECT_GE(output, 0.01);
    EXPECT_DOUBLE_EQ(timers.total(), flow + pressure + output);
    EXPECT_TRUE(timers.running().empty());
}

TEST(PhaseTimers, RejectsMismatchedStopsAndRestarts) {
    PhaseTimers timers;
    EXPECT_THROW(timers.stop("volumes"), RuntimeError);
    timers.start("volumes");
    EXPECT_THROW(timers.start("volumes"), RuntimeError);
    timers.start("delaunay");
    EXPECT_THROW(timers.stop("volumes"), RuntimeError); // not the innermost
    timers.stop("delaunay");
    timers.stop("volumes");
    EXPECT_THROW(timers.add("volumes", -1), RuntimeError);
}
