// SPDX-License-Identifier: GPL-3.0-or-later
// Progress: a one-line progress indicator for a time loop, redrawn in place on a terminal.
//
// Usage:
//     Progress progress(time.startTime(), time.endTime(), Progress::terminal());
//     while (time.running()) { ...; time.advance(dt); progress.update(time.time()); }
//     progress.finish();
//     // stdout:  "\r  t = 0.512 s  [ 34 %]  ETA 1m 12s"
//
// Notes: enabled only when asked (pass Progress::terminal(): stdout is a terminal and Log is not quiet;
// pass false to force it off, e.g. for a log file, where \r lines would be noise). update() redraws at
// most 4 times per second (the first call always draws); finish() draws the final state and ends the
// line. The ETA is the remaining simulated time divided by the rate (simulated seconds per wall-clock
// second) since construction; "ETA --" until the time has moved. Times in seconds. Writes to the stream
// given (std::cout by default), which must outlive the Progress. Not thread-safe.
#pragma once

#include <chrono>
#include <iosfwd>
#include <string>

namespace conflux {

class Progress {
public:
    using Clock = std::chrono::steady_clock;

    Progress(double startTime, double endTime, bool enabled);
    Progress(double startTime, double endTime, bool enabled, std::ostream& out);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// Whether stdout is a terminal and Log is not quiet (the default for enabling).
    static bool terminal();

    /// Redraw for the current time, unless the last redraw was less than 0.25 s ago.
    void update(double time);
    /// Draw the last time given and end the line (once; also done by the destructor if needed).
    void finish();

    bool enabled() const { return enabled_; }
    /// How many times the line was drawn (for tests).
    int redraws() const { return redraws_; }

    /// The line (without \r): "  t = 0.512 s  [ 34 %]  ETA 1m 12s", after `elapsed` wall seconds.
    static std::string line(double time, double startTime, double endTime, double elapsedSeconds);
    /// "12s", "1m 12s", "2h 05m", "--" (negative or not finite).
    static std::string duration(double seconds);

private:
    void draw(Clock::time_point now);

    double startTime_, endTime_;
    bool enabled_;
    std::ostream& out_;
    Clock::time_point start_;
    Clock::time_point lastDraw_{};
    bool drawn_ = false;
    bool finished_ = false;
    double time_;
    std::size_t width_ = 0; ///< length of the last line drawn (a shorter one is padded over it)
    int redraws_ = 0;
};

} // namespace conflux
