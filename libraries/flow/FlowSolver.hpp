// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver: the Lagrangian incompressible free-surface solver of meshfreeFoam (METHOD.md §1, §4–§7,
// §9.2), one named phase per step of the paper's Algorithm 2.
//
// Usage (applications/solvers/meshfreeFoam/main.cpp):
//     FlowSolver<2> solver(theCase, time);          // reads the cloud at time.startTime(), the settings
//     while (time.running()) {
//         time.advance(time.nextDeltaT(solver.stableDeltaT()));
//         solver.movePoints();                       // x += dt v + dt^2/2 a         (METHOD §5)
//         solver.updateFluid();                      // walls, Delaunay complex, free surface (§6, §7.6)
//         solver.managePoints();                     // merge, fill, surface points (§7)
//         solver.updateVolumes();                    // V_i (§9)
//         solver.updateMasses();                     // m̂ for added/deleted points, smoothing, ρ̂ (§10.1-10.2)
//         solver.solveFlow();                        // hydrostatic, viscous, projection (§4.3)
//         solver.correctVolume();                    // artificial displacement (§10.3; method geometric:
//                                                    // GeometricCorrection.hpp)
//         functions.execute(solver.fields());
//         if (time.writeTime()) solver.write();
//     }
//
// Case files: <startTime>/cloud.vtp (positions, kinds, normals, h, patch; fields velocity and, after
// a write, acceleration, pressure, dynamicPressure, volume, divergence, and with representative masses
// mass and density (ρ̂)), system/pointCloudDict (the walls'
// geometry and the spacing field h(x), shared with pointCloudGenerate), system/gfdmSolution,
// system/gfdmSchemes (optional), constant/transportProperties, constant/g (FlowSettings.hpp), constant/geometry
// (optional: the bodies that move walls, Bodies.hpp). Points of kind inflow or outflow are an InputError naming
// the point: inflows and outflows are wall patches whose condition is `inflow` or `outflow`.
// A write produces <t>/cloud.vtp and <t>/uniform/time (time index, the last two steps, the expected
// volume, the ledger of what entered and left, the injectors' releases so far), so a restart from latestTime
// continues exactly where the run stopped.
//
// Fluid that enters (constant/injectionProperties, Injectors.hpp): managePoints appends what the injectors have
// due, after the merges and fills; updateMasses gives a release rho V_drop; the ledger (ledger()) books its exact
// volume and the mass it got, and volumeExpected() follows it. A case may start with walls only when an injector
// releases fluid at its start time.
// Open patches (OpenBoundaries.hpp; walls of type inflow and outflow): in managePoints, on the moved cloud's
// complex, the ledger books the inflows' flux (with representative masses rho q enters at their points), the points
// that reached an outflow leave with their masses (booked), and the inflows' new layers are appended with the
// management's new points (their fields interpolated, their velocity the inflow's).
//
// Walls (Boundaries.hpp): each wall patch has its condition (system/gfdmSolution `walls`) and, when a body of
// constant/geometry carries it, a prescribed rigid motion: its points move with the body every step, and
// their velocity and acceleration are the body's. Wall points near the fluid take part when the Delaunay
// complex wets them (FluidComplex.hpp); the others, and those another moving wall covers, are left out of
// every system. A fluid point that a wall has crossed is put back on the fluid side (counted in the log line).
// Isolated fluid points (spray, §6.5) move ballistically and keep their volume.
//
// Failures: a NaN or a linear solve that does not converge throws RuntimeError after the last good
// state (the start of the failed step) has been written, so the case can be inspected and restarted.
//
// Decomposed runs (meshfreeFoam -parallel; FlowSolverParallel.cpp): each rank reads and writes its processor
// folder and owns the points in its region of space (parallel/Decomposition.hpp: Zoltan's regions of
// system/decomposeCloudDict). Its cloud holds its own points first and, after them, the other ranks' points
// within a halo wide enough for everything one step computes at an own point (haloReach h_max), and every phase
// runs the serial code on all of them: what it does to a halo point is what the halo point's owner does to it,
// and is discarded when the halo is renewed (after the move and after point management; new points go to the
// owner of where they are, and the points that left a region go to its owner when the pressure solver builds a
// fresh hierarchy anyway, at least every 4 steps). The linear systems take the own points' rows
// (ActiveSystem::distribute), sums and extremes go through the communicator. Not yet available in parallel (an
// InputError at their entry): thin walls.
#pragma once

#include "cloud/Cloud.hpp"
#include "cloud/FluidComplex.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Case.hpp"
#include "core/PhaseTimers.hpp"
#include "core/TimeControl.hpp"
#include "flow/FlowSettings.hpp"
#include "flow/FunctionObjects.hpp"
#include "flow/Injectors.hpp"
#include "flow/OpenBoundaries.hpp"
#include "geometry/SpacingField.hpp"
#include "parallel/ParallelRun.hpp"
#include "gfdm/NeighbourSearch.hpp"
#include "gfdm/Stencils.hpp"
#include "volumes/VolumeDefinition.hpp"

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace conflux {

template <int D>
struct ActiveSystem;
template <int D>
class Boundaries;
template <int D>
class GeometricCorrection;

/// What the last flow step did (for the log line and tests).
struct StepReport {
    std::size_t points = 0;       ///< points in the fluid this step (fluid + wetted wall points)
    std::size_t freeSurface = 0;  ///< free-surface points (including contact-line wall points)
    std::size_t isolated = 0;     ///< ballistic points
    std::size_t added = 0;        ///< points added by point management
    std::size_t pushedBack = 0;   ///< fluid points put back on the fluid side of a wall this step
    std::size_t hiddenWalls = 0;  ///< wall points covered by another, moving wall
    std::size_t removed = 0;      ///< points merged or deleted
    std::size_t injected = 0;     ///< points released by injectors (constant/injectionProperties) this step
    std::size_t inflowAdded = 0;  ///< points inflow patches added this step
    std::size_t outflowed = 0;    ///< fluid points removed beyond outflow patches this step
    int stencilPasses = 0;        ///< extra stencil computations after leaving out wall points without one
    SolveResult hydrostatic, velocity, pressure;
    double maxVelocity = 0;       ///< m/s
    std::size_t fastest = 0;      ///< the cloud index of the fastest point
    bool fastestHere = true;      ///< whether this rank owns it (a decomposed run)
    double divergenceError = 0;   ///< max |div v| h / max |v| after the projection, where it enforces div v = 0
    std::size_t massUnmatched = 0; ///< points that needed mass but had no neighbour with mass
    double massLost = 0;          ///< kg of deleted points that had no neighbour to take their mass
    SolveResult artificial;       ///< the artificial-pressure solve of the volume correction (geometric: its B Bᵀ solve)
    double maxDisplacement = 0;   ///< the largest artificial displacement / h
    std::size_t correctionsSkipped = 0; ///< steps whose artificial-pressure solve failed (no correction), in this run
};

/// The fluid that entered and left the case since its start [m³, kg; per metre in 2D] (uniform/time keeps it).
struct FlowLedger {
    double volumeIn = 0, volumeOut = 0; ///< the exact volumes released (whole drops), let in and let out
    double massIn = 0, massOut = 0;     ///< the representative masses given to them (rho V without masses)
    // Compensated (Kahan) sums: an open channel books a few dozen amounts per step for thousands of steps, and the
    // ledger's totals grow far beyond the mass in the case (openChannel: ten times it after 8 s), so that plain sums
    // left M - (M0 + in - out) at 8e-13 of M and growing.
    void enter(double volume, double mass) { add(volumeIn, carry_[0], volume); add(massIn, carry_[1], mass); }
    void enterMass(double mass) { add(massIn, carry_[1], mass); }
    void leave(double volume, double mass) { add(volumeOut, carry_[2], volume); add(massOut, carry_[3], mass); }

private:
    static void add(double& sum, double& carry, double x) {
        const double y = x - carry;
        const double t = sum + y;
        carry = (t - sum) - y;
        sum = t;
    }
    double carry_[4] = {0, 0, 0, 0};
};

template <int D>
class FlowSolver {
public:
    /// parallel: a decomposed run (-parallel: this rank's processor folder); null: the serial run.
    FlowSolver(const Case& theCase, TimeControl& time, const ParallelRun* parallel = nullptr);
    ~FlowSolver();

    // The phases of one time step, in the order of Algorithm 2.
    void movePoints();
    void updateFluid();
    void managePoints();
    void updateVolumes();
    void updateMasses();
    void solveFlow();
    void correctVolume();

    /// The largest stable step for the next move: maxCo min(h/|v|, sqrt(h/|g|)) (METHOD §4.6).
    double stableDeltaT() const;
    /// Write <time>/cloud.vtp, <time>/uniform/time and cloud.pvd (atomically).
    void write();

    /// Measure how each phase changes the fluid complex's volume (the volumeBudget function object; one more
    /// Delaunay complex per corrected step). Off by default, and then no step spends anything on it (fields()
    /// carries no changes). Set it before the first step: the changes start from the volume at construction.
    void measureVolumeChanges(bool on) { measureVolumeChanges_ = on; }
    FlowFields<D> fields() const;
    const Cloud<D>& cloud() const { return cloud_; }
    const FluidComplex<D>& complex() const { return complex_; }
    const StepReport& report() const { return report_; }
    const PhaseTimers& timers() const { return timers_; }
    /// The cost per point-step by phase (timers().table()); in a decomposed run rank 0's, then each phase's
    /// time on the fastest and the slowest rank and the ranks' own point-steps (collective).
    std::string costTable() const;
    const FlowSettings<D>& settings() const { return settings_; }
    /// The fluid volume the run started with: the expected volume at its start time (the stored one after a
    /// restart), with what the injectors released then.
    double initialVolume() const { return startVolume_; }
    /// The volume the fluid should have now: at the case's start, plus what entered, minus what left [m³].
    double volumeExpected() const { return initialVolume_ + ledger_.volumeIn - ledger_.volumeOut; }
    /// What entered and left since the case's start (cumulative over restarts).
    const FlowLedger& ledger() const { return ledger_; }
    const Injectors<D>& injectors() const { return injectors_; }
    /// The inflow and outflow patches.
    const OpenBoundaries<D>& openBoundaries() const { return open_; }
    /// This step's releases (their points' indices hold until the next managePoints).
    const std::vector<Release>& releases() const { return releases_; }
    /// The log line of the last step.
    std::string logLine() const;
    /// The pressure solver's work so far: matrices, AMG set-ups, re-uses through a row map, retries.
    std::string pressureSolverSummary() const;
    /// This step's points, stencils and linear solvers.
    const ActiveSystem<D>& activeSystem() const;
    /// The walls: conditions, bodies, their placement now.
    const Boundaries<D>& boundaries() const { return *boundaries_; }
    /// The points of cloud() this rank owns: the first owned() (all of them in the serial run).
    std::size_t owned() const;
    /// The ranks of the run (one in the serial run).
    const Communicator& communicator() const;

private:
    struct Snapshot;
    struct Subdomain; ///< a decomposed run's region, halo and communicator (FlowSolverParallel.cpp)
    void readState(double startTime);
    void checkInsideWalls();
    std::size_t keepOnTheFluidSide();
    void interpolateToNewPoints(std::size_t firstAdded, const std::vector<bool>& remove);
    void buildActive();
    void hydrostaticPressure();
    void viscousPredictor(std::vector<Vec<D>>& predicted);
    void projection(const std::vector<Vec<D>>& predicted);
    void fail(const std::string& what);
    void startSolversAfresh(); ///< the next matrices get fresh AMG hierarchies (see write())
    void writeState(const Cloud<D>& cloud, double time, std::int64_t timeIndex, double deltaT, double deltaT0,
                    const FlowLedger& ledger, const std::map<std::string, std::int64_t>& injected,
                    const std::map<std::string, double>& travel) const;
    /// Book what entered through the inflow patches over the step (the ledger; with representative masses the mass
    /// enters at the inflow points), on the complex of the moved cloud.
    void bookInflow();
    /// Book the points that leave through outflow patches (their masses, the ledger), before they are removed.
    void bookOutflow(const std::vector<std::size_t>& gone);
    /// Release what the injectors have due by now (appended to the cloud; releases_, the ledger). Returns whether any.
    bool injectDue();
    /// The masses of this step's releases: rho V_drop shared in proportion to their points' volumes.
    void giveReleasesTheirMasses();
    /// The points of release r in this rank's cloud now: [first, first + count) in the serial run, the own points
    /// with its ids in a decomposed one.
    std::vector<std::size_t> releasedHere(const Release& r) const;
    /// A decomposed run: how many of the new points [first, first + count) lie in this rank's region, over all ranks.
    std::size_t ownedHere(std::size_t first, std::size_t count) const;
    /// Whether point management changed what the halo renewal has to bring to every rank: one of this rank's own
    /// points flagged, any merge (merged: the points they kept), or a new point (from firstAdded) in its region.
    bool changesOwnPoints(std::size_t firstAdded, const std::vector<bool>& remove, const std::vector<std::uint32_t>& merged) const;
    /// h of every fluid point from the spacing field at the current time (refinement zones may vary).
    void updateSmoothingLengths();
    void updateSpacing(); ///< the spacing field at the current time, its moving zones where their bodies are
    void initialiseMasses();
    void startState();
    std::int64_t startIndex_ = 0; ///< the time index the run started from (its first step's last good state)
    void handOverMasses(std::size_t firstAdded, const std::vector<bool>& remove);
    template <class Gives, class Takes>
    void giveToNearest(const NeighbourSearch<D>& search, Gives&& gives, Takes&& takes);
    std::vector<double> volumeChangeAsked() const;
    bool displaceForVolume(); ///< the artificial displacement of correctVolume; whether it moved points
    /// surfaceDisplacement's part of the displacement, for the asks e (volumeChangeAsked)
    void handOverAsks(std::vector<double>& e) const;
    /// method geometric's displacement (GeometricCorrection) of the asks e (active indices), per active point
    SolveResult geometricDisplacement(const std::vector<double>& e, std::vector<Vec<D>>& dx);
    void displaceSurface(const std::vector<double>& e, std::vector<Vec<D>>& dx) const;
    void measureMovementOfSimplices(); ///< volumeChanges_'s movementAtSurface, ...AtWalls, ...Inside
    void measureClosedGaps();          ///< volumeChanges_'s closedGaps (after the complex of the moved points)
    void measureAsked();      ///< volumeChanges_'s asked volumes and deficit (measured runs only)
    /// Σ over the counted simplices of `complex` of their size at the cloud's positions less their size at `before`
    double changeOfSimplices(const FluidComplex<D>& complex, const std::vector<Vec<D>>& before) const;

    // Decomposed runs (FlowSolverParallel.cpp; each a no-op in the serial run).
    void startSubdomain(const ParallelRun& parallel); ///< the region, the features it refuses, the first halo
    void renewHalo();                    ///< after the move: points to their owners (when due), a new halo
    void appendHalo();                   ///< the halo of the current own points
    /// After point management (instead of removing the flagged points): the flagged points, the halo and the new
    /// points (from firstAdded on) of other regions dropped, merged points to their owners, ids for the new points
    /// kept (after counterBefore, the id counter before the management), a new halo. Returns where each point of
    /// the complex (its first complex().size() points) is now (-1: gone), for FluidComplex::update.
    std::vector<std::int64_t> renewHaloAfterManagement(std::size_t firstAdded, const std::vector<bool>& remove,
                                                       std::int64_t counterBefore);
    bool anywhere(bool here) const;      ///< true on any rank
    double sumOverRanks(double x) const;
    double maxOverRanks(double x) const;
    double minOverRanks(double x) const;
    std::size_t sumOverRanks(std::size_t n) const;
    /// The volume of the complex's simplices this rank counts (each simplex once over the ranks: its corner of
    /// the smallest id is an own point), summed over the ranks.
    double complexVolume() const;
    /// The same for another complex of the current cloud (the displaced one).
    double volumeOf(const FluidComplex<D>& complex) const;
    /// Whether simplex t of a complex on `cloud` is this rank's to count (its smallest-id corner below `own`;
    /// always in the serial run).
    bool counts(const Cloud<D>& cloud, const Simplex<D>& t, std::size_t own) const;
    /// This rank's own points of `cloud` (the first `owned`), or the cloud itself in the serial run.
    Cloud<D> ownedPart(const Cloud<D>& cloud, std::size_t owned) const;
    /// inFluid_ with the halo's entries 0 (what the function objects sum over).
    std::vector<char> ownedInFluid_;

    const Case& case_;
    Case times_; ///< where the time folders are: the case, or this rank's processor folder
    std::unique_ptr<Subdomain> subdomain_;
    TimeControl& time_;
    FlowSettings<D> settings_;
    PointCloudSpec<D> geometry_; ///< walls and spacing field from system/pointCloudDict
    Cloud<D> cloud_;
    FluidComplex<D> complex_;
    std::unique_ptr<VolumeDefinition<D>> volumes_;
    std::unique_ptr<Boundaries<D>> boundaries_; ///< the walls' conditions and bodies
    std::unique_ptr<ActiveSystem<D>> active_; ///< the points and stencils of this step's systems
    std::unique_ptr<GeometricCorrection<D>> geometric_; ///< volumeCorrection's method geometric (null: another)
    std::unique_ptr<Snapshot> lastGood_;   ///< the state at the start of the step, written on failure
    std::vector<char> inFluid_, isolated_;
    std::vector<char> hiddenWalls_; ///< wall points covered by a moving wall (Boundaries::hiddenWallPoints)
    double initialVolume_ = 0; ///< the expected volume at the case's start, before any release
    double startVolume_ = 0;   ///< the expected volume at this run's start
    FlowLedger ledger_, startLedger_; ///< now, and at this run's start
    Injectors<D> injectors_;
    std::vector<Release> releases_; ///< this step's
    std::optional<Dictionary> restartInjected_; ///< uniform/time's `injected`, until the injectors are read
    std::optional<Dictionary> restartTravel_;   ///< uniform/time's `inflowTravel`, until the open boundaries are made
    OpenBoundaries<D> open_;                    ///< inflow and outflow patches
    bool measureVolumeChanges_ = false;
    std::vector<std::array<std::int64_t, D + 1>> lastSimplices_; ///< the last complex's, sorted corner ids (measured runs)
    std::vector<PointKind> kindsBefore_; ///< the kinds before this step's classification (measured runs)
    std::vector<std::int64_t> lastOwnIds_; ///< a decomposed run: the ids of the last step's own points, sorted
    bool lastDisplaced_ = false; ///< the last step's volume was measured on displacedComplex_ (measured runs)
    VolumeChanges volumeChanges_;    ///< this step's, when measured (volume: after the last completed step)
    FluidComplex<D> displacedComplex_; ///< the complex after the correction's displacement, when measured
    StepReport report_;
    PhaseTimers timers_;
};

extern template class FlowSolver<2>;
extern template class FlowSolver<3>;

} // namespace conflux
