// SPDX-License-Identifier: GPL-3.0-or-later
// TimeControl: controlDict parsing, the adjustable step, write times, latestTime and restarts.
#include "TestSupport.hpp"

#include "core/Log.hpp"
#include "core/TimeControl.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;
using conflux::test::TempDir;

namespace {

// The snippet of TimeControl.hpp's header, verbatim.
const char* const headerSnippet = R"(
application     meshfreeFoam;
startFrom       startTime;           // or latestTime: the last time directory holding cloud.vtp
startTime       0;
endTime         1;
deltaT          1e-4;                // the first step [s]
adjustTimeStep  yes;
maxCo           0.2;                 // COEFF_dt of METHOD §4.6 (the solver applies it)
maxDeltaT       0.01;
writeControl    adjustableRunTime;   // timeStep | runTime | adjustableRunTime
writeInterval   0.1;                 // [s], or a number of steps for timeStep
writeFormat     binary;
functions                            // function objects (flow/FunctionObjects.hpp)
{
    front { type extent; region { type box; min (0 0); max (1 0.02); } axis x; direction max; }
}
)";

TimeControl control(const std::string& text, const Case& c = Case(".")) {
    return TimeControl(c, Dictionary::readString(text, "controlDict"));
}

/// Run to the end with a constant stable step; the times written and every step taken.
struct RunRecord {
    std::vector<double> writeTimes;
    std::vector<double> steps;
    std::vector<double> times; ///< the time after each step
};

RunRecord run(TimeControl& time, double stable) {
    RunRecord r;
    while (time.running()) {
        const double dt = time.nextDeltaT(stable);
        time.advance(dt);
        r.steps.push_back(dt);
        r.times.push_back(time.time());
        if (time.writeTime()) r.writeTimes.push_back(time.time());
        if (r.steps.size() > 100000) break; // a test failure, not a hang
    }
    return r;
}

} // namespace

TEST(TimeControl, ParsesTheControlDictOfItsHeader) {
    const TimeControl time = control(headerSnippet);
    EXPECT_EQ(time.application(), "meshfreeFoam");
    EXPECT_EQ(time.startTime(), 0);
    EXPECT_EQ(time.endTime(), 1);
    EXPECT_EQ(time.time(), 0);
    EXPECT_EQ(time.timeIndex(), 0);
    EXPECT_EQ(time.deltaT(), 1e-4);
    EXPECT_EQ(time.deltaT0(), 1e-4);
    EXPECT_TRUE(time.adjustTimeStep());
    EXPECT_EQ(time.maxCo(), 0.2);
    EXPECT_EQ(time.maxDeltaT(), 0.01);
    EXPECT_EQ(time.writeControl(), WriteControl::adjustableRunTime);
    EXPECT_EQ(time.writeInterval(), 0.1);
    EXPECT_TRUE(time.running());
    EXPECT_FALSE(time.writeTime());
    ASSERT_NE(time.functions(), nullptr);
    EXPECT_EQ(time.functions()->keys(), std::vector<std::string>{"front"});
    EXPECT_EQ(time.functions()->subDict("front").get<std::string>("type"), "extent");
}

TEST(TimeControl, FillsAndLogsEveryDefault) {
    Log::setQuiet(false);
    testing::internal::CaptureStdout();
    const TimeControl time = control("endTime 2; deltaT 0.001; writeInterval 0.5;");
    const std::string log = testing::internal::GetCapturedStdout();
    EXPECT_EQ(time.application(), "");
    EXPECT_EQ(time.startTime(), 0);
    EXPECT_TRUE(time.adjustTimeStep());
    EXPECT_EQ(time.maxCo(), 0.2);
    EXPECT_EQ(time.maxDeltaT(), 1e300);
    EXPECT_EQ(time.writeControl(), WriteControl::adjustableRunTime);
    EXPECT_EQ(time.functions(), nullptr);
    for (const char* line : {"controlDict: startFrom not given, using the default startTime",
                             "controlDict: startTime not given, using the default 0",
                             "controlDict: adjustTimeStep not given, using the default yes",
                             "controlDict: maxCo not given, using the default 0.2",
                             "controlDict: maxDeltaT not given, using the default 1e300",
                             "controlDict: writeControl not given, using the default adjustableRunTime",
                             "controlDict: writeFormat not given, using the default binary"})
        EXPECT_TRUE(contains(log, line)) << line << "\n" << log;
    EXPECT_TRUE(contains(controlDictKeys().annotated(), "maxCo")) << controlDictKeys().annotated();
}

TEST(TimeControl, RejectsEveryBadInputWithFileAndLine) {
    Log::setQuiet(true);
    const std::string base = "deltaT 0.001;\nwriteInterval 0.1;\n"; // lines 1-2
    struct BadInput {
        std::string text; // appended as line 3 (and later)
        std::vector<std::string> parts;
    };
    const std::vector<BadInput> cases = {
        {"endTme 1;", {"controlDict:3:", "endTme", "did you mean 'endTime'?"}},
        {"", {"controlDict", "endTime", "required"}},
        {"endTime 0;", {"controlDict:3:", "endTime", "> startTime (0)"}},
        {"startTime 2;\nendTime 1;", {"controlDict:4:", "endTime", "> startTime (2)"}},
        {"endTime 1; deltaT 0;", {"controlDict:3:", "deltaT", "> 0"}},
        {"endTime 1; deltaT 1e-300; adjustTimeStep no;",
         {"controlDict:3:", "deltaT", "reaches endTime in at most 1e9 steps", "1e+300 steps from startTime 0"}},
        {"endTime 1; maxCo 0;", {"controlDict:3:", "maxCo", "in (0, 1]"}},
        {"endTime 1; maxCo 1.5;", {"controlDict:3:", "maxCo", "in (0, 1]"}},
        {"endTime 1; maxDeltaT -1;", {"controlDict:3:", "maxDeltaT", "> 0"}},
        {"endTime 1; adjustTimeStep maybe;", {"controlDict:3:", "adjustTimeStep", "switch"}},
        {"endTime 1; writeControl clockTime;",
         {"controlDict:3:", "writeControl", "timeStep runTime adjustableRunTime"}},
        {"endTime 1; writeInterval 0;", {"controlDict:3:", "writeInterval", "> 0"}},
        {"endTime 1; writeControl timeStep; writeInterval 2.5;", {"controlDict:3:", "writeInterval", "whole number"}},
        {"endTime 1; writeFormat ascii;", {"controlDict:3:", "writeFormat", "only binary is supported"}},
        {"endTime 1; writeFormat binry;", {"controlDict:3:", "writeFormat", "did you mean 'binary'?"}},
        {"endTime 1; startFrom latest;", {"controlDict:3:", "startFrom", "startTime latestTime"}},
        {"endTime 1; functions (a b);", {"controlDict:3:", "functions", "sub-dictionary"}},
        {"endTime 1; application (a);", {"controlDict:3:", "application", "word"}},
    };
    for (const BadInput& c : cases) {
        const std::string msg = inputError([&] { control(base + c.text + "\n"); });
        for (const std::string& part : c.parts)
            EXPECT_TRUE(contains(msg, part)) << "input: " << c.text << "\nmissing: " << part << "\nmessage: " << msg;
    }
}

TEST(TimeControl, AdjustableRunTimeLandsExactlyOnWriteTimesWithoutTinySteps) {
    TimeControl time = control("endTime 0.5; deltaT 0.01; writeInterval 0.1;");
    const double stable = 0.013; // 0.1 / 0.013 = 7.7: each interval takes 8 equal steps of 0.0125
    const RunRecord r = run(time, stable);
    ASSERT_EQ(r.writeTimes.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) {
        EXPECT_EQ(r.writeTimes[k], static_cast<double>(k + 1) * 0.1); // exactly k·writeInterval
        EXPECT_EQ(Case::timeName(r.writeTimes[k]), std::vector<std::string>({"0.1", "0.2", "0.3", "0.4", "0.5"})[k]);
    }
    EXPECT_EQ(time.time(), 0.5);
    EXPECT_FALSE(time.running());
    EXPECT_EQ(r.steps.front(), 0.01); // the first step is at most deltaT
    for (std::size_t i = 1; i < r.steps.size(); ++i) {
        EXPECT_LE(r.steps[i], stable * (1 + 1e-12));
        EXPECT_LE(r.steps[i], 1.2 * r.steps[i - 1] * (1 + 1e-12));
    }
    // No sliver: the first interval (growing from deltaT) takes 0.01 then 8 × 0.01125, every later one
    // 8 equal steps of 0.1/8.
    EXPECT_EQ(*std::min_element(r.steps.begin(), r.steps.end()), 0.01);
    for (std::size_t i = 0; i < r.steps.size(); ++i)
        if (r.times[i] > 0.1 + 1e-12) {
            EXPECT_NEAR(r.steps[i], 0.0125, 1e-15) << "step ending at " << r.times[i];
        }
    EXPECT_EQ(r.steps.size(), 9u + 4 * 8);
    EXPECT_EQ(time.timeIndex(), static_cast<std::int64_t>(r.steps.size()));
}

TEST(TimeControl, SpreadsASmallRemainderEvenlyOverTheInterval) {
    // 0.1 / 0.0099 = 10.1: ten full steps would leave 0.001 (0.1 of a step); eleven equal ones are taken.
    TimeControl time = control("endTime 0.2; deltaT 0.0099; writeInterval 0.1;");
    const RunRecord r = run(time, 0.0099);
    ASSERT_EQ(r.steps.size(), 22u);
    for (double dt : r.steps)
        EXPECT_NEAR(dt, 0.1 / 11, 1e-15);
    EXPECT_EQ(r.writeTimes, (std::vector<double>{0.1, 0.2}));
}

TEST(TimeControl, LimitsGrowthAndTheLargestStep) {
    // Landing on the write time 5 shortens each step by at most dt/steps (< 1e-3 relative here).
    TimeControl time = control("endTime 10; deltaT 0.001; maxDeltaT 0.004; writeInterval 5;");
    std::vector<double> steps;
    for (int i = 0; i < 12; ++i) {
        const double dt = time.nextDeltaT(1.0); // the solver would allow a huge step
        time.advance(dt);
        steps.push_back(dt);
    }
    EXPECT_EQ(steps[0], 0.001);
    for (std::size_t i = 1; i < steps.size(); ++i) {
        const double expected = std::min(0.004, 1.2 * steps[i - 1]);
        EXPECT_LE(steps[i], expected);
        EXPECT_NEAR(steps[i], expected, 1e-3 * expected) << i;
    }
    EXPECT_NEAR(steps.back(), 0.004, 4e-6);
    EXPECT_EQ(time.deltaT(), steps.back());
    EXPECT_EQ(time.deltaT0(), steps[steps.size() - 2]);
    // A falling stable step is followed at once.
    EXPECT_NEAR(time.nextDeltaT(0.0005), 0.0005, 1e-7);
    EXPECT_LE(time.nextDeltaT(0.0005), 0.0005);
}

TEST(TimeControl, KeepsAFixedStepAndClipsOnlyTheLastOne) {
    TimeControl time = control("endTime 0.105; deltaT 0.01; adjustTimeStep no; writeControl adjustableRunTime; "
                               "writeInterval 0.05;");
    const RunRecord r = run(time, 1e-6); // ignored without adjustTimeStep
    ASSERT_EQ(r.steps.size(), 11u);
    for (std::size_t i = 0; i < 10; ++i)
        EXPECT_EQ(r.steps[i], 0.01);
    EXPECT_NEAR(r.steps.back(), 0.005, 1e-12);
    EXPECT_EQ(time.time(), 0.105);
    // the steps nearest 0.05 and 0.1, then the final time
    ASSERT_EQ(r.writeTimes.size(), 3u);
    EXPECT_EQ(r.writeTimes[0], 0.05);
    EXPECT_EQ(r.writeTimes[1], 0.1);
    EXPECT_EQ(r.writeTimes[2], 0.105);
}

TEST(TimeControl, RunTimeWritesAtTheStepNearestEachMultiple) {
    TimeControl time = control("endTime 0.3; deltaT 0.03; adjustTimeStep no; writeControl runTime; writeInterval 0.1;");
    const RunRecord r = run(time, 1.0);
    // steps end at 0.03, 0.06, ...: 0.09 is nearest 0.1, 0.21 nearest 0.2, 0.3 is 0.3 and the end
    ASSERT_EQ(r.writeTimes.size(), 3u);
    EXPECT_NEAR(r.writeTimes[0], 0.09, 1e-12);
    EXPECT_NEAR(r.writeTimes[1], 0.21, 1e-12);
    EXPECT_EQ(r.writeTimes[2], 0.3);
}

TEST(TimeControl, WriteTimesAreMultiplesOfTheIntervalWhateverTheStartTime) {
    TimeControl time = control("startTime 0.07; endTime 0.3; deltaT 0.01; writeInterval 0.1;");
    const RunRecord r = run(time, 0.01);
    EXPECT_EQ(r.writeTimes, (std::vector<double>{0.1, 0.2, 0.3}));
    EXPECT_EQ(time.time(), 0.3); // the final time is endTime itself
}

TEST(TimeControl, TimeStepWritesEveryNthStepAndAtTheEnd) {
    TimeControl time = control("endTime 1; deltaT 0.1; adjustTimeStep no; writeControl timeStep; writeInterval 3;");
    std::vector<std::int64_t> written;
    while (time.running()) {
        time.advance(time.nextDeltaT(1.0));
        if (time.writeTime()) written.push_back(time.timeIndex());
    }
    EXPECT_EQ(written, (std::vector<std::int64_t>{3, 6, 9, 10}));
    EXPECT_EQ(time.time(), 1.0);
}

TEST(TimeControl, StartsFromTheLatestTimeHoldingACloud) {
    TempDir dir;
    dir.write("0/cloud.vtp", "x");
    dir.write("0.5/cloud.vtp", "x");
    std::filesystem::create_directories(dir.path() / "0.75"); // no cloud: not a time to start from
    dir.write("constant/transportProperties", "rho 1000;");
    const Case c(dir.path());
    const TimeControl time = control("startFrom latestTime; endTime 1; deltaT 0.01; writeInterval 0.1;", c);
    EXPECT_EQ(time.startTime(), 0.5);
    EXPECT_EQ(time.time(), 0.5);
    EXPECT_TRUE(time.running());

    TempDir empty;
    std::filesystem::create_directories(empty.path() / "0");
    try {
        control("endTime 1;\nstartFrom latestTime; deltaT 0.01; writeInterval 0.1;", Case(empty.path()));
        ADD_FAILURE() << "expected a RuntimeError";
    } catch (const RuntimeError& e) {
        EXPECT_TRUE(contains(e.what(), "controlDict:2: keyword 'startFrom'")) << e.what();
        EXPECT_TRUE(contains(e.what(), "cloud.vtp")) << e.what();
    }
    // A latest time at endTime: nothing to run.
    TempDir done;
    done.write("1/cloud.vtp", "x");
    const TimeControl finished =
        control("startFrom latestTime; endTime 1; deltaT 0.01; writeInterval 0.1;", Case(done.path()));
    EXPECT_FALSE(finished.running());
}

TEST(TimeControl, RestoresAStoredStateAndContinuesFromIt) {
    TimeControl time = control("endTime 1; deltaT 0.01; writeInterval 0.1;");
    time.restore(0.3, 40, 0.004, 0.0038);
    EXPECT_EQ(time.time(), 0.3);
    EXPECT_EQ(time.timeIndex(), 40);
    EXPECT_EQ(time.deltaT(), 0.004);
    EXPECT_EQ(time.deltaT0(), 0.0038);
    EXPECT_FALSE(time.writeTime());
    EXPECT_NEAR(time.nextWriteTime(), 0.4, 1e-15);
    const double dt = time.nextDeltaT(1.0);
    EXPECT_NEAR(dt, 0.1 / 21, 1e-15); // 1.2 × 0.004 = 0.0048 → 21 equal steps to 0.4
    time.advance(dt);
    EXPECT_EQ(time.timeIndex(), 41);
    EXPECT_EQ(time.deltaT0(), 0.004);
    EXPECT_THROW(time.restore(0.3, 40, 0, 0.001), RuntimeError);
}

TEST(TimeControl, RejectsAStableStepThatIsNotPositive) {
    TimeControl time = control("endTime 1; deltaT 0.01; writeInterval 0.1;");
    EXPECT_THROW(time.nextDeltaT(0), RuntimeError);
    EXPECT_THROW(time.nextDeltaT(-1), RuntimeError);
    EXPECT_THROW(time.nextDeltaT(std::nan("")), RuntimeError);
    EXPECT_THROW(time.advance(0), RuntimeError);
    EXPECT_EQ(time.nextDeltaT(std::numeric_limits<double>::infinity()), 0.01); // no bound from the solver
}

TEST(TimeControl, NeverStepsPastEndTime) {
    TimeControl time = control("endTime 0.33; deltaT 0.01; writeControl runTime; writeInterval 0.1;");
    const RunRecord r = run(time, 0.04);
    EXPECT_EQ(time.time(), 0.33);
    EXPECT_EQ(r.writeTimes.back(), 0.33);
    for (double dt : r.steps)
        EXPECT_LE(dt, 0.04 * (1 + 1e-12));
    EXPECT_EQ(time.nextDeltaT(0.01), 0); // not running: nothing left
}
