// SPDX-License-Identifier: GPL-3.0-or-later
// Case: case paths and OpenFOAM-style time directory names.
#include "core/Case.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace conflux {

namespace fs = std::filesystem;

Case::Case(fs::path root) : root_(std::move(root)) {}

Dictionary Case::readSystem(const std::string& name) const {
    return Dictionary::readFile(system(name));
}

Dictionary Case::readConstant(const std::string& name) const {
    return Dictionary::readFile(constant(name));
}

std::vector<TimeDirectory> Case::times() const {
    std::vector<TimeDirectory> out;
    std::error_code ec;
    for (fs::directory_iterator it(root_, ec), end; !ec && it != end; it.increment(ec)) {
        if (!it->is_directory(ec)) continue;
        const std::string name = it->path().filename().string();
        // A time name is a plain number ("0", "0.05", "1e-05"); "constant", "system", "processor0" are not.
        double t = 0;
        auto [last, err] = std::from_chars(name.data(), name.data() + name.size(), t);
        if (name.empty() || err != std::errc() || last != name.data() + name.size() || !std::isfinite(t)) continue;
        out.push_back({t, name});
    }
    std::sort(out.begin(), out.end(), [](const TimeDirectory& a, const TimeDirectory& b) { return a.time < b.time; });
    return out;
}

// OpenFOAM's default timeFormat general with timePrecision 8: printf's %g with 8 significant digits,
// which drops trailing zeros ("0.05", "1.25", "1e-05", "100").
std::string Case::timeName(double time) {
    if (time == 0) time = 0; // no "-0"
    std::ostringstream os;
    os.precision(8);
    os << time;
    return os.str();
}

} // namespace conflux
