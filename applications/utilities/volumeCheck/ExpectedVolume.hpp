// SPDX-License-Identifier: GPL-3.0-or-later
// ExpectedVolume: the volume the fluid should have at a time, found the way the run's `conservation`
// monitor finds it (flow/FunctionObjects.hpp), so volumeCheck's ε_V of delaunayDual is the monitor's
// volumeError:
//   1. `volumeExpected` of the first function object of type conservation in system/controlDict
//      `functions` (checked with the solver's own keys): a constant;
//   2. else volumeExpected of <t>/uniform/time, which the solver writes at every write time: the fluid
//      volume at the start of the run, carried over restarts (the monitor's initialVolume);
//   3. else (a time the solver did not write, e.g. the cloud of pointCloudGenerate) what the solver
//      would take as the initial volume: the Delaunay complex's volume at the case's first time (the
//      caller computes it: volumeCheck -parallel sums it over the ranks).
#pragma once

#include "core/Case.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace conflux {

template <int D> class ExpectedVolume {
public:
    /// times: where the time folders are (the case, or a rank's processor folder); firstTime: the first time
    /// holding cloud.vtp there; initialVolume: the complex's volume at firstTime (called once, if rule 3 is
    /// needed).
    ExpectedVolume(const Case& theCase, std::filesystem::path times, TimeDirectory firstTime,
                   std::function<double()> initialVolume);

    /// The expected volume at time t [m³]; InputError for an unreadable uniform/time.
    double at(const TimeDirectory& t);

    /// One line per source used so far: "<source>: times 0 0.5 1".
    std::vector<std::string> sources() const;

private:
    std::filesystem::path times_;
    TimeDirectory firstTime_;
    std::function<double()> initialVolume_;
    std::optional<double> constant_;
    std::string constantSource_;
    std::optional<double> initial_; // rule 3, computed once
    std::map<std::string, std::vector<std::string>> used_;
};

extern template class ExpectedVolume<2>;
extern template class ExpectedVolume<3>;

} // namespace conflux
