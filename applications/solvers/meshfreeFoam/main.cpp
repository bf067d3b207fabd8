// SPDX-License-Identifier: GPL-3.0-or-later
// meshfreeFoam: Lagrangian meshfree (GFDM) solver for incompressible free-surface flow, 2D and 3D.
//
//     pointCloudGenerate -case damBreak      # the initial cloud 0/cloud.vtp
//     meshfreeFoam -case damBreak            # to endTime; restart: startFrom latestTime in controlDict
//     decomposeCloud -case damBreak && mpirun -np 2 meshfreeFoam -case damBreak -parallel && reconstructCloud -case damBreak
//
// One time step is the paper's Algorithm 2: move the points, triangulate the fluid and find its free
// surface, manage the points, compute volumes, adapt the representative masses, solve the flow on the
// moved cloud, correct the volume. Masses and correction are off unless system/gfdmSolution turns them
// on (representativeMass, volumeCorrection). Fluid enters as the injectors of constant/injectionProperties
// release it (point management). The physics is in libraries/flow (FlowSolver).
#include "cloud/CloudIO.hpp"
#include "core/Arguments.hpp"
#include "core/Log.hpp"
#include "core/Progress.hpp"
#include "flow/BoundaryCondition.hpp"
#include "flow/FlowSolver.hpp"
#include "geometry/Bodies.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "parallel/ParallelRun.hpp"

using namespace conflux;

namespace {

template <int D>
int run(const Case& theCase, TimeControl& time, const ParallelRun& parallel) {
    FlowSolver<D> solver(theCase, time, &parallel);
    FunctionObjects<D> functions(theCase, time.functions(), time.startTime(), solver.initialVolume(),
                                 parallel.parallel ? &parallel.world : nullptr);
    solver.measureVolumeChanges(functions.needVolumeChanges());
    // Under mpirun stdout is a pseudo-terminal even when the log goes to a file: the per-step log instead.
    Progress progress(time.startTime(), time.endTime(), Progress::terminal() && !parallel.parallel);
    Log::info("Starting time loop at t = " + Case::timeName(time.time()) + " with " +
              std::to_string(solver.communicator().sum(static_cast<std::int64_t>(solver.owned()))) + " points" +
              (parallel.parallel ? " on " + std::to_string(parallel.world.size()) + " ranks" : std::string()));

    while (time.running()) {
        time.advance(time.nextDeltaT(solver.stableDeltaT()));
        solver.movePoints();      // x^{n+1} = x^n + dt v^n + dt^2/2 a^n
        solver.updateFluid();     // Delaunay complex: wetted walls, free surface, normals
        solver.managePoints();    // merge, fill holes, inflow layers, outflow; fields of new points; injected drops
        solver.updateVolumes();   // V_i
        solver.updateMasses();    // representative masses of added and deleted points, smoothing, densities
        solver.solveFlow();       // hydrostatic pressure, viscous predictor, projection
        solver.correctVolume();   // the artificial displacement that restores the volume the masses carry
        functions.execute(solver.fields());
        if (time.writeTime()) solver.write();
        // On a terminal the progress line stands in for the per-step log (kept at write times).
        if (!progress.enabled() || time.writeTime()) Log::info(solver.logLine());
        progress.update(time.time());
    }
    progress.finish();
    Log::info(solver.pressureSolverSummary());
    Log::info("End at t = " + Case::timeName(time.time()) + " after " + std::to_string(time.timeIndex()) +
              " steps. Cost per point-step:\n" + solver.costTable());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    Arguments args("meshfreeFoam", "Lagrangian GFDM solver for incompressible free-surface flow (2D and 3D)");
    args.printable(gfdmSolutionKeys()).printable(transportPropertiesKeys()).printable(gravityKeys())
        .printable(controlDictKeys()).printable(functionObjectSelector<2>()).printable(volumeSelector<2>())
        .printable(wallConditionSelector<2>()).printable(geometryKeys<2>()).printable(bodyKeys<2>())
        .printable(motionSelector<3>()).printable(injectorSelector<3>());
    addParallelOption(args);
    return runMain(args, argc, argv, [&](const Arguments& a) {
        const Case theCase(a.casePath());
        const ParallelRun parallel = parallelRun(theCase, a.has("parallel"), mpi.world());
        // A decomposed run's time folders are its processor folders (startFrom latestTime: theirs).
        const Case times(parallel.data);
        TimeControl time = together(parallel.world, [&] { return TimeControl(times, theCase.readSystem("controlDict")); });
        if (parallel.world.min(time.startTime()) != parallel.world.max(time.startTime()))
            throw RuntimeError("the processor folders' latest times differ (a run killed while writing?): remove the "
                               "newest time of the processor folders that have it, or startFrom startTime");
        const auto start = times.timeDir(time.startTime()) / "cloud.vtp";
        const int dimension = together(parallel.world, [&] { return readCloudDimension(start); });
        return dimension == 2 ? run<2>(theCase, time, parallel) : run<3>(theCase, time, parallel);
    });
}
