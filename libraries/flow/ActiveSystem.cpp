// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/ActiveSystem.hpp"

#include "core/Error.hpp"
#include "linearSolvers/DirectSolver.hpp"
#include "linearSolvers/StencilAssembly.hpp"
#include "parallel/PointExchange.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace conflux {


template <int D>
ActiveSystem<D>::ActiveSystem(StencilSettings stencilSettings, const LinearSolverSettings& pressure,
                              const LinearSolverSettings& velocity)
    : search(cloud.positions()), stencils(stencilSettings), pressureSolver(pressure), velocitySolver(velocity) {
    stencils.setFallbackWarnings(false); // counted in the solver's log line instead, every step
    // At free-surface points the quadratic stencil is one-sided and extrapolates: in thin sheets and at a
    // front tip its pressure gradient reaches 1e5-1e6 Pa/m from noise. There the gradient is the weighted
    // linear least-squares fit instead (exact for linear fields, so still water stays exactly at rest).
    // In 3D the interior points take it too. With the quadratic stencil's gradient the projection amplified a
    // velocity at an interior point next to a tank's vertical edge below the surface, and later at one next
    // to a floor corner, by about 1.08 per step whatever the step (frozen points alike, 1.037 with no-slip
    // walls and no surface filter): 3D still water went from 1e-13 to 1e-3 m/s in 0.3 s and to 0.05 by 0.4 s.
    // With the linear fit's gradient it stays below 1e-7 m/s over 1 s (5.7e-8 in the StillWater3D test's tank,
    // 5e-10 in a 0.2 x 0.1 x 0.1 m one), and the 3D dam break's fronts and columns are as before or better
    // (seeds 1-4: fronts 2.0-3.0 % against 2.3-4.5 %, columns 0.028-0.033 against 0.034-0.042). In 2D still
    // water is at rest either way, and the 20 dam-break runs of tests/benchmark/damBreakStudy were mixed with
    // it (3 fronts above 5 % against 1, no column above 0.05 against one at 1.07): 2D keeps the quadratic
    // gradient inside.
    // The fit's coefficients come with the stencils, from their own fits' weights; a separate refit, with an
    // exp per neighbour, cost about 1.3 us per point-step in 3D.
    if constexpr (D == 3)
        stencils.setLinearFitKinds({PointKind::freeSurface, PointKind::interior});
    else
        stencils.setLinearFitKinds({PointKind::freeSurface});
}

template <int D>
void ActiveSystem<D>::gather(const Cloud<D>& full, const FluidComplex<D>& complex, const std::vector<char>& excluded,
                             const Boundaries<D>& boundaries) {
    boundaries_ = &boundaries;
    toFull.clear();
    // The water line on a wall: wetted wall points that share no simplex with an interior fluid point (their
    // fluid neighbours are all free-surface points), or (2D) that lie less than waterLineDepth h below the
    // free surface next to them. With the contact-line points they get p_dyn = 0 below.
    // heightOverSurface: how far (in h) a wall point lies outside the free surface of the surface points it
    // shares a simplex with, along their outward normals (for aboveWater below).
    std::vector<char> touchesInterior(full.size(), 0);
    std::vector<double> heightOverSurface(full.size(), -std::numeric_limits<double>::infinity());
    for (const Simplex<D>& t : complex.simplices()) {
        bool interior = false;
        for (std::uint32_t v : t.vertices) interior = interior || full.kinds()[v] == PointKind::interior;
        for (std::uint32_t v : t.vertices) {
            if (interior) touchesInterior[v] = 1;
            if (full.kinds()[v] != PointKind::wall) continue;
            for (std::uint32_t s : t.vertices)
                if (full.kinds()[s] == PointKind::freeSurface)
                    heightOverSurface[v] = std::max(heightOverSurface[v],
                                                    (full.positions()[v] - full.positions()[s]).dot(full.normals()[s]) /
                                                        full.h()[v]);
        }
    }
    // Every wetted wall point takes part, those on the contact line (just above the water line, ahead of a
    // front) included: without them a free-surface point next to the wall has a one-sided stencil that
    // pushes it further up when it rises (StillWater.RaisedSurfacePointIsPulledBack).
    for (std::size_t i = 0; i < full.size(); ++i) {
        const bool wall = complex.isActiveWall(i);
        if (((complex.isFluid(i) && !complex.isIsolated(i)) || wall) && (excluded.empty() || !excluded[i]))
            toFull.push_back(static_cast<std::uint32_t>(i));
    }
    cloud.clear();
    cloud.wallPatches() = full.wallPatches();
    cloud.reserve(toFull.size());
    const auto& p = full.scalarField("pressure");
    const auto& pd = full.scalarField("dynamicPressure");
    pHyd.resize(toFull.size());
    pDyn.resize(toFull.size());
    dirichlet.assign(toFull.size(), 0);
    contactLine.assign(toFull.size(), 0);
    aboveWater.assign(toFull.size(), 0);
    wallMotion.assign(toFull.size(), WallMotion<D>{});
    velocity_.resize(toFull.size());
    const auto& velocities = full.vectorField("velocity");
    for (std::size_t k = 0; k < toFull.size(); ++k) {
        const std::size_t i = toFull[k];
        cloud.add(full.positions()[i], full.kinds()[i], full.normals()[i], full.h()[i], full.ids()[i], full.patch()[i]);
        velocity_[k] = velocities[i];
        if (full.kinds()[i] == PointKind::wall)
            wallMotion[k] = boundaries.wallMotion(full.patch()[i], full.positions()[i], full.normals()[i]);
        pHyd[k] = p[i] - pd[i]; // the last step's values start the iterations
        pDyn[k] = pd[i];
        dirichlet[k] = full.kinds()[i] == PointKind::freeSurface;
        // An outflow's points hold p_dyn = 0 as well (the pressure of the outside, BoundaryCondition::fixesDynamicPressure).
        contactLine[k] = complex.isContactLine(i) ||
                         (full.kinds()[i] == PointKind::wall &&
                          (!touchesInterior[i] || (D == 2 && heightOverSurface[i] > -waterLineDepth) ||
                           boundaries.condition(full.patch()[i]).fixesDynamicPressure()));
        aboveWater[k] = full.kinds()[i] == PointKind::wall && !touchesInterior[i] &&
                        heightOverSurface[i] > aboveWaterHeight;
    }
    // No stencil, fit or neighbour reaches through a thin wall (METHOD.md §2.2): the fluid on one side of a plate
    // is not coupled to the points on the other.
    search.setWallCrossing(boundaries.thinWalls());
    search.rebuild();
    if (halo_) {
        std::vector<std::size_t> pointOfRow(toFull.begin(), toFull.end());
        rows_ = numberRows(*halo_, pointOfRow, comm_);
    }
}

template <int D> void ActiveSystem<D>::distribute(const Halo<D>* halo, const Communicator& comm) {
    halo_ = halo;
    comm_ = comm;
}

template <int D> void ActiveSystem<D>::setSystem(LinearSolver& solver, const CsrMatrix& matrix, bool keyed, bool variant) {
    // A decomposed run gives the solver this rank's own rows and their keys.
    CsrMatrix own;
    std::vector<RowKey> ownKeys;
    if (halo_) {
        own = rows_.ownedRows(matrix);
        if (keyed || variant)
            for (std::size_t k = 0; k < rowKeys_.size(); ++k)
                if (ownsRow(k)) ownKeys.push_back(rowKeys_[k]);
    }
    const CsrMatrix& A = halo_ ? own : matrix;
    const std::vector<RowKey>& keys = halo_ ? ownKeys : rowKeys_;
    if (variant)
        solver.setVariantMatrix(A, keys);
    else if (keyed)
        solver.setMatrix(A, keys);
    else
        solver.setMatrix(A);
}

template <int D> SolveResult ActiveSystem<D>::trySolveSystem(LinearSolver& solver, std::vector<double>& x, double tolerance) {
    if (!halo_) return solver.trySolve(rhs_, x, tolerance);
    const std::vector<double> b = rows_.ownedEntries(rhs_);
    std::vector<double> own = rows_.ownedEntries(x);
    const SolveResult r = solver.trySolve(b, own, tolerance);
    spreadSolution(own, x);
    return r;
}

// The own rows' values into x, the halo rows' their owners' (a halo point without a row on its owner keeps its
// local value; no own row reaches it, DistributedRows checks).
template <int D> void ActiveSystem<D>::spreadSolution(const std::vector<double>& own, std::vector<double>& x) const {
    rows_.scatter(own, x);
    std::vector<double> atPoints(halo_->owned() + halo_->size(), 0.0);
    for (std::size_t k = 0; k < toFull.size(); ++k) atPoints[toFull[k]] = x[k];
    halo_->update(atPoints);
    for (std::size_t k = 0; k < toFull.size(); ++k)
        if (!ownsRow(k) && rows_.globalRowOf(k) >= 0) x[k] = atPoints[toFull[k]];
}

// A decomposed run's last resort, as the serial run's: the whole system gathered on rank 0, its sparse LU there,
// each rank's part of the solution sent back (collective). Rare (the serial 2D peer case needs none in 3 000
// steps; a decomposed one stopped at t = 0.82 s on a hydrostatic system whose GMRES stalled at 6e-3), so the
// one rank's work does not weigh; a system beyond directFallbackRows rows is left to the Krylov result.
template <int D>
SolveResult ActiveSystem<D>::gatheredDirectSolve(const CsrMatrix& matrix, std::vector<double>& x, double tolerance,
                                                 const SolveResult& krylov) {
    if (rows_.globalRows() > static_cast<GlobalIndex>(directFallbackRows)) return krylov;
    const CsrMatrix own = rows_.ownedRows(matrix);
    const std::vector<double> b = rows_.ownedEntries(rhs_);
    // To rank 0: the first row, the number of rows, then each row's length, columns and values, and b.
    std::vector<std::vector<char>> out(static_cast<std::size_t>(comm_.size()));
    std::vector<char>& mine = out[0];
    const auto put = [&](const auto& value) {
        const char* p = reinterpret_cast<const char*>(&value);
        mine.insert(mine.end(), p, p + sizeof value);
    };
    put(rows_.firstRow());
    put(static_cast<GlobalIndex>(own.rows()));
    for (LocalIndex i = 0; i < own.rows(); ++i) {
        const CsrMatrix::ConstRow row = own.row(i);
        put(static_cast<GlobalIndex>(row.columns.size()));
        for (std::size_t k = 0; k < row.columns.size(); ++k) put(row.columns[k]), put(row.values[k]);
        put(b[static_cast<std::size_t>(i)]);
    }
    const std::vector<std::vector<char>> gathered = exchangeBytes(out, comm_);
    std::vector<std::vector<char>> back(static_cast<std::size_t>(comm_.size()));
    if (comm_.rank() == 0) {
        CsrMatrix A(rows_.globalRows());
        std::vector<double> all(static_cast<std::size_t>(rows_.globalRows()), 0.0), y(all.size(), 0.0);
        std::vector<std::pair<GlobalIndex, GlobalIndex>> parts; // (first row, rows) per rank
        for (const std::vector<char>& bytes : gathered) {
            const char* p = bytes.data();
            const auto take = [&](auto& value) {
                std::memcpy(&value, p, sizeof value);
                p += sizeof value;
            };
            GlobalIndex first = 0, count = 0;
            take(first), take(count);
            parts.emplace_back(first, count);
            for (GlobalIndex i = 0; i < count; ++i) {
                GlobalIndex length = 0;
                take(length);
                CsrMatrix::Row row = A.appendRow(static_cast<LocalIndex>(length));
                for (GlobalIndex k = 0; k < length; ++k) take(row.columns[k]), take(row.values[k]);
                take(all[static_cast<std::size_t>(first + i)]);
            }
        }
        SolveResult d;
        try {
            DirectSolver direct(std::max(1e-10, tolerance));
            direct.setMatrix(A);
            d = direct.trySolve(all, y);
        } catch (const RuntimeError&) { // singular: the Krylov result stands
            d.converged = false;
        }
        for (std::size_t r = 0; r < parts.size(); ++r) {
            std::vector<char>& reply = back[r];
            const double flags[2] = {d.converged ? 1.0 : 0.0, d.finalRelativeResidual};
            reply.resize(sizeof flags + static_cast<std::size_t>(parts[r].second) * sizeof(double));
            std::memcpy(reply.data(), flags, sizeof flags);
            std::memcpy(reply.data() + sizeof flags, y.data() + parts[r].first, static_cast<std::size_t>(parts[r].second) * sizeof(double));
        }
    }
    const std::vector<std::vector<char>> answer = exchangeBytes(back, comm_);
    double flags[2] = {0, 0};
    std::memcpy(flags, answer[0].data(), sizeof flags);
    if (flags[0] == 0) return krylov;
    std::vector<double> solution(static_cast<std::size_t>(own.rows()));
    std::memcpy(solution.data(), answer[0].data() + sizeof flags, solution.size() * sizeof(double));
    spreadSolution(solution, x);
    ++directSolves;
    SolveResult d;
    d.converged = true;
    d.finalRelativeResidual = flags[1];
    return d;
}

template <int D>
std::vector<std::uint32_t> ActiveSystem<D>::computeStencils() {
    stencils.compute(cloud, search);
    const std::size_t n = cloud.size();
    std::vector<std::uint32_t> unusableWalls;
    for (std::size_t k = 0; k < n; ++k)
        if (cloud.kinds()[k] == PointKind::wall && (!stencils.hasLaplacian(k) || !stencils.hasBoundaryStencils(k)) &&
            ownsRow(k)) // a halo point's is its owner's to tell (FlowSolver passes it on)
            unusableWalls.push_back(toFull[k]);
    if (anywhere(!unusableWalls.empty())) return unusableWalls; // every rank gathers again (FlowSolver::buildActive)
    velocityRows.assign(n, VelocityRow::pde);
    bool anyDirichlet = false;
    for (std::size_t k = 0; k < n; ++k) {
        const bool wall = cloud.kinds()[k] == PointKind::wall;
        if (!stencils.hasLaplacian(k) || (wall && !stencils.hasBoundaryStencils(k))) dirichlet[k] = 1;
        anyDirichlet = anyDirichlet || dirichlet[k];
        if (!stencils.hasLaplacian(k))
            velocityRows[k] = VelocityRow::explicitUpdate;
        else if (wall)
            velocityRows[k] = VelocityRow::wall;
        else if (cloud.kinds()[k] == PointKind::freeSurface && stencils.hasBoundaryStencils(k))
            velocityRows[k] = VelocityRow::stressFreeSurface;
    }
    if (anyRows(n) && !anywhere(anyDirichlet))
        throw RuntimeError("the fluid has no free surface: a completely filled closed container makes the pressure "
                           "problem singular, which this version does not handle");
    return unusableWalls;
}

template <int D>
SolveResult ActiveSystem<D>::solveHydrostatic(double rho, const Vec<D>& g) {
    const std::size_t n = cloud.size();
    pressureGradient.resize(n);
    if (!anyRows(n)) return nothingToSolve();
    conditions_.resize(n);
    f_.assign(n, 0.0);
    // The acceleration of each wall point's Neumann condition: the wall's, with the normal part that of the
    // fluid sliding along it (the Gaussian-weighted mean velocity of its fluid neighbours; WallMotion).
    // Its part in the hydrostatic system, hydrostaticAcceleration: what is the same at every point of the wall (a
    // translating wall's acceleration, or the translating frame's a turning wall rides on; WallMotion); the rest
    // goes with the projection (dynamicNeumann).
    neumannAcceleration.assign(n, Vec<D>::Zero());
    hydrostaticAcceleration.assign(n, Vec<D>::Zero());
    for (std::size_t k = 0; k < n; ++k) {
        if (cloud.kinds()[k] != PointKind::wall) continue;
        const WallMotion<D>& wall = wallMotion[k];
        neumannAcceleration[k] = wall.acceleration;
        hydrostaticAcceleration[k] = wall.frameAcceleration;
        if (!wall.needsSliding()) continue;
        const Vec<D> nk = stencils.normal(k);
        const Vec<D> u = fluidMean(k, velocity_).value_or(wall.velocity);
        neumannAcceleration[k] += (wall.fluidNormalAcceleration(nk, u) - wall.acceleration.dot(nk)) * nk;
    }
    // A wall point above or ahead of the water (aboveWater) gets a Dirichlet value. With a Neumann row there
    // its value is a one-sided extrapolation that nothing pins down: in the 3D dam break GMRES stalled at
    // relative residuals of 1e-4 to 6e-2 after 300 iterations on every step's hydrostatic system, and the LU
    // took each of them over. The value is the hydrostatic field of the nearest free-surface point (within
    // 2 h) extended to it, min(0, rho g.(x_w - x_s)), not 0: a p = 0 row above the water pins a field that is
    // not the linear one, and the Neumann rows of the wall points between it and the water line carry the
    // error to the surface. 3D still water then moved at 0.15 m/s after 20 ms (the wall points 0.5 h above
    // the surface need -55 to -70 Pa); with the extension, 1e-10 m/s. An earlier trial of it saw the 3D dam
    // break's volume grow: that was point management's surface-gap points, placed outside the fluid (fixed).
    // In 2D, still water is at rest with p = 0 there (1e-10 m/s after 1 s), and the 20 dam-break runs of
    // tests/benchmark/damBreakStudy went worse with the extension: 3 fronts above 5 % (1 before), a run with
    // 3.4 % of the energy left (at most 2.0 % before), written-time volume errors up to 9.7 % (8.0 %). So 2D
    // keeps p = 0.
    dynamicNeumann.assign(n, 0.0);
    std::vector<std::uint32_t> near;
    const auto extendedSurfacePressure = [&](std::size_t k) {
        search.within(cloud.positions()[k], 2 * cloud.h()[k], near);
        double nearest = std::numeric_limits<double>::infinity(), value = 0;
        for (const std::uint32_t j : near) {
            if (cloud.kinds()[j] != PointKind::freeSurface) continue;
            const Vec<D> d = cloud.positions()[k] - cloud.positions()[j];
            // A translating wall's acceleration takes part, as in its Neumann condition: the fluid at rest in an
            // accelerating tank has the hydrostatic field of g - a.
            if (d.squaredNorm() < nearest)
                nearest = d.squaredNorm(), value = std::min(0.0, rho * (g - hydrostaticAcceleration[k]).dot(d));
        }
        return value;
    };
    for (std::size_t k = 0; k < n; ++k) {
        if (dirichlet[k])
            conditions_[k] = Condition::dirichlet(0.0);
        else if (cloud.kinds()[k] == PointKind::wall && condition(k).opensToTheAir())
            conditions_[k] = Condition::dirichlet(0.0); // an outflow onto the air: a drain, a free outfall
        else if (aboveWater[k])
            conditions_[k] = Condition::dirichlet(D == 3 ? extendedSurfacePressure(k) : 0.0);
        else if (cloud.kinds()[k] == PointKind::wall) {
            // The normal momentum balance dp/dn = rho (g - a).n in two parts, each with the pressure field it drives:
            // gravity and the frame's uniform acceleration here (a linear field), the rest in the projection. With a
            // turning wall's acceleration here the hydrostatic field of a tank turning with its water is harmonic
            // with the wall's centripetal flux, r^2 - 2 z^2 (not the forced vortex's r^2), and the projection must
            // take most of it off again; the one-sided gradients of the two large fields near the walls and the
            // surface do not cancel, and the water swelled by 12.5 % in 0.25 s (tutorials/rotatingTank/README.md).
            const Vec<D> nk = stencils.normal(k);
            const Vec<D> dynamic = neumannAcceleration[k] - hydrostaticAcceleration[k];
            conditions_[k] =
                Condition::neumann(condition(k).hydrostaticNormalGradient(rho, g, hydrostaticAcceleration[k], nk));
            dynamicNeumann[k] = condition(k).hydrostaticNormalGradient(rho, Vec<D>::Zero(), dynamic, nk);
        } else
            conditions_[k] = Condition::pde();
    }
    matrix_.reset(static_cast<GlobalIndex>(n));
    rhs_.resize(n);
    assembleScalarSystem(stencils, 0.0, -1.0, f_, conditions_, matrix_, rhs_);
    // In 3D, a wall point on the water line whose embedded-Neumann row has lost its diagonal (the -Δ row's own
    // coefficient <= weakRowShare of the row's absolute sum, or negative) gets the extended surface pressure
    // too. Its neighbours are wall points in its own plane and a few surface points, so the row hardly
    // constrains its value: in the 3D dam break at 1e4 points some 30 of 170 such rows (all on the water
    // line, none elsewhere) made the hydrostatic system nearly singular: 30-220 GMRES iterations per step
    // (the projection, with p_dyn = 0 on the water line, took 7-9), and a few LU fallbacks. With them pinned,
    // 4-9 iterations. Pinning every water-line wall point instead breaks the wall-normal balance of the
    // Neumann rows: the dam break then lost 32-43 % of its volume by t = 0.25 s (with only the weak rows
    // pinned, 14-16 %, as before).
    // In 2D one or two rows are affected and the solve is not slowed (13 iterations either way): 2D keeps them.
    // The row is rewritten in place (a row's first entry is its diagonal, as in the stencils).
    if (D == 3 && weakRowShare > 0) {
        for (std::size_t k = 0; k < n; ++k) {
            if (conditions_[k].type != Condition::Type::neumann || !contactLine[k]) continue;
            const CsrMatrix::Row row = matrix_.row(static_cast<LocalIndex>(k));
            double absoluteSum = 0;
            for (const double a : row.values) absoluteSum += std::abs(a);
            if (row.values[0] > weakRowShare * absoluteSum) continue;
            conditions_[k] = Condition::dirichlet(extendedSurfacePressure(k));
            rhs_[k] = stencils.laplacianRow(k, 0.0, -1.0, f_[k], conditions_[k], row.values);
        }
    }
    hydrostaticNeumannRow_.assign(n, 0);
    for (std::size_t k = 0; k < n; ++k)
        hydrostaticNeumannRow_[k] = conditions_[k].type == Condition::Type::neumann;
    keyPressureRows();
    setSystem(pressureSolver, matrix_, true);
    const SolveResult r = solveWithFreshSetupOnFailure(pressureSolver, pHyd);
    pressureGradient = stencils.gradientPreferringLinearFit(pHyd);
    return r;
}

template <int D>
SolveResult ActiveSystem<D>::solveViscous(const std::vector<Vec<D>>& fullVelocity, double dt, double rho, double nu,
                                          const Vec<D>& g, std::vector<Vec<D>>& predicted) {
    const std::size_t n = cloud.size();
    predicted.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        predicted[k] = fullVelocity[toFull[k]] + dt * (g - pressureGradient[k] / rho);
    imposeWalls(predicted);
    SolveResult result;
    result.converged = true;
    if (nu > 0 && anyRows(n)) {
        // (I - dt nu Δ) v* = f per component; wall rows hold the wall values; one matrix for all components.
        // Free-surface rows keep the equation with dv/dn = 0 embedded (METHOD §3.5): a stress-free surface to
        // lowest order. The equation with the one-sided Laplacian alone made a viscous drop in free fall unstable
        // (nu 0.051, h 0.04 in 2D, dt nu / dx^2 = 1: div v grew tenfold every five steps from 1e-15 at 0.06 s to
        // 0.1 at 0.3 s, and the drop burst); with dv/dn = 0 it stays at 1e-15 (issue 25, the paper's drops).
        conditions_.resize(n);
        f_.resize(n);
        rhs_.resize(n);
        for (int c = 0; c < D; ++c) {
            for (std::size_t k = 0; k < n; ++k) {
                f_[k] = predicted[k][c];
                conditions_[k] = velocityRows[k] == VelocityRow::pde            ? Condition::pde()
                                 : velocityRows[k] == VelocityRow::stressFreeSurface ? Condition::neumann(0.0)
                                                                                    : Condition::dirichlet(f_[k]);
                if (velocityRows[k] == VelocityRow::held) conditions_[k] = Condition::dirichlet(f_[k]);
            }
            if (c == 0) {
                velocityMatrix_.reset(static_cast<GlobalIndex>(n));
                assembleScalarSystem(stencils, 1.0, -dt * nu, f_, conditions_, velocityMatrix_, rhs_);
                if (holdUndominatedRows()) {
                    for (std::size_t k = 0; k < n; ++k)
                        if (velocityRows[k] == VelocityRow::held) conditions_[k] = Condition::dirichlet(f_[k]);
                    velocityMatrix_.reset(static_cast<GlobalIndex>(n));
                    assembleScalarSystem(stencils, 1.0, -dt * nu, f_, conditions_, velocityMatrix_, rhs_);
                }
                setSystem(velocitySolver, velocityMatrix_, false);
            } else {
                rhs_ = f_; // every row's right-hand side is its f (PDE) or its value (Dirichlet)
            }
            x_ = f_;
            // With a fresh set-up, then the direct solver, when it fails (a BiCGSTAB breakdown on the rows of a
            // small viscous drop, issue 25), as the pressure solves do.
            const SolveResult r =
                solveWithFreshSetupOnFailure(velocitySolver, velocityMatrix_, x_, DirectFallback::yes, 0);
            result.iterations = std::max(result.iterations, r.iterations);
            result.finalRelativeResidual = std::max(result.finalRelativeResidual, r.finalRelativeResidual);
            result.converged = result.converged && r.converged;
            for (std::size_t k = 0; k < n; ++k) predicted[k][c] = x_[k];
        }
        imposeWalls(predicted);
    }
    return result;
}

// A row of (I - dt nu Δ) far from diagonally dominant (Laplacian coefficients of the wrong sign at a point whose
// stencil is lopsided, a film's edge or a tip, with dt nu / dx^2 near 1) can amplify what it is given: in the drops
// case (nu 0.051, h 0.04) surface points reached 10-30 m/s from 1.5 m/s in one step, 700 m/s with the volume
// correction (issue 25). Such a point keeps its explicit velocity f this step (no implicit viscous update; rows
// marked held). Held when the off-diagonal sum exceeds heldRowRatio times the diagonal; over the drops case's first
// 0.5 s (tutorials/dropsFalling, standard method) the ratio 1 / 1.5 / 2.5 / 4 / never held 46000 (in 80 steps) /
// 4507 / 626 / 389 / 0 rows, and |v|max was 2.9 / 2.4 / 2.2 / 2.3 / 28 m/s: interior rows of ratio 1-1.8 are common
// and harmless, the rows that kick are far beyond. Returns whether any.
namespace {
constexpr double heldRowRatio = 2.5;
} // namespace

template <int D>
bool ActiveSystem<D>::holdUndominatedRows() {
    bool any = false;
    const auto offsets = velocityMatrix_.rowOffsets();
    const auto columns = velocityMatrix_.columns();
    const auto values = velocityMatrix_.values();
    const GlobalIndex first = velocityMatrix_.firstRow();
    for (std::size_t k = 0; k < velocityRows.size(); ++k) {
        if (velocityRows[k] != VelocityRow::pde && velocityRows[k] != VelocityRow::stressFreeSurface) continue;
        double diagonal = 0, off = 0;
        for (auto e = offsets[k]; e < offsets[k + 1]; ++e)
            (columns[static_cast<std::size_t>(e)] == first + static_cast<GlobalIndex>(k) ? diagonal : off) +=
                std::abs(values[static_cast<std::size_t>(e)]);
        if (heldRowRatio * diagonal >= off) continue;
        velocityRows[k] = VelocityRow::held;
        ++heldRows;
        any = true;
    }
    return any;
}

template <int D>
SolveResult ActiveSystem<D>::solveProjection(const std::vector<Vec<D>>& predicted, double dt, double rho, double beta,
                                             const std::vector<double>& fullOldDivergence,
                                             const std::vector<double>& artificialDivergence) {
    // Δp_dyn = rho/dt (div v* + beta div v^n); rows as in the hydrostatic system, Neumann data -rho a.n (0 at
    // walls at rest), except at
    // the water line (contactLine): p_dyn = 0 there (METHOD §6.2 item 4). A Neumann row there leaves the
    // wall value an unconstrained one-sided extrapolation (it reached 25 kPa next to a surface point 0.45 h
    // away in the dam break), whose gradient throws the neighbouring surface point off: the dam break blew
    // up within 0.02-0.03 s. The hydrostatic system keeps its Neumann rows (p = 0 at a wall point above the
    // surface would be wrong for still water), so the projection then needs its own matrix; it differs
    // only in those rows, so (with reuseSetup > 1) the hydrostatic hierarchy preconditions it.
    const std::size_t n = cloud.size();
    if (!anyRows(n)) return nothingToSolve();
    // The fluid's v* is its velocity of the last step carried to where it moved (plus gravity's and p_hyd's
    // increments), while a wall row holds the wall's velocity now: what the fluid there will have after the
    // projection, not before it. The part of it that the projection's share of the acceleration makes in the step,
    // dt a (a = neumannAcceleration - hydrostaticAcceleration: a turning wall's, the sliding), is taken off for
    // the divergence, so that the fluid rows next to the wall see one field; p_dyn's Neumann data -rho a.n puts
    // it back at the wall. Where the wall's velocity comes from the fluid (slip: its tangential part is the
    // fluid's, carried like it), only the normal part is taken off.
    std::vector<Vec<D>> carried = predicted;
    for (std::size_t k = 0; k < n; ++k) {
        if (cloud.kinds()[k] != PointKind::wall) continue;
        Vec<D> a = neumannAcceleration[k] - hydrostaticAcceleration[k];
        if (a.isZero(0)) continue;
        if (condition(k).usesFluidVelocity()) {
            const Vec<D> nk = stencils.normal(k);
            a = a.dot(nk) * nk;
        }
        carried[k] -= dt * a;
    }
    const std::vector<double> div = stencils.divergence(carried);
    const bool ownMatrix = anywhere(std::find(contactLine.begin(), contactLine.end(), 1) != contactLine.end());
    if (ownMatrix) {
        conditions_.resize(n);
        f_.assign(n, 0.0);
        for (std::size_t k = 0; k < n; ++k) {
            if (dirichlet[k] || contactLine[k])
                conditions_[k] = Condition::dirichlet(0.0);
            else if (cloud.kinds()[k] == PointKind::wall)
                conditions_[k] = Condition::neumann(0.0);
            else
                conditions_[k] = Condition::pde();
        }
        rhs_.resize(n);
        assembleScalarSystem(stencils, 0.0, -1.0, f_, conditions_, matrix_, rhs_);
        keyPressureRows();
        setSystem(pressureSolver, matrix_, true, true);
    }
    rhs_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double target = artificialDivergence.empty() ? 0.0 : artificialDivergence[k];
        const double divergenceSource = rho / dt * (div[k] + beta * fullOldDivergence[toFull[k]] - target);
        // No source at wall points: their velocity is imposed (imposeWalls), not solved for, so its one-sided
        // divergence there is no measure of the flow's (it reached |div v| dt = 0.9 at a slip wall in the dam
        // break, p_dyn 18 kPa, and kicked the fluid points next to it to several m/s). The interior rows next
        // to the wall carry the divergence constraint; the wall row keeps Δp and the Neumann condition.
        rhs_[k] = enforcesDivergence(k) ? -divergenceSource : 0.0;
        // A Neumann row of a moving wall: its data -rho a.n (the row's coefficients are the matrix's).
        const bool neumannRow = ownMatrix ? conditions_[k].type == Condition::Type::neumann : hydrostaticNeumannRow_[k];
        if (neumannRow && dynamicNeumann[k] != 0) {
            const CsrMatrix::Row row = matrix_.row(static_cast<LocalIndex>(k));
            rowScratch_.assign(row.values.begin(), row.values.end());
            rhs_[k] = stencils.laplacianRow(k, 0.0, -1.0, 0.0, Condition::neumann(dynamicNeumann[k]), rowScratch_);
        }
    }
    return solveWithFreshSetupOnFailure(pressureSolver, pDyn);
}

template <int D>
SolveResult ActiveSystem<D>::solveArtificialDisplacement(const std::vector<double>& e, double tolerance,
                                                          std::vector<Vec<D>>& displacement) {
    const std::size_t n = cloud.size();
    displacement.resize(n);
    if (!anyRows(n)) return nothingToSolve();
    rhs_.resize(n);
    // Rows are -Δq; no source at wall points (as in the projection; their Neumann data is 0).
    for (std::size_t k = 0; k < n; ++k)
        rhs_[k] = enforcesDivergence(k) ? e[k] : 0.0;
    std::vector<double> q(n, 0.0);
    const SolveResult r = solveWithFreshSetupOnFailure(pressureSolver, q, DirectFallback::no, tolerance);
    const std::vector<Vec<D>> gradient = stencils.gradientPreferringLinearFit(q);
    displacement.resize(n);
    for (std::size_t k = 0; k < n; ++k) displacement[k] = -gradient[k];
    return r;
}

// No point takes part (the fluid is all spray, or gone): the empty system is solved.
template <int D>
SolveResult ActiveSystem<D>::nothingToSolve() {
    SolveResult r;
    r.converged = true;
    return r;
}

// A hierarchy re-used from earlier steps or from the hydrostatic system (reuseSetup > 1) can fail when the
// free surface or the wetted walls changed a lot: then solve once more with a fresh one (matrix_ and
// rowKeys_ still hold this system).
// The last resort on one rank: a sparse LU of the same system. A wall point at a corner of the water can
// get an embedded Neumann row with a non-negative diagonal, and GMRES and BiCGSTAB both diverged on such
// systems in the dam break; about one pressure solve in a 3 s run needs the LU (damBreakStudy logs count
// them), which then solves it to the tolerance. (Replacing such rows by the plain Neumann condition
// instead broke the still-water corner: StillWater.RaisedSurfacePointIsPulledBack.) DirectFallback::no
// skips the LU (the volume correction: see FlowSolver::correctVolume).
template <int D>
SolveResult ActiveSystem<D>::solveWithFreshSetupOnFailure(LinearSolver& solver, std::vector<double>& x,
                                                           DirectFallback fallback, double tolerance) {
    return solveWithFreshSetupOnFailure(solver, matrix_, x, fallback, tolerance);
}

template <int D>
SolveResult ActiveSystem<D>::solveWithFreshSetupOnFailure(LinearSolver& solver, const CsrMatrix& matrix,
                                                           std::vector<double>& x, DirectFallback fallback,
                                                           double tolerance) {
    if (tolerance == 0) tolerance = solver.settings().tolerance;
    const std::vector<double> start = x;
    SolveResult r = trySolveSystem(solver, x, tolerance);
    if (r.converged) return r;
    if (solver.usesReusedHierarchy()) { // collective: the hierarchy is the same on every rank
        x = start;
        solver.requestSetup();
        setSystem(solver, matrix, &matrix == &matrix_);
        ++freshSetups;
        r = trySolveSystem(solver, x, tolerance);
        if (r.converged) return r;
    }
    if (fallback == DirectFallback::no || !solver.settings().directFallback) return r;
    if (halo_) return gatheredDirectSolve(matrix, x, tolerance, r);
    if (!matrix.isSerial() || static_cast<std::size_t>(matrix.rows()) > directFallbackRows) return r;
    try {
        DirectSolver direct(std::max(1e-10, solver.settings().tolerance));
        direct.setMatrix(matrix);
        std::vector<double> y(x.size());
        const SolveResult d = direct.trySolve(rhs_, y);
        if (!d.converged) return r;
        x = y;
        ++directSolves;
        return d;
    } catch (const RuntimeError&) { // singular: report the Krylov failure
        return r;
    }
}

// The key of each row of the pressure system in conditions_: the point's stable id and the kind of its row.
// A point whose row changed kind is a new row to a hierarchy built before: a Dirichlet row (1 on the
// diagonal) and a Laplacian row (~1/h²) of the same point are different equations, and the hierarchy's
// V-cycle on the one would be a correction of the wrong scale for the other.
template <int D>
void ActiveSystem<D>::keyPressureRows() {
    constexpr int kinds = 4; // Condition::Type: pde, dirichlet, neumann, robin
    rowKeys_.resize(conditions_.size());
    for (std::size_t k = 0; k < conditions_.size(); ++k)
        rowKeys_[k] = static_cast<RowKey>(cloud.ids()[k]) * kinds + static_cast<RowKey>(conditions_[k].type);
}

template <int D>
std::vector<Vec<D>> ActiveSystem<D>::correct(const std::vector<Vec<D>>& predicted, double dt, double rho) const {
    const std::vector<Vec<D>> gradient = stencils.gradientPreferringLinearFit(pDyn);
    std::vector<Vec<D>> v(predicted.size());
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = predicted[k] - dt / rho * gradient[k];
    limitCorrection(predicted, v);
    // The fit of a surface point next to a wall uses the wall values: impose them first (the raw corrected
    // value of a wall point carries the gradient of p_dyn there, metres per second at a contact line).
    imposeWalls(v);
    filterSurface(v);
    imposeWalls(v);
    return v;
}

// A wall point's velocity is not carried from step to step: it is what its patch's condition makes of the
// wall's own velocity and (slip) of the Gaussian-weighted mean of its fluid neighbours' velocities (dv_t/dn = 0
// to lowest order), so that the fluid slides along the wall.
// The Gaussian-weighted mean of v over the fluid points of wall point k's stencil (dv_t/dn = 0 to lowest order:
// the velocity of the fluid beside the wall); none when the stencil has no fluid point.
template <int D>
std::optional<Vec<D>> ActiveSystem<D>::fluidMean(std::size_t k, const std::vector<Vec<D>>& v) const {
    const double c = stencils.settings().weightCoeff;
    Vec<D> sum = Vec<D>::Zero();
    double weights = 0;
    const double h2 = cloud.h()[k] * cloud.h()[k];
    for (std::uint32_t j : stencils.columns(k)) {
        if (cloud.kinds()[j] == PointKind::wall) continue;
        const double w = std::exp(-c * (cloud.positions()[j] - cloud.positions()[k]).squaredNorm() / h2);
        sum += w * v[j];
        weights += w;
    }
    if (!(weights > 0)) return std::nullopt;
    return Vec<D>(sum / weights);
}

template <int D>
void ActiveSystem<D>::imposeWalls(std::vector<Vec<D>>& v) const {
    for (std::size_t k = 0; k < v.size(); ++k) {
        if (cloud.kinds()[k] != PointKind::wall) continue;
        const BoundaryCondition<D>& wall = condition(k);
        const Vec<D> mean = wall.usesFluidVelocity() ? fluidMean(k, v).value_or(Vec<D>::Zero()) : Vec<D>::Zero();
        v[k] = wall.velocity(boundaries_->time(), wallMotion[k].velocity, cloud.normals()[k], mean);
    }
}

// The velocity of a free-surface point, whose pressure is fixed (p = 0) and whose stencil is one-sided,
// is the least-squares quadratic fit of the velocities around it (the GFDM interpolation at the point
// itself). The fit reproduces quadratic fields exactly, so resolved flow is untouched, while the grid-
// scale mode of a lone surface point (which the one-sided pressure gradient can amplify next to a wall)
// is filtered out.
template <int D>
void ActiveSystem<D>::filterSurface(std::vector<Vec<D>>& v) const {
    const Interpolation<D> fit(search, stencils.settings());
    std::vector<std::uint32_t> columns;
    std::vector<double> coefficients;
    std::vector<std::pair<std::size_t, Vec<D>>> filtered;
    for (std::size_t k = 0; k < v.size(); ++k) {
        if (cloud.kinds()[k] != PointKind::freeSurface) continue;
        if (fit.stencil(cloud.positions()[k], cloud.h()[k], columns, coefficients) != StencilStatus::quadratic &&
            columns.empty())
            continue;
        Vec<D> value = Vec<D>::Zero();
        double largest = 0;
        for (std::size_t j = 0; j < columns.size(); ++j) {
            value += coefficients[j] * v[columns[j]];
            largest = std::max(largest, v[columns[j]].norm());
        }
        // No faster than the fastest point it is fitted to: at a surface point beside a wall the fit is
        // nearly an extrapolation, and its coefficients can amplify (a kick from 0.2 to 5.6 m/s in a calm
        // dam break at t = 1.75 s).
        if (value.norm() > largest) value *= largest / value.norm();
        filtered.emplace_back(k, value);
    }
    for (const auto& [k, value] : filtered) v[k] = value;
}

// The projection removes the divergent part of v*; in the continuum it cannot make any point faster
// than the flow around it. A one-sided pressure gradient at a wall or a front tip can (a single point
// kicked from 0.2 to 9 m/s in one step, followed by a blow-up). So the corrected speed of a point is
// capped at limitFactor times the largest predicted speed in its support, plus sqrt(|g| h) / 10 so that
// a fluid at rest is not constrained; the number of points capped is reported.
template <int D>
void ActiveSystem<D>::limitCorrection(const std::vector<Vec<D>>& predicted, std::vector<Vec<D>>& v) const {
    limited = 0;
    if (!(limitFactor > 0)) return;
    for (std::size_t k = 0; k < v.size(); ++k) {
        double local = 0;
        for (std::uint32_t j : stencils.columns(k)) local = std::max(local, predicted[j].norm());
        const double bound = limitFactor * local + 0.1 * std::sqrt(gravity * cloud.h()[k]);
        const double speed = v[k].norm();
        if (speed > bound) {
            v[k] *= bound / speed;
            ++limited;
        }
    }
}

template struct ActiveSystem<2>;
template struct ActiveSystem<3>;

} // namespace conflux
