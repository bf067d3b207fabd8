// SPDX-License-Identifier: GPL-3.0-or-later
// reconstructCloud: merge the subdomains of a decomposed case back into its clouds, as OpenFOAM's
// reconstructPar.
//
//     reconstructCloud -case damBreak                # every time folder of processor0
//     reconstructCloud -case damBreak -latestTime    # or -time LIST
//     reconstructCloud -case damBreak -newTimes      # only the times the case does not hold yet
//
// For each selected time: processorN/<time>/cloud.vtp of every processor folder, merged by global id
// (parallel/CloudParts.hpp), is written to <time>/cloud.vtp with the rest of processor0's time folder
// (uniform/time, which every rank writes alike), and cloud.pvd is rewritten. A time that a processor
// folder lacks, clouds that disagree in dimension, fields or wall patches, and an id in two subdomains
// are errors naming the files.
#include "cloud/CloudIO.hpp"
#include "core/Arguments.hpp"
#include "core/AtomicFile.hpp"
#include "core/Log.hpp"
#include "core/TimeSelection.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/ProcessorDirectories.hpp"

#include <sstream>

using namespace conflux;

namespace {

template <int D>
void reconstruct(const Case& theCase, const TimeDirectory& t, const std::vector<std::filesystem::path>& processors) {
    std::vector<Cloud<D>> pieces;
    std::vector<std::filesystem::path> files;
    for (const auto& dir : processors) {
        const auto file = dir / t.name / "cloud.vtp";
        if (!std::filesystem::exists(file))
            throw InputError(SourceLocation{file.string(), 0}, "-time",
                             "a time that every processor folder holds (" + processors.front().string() + " has " +
                                 t.name + ")",
                             "no such file");
        if (readCloudDimension(file) != D)
            throw InputError(SourceLocation{file.string(), 0}, "dimension",
                             "the dimension of " + files.front().string() + " (" + std::to_string(D) + ")",
                             std::to_string(readCloudDimension(file)));
        pieces.push_back(readCloud<D>(file));
        files.push_back(file);
    }
    const double time = readCloudTime(files.front());
    const Cloud<D> whole = mergeClouds(pieces, files);
    const auto dir = theCase.root() / t.name;
    writeDirectoryAtomically(dir, [&](const std::filesystem::path& into) {
        writeCloud(whole, into / "cloud.vtp", time);
        copyTimeExtras(processors.front() / t.name, into);
    });
    Log::info("reconstructCloud: time " + t.name + ", " + std::to_string(whole.size()) + " points from " +
              std::to_string(processors.size()) + " subdomains -> " + (dir / "cloud.vtp").string());
}

} // namespace

int main(int argc, char** argv) {
    Arguments args("reconstructCloud", "Merge processor<N>/<time>/cloud.vtp of a decomposed case back into "
                                       "<time>/cloud.vtp");
    addTimeOptions(args);
    args.flag("newTimes", "only the times that the case does not hold yet");
    return runMain(args, argc, argv, [](const Arguments& a) {
        const Case theCase(a.casePath());
        const std::vector<std::filesystem::path> processors = processorDirectories(theCase.root());
        const TimeSelection selection = selectTimes(Case(processors.front()), a, "cloud.vtp");
        const int dimension = readCloudDimension(processors.front() / selection.times.front().name / "cloud.vtp");
        std::size_t done = 0;
        for (const TimeDirectory& t : selection.times) {
            if (a.has("newTimes") && std::filesystem::exists(theCase.root() / t.name / "cloud.vtp")) continue;
            dimension == 2 ? reconstruct<2>(theCase, t, processors) : reconstruct<3>(theCase, t, processors);
            ++done;
        }
        writePvd(theCase.root());
        Log::info("reconstructCloud: " + std::to_string(done) + " times reconstructed");
        return 0;
    });
}
