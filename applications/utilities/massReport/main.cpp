// SPDX-License-Identifier: GPL-3.0-or-later
// massReport: how much representative mass is where, and does the mass budget close.
//
//     massReport -case damBreak                                 # system/massRegions if present, every time
//     massReport -case damBreak -regions system/massRegions -latestTime -tolerance 1e-12 -plot
//     massReport -printDict massRegions                         # the annotated region dictionary
//
// For each selected time with a `mass` field: Σ m̂ over the cloud, the mass inside each named region
// (masses/RegionMasses.hpp), and the ledger M(t) = M(0) + inflow - outflow with its closure error
// |M - ledger| / ledger. M(0) is Σ m̂ at the case's first time whose cloud has a `mass` field (the cloud of
// pointCloudGenerate has none: the solver sets m̂ = ρV at the start and conserves it). inflow and outflow are
// what entered (the masses the solver gave the drops of constant/injectionProperties and let in through inflow
// patches) and left (through outflow patches) between M(0)'s
// time and t, from the ledger the solver writes in <t>/uniform/time (massIn, massOut since the case's start; a time
// folder without it: nothing entered). Writes postProcessing/massReport/mass.dat (and
// mass.png with -plot). Exit code 2 when the closure error exceeds -tolerance at a selected time, 1 for
// bad input. A region with `frame BODY;` moves with that body of constant/geometry (masses/RegionMasses.hpp):
// massReport places it where the body is at each time.
//
//     mpirun -np 2 massReport -case damBreak -parallel          # a decomposed case: processor<N>/<time>
//
// With -parallel each rank reads its own processor folder and the sums go through the communicator; the
// table and the log come from rank 0 (the same figures as the serial report of the reconstructed case, up to
// the order of the sums).
#include "cloud/CloudIO.hpp"
#include "core/Arguments.hpp"
#include "core/Log.hpp"
#include "core/ResultTable.hpp"
#include "core/TimeSelection.hpp"
#include "geometry/Bodies.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "masses/RegionMasses.hpp"
#include "parallel/ParallelRun.hpp"

#include <cmath>
#include <optional>
#include <sstream>

using namespace conflux;

namespace {

const SourceLocation commandLine{"command line", 0};
const char* const massField = "mass";

std::string general(double x) {
    std::ostringstream os;
    os.precision(9);
    os << x;
    return os.str();
}

/// massIn and massOut of <time>/uniform/time: what entered and left since the case's start [kg] (0 without them).
std::pair<double, double> ledgerAt(const std::filesystem::path& timeDir) {
    const auto file = timeDir / "uniform" / "time";
    if (!std::filesystem::exists(file)) return {0.0, 0.0};
    const Dictionary d = Dictionary::readFile(file);
    std::pair<double, double> inOut{d.has("massIn") ? d.get<double>("massIn") : 0.0,
                                    d.has("massOut") ? d.get<double>("massOut") : 0.0};
    if (!(inOut.first >= 0) || !(inOut.second >= 0) || !std::isfinite(inOut.first) || !std::isfinite(inOut.second))
        throw InputError(d.whereOf(inOut.first >= 0 && std::isfinite(inOut.first) ? "massOut" : "massIn"), "massIn",
                         "a finite mass >= 0 (what entered or left since the case's start)", "");
    return inOut;
}

InputError noMass(const std::filesystem::path& file) {
    return InputError(SourceLocation{file.string(), 0}, massField,
                      "a point field 'mass' (the representative masses: representativeMass { enabled yes; } in "
                      "system/gfdmSolution, then run meshfreeFoam)",
                      "a cloud without it");
}

// -regions FILE (relative to the case, as the other case files), else system/massRegions when it exists.
template <int D> RegionMasses<D> readRegions(const Case& theCase, const Arguments& a, std::string& source) {
    if (a.has("regions")) {
        std::filesystem::path file = a.value("regions");
        if (file.is_relative()) file = theCase.root() / file;
        if (!std::filesystem::exists(file))
            throw InputError(commandLine, "-regions",
                             "a region dictionary file (relative paths are relative to the case)",
                             "'" + a.value("regions") + "': no file '" + file.string() + "'");
        source = file.string();
        return RegionMasses<D>::read(Dictionary::readFile(file));
    }
    const auto file = theCase.system("massRegions");
    if (std::filesystem::exists(file)) {
        source = file.string();
        return RegionMasses<D>::read(Dictionary::readFile(file));
    }
    Log::info("massReport: no " + file.string() + " and no -regions: the total mass only");
    source = "none";
    return RegionMasses<D>(std::vector<MassRegion<D>>{});
}

/// Where each region is at time t (RegionMasses::placements): its body's placement for one with a `frame`.
template <int D>
std::vector<const RigidState<D>*> placementsAt(const RegionMasses<D>& regions, const Bodies<D>& bodies, double t,
                                               std::vector<RigidState<D>>& states) {
    if (!regions.moving()) return {};
    states = bodies.states(t);
    std::vector<std::string> names;
    for (std::size_t b = 0; b < bodies.size(); ++b) names.push_back(bodies.body(b).name);
    return regions.placements(
        [&](const std::string& body) -> const RigidState<D>* {
            for (std::size_t b = 0; b < names.size(); ++b)
                if (names[b] == body) return &states[b];
            return nullptr;
        },
        names);
}

/// The bodies of constant/geometry, for regions that move with one (none: an empty set).
template <int D> Bodies<D> caseBodies(const Case& theCase, const RegionMasses<D>& regions) {
    if (!regions.moving()) return Bodies<D>();
    std::vector<std::string> walls;
    const Dictionary cloudDict = theCase.readSystem("pointCloudDict");
    if (cloudDict.has("walls"))
        for (const Dictionary* w : cloudDict.dictList("walls")) walls.push_back(w->get<std::string>("name"));
    if (!std::filesystem::exists(theCase.constant("geometry"))) return Bodies<D>(); // every frame is then unknown
    return readBodies<D>(theCase.readConstant("geometry"), walls);
}

std::string plotScript(const ResultTable& table, const std::vector<std::string>& regionColumns,
                       const std::filesystem::path& dat, const std::filesystem::path& png) {
    std::ostringstream gp;
    const std::string data = gnuplotQuoted(dat.string());
    gp << "# massReport -plot: gnuplot mass.gp -> mass.png\n"
       << "set terminal pngcairo size 1200,650 noenhanced\nset output " << gnuplotQuoted(png.string()) << "\n"
       << "set grid\nset xlabel 't [s]'\nset multiplot layout 1,2 title 'Representative mass (massReport)'\n"
       << "set key outside below\nset ylabel 'mass [kg]'\nplot " << data << " using 1:" << table.columnNumber("mass")
       << " with linespoints lw 2 title 'total', " << data << " using 1:" << table.columnNumber("massLedger")
       << " with lines lw 2 dt 2 title 'ledger M(0) + in - out'";
    for (const std::string& c : regionColumns)
        gp << ", \\\n     " << data << " using 1:" << table.columnNumber(c) << " with linespoints title "
           << gnuplotQuoted(c);
    gp << "\nset ylabel '|M - ledger| / ledger'\nset key inside top left\nplot " << data
       << " using 1:" << table.columnNumber("closureError")
       << " with linespoints lw 2 title 'closure error'\nunset multiplot\n";
    return gp.str();
}

/// The tally over every rank's points (collective).
RegionMassTally summed(RegionMassTally t, const Communicator& world) {
    t.total = world.sum(t.total);
    t.points = static_cast<std::size_t>(world.sum(static_cast<std::int64_t>(t.points)));
    for (double& m : t.mass) m = world.sum(m);
    for (std::size_t& c : t.count) c = static_cast<std::size_t>(world.sum(static_cast<std::int64_t>(c)));
    return t;
}

template <int D>
int report(const Case& theCase, const ParallelRun& run, const TimeSelection& selection, const Arguments& a) {
    std::optional<double> tolerance;
    if (a.has("tolerance")) {
        tolerance = a.scalar("tolerance");
        if (*tolerance < 0)
            throw InputError(commandLine, "-tolerance", "a relative mass error >= 0", a.value("tolerance"));
    }
    std::string regionSource;
    const RegionMasses<D> regions = readRegions<D>(theCase, a, regionSource);
    const Bodies<D> bodies = caseBodies<D>(theCase, regions);
    std::vector<RigidState<D>> states;

    const Communicator& world = run.world;
    const auto fileOf = [&](const TimeDirectory& t) { return run.data / t.name / "cloud.vtp"; };
    const auto readAt = [&](const TimeDirectory& t) { return together(world, [&] { return readCloud<D>(fileOf(t)); }); };
    // Every rank must see the mass field where the others do (one decomposition of one run).
    const auto hasMass = [&](const Cloud<D>& cloud) {
        const int here = cloud.hasScalarField(massField) ? 1 : 0;
        if (world.min(here) != world.max(here))
            throw RuntimeError("the processor folders disagree on the 'mass' field at one time: not one decomposition");
        return here == 1;
    };
    // M(0): the first time of the case with masses (read again below if it is also selected; clouds are small
    // next to the run that wrote them).
    std::optional<MassLedger> ledger;
    std::string startName;
    std::pair<double, double> startInOut;
    for (const TimeDirectory& t : selection.all) {
        const Cloud<D> cloud = readAt(t);
        if (!hasMass(cloud)) continue;
        const std::vector<const RigidState<D>*> placed = placementsAt(regions, bodies, t.time, states);
        ledger.emplace(summed(regions.measure(cloud, cloud.scalarField(massField), nullptr,
                                              placed.empty() ? nullptr : &placed),
                              world)
                           .total);
        startName = t.name;
        startInOut = together(world, [&] { return ledgerAt(run.data / t.name); });
        break;
    }
    if (!ledger) throw noMass(fileOf(selection.all.back()));

    std::vector<std::string> columns = {"time", "nPoints", "mass", "inflow", "outflow", "massLedger", "closureError"};
    std::vector<std::string> regionColumns;
    for (const MassRegion<D>& r : regions.regions()) {
        regionColumns.push_back(r.name + "Mass");
        columns.push_back(r.name + "Mass");
        columns.push_back(r.name + "Points");
    }
    ResultTable table(columns);
    std::vector<std::string> skipped, exceeded;
    for (const TimeDirectory& t : selection.times) {
        const Cloud<D> cloud = readAt(t);
        if (!hasMass(cloud)) {
            if (selection.explicitly) throw noMass(fileOf(t));
            skipped.push_back(t.name);
            continue;
        }
        const std::vector<const RigidState<D>*> placed = placementsAt(regions, bodies, t.time, states);
        const RegionMassTally tally = summed(
            regions.measure(cloud, cloud.scalarField(massField), nullptr, placed.empty() ? nullptr : &placed), world);
        // The ledger since M(0)'s time: what entered and left between it and t.
        const std::pair<double, double> inOut = together(world, [&] { return ledgerAt(run.data / t.name); });
        ledger->add(inOut.first - startInOut.first - ledger->inflow(), inOut.second - startInOut.second - ledger->outflow());
        const double error = ledger->closureError(tally.total);
        std::vector<double> row = {t.time,
                                   static_cast<double>(tally.points),
                                   tally.total,
                                   ledger->inflow(),
                                   ledger->outflow(),
                                   ledger->expected(),
                                   error};
        for (std::size_t k = 0; k < tally.mass.size(); ++k) {
            row.push_back(tally.mass[k]);
            row.push_back(static_cast<double>(tally.count[k]));
        }
        table.addRow(row);
        if (tolerance && !(error <= *tolerance)) exceeded.push_back(t.name + " (" + general(error) + ")");
    }
    if (!skipped.empty())
        Log::info("massReport: times without a 'mass' field skipped: " + joinWords(skipped) +
                  " (the generated cloud has none; the solver initialises m = rho V at the start)");
    if (table.rows().empty()) throw noMass(fileOf(selection.times.back()));

    table.comment("massReport: mass = sum of the representative masses m over all points [kg" +
                  std::string(D == 2 ? "/m (2D)" : "") + "]; <region>Mass, <region>Points: inside the region");
    table.comment("inflow, outflow: the mass that entered (injected drops, inflow patches) and left (outflow patches) since time " + startName +
                  " (the solver's ledger in <time>/uniform/time)");
    table.comment("massLedger = M(0) + inflow - outflow, M(0) = mass at time " + startName +
                  " (the first time with a mass field); closureError = |mass - massLedger| / massLedger");
    std::string list;
    for (const MassRegion<D>& r : regions.regions())
        list += (list.empty() ? "" : ", ") + r.name + " (" + r.type + ", " + r.where.str() + ")";
    table.comment("regions (closed: points on the boundary count) from " + regionSource +
                  (list.empty() ? "" : ": " + list));

    const auto dir = theCase.root() / "postProcessing" / "massReport";
    if (world.rank() == 0) table.write(dir / "mass.dat");
    std::string log = table.text() + "\nWrote " + (dir / "mass.dat").string();
    if (a.has("plot") && world.rank() == 0) {
        runGnuplot(dir / "mass.gp", plotScript(table, regionColumns, dir / "mass.dat", dir / "mass.png"));
        log += " and " + (dir / "mass.png").string();
    }
    Log::info(log);
    if (tolerance) {
        if (!exceeded.empty()) {
            Log::fatal("massReport: the mass closure error exceeds the tolerance " + a.value("tolerance") +
                       " at time " + joinWords(exceeded, ", "));
            return 2;
        }
        Log::info("massReport: the mass closure error is within the tolerance " + a.value("tolerance") +
                  " at every reported time");
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    Arguments args("massReport", "Total representative mass, mass inside named regions and the mass ledger, per time "
                                 "(postProcessing/massReport/mass.dat)");
    addTimeOptions(args);
    args.option("regions", "FILE",
                "the region dictionary, relative to the case (default: system/massRegions if present)")
        .option("tolerance", "TOL", "exit with code 2 when the ledger's closure error exceeds TOL at a selected time")
        .flag("plot", "draw postProcessing/massReport/mass.png (gnuplot)")
        .printable(RegionMasses<2>::keys())
        .printable(shapeSelector<2>())
        .printable(shapeSelector<3>());
    addParallelOption(args);
    return runMain(args, argc, argv, [&](const Arguments& a) {
        const Case theCase(a.casePath());
        const ParallelRun run = parallelRun(theCase, a.has("parallel"), mpi.world());
        const SelectedClouds clouds = selectClouds(run, a);
        return clouds.dimension == 2 ? report<2>(theCase, run, clouds.selection, a)
                                     : report<3>(theCase, run, clouds.selection, a);
    });
}
