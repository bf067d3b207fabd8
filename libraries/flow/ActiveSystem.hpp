// SPDX-License-Identifier: GPL-3.0-or-later
// ActiveSystem: the points that take part in this step's linear systems (the fluid points that are not
// isolated and the wetted wall points below the contact line), their GFDM stencils, and the three solves of the flow step
// (METHOD.md §4.3): hydrostatic pressure, implicit viscous predictor, projection; then the correction.
//
// Usage (inside FlowSolver; indices k are "active" indices, toFull[k] the cloud index):
//     ActiveSystem<2> s(stencilSettings, pressureSettings, velocitySettings);
//     s.gather(cloud, complex, {}, boundaries);      // after the complex is built on the moved cloud
//     s.computeStencils();
//     s.solveHydrostatic(rho, g);                    // pHyd, pressureGradient
//     s.solveViscous(velocity, dt, rho, nu, g, vStar);
//     s.solveProjection(vStar, dt, rho, beta, oldDivergence);   // pDyn
//     std::vector<Vec<2>> v = s.correct(vStar, dt, rho);
//
// Conditions: pressure p = 0 at free-surface points and fluid points whose stencil has no Laplacian; at wall
// points the embedded Neumann rows of their patch's BoundaryCondition (dp_hyd/dn = rho (g - a_wall).n,
// dp_dyn/dn = 0), except p_dyn = 0 at the wall points on the water line (contactLine, METHOD §6.2 item 4).
// Velocity: a wall point holds the velocity its condition gives (slip: the fluid's tangential velocity with
// the wall's normal one, METHOD §4.3 Step B, the simpler variant; movingWall: the wall's; noSlip: 0); points
// without a Laplacian get the explicit update. The two pressure
// systems share one matrix (one AMG set-up) unless a wall point is on the water line; then, with
// reuseSetup > 1, the projection is preconditioned by the hydrostatic system's hierarchy (its contact-line
// rows, Dirichlet there, through LinearSolver's row map). Pressure rows are keyed by the point's id and the
// kind of row, so that a hierarchy of an earlier step serves this step's points. The systems are solved as
// -Δp = -f (positive diagonals).
//
// Decomposed runs (distribute(halo, comm) before gather): the cloud holds this rank's own points first and the
// halo after them (parallel/Halo.hpp); every point's stencil and row is computed as in the serial run, the systems
// keep the own points' rows (parallel/DistributedRows.hpp: global rows rank by rank, hypre's distributed
// matrices), and each solution's halo entries are set to their owners' after the solve, so that the gradients
// of the own points see the whole field. Every decision that changes a system's shape (is there any row, any
// water-line row, any free surface) is taken over all ranks. No LU fallback (it is serial).
#pragma once

#include "cloud/FluidComplex.hpp"
#include "flow/Boundaries.hpp"
#include "flow/FlowSettings.hpp"
#include "gfdm/Interpolation.hpp"
#include "gfdm/Stencils.hpp"
#include "linearSolvers/CsrMatrix.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "parallel/DistributedRows.hpp"
#include "parallel/Halo.hpp"

#include <cstdint>
#include <optional>
#include <vector>

namespace conflux {

template <int D>
struct ActiveSystem {
    /// The viscous predictor's row of a point: the equation, the wall's value, no implicit row (no Laplacian), or
    /// the equation with dv/dn = 0 embedded (a free-surface point), or held at its explicit value this step (a row
    /// that was not diagonally dominant, holdUndominatedRows).
    enum class VelocityRow : std::uint8_t { pde, wall, explicitUpdate, stressFreeSurface, held };

    ActiveSystem(StencilSettings stencilSettings, const LinearSolverSettings& pressure, const LinearSolverSettings& velocity);

    /// Collect the active points of `full` (positions, kinds, normals, h, patch; the pressures as initial
    /// guesses; the velocity and acceleration of the walls at wall points), leaving out the cloud points with
    /// excluded[i] != 0 (empty: none), and rebuild the search. `boundaries` must outlive the solves.
    void gather(const Cloud<D>& full, const FluidComplex<D>& complex, const std::vector<char>& excluded,
                const Boundaries<D>& boundaries);
    /// Stencils on the active points, and the row types of both systems. Returns the cloud indices of wall
    /// points that got no Laplacian (the last wetted points on a wall above the water, with too few
    /// neighbours): the caller gathers again without them, since no wall condition can be imposed there.
    std::vector<std::uint32_t> computeStencils();
    SolveResult solveHydrostatic(double rho, const Vec<D>& g);
    /// fullVelocity is indexed by cloud index; predicted (active indices) is replaced.
    SolveResult solveViscous(const std::vector<Vec<D>>& fullVelocity, double dt, double rho, double nu, const Vec<D>& g,
                             std::vector<Vec<D>>& predicted);
    /// artificialDivergence (active indices, empty: none) is the volume correction's target divergence when it
    /// acts through the projection (method pressure): div v^{n+1} = it instead of 0.
    SolveResult solveProjection(const std::vector<Vec<D>>& predicted, double dt, double rho, double beta,
                                const std::vector<double>& fullOldDivergence,
                                const std::vector<double>& artificialDivergence = {});
    /// The volume correction's displacement (the paper's Eq. 26-27 with the sign of METHOD §10.3): with the
    /// projection's matrix (0 at the free surface, zero normal derivative at walls) solve Δq = -e, where e is
    /// the relative volume change asked of each active point (its clamped (ρ̂ - ρ)/ρ) and q = Δt² p_art / ρ;
    /// then Δx = -∇q, so that div Δx = e. Call after solveProjection (it re-uses the projection's set-up).
    /// A failed solve is returned as such (no LU fallback: see FlowSolver::correctVolume). tolerance: the relative
    /// residual to reach (the correction needs a few digits, not the projection's).
    SolveResult solveArtificialDisplacement(const std::vector<double>& e, double tolerance,
                                            std::vector<Vec<D>>& displacement);
    /// v = v* - dt/rho grad p_dyn, with the wall conditions re-imposed.
    std::vector<Vec<D>> correct(const std::vector<Vec<D>>& predicted, double dt, double rho) const;

    Cloud<D> cloud; ///< the active points (core columns only)
    std::vector<std::uint32_t> toFull;
    std::vector<char> dirichlet; ///< pressure rows with p = 0
    /// wall points at the water line (contact line, no interior fluid point in their simplices, or less than
    /// waterLineDepth h below the free surface next to them): p_dyn = 0
    std::vector<char> contactLine;
    /// wall points with no interior fluid point in their simplices that lie more than aboveWaterHeight h
    /// beyond the free surface next to them: p_hyd = 0 there as well
    std::vector<char> aboveWater;
    /// Whether the projection's row k carries the divergence constraint (the PDE with its source): not at
    /// free-surface, contact-line or wall points, whose rows hold a pressure value or a Neumann condition.
    bool enforcesDivergence(std::size_t k) const {
        return !(dirichlet[k] || contactLine[k] || cloud.kinds()[k] == PointKind::wall);
    }
    std::vector<VelocityRow> velocityRows;
    std::vector<WallMotion<D>> wallMotion; ///< of the wall at each active wall point (at rest elsewhere)
    /// The acceleration of the fluid at each wall point for its Neumann condition (its normal part the fluid's,
    /// WallMotion::fluidNormalAcceleration; the last solveHydrostatic's)
    std::vector<Vec<D>> neumannAcceleration;
    /// Its part in the hydrostatic rows, rho (g - a).n: the wall's uniform acceleration (WallMotion::frameAcceleration)
    std::vector<Vec<D>> hydrostaticAcceleration;
    /// The projection's Neumann data at each wall row, -rho a.n with a the rest, neumannAcceleration -
    /// hydrostaticAcceleration (0 elsewhere and at walls at rest; the last solveHydrostatic's)
    std::vector<double> dynamicNeumann;
    std::vector<double> pHyd, pDyn;
    std::vector<Vec<D>> pressureGradient; ///< grad p_hyd of the last hydrostatic solve
    NeighbourSearch<D> search;
    Stencils<D> stencils;
    /// The pressure systems (hydrostatic, projection, artificial displacement) share pressureSolver.
    LinearSolver pressureSolver, velocitySolver;

    /// The walls' velocities at the wall points of v (their conditions, from the fluid next to them for slip).
    void imposeWalls(std::vector<Vec<D>>& v) const;

    /// A decomposed run: the halo of the cloud the next gather() gets (null: the serial run). The halo must
    /// outlive the solves.
    void distribute(const Halo<D>* halo, const Communicator& comm);
    bool distributed() const { return halo_ != nullptr; }
    /// Whether k is a row of this rank's own point (always, in the serial run).
    bool ownsRow(std::size_t k) const { return !halo_ || toFull[k] < halo_->owned(); }

private:
    std::optional<Vec<D>> fluidMean(std::size_t k, const std::vector<Vec<D>>& v) const;
    void filterSurface(std::vector<Vec<D>>& v) const;
    void limitCorrection(const std::vector<Vec<D>>& predicted, std::vector<Vec<D>>& v) const;
    static SolveResult nothingToSolve();
    std::vector<char> hydrostaticNeumannRow_; ///< the hydrostatic matrix's Neumann rows (the projection may re-use it)
    std::vector<double> rowScratch_;
    bool holdUndominatedRows();
    enum class DirectFallback { yes, no };
    /// tolerance 0: the solver's own. matrix: the one the solver has (matrix_, or velocityMatrix_).
    SolveResult gatheredDirectSolve(const CsrMatrix& matrix, std::vector<double>& x, double tolerance, const SolveResult& krylov);
    void spreadSolution(const std::vector<double>& own, std::vector<double>& x) const;
    SolveResult solveWithFreshSetupOnFailure(LinearSolver& solver, std::vector<double>& x,
                                             DirectFallback direct = DirectFallback::yes, double tolerance = 0);
    SolveResult solveWithFreshSetupOnFailure(LinearSolver& solver, const CsrMatrix& matrix, std::vector<double>& x,
                                             DirectFallback direct, double tolerance);

public:
    double limitFactor = 2;   ///< corrected speed <= limitFactor x the largest predicted speed around (0: off)
    double gravity = 9.81;    ///< |g|, for the rest-state allowance of the limiter
    mutable std::size_t limited = 0; ///< points capped by the last correct()
    std::size_t freshSetups = 0;     ///< solves repeated with a fresh AMG hierarchy after a re-used one failed
    std::size_t directSolves = 0;    ///< pressure systems solved by sparse LU after the Krylov solver failed
    std::size_t heldRows = 0;        ///< viscous rows held at their explicit value (not diagonally dominant), so far
    std::size_t directFallbackRows = 200000; ///< the largest (serial) system the LU fallback takes on
    /// In h. 0.1 h caught the wall point at the still-water line (StillWater.* failed: p 1 % off); 0.2-0.3
    /// pass, and the 3D dam break's hydrostatic solves converge (60-160 iterations instead of stalling).
    double aboveWaterHeight = 0.25;
    /// In h, 2D. A wall point this close below the free surface next to it (or above it) is on the water line,
    /// even if it shares a simplex with an interior point. In the 2D dam break (seed 8, first-order movement)
    /// a left-wall point 0.18 h below the column's surface kept its Neumann row in the projection: with 7
    /// points in its stencil, that row was a near-null mode (p_dyn -1.15 MPa, the column's water climbing the
    /// wall at 3.7 m/s, column deviation 1.26). With 0.25: 0.035, and the 20 runs of damBreakStudy keep the
    /// kinetic energy below 1.5 % (one run had 2.6 %); 0.5 left 3.0 % in that run. Not in 3D: there the rule
    /// makes whole lines of wall points Dirichlet rows of the projection and Neumann rows of the hydrostatic
    /// system, more than the pressure solver's maxNewRowShare (2 %) of the rows at 1e4 points, so each matrix
    /// got its own AMG set-up (46 of 47 matrices, against 12); the 3D dam break's figures were the same.
    double waterLineDepth = 0.25;
    /// 3D: a water-line wall point's hydrostatic row whose diagonal is at most this share of the row's absolute
    /// sum gets the extended surface pressure instead of its Neumann condition (solveHydrostatic; 0: off).
    double weakRowShare = 0.1;

private:
    void keyPressureRows();
    const BoundaryCondition<D>& condition(std::size_t k) const { return boundaries_->condition(cloud.patch()[k]); }

    const Boundaries<D>* boundaries_ = nullptr;
    std::vector<Vec<D>> velocity_; ///< v^n of each active point (gather)

    // Decomposed runs (distribute()).
    const Halo<D>* halo_ = nullptr;
    Communicator comm_ = Communicator::world();
    DistributedRows rows_;
    /// Whether any rank has rows (n here, or the ranks' in a decomposed run): the solves are collective.
    bool anyRows(std::size_t n) const { return halo_ ? comm_.max(n > 0 ? 1 : 0) > 0 : n > 0; }
    /// A condition true on some rank (this one's alone in the serial run).
    bool anywhere(bool here) const { return halo_ ? comm_.max(here ? 1 : 0) > 0 : here; }
    /// solver.setMatrix (variant: setVariantMatrix) of a system over the active rows, keyed or not; a decomposed
    /// run gives the solver this rank's own rows.
    void setSystem(LinearSolver& solver, const CsrMatrix& matrix, bool keyed, bool variant = false);
    /// solver.trySolve(rhs_, x): over the own rows in a decomposed run, and the halo rows then set from their owners.
    SolveResult trySolveSystem(LinearSolver& solver, std::vector<double>& x, double tolerance);

    CsrMatrix matrix_;            ///< the last pressure system
    CsrMatrix velocityMatrix_;    ///< the viscous predictor's (kept, so that its storage is reused)
    std::vector<RowKey> rowKeys_; ///< its rows' keys (keyPressureRows)
    std::vector<Condition> conditions_;
    std::vector<double> f_, rhs_, x_;
};

extern template struct ActiveSystem<2>;
extern template struct ActiveSystem<3>;

} // namespace conflux
