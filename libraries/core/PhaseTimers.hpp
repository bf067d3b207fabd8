// SPDX-License-Identifier: GPL-3.0-or-later
// PhaseTimers: wall-clock time per named phase of a solver, and its cost per point-step.
//
// Usage:
//     PhaseTimers timers;
//     { ScopedPhase p(timers, "move points"); movePoints(); }          // or timers.start/stop
//     { ScopedPhase p(timers, "flow step");
//       ...; { ScopedPhase q(timers, "pressure solve"); solve(); } }    // nested: counted once
//     timers.addPointSteps(cloud.size());                               // once per time step
//     Log::info(timers.table());
//
// Notes: phases are listed in the order they were first seen. Time is exclusive ("self" time): while a
// nested phase runs, the enclosing one is paused, so the phases add up to the total and nothing is
// counted twice. stop() must name the innermost running phase (RuntimeError otherwise). A point-step
// is one point advanced by one time step; the table gives each phase in total seconds, % of the total
// and µs per point-step ("-" before any point-steps are counted). add() books seconds directly (work
// timed elsewhere; tests). Seconds of std::chrono::steady_clock. Not thread-safe: time on one thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace conflux {

class PhaseTimers {
public:
    using Clock = std::chrono::steady_clock;

    /// Start timing `phase` (pausing the running one, if any).
    void start(const std::string& phase);
    /// Stop the innermost running phase, which must be `phase`; the enclosing one resumes.
    void stop(const std::string& phase);
    /// Book `seconds` (>= 0) to `phase` without timing it.
    void add(const std::string& phase, double seconds);
    void addPointSteps(std::int64_t n);

    /// Phase names in the order first seen.
    std::vector<std::string> phases() const;
    /// Seconds booked to `phase` (0 for a phase never seen); a running phase counts up to now.
    double seconds(const std::string& phase) const;
    /// The sum over all phases.
    double total() const;
    std::int64_t pointSteps() const { return pointSteps_; }
    /// Phase names of the running phases, outermost first.
    std::vector<std::string> running() const;

    /// The table: one line per phase (seconds, % of total, µs per point-step) and a total line.
    std::string table() const;

private:
    struct Phase {
        std::string name;
        double seconds = 0;
    };
    std::size_t indexOf(const std::string& phase); // adds it when new
    double runningSeconds(std::size_t index) const;

    std::vector<Phase> phases_;
    std::vector<std::size_t> stack_; ///< running phases, innermost last; only the innermost is timed
    Clock::time_point since_{};      ///< when the innermost running phase was (re)started
    std::int64_t pointSteps_ = 0;
};

/// Times one phase for the lifetime of the object.
class ScopedPhase {
public:
    ScopedPhase(PhaseTimers& timers, std::string phase);
    ~ScopedPhase();
    ScopedPhase(const ScopedPhase&) = delete;
    ScopedPhase& operator=(const ScopedPhase&) = delete;

private:
    PhaseTimers& timers_;
    std::string phase_;
};

} // namespace conflux
