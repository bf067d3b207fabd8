// SPDX-License-Identifier: GPL-3.0-or-later
// PhaseTimers: exclusive wall time per phase and the per-point-step table.
#include "core/PhaseTimers.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>

namespace conflux {

namespace {
double secondsBetween(PhaseTimers::Clock::time_point a, PhaseTimers::Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}
} // namespace

std::size_t PhaseTimers::indexOf(const std::string& phase) {
    for (std::size_t i = 0; i < phases_.size(); ++i)
        if (phases_[i].name == phase) return i;
    phases_.push_back({phase, 0});
    return phases_.size() - 1;
}

void PhaseTimers::start(const std::string& phase) {
    const Clock::time_point now = Clock::now();
    const std::size_t index = indexOf(phase);
    if (std::find(stack_.begin(), stack_.end(), index) != stack_.end())
        throw RuntimeError("PhaseTimers: phase '" + phase + "' started while it is running");
    if (!stack_.empty()) phases_[stack_.back()].seconds += secondsBetween(since_, now);
    stack_.push_back(index);
    since_ = now;
}

void PhaseTimers::stop(const std::string& phase) {
    const Clock::time_point now = Clock::now();
    if (stack_.empty() || phases_[stack_.back()].name != phase)
        throw RuntimeError("PhaseTimers: stop('" + phase + "') but the innermost running phase is " +
                           (stack_.empty() ? std::string("none") : "'" + phases_[stack_.back()].name + "'"));
    phases_[stack_.back()].seconds += secondsBetween(since_, now);
    stack_.pop_back();
    since_ = now; // the enclosing phase resumes
}

void PhaseTimers::add(const std::string& phase, double seconds) {
    if (!(seconds >= 0)) throw RuntimeError("PhaseTimers: cannot add " + std::to_string(seconds) + " s to " + phase);
    phases_[indexOf(phase)].seconds += seconds;
}

void PhaseTimers::addPointSteps(std::int64_t n) {
    pointSteps_ += n;
}

std::vector<std::string> PhaseTimers::phases() const {
    std::vector<std::string> names;
    for (const Phase& p : phases_)
        names.push_back(p.name);
    return names;
}

double PhaseTimers::runningSeconds(std::size_t index) const {
    double s = phases_[index].seconds;
    if (!stack_.empty() && stack_.back() == index) s += secondsBetween(since_, Clock::now());
    return s;
}

double PhaseTimers::seconds(const std::string& phase) const {
    for (std::size_t i = 0; i < phases_.size(); ++i)
        if (phases_[i].name == phase) return runningSeconds(i);
    return 0;
}

double PhaseTimers::total() const {
    double sum = 0;
    for (std::size_t i = 0; i < phases_.size(); ++i)
        sum += runningSeconds(i);
    return sum;
}

std::vector<std::string> PhaseTimers::running() const {
    std::vector<std::string> names;
    for (std::size_t index : stack_)
        names.push_back(phases_[index].name);
    return names;
}

std::string PhaseTimers::table() const {
    std::size_t width = 5; // "total"
    for (const Phase& p : phases_)
        width = std::max(width, p.name.size());
    const int w = static_cast<int>(width);
    const double sum = total();
    char line[512];
    std::string out;
    std::snprintf(line, sizeof line, "  %-*s %12s %7s %14s\n", w, "phase", "time [s]", "%", "µs/point-step");
    out += line;
    auto row = [&](const std::string& name, double s) {
        const double percent = sum > 0 ? 100 * s / sum : 0;
        char perPoint[32] = "-";
        if (pointSteps_ > 0)
            std::snprintf(perPoint, sizeof perPoint, "%.4g", 1e6 * s / static_cast<double>(pointSteps_));
        std::snprintf(line, sizeof line, "  %-*s %12.4f %7.1f %13s\n", w, name.c_str(), s, percent, perPoint);
        out += line;
    };
    for (std::size_t i = 0; i < phases_.size(); ++i)
        row(phases_[i].name, runningSeconds(i));
    row("total", sum);
    std::snprintf(line, sizeof line, "  (%lld point-steps)\n", static_cast<long long>(pointSteps_));
    out += line;
    return out;
}

ScopedPhase::ScopedPhase(PhaseTimers& timers, std::string phase) : timers_(timers), phase_(std::move(phase)) {
    timers_.start(phase_);
}

ScopedPhase::~ScopedPhase() {
    try {
        timers_.stop(phase_);
    } catch (const RuntimeError& e) {
        Log::warning(e.what()); // destructors must not throw
    }
}

} // namespace conflux
