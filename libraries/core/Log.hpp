// SPDX-License-Identifier: GPL-3.0-or-later
// Log: one place that prints, so every application's output looks the same and can be grepped.
//
// Usage:
//     Log::info("pointCloudGenerate: 1234 points");
//     Log::defaulted("system/pointCloudDict", "spacingRatio", "0.37");   // a documented default was used
//     Log::warning("3 isolated points");
//     Log::fatal(message);      // "--> FATAL ERROR: message" on stderr
//
// Notes: info goes to stdout, warnings and fatal errors to stderr. Log::setQuiet(true) silences info
// (tests).
#pragma once

#include <string>

namespace conflux {

class Log {
public:
    static void info(const std::string& message);
    static void defaulted(const std::string& dictionary, const std::string& key, const std::string& value);
    static void warning(const std::string& message);
    static void fatal(const std::string& message);
    static void setQuiet(bool quiet);
    static bool quiet();
};

} // namespace conflux
