// SPDX-License-Identifier: GPL-3.0-or-later
// Case: the paths of an OpenFOAM-style case and the names of its time directories.
//
// Usage:
//     Case c(args.casePath());
//     Dictionary d = c.readSystem("pointCloudDict");   // InputError naming the file if missing
//     std::filesystem::path f = c.timeDir(0.05) / "cloud.vtp";  // <case>/0.05/cloud.vtp
//     for (const auto& t : c.times()) ...                // time directories, in increasing time
//
// Notes: time names follow OpenFOAM's general format: up to 8 significant digits, no trailing
// zeros ("0", "0.05", "1.25", "1e-05").
#pragma once

#include "core/Dictionary.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace conflux {

struct TimeDirectory {
    double time;
    std::string name;
};

class Case {
public:
    explicit Case(std::filesystem::path root);

    const std::filesystem::path& root() const { return root_; }
    std::filesystem::path system(const std::string& name) const { return root_ / "system" / name; }
    std::filesystem::path constant(const std::string& name) const { return root_ / "constant" / name; }
    std::filesystem::path timeDir(double time) const { return root_ / timeName(time); }

    Dictionary readSystem(const std::string& name) const;
    Dictionary readConstant(const std::string& name) const;

    /// Existing time directories (names that parse as numbers), sorted by time.
    std::vector<TimeDirectory> times() const;

    static std::string timeName(double time);

private:
    std::filesystem::path root_;
};

} // namespace conflux
