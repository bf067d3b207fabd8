// SPDX-License-Identifier: GPL-3.0-or-later
// Error: the exceptions Conflux throws for bad input, and the debug assertion for invariants.
//
// Usage:
//     throw InputError(where, "spacingRatio", "a scalar in (0, 1]", "'abc'");
//     // -> "system/pointCloudDict:12: keyword 'spacingRatio': expected a scalar in (0, 1], got 'abc'"
//
// Notes: anything read from a file, the command line or the environment is checked with an always-on
// InputError carrying the file:line and the keyword; internal invariants use CONFLUX_ASSERT (debug only).
#pragma once

#include <cassert>
#include <stdexcept>
#include <string>

namespace conflux {

/// Where a token came from: a file (or a named string) and a 1-based line number (0 when unknown).
struct SourceLocation {
    std::string file;
    int line = 0;

    /// "file:line", or "file" when the line is unknown.
    std::string str() const;
};

/// Bad input: a syntax error, a missing or unknown key, a wrong type, a value out of range.
/// what() reads "file:line: keyword 'key': expected <expected>[, got <got>]".
class InputError : public std::runtime_error {
public:
    InputError(SourceLocation where, std::string keyword, std::string expected, std::string got = "");

    /// An error that is not about one keyword (a syntax error, a missing file).
    static InputError syntax(SourceLocation where, const std::string& message);

    const SourceLocation& where() const { return where_; }
    const std::string& keyword() const { return keyword_; }

private:
    InputError(SourceLocation where, std::string keyword, const std::string& message, int);
    SourceLocation where_;
    std::string keyword_;
};

/// A failure at run time that is not the input's fault (a solver that diverged, a write that failed).
class RuntimeError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

} // namespace conflux

#define CONFLUX_ASSERT(cond) assert(cond)
