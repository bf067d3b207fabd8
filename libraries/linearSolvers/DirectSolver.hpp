// SPDX-License-Identifier: GPL-3.0-or-later
// DirectSolver: a sparse LU factorisation (Eigen::SparseLU) behind the same interface as the hypre
// LinearSolver, as the exact reference in tests and for small serial systems.
//
// Usage (configures nothing; the hypre solver is the one a case selects):
//     DirectSolver direct;
//     direct.setMatrix(A);                       // factorises A (serial: all rows on this rank)
//     SolveResult r = direct.solve(b, x);        // x's initial contents are ignored
//
// Notes: only a serial matrix (A.isSerial()) is accepted; setMatrix throws RuntimeError for a
// structurally or numerically singular matrix. The result reports 0 iterations and the true relative
// residual; it counts as converged when that residual is at most `tolerance` (default 1e-10: a direct
// solve of a well-conditioned system reaches round-off, so anything larger signals ill-conditioning).
// Memory and time grow much faster than N (fill-in): meant for N up to ~1e5 in 2D.
#pragma once

#include "linearSolvers/SparseSolver.hpp"

#include <Eigen/SparseLU>

namespace conflux {

class DirectSolver : public SparseSolver {
public:
    explicit DirectSolver(double tolerance = 1e-10);

    void setMatrix(const CsrMatrix& A) override;
    SolveResult trySolve(std::span<const double> b, std::span<double> x) override;
    std::string description() const override;

private:
    double tolerance_;
    Eigen::SparseMatrix<double> matrix_; // column-major: what SparseLU factorises
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu_;
    bool factorised_ = false;
};

} // namespace conflux
