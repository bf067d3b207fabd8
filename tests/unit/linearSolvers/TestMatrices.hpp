// SPDX-License-Identifier: GPL-3.0-or-later
// Model matrices for the linearSolvers tests: finite-difference Poisson and upwind convection-diffusion
// on the unit square or cube, homogeneous Dirichlet boundaries, interior unknowns only (as in
// performance-notes B4), and a smooth exact solution with its right-hand side b = A u.
#pragma once

#include "linearSolvers/CsrMatrix.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace conflux::test {

/// -Δu + c·∇u (first-order upwind, c ≥ 0 componentwise) on an n^dim grid of interior points with
/// spacing 1/(n+1), scaled by h²: the 5-point (2D) or 7-point (3D) stencil. c = 0 gives Poisson
/// (symmetric positive definite); c > 0 makes it nonsymmetric.
inline CsrMatrix gridOperator(int dim, int n, double convection = 0) {
    const GlobalIndex total = dim == 2 ? GlobalIndex(n) * n : GlobalIndex(n) * n * n;
    const double h = 1.0 / (n + 1);
    CsrMatrix A(total);
    A.reserve(static_cast<std::size_t>(total) * (2 * dim + 1));
    const GlobalIndex stride[3] = {1, n, GlobalIndex(n) * n};
    std::vector<GlobalIndex> columns;
    std::vector<double> values;
    for (GlobalIndex p = 0; p < total; ++p) {
        const GlobalIndex ijk[3] = {p % n, (p / n) % n, p / (GlobalIndex(n) * n)};
        columns.assign(1, p);
        values.assign(1, 2.0 * dim + dim * convection * h);
        for (int d = 0; d < dim; ++d) {
            if (ijk[d] > 0) columns.push_back(p - stride[d]), values.push_back(-1.0 - convection * h);
            if (ijk[d] < n - 1) columns.push_back(p + stride[d]), values.push_back(-1.0);
        }
        A.appendRow(columns, values);
    }
    return A;
}

/// The 2D operator of gridOperator(2, n, convection) on a subset of the grid points only, as the GFDM
/// system of a cloud whose points changed: rows in the order of `points` (grid indices). A neighbour that
/// is not in the subset is left out and its coupling taken off the diagonal, so that the row sums stay
/// those of the full grid (a GFDM Laplacian row re-formed without the point also still sums to zero); the
/// grid's edge stays Dirichlet. Every point needs a neighbour in the subset or on the edge.
inline CsrMatrix subsetOperator(int n, const std::vector<GlobalIndex>& points, double convection = 0) {
    const double h = 1.0 / (n + 1);
    std::vector<GlobalIndex> row(static_cast<std::size_t>(n) * n, -1);
    for (std::size_t k = 0; k < points.size(); ++k)
        row[static_cast<std::size_t>(points[k])] = GlobalIndex(k);
    CsrMatrix A(static_cast<GlobalIndex>(points.size()));
    std::vector<GlobalIndex> columns;
    std::vector<double> values;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const GlobalIndex p = points[k], i = p % n, j = p / n;
        columns.assign(1, GlobalIndex(k));
        values.assign(1, 4.0 + 2 * convection * h);
        const auto couple = [&](bool inside, GlobalIndex q, double value) {
            if (!inside) return; // the edge: Dirichlet
            if (row[static_cast<std::size_t>(q)] >= 0)
                columns.push_back(row[static_cast<std::size_t>(q)]), values.push_back(value);
            else
                values[0] += value;
        };
        couple(i > 0, p - 1, -1.0 - convection * h);
        couple(i < n - 1, p + 1, -1.0);
        couple(j > 0, p - n, -1.0 - convection * h);
        couple(j < n - 1, p + n, -1.0);
        A.appendRow(columns, values);
    }
    return A;
}

/// A smooth field that vanishes on the boundary, sampled at the interior grid points.
inline std::vector<double> exactSolution(int dim, int n) {
    const GlobalIndex total = dim == 2 ? GlobalIndex(n) * n : GlobalIndex(n) * n * n;
    const double h = 1.0 / (n + 1);
    std::vector<double> u(static_cast<std::size_t>(total));
    for (GlobalIndex p = 0; p < total; ++p) {
        const double x = h * double(p % n + 1), y = h * double((p / n) % n + 1),
                     z = h * double(p / (GlobalIndex(n) * n) + 1);
        u[static_cast<std::size_t>(p)] = std::sin(std::numbers::pi * x) * std::sin(2 * std::numbers::pi * y) *
                                             (dim == 3 ? std::sin(std::numbers::pi * z) : 1.0) +
                                         x * (1 - x) * y;
    }
    return u;
}

inline std::vector<double> times(const CsrMatrix& A, const std::vector<double>& x) {
    std::vector<double> y(static_cast<std::size_t>(A.rows()));
    A.multiply(x, y);
    return y;
}

/// ‖b − A x‖ / ‖b‖, computed here independently of any solver.
inline double relativeResidual(const CsrMatrix& A, const std::vector<double>& b, const std::vector<double>& x) {
    const std::vector<double> Ax = times(A, x);
    double r = 0, s = 0;
    for (std::size_t i = 0; i < b.size(); ++i)
        r += (b[i] - Ax[i]) * (b[i] - Ax[i]), s += b[i] * b[i];
    return std::sqrt(r / s);
}

inline double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

} // namespace conflux::test
