// SPDX-License-Identifier: GPL-3.0-or-later
// TimeControl: the run control of system/controlDict — start and end time, the time step (fixed, or
// adjusted from the solver's stable step, METHOD.md §4.6) and when to write.
//
// Usage (system/controlDict; -printDict controlDict shows every key with its default):
//     application     meshfreeFoam;
//     startFrom       startTime;           // or latestTime: the last time directory holding cloud.vtp
//     startTime       0;
//     endTime         1;
//     deltaT          1e-4;                // the first step [s]
//     adjustTimeStep  yes;
//     maxCo           0.2;                 // COEFF_dt of METHOD §4.6 (the solver applies it)
//     maxDeltaT       0.01;
//     writeControl    adjustableRunTime;   // timeStep | runTime | adjustableRunTime
//     writeInterval   0.1;                 // [s], or a number of steps for timeStep
//     writeFormat     binary;
//     functions                            // function objects (flow/FunctionObjects.hpp)
//     {
//         front { type extent; region { type box; min (0 0); max (1 0.02); } axis x; direction max; }
//     }
//
//     TimeControl time(c, c.readSystem("controlDict"));
//     while (time.running()) {
//         const double dt = time.nextDeltaT(solver.stableDeltaT());   // maxCo already applied
//         ... step by dt ...
//         time.advance(dt);
//         if (time.writeTime()) writeCloud(..., c.timeDir(time.time()) / "cloud.vtp", time.time());
//     }
//
// Notes: times in seconds. Write times of runTime and adjustableRunTime are the multiples
// k·writeInterval, independent of startTime (as in OpenFOAM); a step counts as reaching one when it ends
// within half a step of it (OpenFOAM's rule). adjustableRunTime (with adjustTimeStep yes) shortens steps
// so that they land exactly on every write time and on endTime; timeStep writes when timeIndex is a
// multiple of writeInterval. The final time (endTime) is always a write time, so a finished run can be
// continued. The adjustable step is min(stable step, 1.2 × the previous step, maxDeltaT); the first
// step of a run is at most deltaT. Landing never exceeds the stable step: the next target (write time
// or endTime) is reached in the fewest steps of at most that step, all of equal length (OpenFOAM's
// adjustDeltaT), so a remainder below 0.1 of a step (or any other) is spread evenly over them and
// there are no tiny steps; each step is shorter than the stable one by at most 1/(steps left) of
// it, and the 1.2× growth after a write time starts from an almost full step. Re-evaluated every
// step, so a changing stable step is followed. With adjustTimeStep no, every step is deltaT,
// clipped only so that the last one ends on endTime. startFrom latestTime with no time directory holding
// cloud.vtp is a RuntimeError naming controlDict and the case. A latest time at or beyond endTime is
// accepted: running() is then false at once.
#pragma once

#include "core/Case.hpp"
#include "core/Keys.hpp"

#include <cstdint>
#include <optional>
#include <string>

namespace conflux {

enum class WriteControl { timeStep, runTime, adjustableRunTime };

/// "timeStep", "runTime", "adjustableRunTime" as in controlDict.
const char* toString(WriteControl control);

/// The declared keys of system/controlDict (for -printDict controlDict).
const Keys& controlDictKeys();

class TimeControl {
public:
    /// Check controlDict (InputError with file:line on bad input; each default used is logged) and set
    /// the time to the start time.
    TimeControl(const Case& c, const Dictionary& controlDict);

    /// The time the run starts from (latestTime resolved through Case::times()).
    double startTime() const { return startTime_; }
    double endTime() const { return settings_.endTime; }
    /// The current time, and the number of steps taken to reach it (0 at the start, unless restored).
    double time() const { return time_; }
    std::int64_t timeIndex() const { return timeIndex_; }
    /// The step that led to the current time (before the first step: the initial deltaT).
    double deltaT() const { return deltaT_; }
    /// The step before that.
    double deltaT0() const { return deltaT0_; }

    /// time < endTime (up to round-off).
    bool running() const;

    /// The next step, from the solver's stable step (maxCo already applied by the solver): limited to
    /// 1.2 × the previous step and maxDeltaT, landing on write times (adjustableRunTime) and on endTime
    /// (see the notes). RuntimeError for a stable step that is not positive (NaN, zero, negative).
    double nextDeltaT(double stableDeltaT) const;
    /// time += dt, timeIndex + 1; a time within round-off of a write time or endTime is set to it exactly.
    void advance(double dt);
    /// Whether the current time is a write time (evaluated by advance; false after construction/restore).
    bool writeTime() const { return writeTime_; }

    /// Continue a run: the state stored with a written time.
    void restore(double time, std::int64_t timeIndex, double deltaT, double deltaT0);

    /// The `functions` sub-dictionary of controlDict, or nullptr when there is none.
    const Dictionary* functions() const { return functions_ ? &*functions_ : nullptr; }
    double maxCo() const { return settings_.maxCo; }
    bool adjustTimeStep() const { return settings_.adjustTimeStep; }
    double maxDeltaT() const { return settings_.maxDeltaT; }
    WriteControl writeControl() const { return settings_.writeControl; }
    double writeInterval() const { return settings_.writeInterval; }
    /// The next write time k·writeInterval after the current time (runTime and adjustableRunTime only).
    double nextWriteTime() const;
    /// The `application` entry, or "" when not given.
    const std::string& application() const { return settings_.application; }

private:
    /// floor((t + dt/2) / writeInterval): the index of the last write time reached at t.
    std::int64_t writeIndexAt(double t, double dt) const;

    /// What controlDict says (after checking).
    struct Settings {
        std::string application;
        double endTime = 0;
        double deltaT = 0; ///< the initial (or, without adjustTimeStep, every) step
        bool adjustTimeStep = true;
        double maxCo = 0.2, maxDeltaT = 1e300;
        WriteControl writeControl = WriteControl::adjustableRunTime;
        double writeInterval = 0;
        std::int64_t writeSteps = 0; ///< writeInterval as a step count (timeStep)
    };
    Settings settings_;
    double startTime_ = 0;
    std::optional<Dictionary> functions_;

    double time_ = 0, deltaT_ = 0, deltaT0_ = 0;
    std::int64_t timeIndex_ = 0;
    std::int64_t writeIndex_ = 0; ///< writeIndexAt(time_) as last evaluated (runTime, adjustableRunTime)
    bool stepped_ = false;        ///< a step has been taken (or restored): the 1.2× growth limit applies
    bool writeTime_ = false;
};

} // namespace conflux
