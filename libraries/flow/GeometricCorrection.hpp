// SPDX-License-Identifier: GPL-3.0-or-later
// GeometricCorrection: the volume correction's displacement (`volumeCorrection { method geometric; }`) as the
// displacement of least norm that changes each fluid point's share of the fluid complex by the volume asked of
// it (to first order). The GFDM solve of method displacement asks div Δx = e of the rows that carry the divergence;
// where the fluid is a few points deep between walls (a film, a screw's channel, the water under a car) its
// Neumann rows and q = 0 rows are most of the rows, and the complex changed by a third of what it enforced
// (tutorials/waterCrossing/README.md). Here the constraint is the complex's own volume.
//
// Usage (FlowSolver::displaceForVolume; indices are cloud indices):
//     GeometricCorrection<3> geometric(pressureSolverSettings);
//     std::vector<double> asked(cloud.size());     // m^3 asked of each point (Eq. 25's e_i V_i; walls: see below)
//     std::vector<Vec<3>> dx;
//     SolveResult r = geometric.displacement(cloud, complex, asked, 1e-4, 0.5, handWallAsks, dx, halo, world);
//
// The share of a fluid point i is S_i = Σ over its simplices T of |T| / F_T, with F_T the number of fluid
// corners of T: every simplex with a fluid corner is shared among its fluid corners alone, so Σ S_i is the
// complex's volume (its all-wall simplices do not move). Wall points stay where they are. With B the derivative
// of the shares with respect to the fluid points' positions (a row per fluid point, a D-block per fluid
// neighbour), the displacement is Δx = Bᵀ λ with B Bᵀ λ = a: the least-norm Δx whose linearised change of every
// share is its ask a_i. B Bᵀ couples each point to its neighbours' neighbours; it is symmetric positive definite
// where the fluid is well triangulated (the free surface and the fixed walls leave no volume-neutral mode in the
// image of Bᵀ) and behaves as a Laplacian, so PCG with BoomerAMG solves it, after a symmetric diagonal scaling (points of another h), with a
// small regularisation for the clusters where it is singular (spray, films one simplex thick; GeometricCorrection.cpp).
// A prototype (serial, Eigen's CG) delivered 99 % of the asks on waterCrossing, where method displacement
// delivered 37 %; the shares |T| / (D + 1) of every corner delivered 40-50 % (the wall corners' shares, which
// cannot move, absorbed the rest).
// Rows whose asks no move can deliver are left out (λ_r = 0): a point whose neighbours are all walls, and the points
// around one that a nearly singular cage of walls would move beyond maxMove h (GeometricCorrection.cpp).
// handWallAsks: a wall point's ask is given to the fluid corners of its simplices, in proportion to |T| and split
// evenly among each simplex's fluid corners (boundaryAsks walls); otherwise a wall point's ask is dropped.
// A decomposed run (halo non-null): the rows of own points are assembled (from the complex of own and halo
// points: they reach two simplices out, well within the halo), λ of the halo from the owners; every local
// fluid point gets its Δx (the halo's from its local simplices, exact near the own points).
#pragma once

#include "cloud/Cloud.hpp"
#include "cloud/FluidComplex.hpp"
#include "linearSolvers/CsrMatrix.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "parallel/DistributedRows.hpp"
#include "parallel/Halo.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace conflux {

template <int D> class GeometricCorrection {
public:
    /// The pressure solver's settings, with PCG (the system is symmetric) and without an absolute tolerance.
    explicit GeometricCorrection(const LinearSolverSettings& pressure);

    /// dx (cloud.size() long) for the asks (m^3 per cloud point; those of points that are not fluid are handed
    /// or dropped, above); zero at wall points and at fluid points of no simplex. tolerance: the relative residual;
    /// maxMove: in h, the move beyond which the rows around a point are left out and the system solved again.
    SolveResult displacement(const Cloud<D>& cloud, const FluidComplex<D>& complex, const std::vector<double>& asked,
                             double tolerance, double maxMove, bool handWallAsks, std::vector<Vec<D>>& dx,
                             const Halo<D>* halo = nullptr, const Communicator& comm = Communicator::world());

private:
    /// B by rows: for fluid point i (a row), its fluid neighbours v and ∂S_i/∂x_v; and the transpose.
    void buildDerivative(const Cloud<D>& cloud, const FluidComplex<D>& complex);
    void assemble(const std::vector<char>& constrained, const std::vector<double>& d);
    SolveResult solve(const CsrMatrix& A, const std::vector<RowKey>& keys, const std::vector<double>& b,
                      std::vector<double>& x, double tolerance);
    SolveResult solveDistributed(const DistributedRows& distributed, const Halo<D>& halo, const std::vector<RowKey>& keys,
                                 const std::vector<double>& b, std::vector<double>& y, double tolerance);

    LinearSolver solver_;
    std::vector<std::int64_t> rowOf_;           ///< per cloud point: its row, or -1
    std::vector<std::size_t> pointOfRow_;       ///< per row: its cloud point (increasing)
    std::vector<std::size_t> offsets_, tOffsets_; ///< CSR of B and of Bᵀ, by row
    std::vector<std::uint32_t> columns_, tRows_; ///< B's column rows; Bᵀ's row rows
    std::vector<Vec<D>> blocks_, tBlocks_;
    std::vector<std::array<Vec<D>, D + 1>> gradients_; ///< per simplex: ∂|T|/∂x_c / F_T of each corner c
    std::vector<double> uncancelled_; ///< per row: Σ |∂|T|/∂x_v / F_T|² over its simplices and fluid corners
    std::size_t owned_ = 0;  ///< the cloud's own points (all in the serial run)
    CsrMatrix local_;        ///< the system's rows over the local rows (kept, so that its storage is reused)
};

extern template class GeometricCorrection<2>;
extern template class GeometricCorrection<3>;

} // namespace conflux
