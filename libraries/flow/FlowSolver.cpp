// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/FlowSolver.hpp"

#include "cloud/CloudIO.hpp"
#include "cloud/InitialFields.hpp"
#include "core/AtomicFile.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"
#include "flow/FlowFieldNames.hpp"
#include "flow/FlowSolverSubdomain.hpp"
#include "flow/GeometricCorrection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

namespace conflux {

using namespace flowFields;

namespace {

StencilSettings readSchemes(const Case& theCase) {
    if (std::filesystem::exists(theCase.system("gfdmSchemes"))) return readStencilSettings(theCase.readSystem("gfdmSchemes"));
    Log::info("No " + theCase.system("gfdmSchemes").string() + ": default GFDM stencils");
    return readStencilSettings(Dictionary("gfdmSchemes"));
}

Dictionary readUniformTime(const std::filesystem::path& file) { return Dictionary::readFile(file); }

/// The bodies of constant/geometry, if the case has it (every wall is static otherwise).
template <int D>
Bodies<D> readCaseBodies(const Case& theCase, const std::vector<WallSurface<D>>& walls) {
    std::vector<std::string> names;
    for (const WallSurface<D>& w : walls) names.push_back(w.name);
    const std::filesystem::path file = theCase.constant("geometry");
    if (!std::filesystem::exists(file)) {
        Log::info("No " + file.string() + ": every wall is static");
        return Bodies<D>();
    }
    return readBodies<D>(theCase.readConstant("geometry"), names);
}

std::string residualText(const SolveResult& r) {
    char text[96];
    std::snprintf(text, sizeof text, " (relative residual %.2e after %d iterations)", r.finalRelativeResidual, r.iterations);
    return text;
}

} // namespace

template <int D>
FlowSolver<D>::FlowSolver(const Case& theCase, TimeControl& time, const ParallelRun* parallel)
    : case_(theCase), times_(parallel && parallel->parallel ? Case(parallel->data) : theCase), time_(time) {
    // What a killed run left half written: temporary files and time folders of a process that is gone.
    for (const std::filesystem::path& p : removeStaleTemporaries(times_.root()))
        Log::warning("removed " + p.string() + ", left by an interrupted write");
    const Dictionary pointCloudDict = case_.readSystem("pointCloudDict");
    geometry_ = readPointCloudSpec<D>(pointCloudDict);
    readState(time_.startTime());
    startIndex_ = time_.timeIndex();
    settings_ = readFlowSettings<D>(case_, cloud_.wallPatches());
    boundaries_ = std::make_unique<Boundaries<D>>(settings_.wallConditions, settings_.wallConditionsAt,
                                                  cloud_.wallPatches(), geometry_.walls,
                                                  readCaseBodies<D>(case_, geometry_.walls), time_.time());
    updateSpacing(); // a moving zone's body known (an InputError at its frame entry otherwise), placed at the start
    if (boundaries_->moving() && settings_.movement == Movement::frozen)
        throw InputError(case_.readSystem("gfdmSolution").whereOf("movement"), "movement",
                         "secondOrder or firstOrder: frozen (Eulerian) points cannot follow the moving walls of "
                         "constant/geometry",
                         "frozen");
    // A decomposed run's patches counted over every rank's points (each holds its own here).
    open_ = OpenBoundaries<D>(*boundaries_, cloud_, geometry_, settings_.wallConditionsAt,
                              parallel && parallel->parallel ? &parallel->world : nullptr);
    open_.restore(restartTravel_ ? &*restartTravel_ : nullptr);
    injectors_ = Injectors<D>(case_, geometry_);
    injectors_.restore(restartInjected_ ? &*restartInjected_ : nullptr, time_.time());
    volumes_ = makeVolumeDefinition<D>(settings_.volume);
    active_ = std::make_unique<ActiveSystem<D>>(readSchemes(case_), settings_.pressure, settings_.velocity);
    active_->gravity = settings_.g.norm();
    active_->limitFactor = settings_.correctionLimit;
    if (settings_.correction.method == CorrectionMethod::geometric)
        geometric_ = std::make_unique<GeometricCorrection<D>>(settings_.pressure);
    lastGood_ = std::make_unique<Snapshot>();
    if (parallel && parallel->parallel) {
        together(parallel->world, [&] { checkInsideWalls(); });
        startSubdomain(*parallel);
    } else {
        checkInsideWalls();
    }
    // What is released at the start time (a case whose fluid all enters: its first drop); a decomposed run keeps
    // each rank's part of it, as after point management.
    const std::int64_t counterBefore = cloud_.nextId();
    const std::size_t firstReleased = cloud_.size();
    if (injectDue() && subdomain_) renewHaloAfterManagement(firstReleased, {}, counterBefore);
    if (!anywhere(std::any_of(cloud_.kinds().begin(), cloud_.kinds().end(), isFluidKind))) {
        std::ostringstream os;
        os << "the cloud has no fluid point at the start time " << Case::timeName(time_.time());
        if (injectors_.empty())
            os << ", and the case has no constant/injectionProperties to release any";
        else
            os << ", and no injector of " << injectors_.file() << " releases one then (the first release is at t = "
               << injectors_.firstRelease() << ")";
        throw InputError::syntax({(times_.timeDir(time_.startTime()) / "cloud.vtp").string(), 0}, os.str());
    }

    // The state at the start time: the fluid, its volumes and the hydrostatic pressure.
    const bool restarted = std::filesystem::exists(times_.timeDir(time_.startTime()) / "uniform" / "time");
    if (!restarted && time_.startTime() > 0)
        Log::warning(times_.timeDir(time_.startTime()).string() + " has no uniform/time: the run starts from its cloud as a "
                     "new run (its time-step history and expected volume start afresh)");
    keepOnTheFluidSide();
    updateSmoothingLengths();
    updateFluid();
    updateVolumes();
    // A generated cloud without a single quadratic stencil is an input error (h too small for the spacing);
    // a written state may be a fluid that dwindled to a few points (first-order movement without volume
    // correction loses 99 % of the dam break by 1.9 s), and so may every later step: its points are isolated.
    active_->stencils.setSpacingCheck(!restarted);
    buildActive();
    active_->stencils.setSpacingCheck(false);
    hydrostaticPressure();
    if (!restarted) startState();
    if (!restarted) {
        // The released drops are booked at their exact volume (the ledger), not at their points' volumes.
        initialVolume_ = complexVolume();
        const auto& V = cloud_.scalarField(volumeName);
        double released = 0;
        for (const Release& r : releases_)
            for (std::size_t i : releasedHere(r)) released += inFluid_[i] ? V[i] : 0.0;
        initialVolume_ -= sumOverRanks(released);
        if (releases_.empty()) initialVolume_ = complexVolume();
    }
    volumeChanges_.volume = complexVolume();
    // A restart continues with the masses and densities as written: adapting them once more here (the smoothing
    // moves a few per cent between neighbours) made a restarted dam break differ from the uninterrupted run in
    // its first step. A restart that turns the masses on starts them as a new run does.
    if (settings_.masses.enabled && (!restarted || !cloud_.hasScalarField(massName))) {
        initialiseMasses();
        updateMasses();
    }
    releases_.clear();
    startLedger_ = ledger_;
    startVolume_ = volumeExpected();
    std::size_t ownRows = 0;
    for (std::size_t k = 0; k < active_->toFull.size(); ++k) ownRows += active_->ownsRow(k);
    report_.points = sumOverRanks(ownRows);
    startSolversAfresh(); // the first step as a restart from this time would begin it (write())
}

// The pressure and the acceleration at the start of a run. Fluid at rest: the hydrostatic pressure, and the
// first second-order move starts from the acceleration of the fluid at rest. A given velocity (setCloudFields)
// is first projected onto the divergence-free fields the walls allow (unchanged to round-off when it is one
// already: a translation, a rotation, a linear shear); its pressure then keeps it so, as the Lagrangian form of
// incompressibility asks: ∂t(∇·v) = 0 along the points gives ∇·a = ∂_i v_j ∂_j v_i, so Δp_dyn = -ρ ∂_i v_j ∂_j v_i
// with p_dyn = 0 on the free surface (for a rigid rotation ρ ω² r²/2 + c: the centripetal acceleration), and
// a = g - ∇(p_hyd + p_dyn)/ρ. The viscous term ν Δv is left to the first step's implicit predictor.
template <int D>
void FlowSolver<D>::startState() {
    auto& p = cloud_.scalarField(pressureName);
    auto& pd = cloud_.scalarField(dynamicPressureName);
    auto& a = cloud_.vectorField(accelerationName);
    auto& v = cloud_.vectorField(velocityName);
    const std::size_t n = active_->toFull.size();
    double given = 0, pressureGiven = 0;
    for (std::size_t i = 0; i < owned(); ++i) {
        if (isFluidKind(cloud_.kinds()[i])) given = std::max(given, v[i].norm());
        pressureGiven = std::max(pressureGiven, std::abs(p[i]));
    }
    given = maxOverRanks(given);
    pressureGiven = maxOverRanks(pressureGiven);
    if (pressureGiven > 0)
        Log::warning("the pressure of the start cloud (up to " + std::to_string(pressureGiven) +
                     " Pa) is replaced by the pressure its velocity and gravity give: an incompressible flow's "
                     "pressure is not a state of its own");
    std::vector<Vec<D>> gradient = active_->pressureGradient;
    std::vector<double> dynamic(n, 0.0);
    if (given > 0 && anywhere(n > 0)) {
        const double dt = time_.deltaT(), rho = settings_.rho;
        const std::vector<double> noDivergence(cloud_.size(), 0.0);
        std::vector<Vec<D>> predicted(n);
        for (std::size_t k = 0; k < n; ++k) predicted[k] = v[active_->toFull[k]];
        // The wall points carry their walls' velocity, not what the cloud file has (setCloudFields leaves them).
        active_->imposeWalls(predicted);
        SolveResult r = active_->solveProjection(predicted, dt, rho, 0.0, noDivergence, {});
        if (!r.converged) fail("the projection of the initial velocity did not converge" + residualText(r));
        // Without the step's cap on corrected speeds (limitCorrection): it guards against kicks of one-sided
        // gradients during a run, but a projection of a given field may rightly create velocity where it had
        // none ((x, 0) in a free disc becomes (x/2, -y/2)).
        active_->limitFactor = 0;
        const std::vector<Vec<D>> projected = active_->correct(predicted, dt, rho);
        active_->limitFactor = settings_.correctionLimit;
        double change = 0;
        std::size_t where = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const double c = (projected[k] - v[active_->toFull[k]]).norm();
            if (active_->ownsRow(k) && isFluidKind(cloud_.kinds()[active_->toFull[k]]) && c > change)
                change = c, where = active_->toFull[k];
            v[active_->toFull[k]] = projected[k];
        }
        const bool here = change == maxOverRanks(change); // the position is this rank's to tell (rank 0's log)
        change = maxOverRanks(change);
        std::vector<double> target(n);
        const auto G = active_->stencils.gradient(projected);
        for (std::size_t k = 0; k < n; ++k) target[k] = dt * (G[k] * G[k]).trace();
        r = active_->solveProjection(std::vector<Vec<D>>(n, Vec<D>::Zero()), dt, rho, 0.0, noDivergence, target);
        if (!r.converged) fail("the start's dynamic pressure solve did not converge" + residualText(r));
        dynamic = active_->pDyn;
        const std::vector<Vec<D>> dynamicGradient = active_->stencils.gradientPreferringLinearFit(dynamic);
        for (std::size_t k = 0; k < n; ++k) gradient[k] += dynamicGradient[k];
        std::ostringstream os;
        os << "Initial velocity: up to " << given << " m/s; its projection changed it by up to " << change << " m/s";
        if (change > 0 && here)
            os << " (at (" << cloud_.positions()[where].transpose() << "), a " << toString(cloud_.kinds()[where]) << " point)";
        Log::info(os.str());
    }
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = active_->toFull[k];
        p[i] = active_->pHyd[k] + dynamic[k];
        pd[i] = dynamic[k];
        if (isFluidKind(cloud_.kinds()[i])) a[i] = settings_.g - gradient[k] / settings_.rho;
    }
}

template <int D>
FlowSolver<D>::~FlowSolver() = default;

template <int D>
void FlowSolver<D>::readState(double startTime) {
    const auto file = times_.timeDir(startTime) / "cloud.vtp";
    cloud_ = readCloud<D>(file);
    // A time written after the fluid was lost (or a cloud file emptied by hand) leaves nothing to step: say so
    // instead of running on no points (the per-step log indexed the fastest of none).
    if (cloud_.empty())
        throw InputError::syntax({file.string(), 0}, "the cloud has no points: nothing to run from (was the fluid lost before "
                                                     "this time was written? start from an earlier time)");
    // The file contract has inflow and outflow kinds, but no boundary condition acts on them yet: the steps would
    // move such points with the fluid, and no phase would add or remove fluid there, silently.
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
        const PointKind kind = cloud_.kinds()[i];
        if (kind == PointKind::inflow || kind == PointKind::outflow)
            throw InputError({file.string(), 0}, "kind",
                             "0 (interior), 1 (freeSurface) or 2 (wall): inflows and outflows are wall points whose patch "
                             "has type inflow or outflow in system/gfdmSolution walls",
                             std::to_string(static_cast<int>(kind)) + " (" + toString(kind) + ") at point " +
                                 std::to_string(i));
    }
    for (const char* name : {velocityName, accelerationName})
        if (!cloud_.hasVectorField(name)) cloud_.vectorField(name);
    for (const char* name : {pressureName, dynamicPressureName, volumeName, divergenceName})
        if (!cloud_.hasScalarField(name)) cloud_.scalarField(name);
    const auto uniform = times_.timeDir(startTime) / "uniform" / "time";
    if (std::filesystem::exists(uniform)) {
        const Dictionary d = readUniformTime(uniform);
        time_.restore(d.get<double>("time"), d.get<long>("timeIndex"), d.get<double>("deltaT"), d.get<double>("deltaT0"));
        // volumeExpected is the expected volume at that time: the case's start's, plus what entered, minus what left.
        // Older time folders have no ledger: nothing entered.
        for (const auto& [key, value] : {std::pair{"volumeIn", &ledger_.volumeIn}, std::pair{"volumeOut", &ledger_.volumeOut},
                                         std::pair{"massIn", &ledger_.massIn}, std::pair{"massOut", &ledger_.massOut}})
            if (d.has(key)) *value = d.get<double>(key);
        initialVolume_ = d.get<double>("volumeExpected") - ledger_.volumeIn + ledger_.volumeOut;
        if (d.has("injected")) restartInjected_ = d.subDict("injected");
        if (d.has("inflowTravel")) restartTravel_ = d.subDict("inflowTravel");
        if (d.has("nextId")) cloud_.continueIdsFrom(d.get<long>("nextId")); // older time folders lack it
        Log::info("Restart from " + file.string() + " (time index " + std::to_string(d.get<long>("timeIndex")) + ")");
    }
}

// The cloud of the start time against the walls where they are then: fluid outside a container cannot be right
// (an error); fluid inside a solid body (a body edited or placed into the water after the cloud was made) is
// removed, and the log says how much.
template <int D>
void FlowSolver<D>::checkInsideWalls() {
    const auto file = times_.timeDir(time_.startTime()) / "cloud.vtp";
    std::vector<bool> inside(cloud_.size(), false);
    std::vector<std::size_t> removed(boundaries_->walls().size(), 0);
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
        if (!isFluidKind(cloud_.kinds()[i])) continue;
        for (std::size_t w = 0; w < boundaries_->walls().size(); ++w) {
            const WallSurface<D>& wall = boundaries_->walls()[w];
            const double d = wall.shape->signedDistance(cloud_.positions()[i]) * (wall.fluidInside ? 1 : -1);
            if (!(d > 1e-6 * cloud_.h()[i])) continue;
            if (!wall.fluidInside) {
                if (!inside[i]) ++removed[w];
                inside[i] = true;
                continue;
            }
            std::ostringstream os;
            os << "every fluid point on the fluid side of wall '" << wall.name << "' (" << wall.where.str()
               << "); point " << i << " (id " << cloud_.ids()[i] << ") at (" << cloud_.positions()[i].transpose()
               << ") is " << d << " m outside: regenerate the cloud (pointCloudGenerate) or fix the walls";
            throw InputError(SourceLocation{file.string(), 0}, "positions", os.str());
        }
    }
    for (std::size_t w = 0; w < removed.size(); ++w)
        if (removed[w] > 0)
            Log::warning(file.string() + ": " + std::to_string(removed[w]) + " fluid points inside solid body '" +
                         boundaries_->walls()[w].name + "' (" + boundaries_->walls()[w].where.str() +
                         ") removed; regenerate the cloud (pointCloudGenerate) to fill the fluid around it");
    if (std::find(inside.begin(), inside.end(), true) != inside.end()) cloud_.remove(inside);
}

template <int D>
void FlowSolver<D>::updateSpacing() {
    // A refinement zone whose h follows a table: the field at the current time, which point management
    // (merging, hole filling), inflow layers and drops then use too; a zone that moves with a body: where the body
    // is now (moveWalls put it there). A static field is left alone (it costs nothing).
    if (geometry_.spacing.timeVarying()) geometry_.spacing = geometry_.spacing.at(time_.time());
    if (geometry_.spacing.moving())
        geometry_.spacing = geometry_.spacing.placed([&](const std::string& b) { return boundaries_->placement(b); },
                                                     boundaries_->bodyNames());
}

template <int D>
void FlowSolver<D>::updateSmoothingLengths() {
    updateSpacing();
    for (std::size_t i = 0; i < cloud_.size(); ++i)
        if (isFluidKind(cloud_.kinds()[i])) cloud_.h()[i] = geometry_.spacing(cloud_.positions()[i]);
}

// 1. Move (METHOD §5): x^{n+1} = x^n + dt v^n (+ dt^2/2 a^n for M2); wall points with their bodies.
template <int D>
void FlowSolver<D>::movePoints() {
    ScopedPhase phase(timers_, "move");
    // Kept (reusing its storage) so that a failed step can write the state it started from.
    lastGood_->cloud = cloud_;
    lastGood_->time = time_.time() - time_.deltaT();
    lastGood_->timeIndex = time_.timeIndex() - 1;
    lastGood_->deltaT = time_.deltaT0();
    lastGood_->deltaT0 = time_.deltaT0();
    lastGood_->ledger = ledger_;
    lastGood_->injected = injectors_.state();
    lastGood_->travel = open_.state();
    lastGood_->valid = true;
    if (subdomain_) subdomain_->lastGoodOwned = owned();
    releases_.clear();
    report_.injected = report_.inflowAdded = report_.outflowed = 0;
    if (settings_.movement == Movement::frozen) return;
    const double dt = time_.deltaT();
    const double a2 = settings_.movement == Movement::secondOrder ? 0.5 * dt * dt : 0.0;
    auto& x = cloud_.positions();
    const auto& v = cloud_.vectorField(velocityName);
    const auto& a = cloud_.vectorField(accelerationName);
    for (std::size_t i = 0; i < cloud_.size(); ++i)
        if (isFluidKind(cloud_.kinds()[i])) x[i] += dt * v[i] + a2 * a[i];
    boundaries_->moveWalls(cloud_, time_.time());
    report_.added = report_.removed = report_.stencilPasses = 0;
    report_.massLost = 0;
    report_.pushedBack = keepOnTheFluidSide();
    renewHalo();
}

// Fluid points the move took through a thin wall, or nearer to a wall than wallDistance h / 2, put back; before
// the halo is renewed, while the cloud's points are those of the step's start (the thin walls compare each point's
// move by index). Counted over each rank's own points.
template <int D> std::size_t FlowSolver<D>::keepOnTheFluidSide() {
    if (settings_.movement == Movement::frozen) return 0;
    const std::size_t own = owned();
    const std::vector<Vec<D>> moved(cloud_.positions().begin(), cloud_.positions().begin() + static_cast<std::ptrdiff_t>(own));
    const double d = settings_.management.wallDistance;
    boundaries_->keepBehindThinWalls(cloud_, lastGood_->valid ? lastGood_->cloud.positions() : std::vector<Vec<D>>{}, d);
    keepInsideWalls(cloud_, boundaries_->closedWalls(), d);
    std::size_t pushed = 0;
    for (std::size_t i = 0; i < own; ++i) pushed += cloud_.positions()[i] != moved[i];
    return sumOverRanks(pushed);
}

// 2-4. Walls, Delaunay complex, free surface (METHOD §6, §7.6).
template <int D>
void FlowSolver<D>::updateFluid() {
    {
        ScopedPhase phase(timers_, "management");
        updateSmoothingLengths();
        report_.hiddenWalls = boundaries_->hiddenWallPoints(cloud_, settings_.management.wallDistance, hiddenWalls_);
        complex_.hideWallPoints(hiddenWalls_);
    }
    ScopedPhase phase(timers_, "triangulation");
    if (measureVolumeChanges_) measureMovementOfSimplices();
    complex_.setWallCrossing(boundaries_->thinWalls());
    complex_.build(cloud_, settings_.alphaFS, settings_.closingAlphaFS);
    if (measureVolumeChanges_) kindsBefore_ = cloud_.kinds();
    classifyFreeSurface(cloud_, complex_);
    if (measureVolumeChanges_) { // volume: where the last step ended
        volumeChanges_.movement = complexVolume() - volumeChanges_.volume;
        measureClosedGaps();
        volumeChanges_.management = volumeChanges_.correction = 0;
    }
}

// 6. Volumes (METHOD §9).
template <int D>
void FlowSolver<D>::updateVolumes() {
    ScopedPhase phase(timers_, "volumes");
    if (measureVolumeChanges_)
        volumeChanges_.management = complexVolume() - volumeChanges_.volume - volumeChanges_.movement;
    volumes_->compute(cloud_, complex_, cloud_.scalarField(volumeName));
    inFluid_.assign(cloud_.size(), 0);
    isolated_.assign(cloud_.size(), 0);
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
        inFluid_[i] = complex_.isFluid(i) || complex_.isActiveWall(i);
        isolated_[i] = complex_.isIsolated(i);
    }
    ownedInFluid_ = inFluid_;
    for (std::size_t i = owned(); i < ownedInFluid_.size(); ++i) ownedInFluid_[i] = 0;
}

template <int D>
void FlowSolver<D>::buildActive() {
    // Leaving a wall point out can take the quadratic stencil from its neighbour on the wall, so repeat
    // until every wall point left has one (the set only shrinks, so this ends).
    // In a decomposed run each rank leaves out its own such points, and the halo's as their owners do; and the halo
    // points beyond activeReach h_max of its own points take no part: the systems give each own row its serial
    // value with the halo's rows within 2 h (the ParallelActiveSystem test), and the halo's rows are the owners'
    // business (every solution's halo entries are set from them). In 3D the halo of 6 h is half as many points
    // again as a rank's own; within 2.5 h, a fifth of that.
    constexpr double activeReach = 2.5;
    std::vector<char> excluded, far;
    if (subdomain_) {
        far = subdomain_->halo->near(cloud_, activeReach * subdomain_->hMax);
        for (char& f : far) f = !f;
        excluded = far;
    }
    for (;;) {
        {
            ScopedPhase phase(timers_, "neighbours");
            active_->gather(cloud_, complex_, excluded, *boundaries_);
        }
        ScopedPhase phase(timers_, "stencils");
        const std::vector<std::uint32_t> unusable = active_->computeStencils();
        if (!anywhere(!unusable.empty())) return;
        excluded.resize(cloud_.size(), 0);
        for (std::uint32_t i : unusable) excluded[i] = 1;
        if (subdomain_) {
            std::vector<std::int32_t> flags(excluded.begin(), excluded.end());
            subdomain_->halo->update(flags);
            for (std::size_t i = owned(); i < flags.size(); ++i) excluded[i] = static_cast<char>(flags[i] || far[i]);
        }
        ++report_.stencilPasses;
    }
}

template <int D>
void FlowSolver<D>::hydrostaticPressure() {
    ScopedPhase phase(timers_, "pressure solve");
    report_.hydrostatic = active_->solveHydrostatic(settings_.rho, settings_.g);
    if (!report_.hydrostatic.converged) fail("the hydrostatic pressure solve did not converge" + residualText(report_.hydrostatic));
}

// 11. The flow step on the moved cloud (METHOD §4.3).
template <int D>
void FlowSolver<D>::solveFlow() {
    buildActive();
    const double dt = time_.deltaT();
    hydrostaticPressure();

    auto& v = cloud_.vectorField(velocityName);
    std::vector<Vec<D>> predicted;
    {
        ScopedPhase phase(timers_, "viscous solve");
        report_.velocity = active_->solveViscous(v, dt, settings_.rho, settings_.nu, settings_.g, predicted);
        if (!report_.velocity.converged) fail("the viscous predictor solve did not converge" + residualText(report_.velocity));
    }
    {
        ScopedPhase phase(timers_, "pressure solve");
        const auto& oldDivergence = cloud_.scalarField(divergenceName);
        std::vector<double> artificial;
        if (settings_.correction.enabled && settings_.correction.method == CorrectionMethod::pressure) {
            artificial = volumeChangeAsked();
            for (double& e : artificial) e /= dt; // (∇·v)^art of Eq. 25
        }
        report_.pressure =
            active_->solveProjection(predicted, dt, settings_.rho, settings_.divergenceFeedback, oldDivergence, artificial);
        if (!report_.pressure.converged) fail("the pressure (projection) solve did not converge" + residualText(report_.pressure));
    }

    ScopedPhase phase(timers_, "correction");
    auto& a = cloud_.vectorField(accelerationName);
    auto& p = cloud_.scalarField(pressureName);
    auto& pd = cloud_.scalarField(dynamicPressureName);
    auto& divergence = cloud_.scalarField(divergenceName);
    const std::vector<Vec<D>> corrected = active_->correct(predicted, dt, settings_.rho);
    const std::vector<double> div = active_->stencils.divergence(corrected);
    std::vector<char> updated(cloud_.size(), 0);
    double maxV = 0, maxDiv = 0;
    const std::size_t own = owned();
    std::size_t ownRows = 0, ownSurface = 0;
    for (std::size_t k = 0; k < active_->toFull.size(); ++k) {
        const std::size_t i = active_->toFull[k];
        updated[i] = 1;
        if (isFluidKind(cloud_.kinds()[i])) a[i] = (corrected[k] - v[i]) / dt;
        v[i] = corrected[k];
        p[i] = active_->pHyd[k] + active_->pDyn[k];
        pd[i] = active_->pDyn[k];
        divergence[i] = div[k];
        if (i >= own) continue; // a halo point: its owner measures it
        ++ownRows;
        ownSurface += active_->dirichlet[k] != 0;
        if (v[i].norm() > maxV) maxV = v[i].norm(), report_.fastest = i;
        // Measured where the projection enforces div v = 0. At wall points the velocity is imposed and its
        // one-sided divergence is no measure of the flow: counting them made this figure |v|/h and more.
        if (active_->enforcesDivergence(k)) maxDiv = std::max(maxDiv, std::abs(div[k]) * cloud_.h()[i]);
    }
    std::size_t isolated = 0;
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
        if (updated[i]) continue;
        if (isFluidKind(cloud_.kinds()[i])) { // isolated: ballistic (METHOD §6.5)
            v[i] += dt * settings_.g;
            a[i] = settings_.g;
            isolated += i < own;
        } else { // a dry wall point: it moves with its wall
            v[i] = boundaries_->wallVelocity(cloud_.patch()[i], cloud_.positions()[i]);
            a[i] = boundaries_->wallAcceleration(cloud_.patch()[i], cloud_.positions()[i]);
        }
        p[i] = pd[i] = divergence[i] = 0;
        if (i < own && v[i].norm() > maxV) maxV = v[i].norm(), report_.fastest = i;
    }
    report_.isolated = sumOverRanks(isolated);
    report_.fastestHere = maxV == maxOverRanks(maxV);
    maxV = maxOverRanks(maxV);
    maxDiv = maxOverRanks(maxDiv);
    report_.maxVelocity = maxV;
    // A step far below the run's scale means the velocities exploded: stop with the last good state.
    const double scale = time_.endTime() - time_.startTime();
    if (stableDeltaT() < 1e-9 * scale) {
        std::ostringstream os;
        os << "the time step collapsed (|v|max " << maxV << " m/s at point " << report_.fastest << ", ("
           << cloud_.positions()[report_.fastest].transpose() << "))";
        fail(os.str());
    }
    report_.divergenceError = maxV > 0 ? maxDiv / maxV : 0;
    // A run whose fluid is gone cannot be right (issue 28's probe: fixed steps of 0.05 s lost the dam break's
    // water by t = 0.3 and the run wrote empty time folders to the end and exited 0): stop with an error.
    const std::size_t rows = sumOverRanks(ownRows);
    if (report_.points > 0 && rows == 0) {
        if (report_.isolated == 0)
            fail("no fluid is left: its last points were merged or deleted (the volume error is 100 %; a time step "
                 "too large for the flow loses it so: see deltaT and maxCo in system/controlDict)");
        Log::warning("at t = " + std::to_string(time_.time()) + " no point takes part in the flow any more: the " +
                     std::to_string(report_.isolated) + " fluid points left are spray and move ballistically");
    }
    report_.points = rows;
    report_.freeSurface = sumOverRanks(ownSurface);
    std::string notANumber;
    for (std::size_t i = 0; i < own && notANumber.empty(); ++i) {
        if (!std::isfinite(p[i]) || !v[i].allFinite() || !cloud_.positions()[i].allFinite()) {
            std::ostringstream os;
            os << "not a number at point " << i << " (id " << cloud_.ids()[i] << ")";
            notANumber = os.str();
        }
    }
    if (anywhere(!notANumber.empty())) fail(notANumber.empty() ? "not a number on another rank" : notANumber);
    timers_.addPointSteps(ownRows); // this rank's cost per point-step
    // The velocities and accelerations of the halo are their owners' when the next step moves them: the halo is
    // renewed after the move (renewHalo), from the owners' points.
}

template <int D>
double FlowSolver<D>::stableDeltaT() const {
    const auto& v = cloud_.vectorField(velocityName);
    const double g = settings_.g.norm();
    double dt = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < owned(); ++i) {
        if (!isFluidKind(cloud_.kinds()[i])) continue;
        const double h = cloud_.h()[i];
        const double speed = v[i].norm();
        if (speed > 0) dt = std::min(dt, h / speed);
        if (g > 0) dt = std::min(dt, std::sqrt(h / g));
    }
    // A moving wall may not move further than maxCo h per step either.
    dt = std::min(dt, boundaries_->wallTimeScale(cloud_));
    return time_.maxCo() * minOverRanks(dt);
}

// <time>/cloud.vtp, <time>/uniform/time (what a restart needs besides the cloud) and cloud.pvd.
template <int D>
void FlowSolver<D>::writeState(const Cloud<D>& cloud, double time, std::int64_t timeIndex, double deltaT, double deltaT0,
                               const FlowLedger& ledger, const std::map<std::string, std::int64_t>& injected,
                               const std::map<std::string, double>& travel) const {
    // A new time folder appears whole (cloud and uniform/time) or not at all, so a restart from latestTime never
    // meets a cloud without its time-step history.
    writeDirectoryAtomically(times_.timeDir(time), [&](const std::filesystem::path& dir) {
        std::filesystem::create_directories(dir / "uniform");
        writeCloud(cloud, dir / "cloud.vtp", time);
        writeAtomically(dir / "uniform" / "time", [&](std::ostream& os) {
            char line[320];
            std::snprintf(line, sizeof line,
                          "FoamFile { version 2.0; format ascii; class dictionary; object time; }\n"
                          "time           %.17g;\ntimeIndex      %lld;\ndeltaT         %.17g;\ndeltaT0        %.17g;\n"
                          "volumeExpected %.17g;\nnextId         %lld;\n",
                          time, static_cast<long long>(timeIndex), deltaT, deltaT0,
                          initialVolume_ + ledger.volumeIn - ledger.volumeOut, static_cast<long long>(cloud.nextId()));
            os << line;
            // What entered and left since the case's start (massReport's inflow and outflow), and how many drops
            // each injector has released, so that a restart continues the sequence.
            std::snprintf(line, sizeof line, "volumeIn       %.17g;\nvolumeOut      %.17g;\nmassIn         %.17g;\n"
                          "massOut        %.17g;\n", ledger.volumeIn, ledger.volumeOut, ledger.massIn, ledger.massOut);
            os << line;
            if (!injected.empty()) {
                os << "injected\n{\n";
                for (const auto& [name, count] : injected) os << "    " << name << " " << count << ";\n";
                os << "}\n";
            }
            // How far each inflow's fluid has moved since its last layer.
            if (!travel.empty()) {
                os << "inflowTravel\n{\n";
                for (const auto& [name, s] : travel) {
                    std::snprintf(line, sizeof line, "    %s %.17g;\n", name.c_str(), s);
                    os << line;
                }
                os << "}\n";
            }
        });
    });
    writePvd(times_.root());
}

template <int D>
void FlowSolver<D>::write() {
    ScopedPhase phase(timers_, "I/O");
    writeState(subdomain_ ? ownedPart(cloud_, owned()) : cloud_, time_.time(), time_.timeIndex(), time_.deltaT(),
               time_.deltaT0(), ledger_, injectors_.state(), open_.state());
    startSolversAfresh();
}

// A run restarted from a written time starts its linear solvers without AMG hierarchies: so that it continues
// as the uninterrupted run does, the latter starts afresh after each write too (with reuseSetup > 1 its next
// matrix would have been preconditioned by the hierarchy of an earlier one, and the restarted run's results
// differed from it by the solvers' tolerance from its first step on). One more set-up per written time.
template <int D>
void FlowSolver<D>::startSolversAfresh() {
    active_->pressureSolver.requestSetup();
    active_->velocitySolver.requestSetup();
}

template <int D>
void FlowSolver<D>::fail(const std::string& what) {
    std::string message = what + " at time " + Case::timeName(time_.time());
    // A failure in the run's first step: the state it started from is the start folder itself, as the user
    // made it (a generated 0/cloud.vtp): writing the solver's version of it over that would change the input
    // of the next run (its normals, fields, a uniform/time that turns it into a restart).
    if (lastGood_ && lastGood_->valid && lastGood_->timeIndex == startIndex_) {
        message += "; in the run's first step: " + times_.timeDir(lastGood_->time).string() +
                   " is left as it was, to start again from";
        throw RuntimeError(message);
    }
    if (lastGood_ && lastGood_->valid) {
        writeState(subdomain_ ? ownedPart(lastGood_->cloud, subdomain_->lastGoodOwned) : lastGood_->cloud,
                   lastGood_->time, lastGood_->timeIndex, lastGood_->deltaT, lastGood_->deltaT0, lastGood_->ledger,
                   lastGood_->injected, lastGood_->travel);
        message += "; the last good state was written to " + times_.timeDir(lastGood_->time).string();
    }
    throw RuntimeError(message);
}

template <int D>
FlowFields<D> FlowSolver<D>::fields() const {
    FlowFields<D> f{cloud_,         subdomain_ ? ownedInFluid_ : inFluid_,  time_.time(),
                    time_.deltaT(), time_.timeIndex(), settings_.rho,
                    &isolated_,     settings_.masses.enabled ? &cloud_.scalarField(massName) : nullptr,
                    settings_.g,    measureVolumeChanges_ ? &volumeChanges_ : nullptr,
                    boundaries_.get()};
    if (subdomain_) {
        f.comm = &subdomain_->world;
        f.owned = owned();
        f.inFluidWithHalo = &inFluid_;
    }
    f.volumeIn = ledger_.volumeIn - startLedger_.volumeIn;
    f.volumeOut = ledger_.volumeOut - startLedger_.volumeOut;
    f.massIn = ledger_.massIn - startLedger_.massIn;
    f.massOut = ledger_.massOut - startLedger_.massOut;
    return f;
}

template <int D>
std::string FlowSolver<D>::logLine() const {
    char line[560];
    const std::size_t f = std::min(report_.fastest, cloud_.size() - 1);
    std::ostringstream where;
    if (report_.fastestHere && !cloud_.empty())
        where << "(" << cloud_.positions()[f].transpose() << ") " << toString(cloud_.kinds()[f]);
    else
        where << "another rank";
    std::snprintf(line, sizeof line,
                  "Time = %-10.6g deltaT = %.3e  points %zu (surface %zu, isolated %zu, +%zu -%zu)  "
                  "p %d it %.1e (hydrostatic %d it)  U %d it  |v|max %.3g at %s  div %.2e  linear stencils %zu  "
                  "walls left out %d  capped %zu",
                  time_.time(), time_.deltaT(), report_.points, report_.freeSurface, report_.isolated, report_.added,
                  report_.removed, report_.pressure.iterations, report_.pressure.finalRelativeResidual,
                  report_.hydrostatic.iterations, report_.velocity.iterations, report_.maxVelocity,
                  where.str().c_str(), report_.divergenceError,
                  active_->stencils.report().linear + active_->stencils.report().isolated, report_.stencilPasses,
                  active_->limited);
    std::string text = line;
    if (settings_.correction.enabled && settings_.correction.method != CorrectionMethod::pressure) {
        std::snprintf(line, sizeof line, "  volume correction %d it, max dx %.2e h", report_.artificial.iterations,
                      report_.maxDisplacement);
        text += line;
        if (report_.correctionsSkipped > 0) {
            std::snprintf(line, sizeof line, " (skipped so far %zu)", report_.correctionsSkipped);
            text += line;
        }
    }
    if (report_.injected > 0) {
        std::snprintf(line, sizeof line, "  injected %zu", report_.injected);
        text += line;
    }
    if (report_.inflowAdded > 0 || report_.outflowed > 0) {
        std::snprintf(line, sizeof line, "  in %zu out %zu", report_.inflowAdded, report_.outflowed);
        text += line;
    }
    if (open_.crowded() > 0) {
        std::snprintf(line, sizeof line, "  (inflow points crowded out so far %zu)", open_.crowded());
        text += line;
    }

    if (report_.pushedBack > 0) {
        std::snprintf(line, sizeof line, "  pushed back from walls %zu", report_.pushedBack);
        text += line;
    }
    if (active_->heldRows > 0) {
        std::snprintf(line, sizeof line, "  viscous rows held so far %zu", active_->heldRows);
        text += line;
    }
    if (active_->directSolves > 0) {
        std::snprintf(line, sizeof line, "  LU fallbacks so far %zu", active_->directSolves);
        text += line;
    }
    if (settings_.masses.enabled && (report_.massUnmatched > 0 || report_.massLost > 0)) {
        std::snprintf(line, sizeof line, "  masses: %zu without donors, %.3g kg lost", report_.massUnmatched,
                      report_.massLost);
        text += line;
    }
    return text;
}

template <int D>
std::string FlowSolver<D>::pressureSolverSummary() const {
    const LinearSolver& s = active_->pressureSolver;
    char line[320];
    std::snprintf(line, sizeof line,
                  "Pressure solver: %d matrices, %d AMG set-ups (reuseSetup %d; %d after iteration growth), %d "
                  "preconditioned through a row map, %zu retried with a fresh set-up, %zu LU fallbacks",
                  s.matrixAssemblies() + s.valueUpdates(), s.setupsDone(), s.settings().reuseSetup,
                  s.setupsAfterIterationGrowth(), s.mappedMatrices(), active_->freshSetups, active_->directSolves);
    return line;
}

template <int D>
const ActiveSystem<D>& FlowSolver<D>::activeSystem() const {
    return *active_;
}

template class FlowSolver<2>;
template class FlowSolver<3>;

} // namespace conflux
