// SPDX-License-Identifier: GPL-3.0-or-later
// SparseSolver: what every linear solver of Conflux does: take a CsrMatrix, then solve A x = b from an
// initial guess and report {iterations, finalRelativeResidual, converged}.
//
// Usage (the hypre solver is configured by a dictionary, see LinearSolver.hpp):
//     LinearSolver solver(dict.subDict("pressure"));    // or DirectSolver solver;  (serial tests)
//     SparseSolver& s = solver;
//     s.setMatrix(A);
//     SolveResult r = s.solve(b, x);                    // x: initial guess in, solution out
//     SolveResult t = s.trySolve(b, x);                 // the same, but reports instead of throwing
//
// Notes: finalRelativeResidual is always the true relative residual ‖b − A x‖ / ‖b‖ of the returned
// x, computed after the solve (not a solver's recursive estimate); for b = 0 the solution is x = 0 and
// the residual 0. solve() throws RuntimeError when the solver did not converge, with the residual and
// the number of iterations in the message; trySolve() returns the same result without throwing. b and
// x hold this rank's rows (A.rows() entries each).
#pragma once

#include "linearSolvers/CsrMatrix.hpp"

#include <span>
#include <string>

namespace conflux {

struct SolveResult {
    int iterations = 0;               ///< Krylov iterations or AMG cycles (0 for a direct solve)
    double finalRelativeResidual = 0; ///< ‖b − A x‖ / ‖b‖ of the returned x
    bool converged = false;           ///< residual ≤ tolerance (or ‖b − A x‖ ≤ absTolerance)
};

class SparseSolver {
public:
    virtual ~SparseSolver() = default;

    /// The matrix of the next solves. The solver keeps what it needs; A may change afterwards.
    virtual void setMatrix(const CsrMatrix& A) = 0;
    /// Solve A x = b starting from x; reports non-convergence in the result instead of throwing.
    virtual SolveResult trySolve(std::span<const double> b, std::span<double> x) = 0;
    /// Solve A x = b starting from x; RuntimeError (residual and iterations in the message) if it did
    /// not converge.
    SolveResult solve(std::span<const double> b, std::span<double> x);
    /// "gmres + boomerAMG (tolerance 1e-08, maxIter 300)": for logs and messages.
    virtual std::string description() const = 0;
};

} // namespace conflux
