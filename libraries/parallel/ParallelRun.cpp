// SPDX-License-Identifier: GPL-3.0-or-later
// ParallelRun: -parallel, the processor folder of a rank, and stopping all ranks together.
#include "parallel/ParallelRun.hpp"

#include "cloud/CloudIO.hpp"
#include "core/Log.hpp"
#include "parallel/ProcessorDirectories.hpp"

namespace conflux {

void addParallelOption(Arguments& args) {
    args.flag("parallel", "run on the decomposed case (processor<N> folders; mpirun -np N, as decomposeCloud made)");
}

ParallelRun parallelRun(const Case& theCase, bool parallel, const Communicator& world) {
    const SourceLocation where{"command line", 0};
    ParallelRun run;
    run.world = world;
    run.parallel = parallel;
    if (world.rank() > 0) Log::setQuiet(true);
    if (!parallel) {
        if (world.size() > 1)
            throw InputError(where, "-parallel", "-parallel when run on " + std::to_string(world.size()) +
                                                     " ranks (mpirun -np N ... -parallel), or one process",
                             "no -parallel");
        run.data = theCase.root();
        return run;
    }
    const auto dirs = processorDirectories(theCase.root());
    if (static_cast<int>(dirs.size()) != world.size())
        throw InputError(where, "-parallel",
                         "as many ranks as processor folders (" + std::to_string(dirs.size()) + " in '" +
                             theCase.root().string() + "': mpirun -np " + std::to_string(dirs.size()) + ")",
                         std::to_string(world.size()) + " ranks");
    run.data = dirs[static_cast<std::size_t>(world.rank())];
    return run;
}

void checkSameTimes(const TimeSelection& selection, const Communicator& world) {
    if (world.size() == 1) return;
    // The count and the sum of the selected and of all times: equal on every rank, or the folders differ.
    double signature[4] = {static_cast<double>(selection.times.size()), 0.0, static_cast<double>(selection.all.size()),
                           0.0};
    for (const TimeDirectory& t : selection.times) signature[1] += t.time;
    for (const TimeDirectory& t : selection.all) signature[3] += t.time;
    for (double s : signature)
        if (world.min(s) != world.max(s))
            throw RuntimeError("the processor folders hold different times (processor" + std::to_string(world.rank()) +
                               ": " + std::to_string(selection.all.size()) +
                               " times): not one decomposition or one run; reconstruct, or decompose again");
}

SelectedClouds selectClouds(const ParallelRun& run, const Arguments& args) {
    SelectedClouds c;
    c.selection = together(run.world, [&] { return selectTimes(Case(run.data), args, "cloud.vtp"); });
    checkSameTimes(c.selection, run.world);
    c.dimension =
        together(run.world, [&] { return readCloudDimension(run.data / c.selection.times.front().name / "cloud.vtp"); });
    if (run.world.min(c.dimension) != run.world.max(c.dimension))
        throw RuntimeError("the processor folders' clouds differ in dimension: not one decomposition");
    return c;
}

void stopTogether(const Communicator& world, std::exception_ptr failure) {
    const int failedRank = world.min(failure ? world.rank() : world.size());
    if (failedRank == world.size()) return;
    if (failure) std::rethrow_exception(failure);
    throw RuntimeError("rank " + std::to_string(failedRank) + " stopped (its message is above)");
}

} // namespace conflux
