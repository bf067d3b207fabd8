// SPDX-License-Identifier: GPL-3.0-or-later
// volumeCheck: how much fluid volume is there, by every volume definition, against what there should be.
//
//     volumeCheck -case damBreak                         # every written time, every definition
//     volumeCheck -case damBreak -latestTime -restHeight # and the paper's rest-height volume (§7.2)
//     volumeCheck -case damBreak -definition localVoronoi -tolerance 1e-3 -plot
//
// For each selected time: the Delaunay complex of the cloud (the case's freeSurface alpha), the total
// volume Σ V_i of the points in the fluid (fluid and wetted wall points, as the conservation monitor sums
// it) by each definition of the `volume` family, the expected volume (ExpectedVolume.hpp: as the
// monitor finds it) and ε_V = |V - V_exp| / V_exp (Eq. 28). Writes postProcessing/volumeCheck/volumes.dat
// (and volumes.png with -plot). Exit code 2 when ε_V of the gated definition exceeds -tolerance at any
// selected time, 1 for bad input.
//
//     mpirun -np 2 volumeCheck -case damBreak -parallel   # a decomposed case: processor<N>/<time>
//
// With -parallel each rank reads its processor folder, appends the other ranks' points within the complex's
// and the definitions' reach (haloReach h_max: parallel/Halo.hpp), computes the volumes of its own points and
// sums them through the communicator; the table and the log come from rank 0. The totals are the serial
// ones of the reconstructed case up to the order of the sums.
#include "ExpectedVolume.hpp"
#include "RestLevel.hpp"

#include "cloud/CloudIO.hpp"
#include "core/Arguments.hpp"
#include "core/Log.hpp"
#include "core/ResultTable.hpp"
#include "core/TimeSelection.hpp"
#include "flow/FlowSettings.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "parallel/Halo.hpp"
#include "parallel/OwnedSimplices.hpp"
#include "parallel/ParallelRun.hpp"
#include "volumes/VolumeDefinition.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

using namespace conflux;

namespace {

const SourceLocation commandLine{"command line", 0};
const char* const defaultGate = "delaunayDual";

// The halo's width in units of the largest h: an admissible simplex has its corners within 2 alpha h of each
// other and its Delaunay test looks at points within that of them, the free-surface and wall flags look one
// simplex further, and globalVoronoi clips a cell by the simplices of its two-ring. 4 alpha (alpha the larger of
// the free-surface and the closing alpha, at least 1) holds all of it; measured: the totals of every definition
// on 2 and 4 ranks equal the serial ones to round-off (tests/applications/parallel.sh).
double haloReach(double alphaFS, double closingAlphaFS) { return 4 * std::max({alphaFS, closingAlphaFS, 1.0}); }

// The volumes of this rank's points need its neighbours' points: the halo (none on one rank).
template <int D> std::optional<Halo<D>> appendHalo(Cloud<D>& cloud, const FlowSettings<D>& settings, const ParallelRun& run) {
    if (!run.parallel) return std::nullopt;
    double hMax = 0;
    for (double h : cloud.h()) hMax = std::max(hMax, h);
    hMax = run.world.max(hMax);
    return Halo<D>::append(cloud, haloReach(settings.alphaFS, settings.closingAlphaFS) * hMax, run.world);
}

std::string general(double x) {
    std::ostringstream os;
    os.precision(9);
    os << x;
    return os.str();
}

// The definitions to compute: the one of -definition, or every one of the family.
template <int D> std::vector<std::string> chosenDefinitions(const Arguments& a) {
    const std::vector<std::string> all = volumeSelector<D>().typeNames();
    if (!a.has("definition")) return all;
    const std::string name = a.value("definition");
    if (std::find(all.begin(), all.end(), name) == all.end()) {
        const std::string suggestion = nearest(name, all);
        throw InputError(commandLine, "-definition", "a volume definition, one of: " + joinWords(all),
                         "'" + name + "'" + (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
    }
    return {name};
}

// The case's own `volume` dictionary for its definition (its keys as configured), the defaults for the others.
template <int D>
std::unique_ptr<VolumeDefinition<D>> makeDefinition(const std::string& name, const FlowSettings<D>& settings) {
    if (settings.volume.has("type") && settings.volume.template get<std::string>("type") == name)
        return makeVolumeDefinition<D>(settings.volume);
    // A definition that declares a density (m/rho) gets the case's, constant/transportProperties rho.
    std::string text = "type " + name + ";";
    if (volumeSelector<D>().keysOf(name, {}).find("rho")) {
        text += " rho " + general(settings.rho) + ";";
        Log::info("volumeCheck: definition " + name + " uses rho " + general(settings.rho) +
                  " from constant/transportProperties");
    }
    return makeVolumeDefinition<D>(Dictionary::readString(text, "volume definition " + name));
}

std::string plotScript(const ResultTable& table, const std::vector<std::string>& definitions, bool rest,
                       const std::filesystem::path& dat, const std::filesystem::path& png) {
    const std::size_t expected = table.columnNumber("volumeExpected");
    std::ostringstream gp;
    gp << "# volumeCheck -plot: gnuplot "
       << "volumes.gp -> volumes.png\n"
       << "set terminal pngcairo size 1000,600 noenhanced\nset output " << gnuplotQuoted(png.string()) << "\n"
       << "set grid\nset key outside right\nset xlabel 't [s]'\nset ylabel 'V / V_expected - 1 [%]'\n"
       << "set title 'Fluid volume by definition (volumeCheck)'\nplot ";
    std::string sep;
    for (const std::string& d : definitions) {
        gp << sep << gnuplotQuoted(dat.string()) << " using 1:(100*($" << table.columnNumber(d) << "/$" << expected
           << "-1)) with linespoints lw 2 title " << gnuplotQuoted(d);
        sep = ", \\\n     ";
    }
    if (rest)
        gp << sep << gnuplotQuoted(dat.string()) << " using 1:(100*($" << table.columnNumber("restVolume") << "/$"
           << expected << "-1)) with linespoints lw 2 dt 2 title 'rest height x width'";
    gp << "\n";
    return gp.str();
}

template <int D>
int check(const Case& theCase, const ParallelRun& run, const TimeSelection& selection, const Arguments& a) {
    const std::vector<std::string> definitions = chosenDefinitions<D>(a);
    const std::string gate = a.has("definition") ? definitions.front() : defaultGate;
    std::optional<double> tolerance;
    if (a.has("tolerance")) {
        tolerance = a.scalar("tolerance");
        if (*tolerance < 0)
            throw InputError(commandLine, "-tolerance", "a relative volume error >= 0", a.value("tolerance"));
    }
    const bool rest = a.has("restHeight");

    const Communicator& world = run.world;
    const auto fileOf = [&](const TimeDirectory& t) { return run.data / t.name / "cloud.vtp"; };
    const auto readAt = [&](const TimeDirectory& t) { return together(world, [&] { return readCloud<D>(fileOf(t)); }); };
    const Cloud<D> first = readAt(selection.times.front());
    const FlowSettings<D> settings = readFlowSettings<D>(theCase, first.wallPatches());
    // What the solver takes as the initial volume: the complex's at the first time (over every rank's own points).
    const auto initialVolume = [&] {
        Cloud<D> cloud = readAt(selection.all.front());
        const std::optional<Halo<D>> halo = appendHalo(cloud, settings, run);
        FluidComplex<D> complex;
        complex.build(cloud, settings.alphaFS, settings.closingAlphaFS);
        return world.sum(halo ? ownedSimplexVolume(cloud, complex, halo->owned()) : complex.volume());
    };
    ExpectedVolume<D> expected(theCase, run.data, selection.all.front(), initialVolume);
    std::optional<Tank<D>> tank;
    if (rest) tank = readTank<D>(theCase, settings.g);

    // A definition chosen with -definition must build; of all of them, one that needs keys the case does not
    // give is reported and written as nan (it must not hide the others).
    std::vector<std::unique_ptr<VolumeDefinition<D>>> defs;
    for (const std::string& name : definitions) {
        try {
            defs.push_back(makeDefinition<D>(name, settings));
        } catch (const InputError& e) {
            if (a.has("definition") || name == gate) throw;
            Log::warning("volumeCheck: definition " + name + " skipped: " + e.what());
            defs.push_back(nullptr);
        }
    }

    std::vector<std::string> columns = {"time", "nPoints", "volumeExpected"};
    for (const std::string& d : definitions) {
        columns.push_back(d);
        columns.push_back(d + "Error");
    }
    if (rest)
        for (const char* c : {"restHeight", "restSpread", "restVolume", "restVolumeError"})
            columns.push_back(c);
    ResultTable table(columns);

    std::vector<std::string> exceeded;
    for (const TimeDirectory& t : selection.times) {
        Cloud<D> cloud = t.name == selection.times.front().name ? first : readAt(t);
        const std::optional<Halo<D>> halo = appendHalo(cloud, settings, run);
        const std::size_t owned = halo ? halo->owned() : cloud.size();
        FluidComplex<D> complex;
        complex.build(cloud, settings.alphaFS, settings.closingAlphaFS);
        std::int64_t n = 0;
        for (std::size_t i = 0; i < owned; ++i)
            n += complex.isFluid(i) || complex.isActiveWall(i);
        n = world.sum(n);
        // Which rule of ExpectedVolume applies must be the same on every rank (rule 3 is collective).
        const int stored = std::filesystem::exists(run.data / t.name / "uniform" / "time") ? 1 : 0;
        if (world.min(stored) != world.max(stored))
            throw RuntimeError("time " + t.name + ": some processor folders have uniform/time and some not: not one "
                               "decomposition");
        const double vExpected = expected.at(t);
        std::vector<double> row = {t.time, static_cast<double>(n), vExpected};
        for (std::size_t k = 0; k < defs.size(); ++k) {
            // The stored volumes are the "previous" ones: isolated points keep them (METHOD §6.5), as in the run.
            std::vector<double> V =
                cloud.hasScalarField("volume") ? cloud.scalarField("volume") : std::vector<double>(cloud.size(), 0.0);
            double total = std::nan("");
            if (defs[k]) {
                std::exception_ptr failure;
                try {
                    defs[k]->compute(cloud, complex, V);
                    total = 0;
                    for (std::size_t i = 0; i < owned; ++i)
                        if (complex.isFluid(i) || complex.isActiveWall(i)) total += V[i];
                } catch (const std::exception& e) {
                    // A definition that cannot work on this cloud (a field it needs is missing) must not hide
                    // the others; the gated one may not fail silently (nan never passes the tolerance).
                    if (a.has("definition")) failure = std::current_exception();
                    Log::warning("volumeCheck: definition " + definitions[k] + " at time " + t.name + ": " + e.what());
                    total = std::nan("");
                }
                stopTogether(world, failure);
                total = world.sum(total); // nan on any rank: nan
            }
            const double error = std::abs(total - vExpected) / vExpected;
            row.push_back(total);
            row.push_back(error);
            if (tolerance && definitions[k] == gate && !(error <= *tolerance))
                exceeded.push_back(t.name + " (" + general(error) + ")");
        }
        if (rest) {
            const RestLevelResult level =
                together(world, [&] { return restLevel(cloud, owned, complex, *tank, world); });
            const double volume = level.height * tank->width;
            row.insert(row.end(), {level.height, level.spread, volume, std::abs(volume - vExpected) / vExpected});
        }
        table.addRow(row);
    }

    table.comment("volumeCheck: total fluid volume sum V_i over the points in the fluid [m^" + std::to_string(D) +
                  "] by each definition; <definition>Error = |V - volumeExpected| / volumeExpected (Eq. 28)");
    for (const std::string& s : expected.sources())
        table.comment("volumeExpected = " + s);
    if (rest)
        table.comment("restHeight = median height of the upward free-surface points above the tank floor, restSpread "
                      "their interquartile range [m]; restVolume = restHeight x " +
                      general(tank->width) + " (tank width); meaningful once the fluid is at rest (paper 7.2)");
    const auto dir = theCase.root() / "postProcessing" / "volumeCheck";
    if (world.rank() == 0) table.write(dir / "volumes.dat");
    std::string log = table.text() + "\nWrote " + (dir / "volumes.dat").string();
    if (a.has("plot") && world.rank() == 0) {
        runGnuplot(dir / "volumes.gp", plotScript(table, definitions, rest, dir / "volumes.dat", dir / "volumes.png"));
        log += " and " + (dir / "volumes.png").string();
    }
    Log::info(log);
    if (tolerance) {
        if (!exceeded.empty()) {
            Log::fatal("volumeCheck: the volume error of " + gate + " exceeds the tolerance " + a.value("tolerance") +
                       " at time " + joinWords(exceeded, ", "));
            return 2;
        }
        Log::info("volumeCheck: the volume error of " + gate + " is within the tolerance " + a.value("tolerance") +
                  " at every selected time");
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    Arguments args("volumeCheck", "Total fluid volume by every volume definition against the expected volume, per time "
                                  "(postProcessing/volumeCheck/volumes.dat)");
    addTimeOptions(args);
    args.option("definition", "NAME", "only this volume definition (default: all; -printDict volume lists them)")
        .option("tolerance", "TOL",
                "exit with code 2 when the volume error of -definition (default delaunayDual) exceeds TOL at a "
                "selected time")
        .flag("restHeight", "also the rest-height volume (paper 7.2): the free-surface level x the tank width")
        .flag("plot", "draw postProcessing/volumeCheck/volumes.png (gnuplot)")
        .printable(volumeSelector<2>())
        .printable(volumeSelector<3>());
    addParallelOption(args);
    return runMain(args, argc, argv, [&](const Arguments& a) {
        const Case theCase(a.casePath());
        const ParallelRun run = parallelRun(theCase, a.has("parallel"), mpi.world());
        const SelectedClouds clouds = selectClouds(run, a);
        return clouds.dimension == 2 ? check<2>(theCase, run, clouds.selection, a)
                                     : check<3>(theCase, run, clouds.selection, a);
    });
}
