// SPDX-License-Identifier: GPL-3.0-or-later
// TimeControl: controlDict keys, the adjustable time step (METHOD.md §4.6) and write times.
#include "core/TimeControl.hpp"

#include "core/Log.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace conflux {

namespace {

constexpr double growthLimit = 1.2; // METHOD §4.6: Δt^{n+1} <= 1.2 Δt^n

std::string number(double x) {
    std::ostringstream os;
    os.precision(12);
    os << x;
    return os.str();
}

std::string written(const Entry& e) {
    std::string out;
    for (const Token& t : e.tokens) {
        if (!out.empty()) out += ' ';
        out += t.str();
    }
    return "'" + out + "'";
}

/// A time t within round-off of a target lands on it exactly (so that write times are k·writeInterval
/// and the last time is endTime, not 0.30000000000000004 or 0.9999999999999999).
bool closeTo(double t, double target, double dt) {
    const double tolerance = std::max(1e-9 * dt, 8 * std::numeric_limits<double>::epsilon() * std::abs(target));
    return std::abs(t - target) <= tolerance;
}

} // namespace

const char* toString(WriteControl control) {
    switch (control) {
    case WriteControl::timeStep:
        return "timeStep";
    case WriteControl::runTime:
        return "runTime";
    case WriteControl::adjustableRunTime:
        return "adjustableRunTime";
    }
    return "?";
}

const Keys& controlDictKeys() {
    static const Keys keys = [] {
        Keys k("controlDict", "Run control: times, time step and writing (system/controlDict)");
        k.word("application", "the solver this case is meant for (informative)").optional();
        k.word("startFrom", "start at startTime, or at the latest time directory holding cloud.vtp")
            .defaultValue("startTime")
            .oneOf({"startTime", "latestTime"});
        k.scalar("startTime", "the start time of startFrom startTime [s]").defaultValue("0");
        k.scalar("endTime", "the time the run ends, greater than startTime [s]").required();
        k.scalar("deltaT", "the first time step; every step with adjustTimeStep no [s]").required().positive();
        k.boolean("adjustTimeStep", "adjust the step to the stable step of the solver (METHOD §4.6)")
            .defaultValue("yes");
        k.scalar("maxCo", "COEFF_dt: a point moves at most maxCo·h per step (METHOD §4.6)")
            .defaultValue("0.2")
            .min(0, false)
            .max(1);
        k.scalar("maxDeltaT", "the largest adjusted time step [s]").defaultValue("1e300").positive();
        k.word("writeControl", "when to write: every writeInterval steps, or every writeInterval seconds "
                               "(adjustableRunTime: steps shortened to land on the write times)")
            .defaultValue("adjustableRunTime")
            .oneOf({"timeStep", "runTime", "adjustableRunTime"});
        k.scalar("writeInterval", "seconds between writes, or steps for writeControl timeStep").required().positive();
        k.word("writeFormat", "format of the written clouds (only binary is supported)")
            .defaultValue("binary")
            .oneOf({"binary"});
        k.dict("functions", "function objects, each `name { type ...; ... }` (-printDict functionObject)",
               Keys("functions", "function objects by name"))
            .optional();
        return k;
    }();
    return keys;
}

TimeControl::TimeControl(const Case& c, const Dictionary& controlDict) {
    // `functions` holds entries of any name, checked by FunctionObjects; the rest is checked here.
    Dictionary body = controlDict;
    if (controlDict.has("functions")) {
        if (!controlDict.isDict("functions"))
            throw InputError(controlDict.whereOf("functions"), "functions",
                             "a sub-dictionary of function objects { name { type ...; } ... }",
                             written(controlDict.entry("functions")));
        functions_ = controlDict.subDict("functions");
        body.remove("functions");
    }
    if (body.has("writeFormat")) {
        const Entry& e = body.entry("writeFormat");
        if (e.tokens.size() == 1 && e.tokens.front().kind == Token::Kind::word && e.tokens.front().text == "ascii")
            throw InputError(e.where, "writeFormat", "binary (only binary is supported)", "'ascii'");
    }
    const Dictionary d = controlDictKeys().check(body);

    if (d.has("application")) settings_.application = d.get<std::string>("application");
    const double startTimeKey = d.get<double>("startTime");
    settings_.endTime = d.get<double>("endTime");
    if (!(settings_.endTime > startTimeKey))
        throw InputError(d.whereOf("endTime"), "endTime", "a scalar > startTime (" + number(startTimeKey) + ")",
                         written(d.entry("endTime")));
    settings_.deltaT = d.get<double>("deltaT");
    settings_.adjustTimeStep = d.get<bool>("adjustTimeStep");
    settings_.maxCo = d.get<double>("maxCo");
    settings_.maxDeltaT = d.get<double>("maxDeltaT");
    // A fixed step far too small for the run (deltaT 1e-300 ran silently for ever): at most 1e9 steps.
    if (!settings_.adjustTimeStep) {
        const double steps = (settings_.endTime - startTimeKey) / settings_.deltaT;
        if (!(steps <= 1e9))
            throw InputError(d.whereOf("deltaT"), "deltaT",
                             "a fixed step (adjustTimeStep no) that reaches endTime in at most 1e9 steps",
                             number(settings_.deltaT) + ": " + number(steps) + " steps from startTime " + number(startTimeKey));
    }
    const std::string control = d.get<std::string>("writeControl");
    settings_.writeControl = control == "timeStep"  ? WriteControl::timeStep
                             : control == "runTime" ? WriteControl::runTime
                                                    : WriteControl::adjustableRunTime;
    settings_.writeInterval = d.get<double>("writeInterval");
    if (settings_.writeControl == WriteControl::timeStep) {
        if (settings_.writeInterval != std::floor(settings_.writeInterval) || settings_.writeInterval > 9e18)
            throw InputError(d.whereOf("writeInterval"), "writeInterval",
                             "a whole number of steps >= 1 (writeControl timeStep)", written(d.entry("writeInterval")));
        settings_.writeSteps = static_cast<std::int64_t>(settings_.writeInterval);
    }

    startTime_ = startTimeKey;
    if (d.get<std::string>("startFrom") == "latestTime") {
        const std::vector<TimeDirectory> times = c.times();
        auto latest = std::find_if(times.rbegin(), times.rend(), [&](const TimeDirectory& t) {
            std::error_code ec;
            return std::filesystem::exists(c.root() / t.name / "cloud.vtp", ec);
        });
        if (latest == times.rend())
            throw RuntimeError(d.whereOf("startFrom").str() +
                               ": keyword 'startFrom': latestTime: no time directory of " + c.root().string() +
                               " holds a cloud.vtp");
        startTime_ = latest->time;
        if (startTime_ >= settings_.endTime)
            Log::info("controlDict: the latest time " + latest->name + " is not before endTime " +
                      number(settings_.endTime) + ": nothing to run");
    }

    time_ = startTime_;
    deltaT_ = deltaT0_ = settings_.deltaT;
    writeIndex_ = writeIndexAt(time_, deltaT_);
}

std::int64_t TimeControl::writeIndexAt(double t, double dt) const {
    if (settings_.writeControl == WriteControl::timeStep) return 0;
    return static_cast<std::int64_t>(std::floor((t + 0.5 * dt) / settings_.writeInterval));
}

double TimeControl::nextWriteTime() const {
    return static_cast<double>(writeIndex_ + 1) * settings_.writeInterval;
}

bool TimeControl::running() const {
    return time_ < settings_.endTime && !closeTo(time_, settings_.endTime, deltaT_);
}

double TimeControl::nextDeltaT(double stableDeltaT) const {
    if (!(stableDeltaT > 0))
        throw RuntimeError("TimeControl: the stable time step at t = " + number(time_) + " is not positive (" +
                           number(stableDeltaT) + ")");
    const double remaining = settings_.endTime - time_;
    if (!(remaining > 0)) return 0; // not running(): nothing left to step

    if (!settings_.adjustTimeStep) return remaining < settings_.deltaT * (1 + 1e-9) ? remaining : settings_.deltaT;

    const double limit = stepped_ ? growthLimit * deltaT_ : settings_.deltaT;
    const double dt = std::min({stableDeltaT, settings_.maxDeltaT, limit});

    double target = remaining;
    if (settings_.writeControl == WriteControl::adjustableRunTime) target = std::min(target, nextWriteTime() - time_);

    // Reach the target in the fewest steps of at most dt, all of the same length (OpenFOAM's
    // adjustDeltaT). This lands exactly on it, and the last step is never a sliver: a remainder under
    // 0.1·dt (and any other) is spread over all the steps, each shorter than dt by at most dt/steps.
    const double steps = std::max(1.0, std::ceil(target / dt - 1e-9));
    return steps == 1 ? target : target / steps;
}

void TimeControl::advance(double dt) {
    if (!(dt > 0) || !std::isfinite(dt))
        throw RuntimeError("TimeControl: cannot advance t = " + number(time_) + " by " + number(dt));
    deltaT0_ = stepped_ ? deltaT_ : dt;
    deltaT_ = dt;
    double t = time_ + dt;
    if (settings_.writeControl != WriteControl::timeStep && closeTo(t, nextWriteTime(), dt)) t = nextWriteTime();
    if (closeTo(t, settings_.endTime, dt)) t = settings_.endTime;
    time_ = t;
    ++timeIndex_;
    stepped_ = true;

    if (settings_.writeControl == WriteControl::timeStep) {
        writeTime_ = timeIndex_ % settings_.writeSteps == 0;
    } else {
        const std::int64_t index = writeIndexAt(time_, dt);
        writeTime_ = index > writeIndex_;
        writeIndex_ = index;
    }
    if (!running()) writeTime_ = true; // the final time is always written
}

void TimeControl::restore(double time, std::int64_t timeIndex, double deltaT, double deltaT0) {
    if (!std::isfinite(time) || timeIndex < 0 || !(deltaT > 0) || !std::isfinite(deltaT) || !(deltaT0 > 0) ||
        !std::isfinite(deltaT0))
        throw RuntimeError("TimeControl: cannot restore t = " + number(time) + ", timeIndex " +
                           std::to_string(timeIndex) + ", deltaT " + number(deltaT) + ", deltaT0 " + number(deltaT0));
    time_ = time;
    timeIndex_ = timeIndex;
    deltaT_ = deltaT;
    deltaT0_ = deltaT0;
    stepped_ = true;
    writeTime_ = false;
    writeIndex_ = writeIndexAt(time_, deltaT_);
}

} // namespace conflux
