// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/DirectSolver.hpp"

#include "core/Error.hpp"

#include <cstdio>

namespace conflux {

DirectSolver::DirectSolver(double tolerance) : tolerance_(tolerance) {}

void DirectSolver::setMatrix(const CsrMatrix& A) {
    factorised_ = false;
    matrix_ = A.toEigen(); // validates A; RuntimeError unless serial
    matrix_.makeCompressed();
    lu_.analyzePattern(matrix_);
    lu_.factorize(matrix_);
    if (lu_.info() != Eigen::Success)
        throw RuntimeError("DirectSolver: LU factorisation of the " + std::to_string(A.rows()) +
                           "-row matrix failed: " + lu_.lastErrorMessage());
    factorised_ = true;
}

SolveResult DirectSolver::trySolve(std::span<const double> b, std::span<double> x) {
    if (!factorised_) throw RuntimeError("DirectSolver::solve: no matrix (call setMatrix first)");
    const auto n = static_cast<std::size_t>(matrix_.rows());
    if (b.size() != n || x.size() != n)
        throw RuntimeError("DirectSolver::solve: b has " + std::to_string(b.size()) + " and x " +
                           std::to_string(x.size()) + " entries for " + std::to_string(n) + " rows");
    const Eigen::Map<const Eigen::VectorXd> bv(b.data(), matrix_.rows());
    Eigen::Map<Eigen::VectorXd> xv(x.data(), matrix_.rows());
    SolveResult result;
    const double bNorm = bv.norm();
    if (bNorm == 0) {
        xv.setZero();
        result.converged = true;
        return result;
    }
    xv = lu_.solve(bv);
    if (lu_.info() != Eigen::Success) throw RuntimeError("DirectSolver: the LU back-substitution failed");
    result.finalRelativeResidual = (bv - matrix_ * xv).norm() / bNorm;
    result.converged = result.finalRelativeResidual <= tolerance_;
    return result;
}

std::string DirectSolver::description() const {
    char text[64];
    std::snprintf(text, sizeof text, "direct (Eigen SparseLU, tolerance %g)", tolerance_);
    return text;
}

} // namespace conflux
