// SPDX-License-Identifier: GPL-3.0-or-later
// ResultTable: the rows a post-processing utility prints and writes to postProcessing/<name>/*.dat,
// and the gnuplot run behind its -plot option.
//
// Usage:
//     ResultTable table({"time", "nPoints", "volume"});
//     table.comment("volume = sum of the Delaunay-dual point volumes [m^3]");
//     table.addRow({0.5, 1234, 0.0065});
//     Log::info(table.text());                                            // aligned, for the console
//     table.write(theCase.root() / "postProcessing/volumeCheck/volumes.dat");   // atomic
//     runGnuplot(dir / "volumes.gp", script);                             // -> the PNG the script names
//
// File format (as the function objects write it, DESIGN "Data on disk"): the first line is
// `# <columns...>`, then one `# ` line per comment, then one row per addRow, whitespace separated, %.9g,
// "nan" for NaN. The console text puts the column names over right-aligned %.6g values.
//
// Notes: addRow with the wrong number of values is std::invalid_argument (a programming error).
// runGnuplot writes the script atomically, runs `gnuplot SCRIPT` (found on PATH) with its stderr in
// SCRIPT with the extension .log, and throws RuntimeError naming both when gnuplot is missing (install
// gnuplot-nox, etc/debian-packages) or exits non-zero. gnuplotQuoted('it''s') makes a gnuplot string.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace conflux {

class ResultTable {
public:
    explicit ResultTable(std::vector<std::string> columns);

    void comment(std::string line);
    void addRow(std::vector<double> values);

    const std::vector<std::string>& columns() const { return columns_; }
    const std::vector<std::vector<double>>& rows() const { return rows_; }
    /// The 1-based column number of `name` (gnuplot's `using`); std::invalid_argument when absent.
    std::size_t columnNumber(const std::string& name) const;

    /// The .dat contents.
    std::string dat() const;
    /// Write dat() atomically (parent directories are created).
    void write(const std::filesystem::path& file) const;
    /// The aligned console table.
    std::string text() const;

private:
    std::vector<std::string> columns_;
    std::vector<std::string> comments_;
    std::vector<std::vector<double>> rows_;
};

/// A gnuplot single-quoted string literal of text ('' inside for each ').
std::string gnuplotQuoted(const std::string& text);

/// Write `script` to scriptFile and run gnuplot on it (see the notes above).
void runGnuplot(const std::filesystem::path& scriptFile, const std::string& script);

} // namespace conflux
