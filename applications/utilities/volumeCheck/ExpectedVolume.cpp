// SPDX-License-Identifier: GPL-3.0-or-later
// ExpectedVolume: controlDict's conservation volumeExpected, else <t>/uniform/time, else the initial volume.
#include "ExpectedVolume.hpp"

#include "cloud/CloudIO.hpp"
#include "cloud/FluidComplex.hpp"
#include "flow/FunctionObjects.hpp"

#include <filesystem>

namespace conflux {

template <int D>
ExpectedVolume<D>::ExpectedVolume(const Case& theCase, std::filesystem::path times, TimeDirectory firstTime,
                                  std::function<double()> initialVolume)
    : times_(std::move(times)), firstTime_(std::move(firstTime)), initialVolume_(std::move(initialVolume)) {
    if (!std::filesystem::exists(theCase.system("controlDict"))) return;
    const Dictionary control = theCase.readSystem("controlDict");
    if (!control.has("functions") || !control.isDict("functions")) return;
    const Dictionary& functions = control.subDict("functions");
    for (const std::string& name : functions.keys()) {
        if (!functions.isDict(name)) continue;
        const Dictionary& d = functions.subDict(name);
        if (!d.has("type") || d.get<std::string>("type") != "conservation") continue;
        // The solver's own keys: a misspelt or negative volumeExpected is rejected here as in the run.
        const Dictionary checked = functionObjectSelector<D>().check(d, CheckContext{.dimension = D});
        if (checked.has("volumeExpected")) {
            constant_ = checked.get<double>("volumeExpected");
            constantSource_ =
                "volumeExpected of " + checked.whereOf("volumeExpected").str() + " (functions/" + name + ")";
        }
        return; // the first conservation entry is the run's monitor
    }
}

template <int D> double ExpectedVolume<D>::at(const TimeDirectory& t) {
    if (constant_) {
        used_[constantSource_].push_back(t.name);
        return *constant_;
    }
    const auto uniform = times_ / t.name / "uniform" / "time";
    if (std::filesystem::exists(uniform)) {
        used_["volumeExpected of <time>/uniform/time (the run's initial volume)"].push_back(t.name);
        return Dictionary::readFile(uniform).get<double>("volumeExpected");
    }
    if (!initial_) initial_ = initialVolume_();
    used_["the Delaunay complex volume at the first time " + firstTime_.name + " (the solver's initial volume)"]
        .push_back(t.name);
    return *initial_;
}

template <int D> std::vector<std::string> ExpectedVolume<D>::sources() const {
    std::vector<std::string> out;
    for (const auto& [source, times] : used_)
        out.push_back(source + ": times " + joinWords(times));
    return out;
}

template class ExpectedVolume<2>;
template class ExpectedVolume<3>;

} // namespace conflux
