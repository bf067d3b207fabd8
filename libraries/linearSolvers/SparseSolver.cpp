// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/SparseSolver.hpp"

#include "core/Error.hpp"

#include <cstdio>

namespace conflux {

SolveResult SparseSolver::solve(std::span<const double> b, std::span<double> x) {
    const SolveResult result = trySolve(b, x);
    if (!result.converged) {
        char residual[32];
        std::snprintf(residual, sizeof residual, "%.3e", result.finalRelativeResidual);
        throw RuntimeError("linear solver " + description() + " did not converge: relative residual " + residual +
                           " after " + std::to_string(result.iterations) + " iterations");
    }
    return result;
}

} // namespace conflux
