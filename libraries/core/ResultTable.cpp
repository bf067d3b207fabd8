// SPDX-License-Identifier: GPL-3.0-or-later
// ResultTable: .dat files and console tables of the post-processing utilities; gnuplot for -plot.
#include "core/ResultTable.hpp"

#include "core/AtomicFile.hpp"
#include "core/Error.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>

extern char** environ;

namespace conflux {

namespace {

std::string formatted(double x, const char* format) {
    if (std::isnan(x)) return "nan"; // never "-nan"
    char text[40];
    std::snprintf(text, sizeof text, format, x);
    return text;
}

} // namespace

ResultTable::ResultTable(std::vector<std::string> columns) : columns_(std::move(columns)) {
    if (columns_.empty()) throw std::invalid_argument("ResultTable: no columns");
}

void ResultTable::comment(std::string line) {
    comments_.push_back(std::move(line));
}

void ResultTable::addRow(std::vector<double> values) {
    if (values.size() != columns_.size())
        throw std::invalid_argument("ResultTable: a row of " + std::to_string(values.size()) + " values for " +
                                    std::to_string(columns_.size()) + " columns");
    rows_.push_back(std::move(values));
}

std::size_t ResultTable::columnNumber(const std::string& name) const {
    const auto it = std::find(columns_.begin(), columns_.end(), name);
    if (it == columns_.end()) throw std::invalid_argument("ResultTable: no column '" + name + "'");
    return static_cast<std::size_t>(it - columns_.begin()) + 1;
}

std::string ResultTable::dat() const {
    std::string out = "#";
    for (const std::string& c : columns_)
        out += " " + c;
    out += "\n";
    for (const std::string& c : comments_)
        out += "# " + c + "\n";
    for (const auto& row : rows_) {
        for (std::size_t j = 0; j < row.size(); ++j) {
            if (j) out += ' ';
            out += formatted(row[j], "%.9g");
        }
        out += "\n";
    }
    return out;
}

void ResultTable::write(const std::filesystem::path& file) const {
    const std::string text = dat();
    writeAtomically(file, [&](std::ostream& os) { os << text; });
}

std::string ResultTable::text() const {
    std::vector<std::size_t> width(columns_.size());
    std::vector<std::vector<std::string>> cells;
    for (std::size_t j = 0; j < columns_.size(); ++j)
        width[j] = columns_[j].size();
    for (const auto& row : rows_) {
        cells.emplace_back();
        for (std::size_t j = 0; j < row.size(); ++j) {
            cells.back().push_back(formatted(row[j], "%.6g"));
            width[j] = std::max(width[j], cells.back().back().size());
        }
    }
    auto line = [&](const std::vector<std::string>& items) {
        std::string out;
        for (std::size_t j = 0; j < items.size(); ++j)
            out.append(width[j] - items[j].size() + (j ? 2 : 0), ' ').append(items[j]);
        return out;
    };
    std::string out = line(columns_);
    for (const auto& row : cells) {
        out += '\n';
        out += line(row);
    }
    return out;
}

std::string gnuplotQuoted(const std::string& text) {
    std::string out = "'";
    for (char c : text)
        out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
}

void runGnuplot(const std::filesystem::path& scriptFile, const std::string& script) {
    writeAtomically(scriptFile, [&](std::ostream& os) { os << script; });
    std::filesystem::path logFile = scriptFile;
    logFile.replace_extension(".log");

    // posix_spawnp, not system(): no shell, so no quoting of the paths.
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::string program = "gnuplot", scriptName = scriptFile.string();
    char* argv[] = {program.data(), scriptName.data(), nullptr};
    pid_t pid = 0;
    const int spawned = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0)
        throw RuntimeError("cannot run gnuplot for '" + scriptName + "': " + std::strerror(spawned) +
                           " (install gnuplot-nox, listed in etc/debian-packages)");
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw RuntimeError("waiting for gnuplot failed: " + std::string(std::strerror(errno)));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw RuntimeError("gnuplot failed on '" + scriptName + "' (its messages are in '" + logFile.string() + "')");
}

} // namespace conflux
