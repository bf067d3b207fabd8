// SPDX-License-Identifier: GPL-3.0-or-later
// Log: the single place where Conflux prints.
#include "core/Log.hpp"

#include <atomic>
#include <iostream>

namespace conflux {

namespace {
std::atomic<bool> quiet_{false};
}

void Log::info(const std::string& message) {
    if (quiet_) return;
    std::cout << message << '\n' << std::flush;
}

void Log::defaulted(const std::string& dictionary, const std::string& key, const std::string& value) {
    info(dictionary + ": " + key + " not given, using the default " + value);
}

void Log::warning(const std::string& message) {
    std::cerr << "--> WARNING: " << message << '\n' << std::flush;
}

// Fatal errors are never silenced: scripts grep for this line.
void Log::fatal(const std::string& message) {
    std::cerr << "--> FATAL ERROR: " << message << '\n' << std::flush;
}

void Log::setQuiet(bool quiet) {
    quiet_ = quiet;
}

bool Log::quiet() {
    return quiet_;
}

} // namespace conflux
