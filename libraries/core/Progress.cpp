// SPDX-License-Identifier: GPL-3.0-or-later
// Progress: the \r-redrawn progress line.
#include "core/Progress.hpp"

#include "core/Log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <unistd.h>

namespace conflux {

namespace {
constexpr std::chrono::milliseconds redrawInterval{250};
}

Progress::Progress(double startTime, double endTime, bool enabled) : Progress(startTime, endTime, enabled, std::cout) {}

Progress::Progress(double startTime, double endTime, bool enabled, std::ostream& out)
    : startTime_(startTime), endTime_(endTime), enabled_(enabled), out_(out), start_(Clock::now()), time_(startTime) {}

Progress::~Progress() {
    if (drawn_ && !finished_) finish();
}

bool Progress::terminal() {
    return !Log::quiet() && ::isatty(::fileno(stdout)) == 1;
}

std::string Progress::duration(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0) return "--";
    const long long s = std::llround(seconds);
    char text[48];
    if (s < 60)
        std::snprintf(text, sizeof text, "%llds", s);
    else if (s < 3600)
        std::snprintf(text, sizeof text, "%lldm %02llds", s / 60, s % 60);
    else
        std::snprintf(text, sizeof text, "%lldh %02lldm", s / 3600, (s % 3600) / 60);
    return text;
}

std::string Progress::line(double time, double startTime, double endTime, double elapsedSeconds) {
    const double span = endTime - startTime;
    const double fraction = span > 0 ? std::clamp((time - startTime) / span, 0.0, 1.0) : 1.0;
    const double done = time - startTime;
    const double eta = done > 0 && elapsedSeconds > 0 ? (endTime - time) * elapsedSeconds / done : -1;
    char text[96];
    std::snprintf(text, sizeof text, "  t = %.6g s  [%3d %%]  ETA %s", time,
                  static_cast<int>(std::floor(100 * fraction)), duration(eta).c_str());
    return text;
}

void Progress::draw(Clock::time_point now) {
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string text = line(time_, startTime_, endTime_, elapsed);
    const std::size_t width = text.size();
    if (width < width_) text.append(width_ - width, ' ');
    width_ = width;
    out_ << '\r' << text << std::flush;
    lastDraw_ = now;
    drawn_ = true;
    ++redraws_;
}

void Progress::update(double time) {
    time_ = time;
    if (!enabled_ || finished_) return;
    const Clock::time_point now = Clock::now();
    if (drawn_ && now - lastDraw_ < redrawInterval) return;
    draw(now);
}

void Progress::finish() {
    if (!enabled_ || finished_) return;
    draw(Clock::now());
    out_ << '\n' << std::flush;
    finished_ = true;
}

} // namespace conflux
