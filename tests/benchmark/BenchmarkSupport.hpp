// SPDX-License-Identifier: GPL-3.0-or-later
// BenchmarkSupport: what every benchmark program shares: a monotonic clock and the machine's load
// (printed beside the figures, since these machines are shared and noisy).
#pragma once

#include <chrono>
#include <fstream>
#include <string>

namespace conflux::benchmark {

/// Seconds on a monotonic clock.
inline double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The 1-, 5- and 15-minute load averages, as /proc/loadavg gives them.
inline std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string one, five, fifteen;
    in >> one >> five >> fifteen;
    return one + " " + five + " " + fifteen;
}

} // namespace conflux::benchmark
