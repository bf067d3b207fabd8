// SPDX-License-Identifier: GPL-3.0-or-later
// TimeSelection: the time directories a post-processing utility works on (-time, -latestTime).
//
// Usage:
//     Arguments args("volumeCheck", "...");
//     addTimeOptions(args);                                          // -time LIST, -latestTime
//     ...
//     TimeSelection s = selectTimes(theCase, args, "cloud.vtp");
//     for (const TimeDirectory& t : s.times) ... theCase.root() / t.name / "cloud.vtp" ...
//
// Rules: the candidates are the case's time directories that hold `file` (Case::times, in increasing
// time). No option: all of them. -time LIST: comma-separated times and ranges A:B (inclusive; ":B" from
// the first time, "A:" to the last), e.g. -time 0.1,0.5:1; a single time must be a time of the case (its
// directory name, or its value within 1e-9 relative), a range must hold at least one. -latestTime: the
// last candidate. Both options, a time that is not in the case, an empty range or a case without any
// candidate is an InputError (file "command line", keyword -time or -case) listing the case's times.
#pragma once

#include "core/Arguments.hpp"
#include "core/Case.hpp"

#include <string>
#include <vector>

namespace conflux {

struct TimeSelection {
    std::vector<TimeDirectory> times; ///< the selected ones, in increasing time, no duplicates
    std::vector<TimeDirectory> all;   ///< every candidate of the case (to find the first time of a run)
    bool explicitly = false;          ///< -time or -latestTime was given (not the default "all")
};

/// Declare -time LIST and -latestTime.
void addTimeOptions(Arguments& args);

/// The candidates holding `file`, filtered by the options as described above.
TimeSelection selectTimes(const Case& theCase, const Arguments& args, const std::string& file);

} // namespace conflux
