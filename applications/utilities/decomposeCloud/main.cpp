// SPDX-License-Identifier: GPL-3.0-or-later
// decomposeCloud: split a case's clouds into subdomains for a parallel run, as OpenFOAM's decomposePar.
//
//     decomposeCloud -case damBreak                 # system/decomposeCloudDict; every time folder
//     decomposeCloud -case damBreak -latestTime     # or -time LIST
//     decomposeCloud -case damBreak -force          # replace an existing decomposition
//     decomposeCloud -printDict decomposeCloudDict  # the annotated dictionary
//
// For each selected time: the cloud's points (fluid and wall points, a wall point weighing wallPointWeight) are
// split by
// Zoltan's geometric partitioner (parallel/Partitioner.hpp) into numberOfSubdomains parts, and part N is
// written to processorN/<time>/cloud.vtp with every field, beside a copy of the rest of the time folder
// (uniform/time), and processorN/cloud.pvd. Each time is partitioned on its own. reconstructCloud merges
// them back by global id (the same cloud, bit for bit). A case that is already decomposed is left alone
// unless -force is given (then its processor folders are removed first).
#include "cloud/CloudIO.hpp"
#include "core/Arguments.hpp"
#include "core/AtomicFile.hpp"
#include "core/Log.hpp"
#include "core/TimeSelection.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/Partitioner.hpp"
#include "parallel/ProcessorDirectories.hpp"

#include <algorithm>
#include <sstream>

using namespace conflux;

namespace {

template <int D>
void decompose(const Case& theCase, const TimeDirectory& t, const DecompositionSettings& settings,
               const Communicator& world) {
    const auto file = theCase.root() / t.name / "cloud.vtp";
    const Cloud<D> cloud = readCloud<D>(file);
    const double time = readCloudTime(file);
    std::vector<double> weights;
    if (settings.wallPointWeight != 1)
        for (PointKind k : cloud.kinds()) weights.push_back(k == PointKind::wall ? settings.wallPointWeight : 1.0);
    const std::vector<int> part = partitionPoints<D>(cloud.positions(), cloud.ids(), weights, settings, world);
    const std::vector<Cloud<D>> pieces = splitCloud(cloud, part, settings.subdomains);

    std::ostringstream os;
    os << "decomposeCloud: time " << t.name << ", " << cloud.size() << " points into " << settings.subdomains
       << " subdomains (" << toString(settings.method) << ")\n";
    std::size_t largest = 0;
    for (int p = 0; p < settings.subdomains; ++p) {
        const Cloud<D>& piece = pieces[static_cast<std::size_t>(p)];
        const auto dir = processorDirectory(theCase.root(), p) / t.name;
        writeDirectoryAtomically(dir, [&](const std::filesystem::path& into) {
            writeCloud(piece, into / "cloud.vtp", time);
            copyTimeExtras(theCase.root() / t.name, into);
        });
        largest = std::max(largest, piece.size());
        os << "    processor" << p << ": " << piece.size() << " points, " << piece.size() - piece.count(PointKind::wall)
           << " of them fluid\n";
    }
    const double mean = static_cast<double>(cloud.size()) / settings.subdomains;
    os << "    imbalance (largest / mean): " << (mean > 0 ? static_cast<double>(largest) / mean : 1.0);
    Log::info(os.str());
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    Arguments args("decomposeCloud", "Split the case's clouds into processor<N>/<time>/cloud.vtp for a parallel run "
                                     "(system/decomposeCloudDict)");
    addTimeOptions(args);
    args.flag("force", "remove an existing decomposition (the processor folders) first")
        .printable(decomposeCloudDictKeys());
    return runMain(args, argc, argv, [&](const Arguments& a) {
        if (mpi.world().size() != 1)
            throw InputError(SourceLocation{"command line", 0}, "mpirun",
                             "decomposeCloud on one process (it writes every subdomain itself)",
                             std::to_string(mpi.world().size()) + " processes");
        const Case theCase(a.casePath());
        const DecompositionSettings settings = readDecompositionSettings(theCase.system("decomposeCloudDict"));
        const TimeSelection selection = selectTimes(theCase, a, "cloud.vtp");
        const auto existing = existingProcessorDirectories(theCase.root());
        if (!existing.empty()) {
            if (!a.has("force"))
                throw InputError(SourceLocation{"command line", 0}, "-force",
                                 "a case that is not decomposed yet, or -force to replace its decomposition",
                                 std::to_string(existing.size()) + " processor folders in '" +
                                     theCase.root().string() + "'");
            for (const auto& dir : existing) std::filesystem::remove_all(dir);
            Log::info("decomposeCloud: -force: removed " + std::to_string(existing.size()) + " processor folders");
        }
        const int dimension = readCloudDimension(theCase.root() / selection.times.front().name / "cloud.vtp");
        for (const TimeDirectory& t : selection.times)
            dimension == 2 ? decompose<2>(theCase, t, settings, mpi.world())
                           : decompose<3>(theCase, t, settings, mpi.world());
        for (int p = 0; p < settings.subdomains; ++p) writePvd(processorDirectory(theCase.root(), p));
        Log::info("decomposeCloud: wrote processor0 ... processor" + std::to_string(settings.subdomains - 1));
        return 0;
    });
}
