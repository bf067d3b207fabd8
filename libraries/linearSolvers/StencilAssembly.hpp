// SPDX-License-Identifier: GPL-3.0-or-later
// StencilAssembly: the matrix of a scalar GFDM problem "alpha φ + beta Δφ = f", with each point's
// boundary condition folded into its row, written straight from the stencils into a CsrMatrix (no
// triplets, no per-entry calls): row i is Stencils::laplacianRow(i, ...) over the support of i.
//
// Usage (configures nothing: the problem is set up in code):
//     std::vector<Condition> bc(n, Condition::pde());
//     bc[i] = Condition::dirichlet(0.0);                        // e.g. p = 0 at free-surface points
//     bc[j] = Condition::neumann(g);                            // embedded by default (gfdmSchemes)
//     CsrMatrix A(n); std::vector<double> rhs(n);
//     assembleScalarSystem(stencils, 0.0, -1.0, minusF, bc, A, rhs);  // -Δp = -f: positive diagonals
//     LinearSolver solver(gfdmSolution.subDict("pressure")); solver.setMatrix(A); solver.solve(rhs, p);
//
// Notes: points are the matrix rows in order, A.firstRow() + i, and their neighbours' columns
// A.firstRow() + j (one rank; decomposed runs renumber through the parallel library). Refilling a
// matrix of the same size keeps its capacity. Give points without a Laplacian (stencil status linear
// or isolated) a Dirichlet condition: laplacianRow throws RuntimeError otherwise. The rows are filled
// in parallel (OpenMP) when the library is built with it.
#pragma once

#include "gfdm/Stencils.hpp"
#include "linearSolvers/CsrMatrix.hpp"

#include <span>

namespace conflux {

template <int D>
void assembleScalarSystem(const Stencils<D>& stencils, double alpha, double beta, std::span<const double> f,
                          std::span<const Condition> conditions, CsrMatrix& A, std::span<double> rhs);

extern template void assembleScalarSystem<2>(const Stencils<2>&, double, double, std::span<const double>,
                                             std::span<const Condition>, CsrMatrix&, std::span<double>);
extern template void assembleScalarSystem<3>(const Stencils<3>&, double, double, std::span<const double>,
                                             std::span<const Condition>, CsrMatrix&, std::span<double>);

} // namespace conflux
