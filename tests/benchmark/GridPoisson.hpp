// SPDX-License-Identifier: GPL-3.0-or-later
// GridPoisson: the finite-difference Poisson matrix (2D 5-point, 3D 7-point, homogeneous Dirichlet,
// interior unknowns of an n^dim grid), the anchor every GFDM pressure solve is timed against.
#pragma once

#include "linearSolvers/CsrMatrix.hpp"

#include <vector>

namespace conflux {

// The rows of the n^dim grid operator, written the way the GFDM code writes its stencils: the row
// sizes first, then every row in place.
inline void fillGridPoisson(CsrMatrix& A, int dim, int n, std::vector<LocalIndex>& sizes) {
    const GlobalIndex stride[3] = {1, n, GlobalIndex(n) * n};
    const auto rows = static_cast<std::size_t>(A.rows());
    sizes.resize(rows);
    for (std::size_t p = 0; p < rows; ++p) {
        const GlobalIndex ijk[3] = {GlobalIndex(p) % n, (GlobalIndex(p) / n) % n, GlobalIndex(p) / stride[2]};
        LocalIndex size = 1;
        for (int d = 0; d < dim; ++d)
            size += (ijk[d] > 0) + (ijk[d] < n - 1);
        sizes[p] = size;
    }
    A.setRowSizes(sizes);
    for (std::size_t p = 0; p < rows; ++p) {
        const GlobalIndex ijk[3] = {GlobalIndex(p) % n, (GlobalIndex(p) / n) % n, GlobalIndex(p) / stride[2]};
        CsrMatrix::Row row = A.row(LocalIndex(p));
        std::size_t k = 0;
        row.columns[k] = GlobalIndex(p), row.values[k++] = 2.0 * dim;
        for (int d = 0; d < dim; ++d) {
            if (ijk[d] > 0) row.columns[k] = GlobalIndex(p) - stride[d], row.values[k++] = -1.0;
            if (ijk[d] < n - 1) row.columns[k] = GlobalIndex(p) + stride[d], row.values[k++] = -1.0;
        }
    }
}

} // namespace conflux
