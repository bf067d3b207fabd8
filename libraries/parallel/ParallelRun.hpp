// SPDX-License-Identifier: GPL-3.0-or-later
// ParallelRun: where a program run with or without -parallel finds its time folders, and the collective
// error handling that keeps one rank's bad input from hanging the others.
//
// Usage (a utility's main):
//     MpiSession mpi(argc, argv);
//     addParallelOption(args);                                        // -parallel
//     const ParallelRun run = parallelRun(theCase, a.has("parallel"), mpi.world());
//     const SelectedClouds clouds = selectClouds(run, a);            // -time, -latestTime; their dimension
//     const Cloud<D> cloud = together(run.world, [&] { return readCloud<D>(run.data / t / "cloud.vtp"); });
//     if (run.world.rank() == 0) table.write(...);                  // results and the log from rank 0
//
// Rules (OpenFOAM's): -parallel needs mpirun with as many ranks as the case has processor folders; without
// -parallel the program runs on one rank on the case's own time folders (mpirun with more ranks is an
// error, which would otherwise do the same work N times). parallelRun silences Log::info on ranks > 0.
// together(world, f): f's exception, if any rank had one, stops every rank: the rank that failed rethrows
// its own (its message is printed), the others throw a RuntimeError saying that rank r failed.
#pragma once

#include "core/Arguments.hpp"
#include "core/Case.hpp"
#include "core/Error.hpp"
#include "core/TimeSelection.hpp"
#include "linearSolvers/Communicator.hpp"

#include <exception>
#include <filesystem>
#include <optional>
#include <string>

namespace conflux {

struct ParallelRun {
    bool parallel = false;
    std::filesystem::path data; ///< where this rank's time folders are
    Communicator world = Communicator::world();
};

void addParallelOption(Arguments& args);
ParallelRun parallelRun(const Case& theCase, bool parallel, const Communicator& world);

/// The times of -time / -latestTime among this rank's time folders that hold cloud.vtp (the same on every rank:
/// checked) and the dimension of their clouds (collective).
struct SelectedClouds {
    TimeSelection selection;
    int dimension = 0;
};
SelectedClouds selectClouds(const ParallelRun& run, const Arguments& args);

/// The ranks' time selections must be the same times (processor folders of one decomposition); a RuntimeError
/// naming the first rank that differs otherwise (collective).
void checkSameTimes(const TimeSelection& selection, const Communicator& world);

/// Throw on every rank when `failed` is true on one (collective); `what` is this rank's message.
void stopTogether(const Communicator& world, std::exception_ptr failure);

template <typename F> auto together(const Communicator& world, F&& f) -> decltype(f()) {
    std::exception_ptr failure;
    if constexpr (std::is_void_v<decltype(f())>) {
        try {
            f();
        } catch (...) {
            failure = std::current_exception();
        }
        stopTogether(world, failure);
    } else {
        std::optional<decltype(f())> result; // what f returns need not be default-constructible
        try {
            result.emplace(f());
        } catch (...) {
            failure = std::current_exception();
        }
        stopTogether(world, failure);
        return std::move(*result);
    }
}

} // namespace conflux
