// SPDX-License-Identifier: GPL-3.0-or-later
// Error: message formatting of the input and run-time exceptions.
#include "core/Error.hpp"

#include <utility>

namespace conflux {

std::string SourceLocation::str() const {
    if (line <= 0) return file;
    return file + ":" + std::to_string(line);
}

namespace {

// "file:line: " — or nothing when the location is entirely unknown, so that messages never start
// with a dangling ": ".
std::string prefix(const SourceLocation& where) {
    const std::string s = where.str();
    return s.empty() ? std::string() : s + ": ";
}

std::string keywordMessage(const SourceLocation& where, const std::string& keyword, const std::string& expected,
                           const std::string& got) {
    std::string message = prefix(where) + "keyword '" + keyword + "': expected " + expected;
    if (!got.empty()) message += ", got " + got;
    return message;
}

} // namespace

InputError::InputError(SourceLocation where, std::string keyword, std::string expected, std::string got)
    : std::runtime_error(keywordMessage(where, keyword, expected, got)), where_(std::move(where)),
      keyword_(std::move(keyword)) {}

InputError::InputError(SourceLocation where, std::string keyword, const std::string& message, int)
    : std::runtime_error(message), where_(std::move(where)), keyword_(std::move(keyword)) {}

InputError InputError::syntax(SourceLocation where, const std::string& message) {
    std::string full = prefix(where) + message;
    return InputError(std::move(where), "", full, 0);
}

} // namespace conflux
