// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/StencilAssembly.hpp"

#include "core/Error.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace conflux {

template <int D>
void assembleScalarSystem(const Stencils<D>& stencils, double alpha, double beta, std::span<const double> f,
                          std::span<const Condition> conditions, CsrMatrix& A, std::span<double> rhs) {
    const std::size_t n = stencils.size();
    if (f.size() != n || conditions.size() != n || rhs.size() != n || static_cast<std::size_t>(A.rows()) != n)
        throw std::invalid_argument("assembleScalarSystem: " + std::to_string(n) +
                                    " points, but f, conditions, rhs or the matrix have another size");
    std::vector<LocalIndex> sizes(n);
    for (std::size_t i = 0; i < n; ++i)
        sizes[i] = static_cast<LocalIndex>(stencils.columns(i).size());
    A.setRowSizes(sizes);
    const GlobalIndex first = A.firstRow();
    const auto rows = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t r = 0; r < rows; ++r) {
        const auto i = static_cast<std::size_t>(r);
        const auto columns = stencils.columns(i);
        CsrMatrix::Row row = A.row(static_cast<LocalIndex>(i));
        for (std::size_t k = 0; k < columns.size(); ++k)
            row.columns[k] = first + columns[k];
        rhs[i] = stencils.laplacianRow(i, alpha, beta, f[i], conditions[i], row.values);
    }
}

template void assembleScalarSystem<2>(const Stencils<2>&, double, double, std::span<const double>,
                                      std::span<const Condition>, CsrMatrix&, std::span<double>);
template void assembleScalarSystem<3>(const Stencils<3>&, double, double, std::span<const double>,
                                      std::span<const Condition>, CsrMatrix&, std::span<double>);

} // namespace conflux
