// SPDX-License-Identifier: GPL-3.0-or-later
// Interpolation: values of cloud fields at any location x* (new points filling holes, probes), by the
// same weighted least-squares fit as the stencils (METHOD.md §3.1: monomials expanded about x*,
// b = (1, 0, ..., 0)), so it reproduces quadratics exactly.
//
// Usage (the `stencil` settings of system/gfdmSchemes; see StencilSettings.hpp):
//     stencil { basis quadratic; weightCoeff 10; widenFactor 1.25; maxCondition 1e10; neumann embedded; }
//
//     NeighbourSearch<2> search(cloud.positions());
//     Interpolation<2> interpolate(search, readStencilSettings(gfdmSchemesDict));
//     double p = interpolate.value(cloud.scalarField("p"), x, h(x));
//     StencilStatus s = interpolate.stencil(x, h(x), columns, coefficients);   // for repeated use
//
// Notes: the support is the points within h of x (h: the smoothing length at x, e.g. the spacing
// field's h(x)); the fallbacks are those of the stencils: the widened radius widenFactor·h, then the
// linear basis (exact for linear fields only), else isolated (no stencil; value() throws RuntimeError).
// The fit smooths: at a cloud point it does not return that point's own value exactly (the trivial
// identity stencil does that). Units: x and h in metres. Lifetimes: keeps a reference to the search,
// which must outlive it and be rebuilt after points move. Const and thread-safe.
#pragma once

#include "gfdm/NeighbourSearch.hpp"
#include "gfdm/Stencils.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace conflux {

template <int D> class Interpolation {
public:
    explicit Interpolation(const NeighbourSearch<D>& search, StencilSettings settings = {});

    /// The stencil of the value at x: value = Σ_k coefficients[k] field[columns[k]]. Both vectors are
    /// replaced (empty for an isolated location).
    StencilStatus stencil(const Vec<D>& x, double h, std::vector<std::uint32_t>& columns,
                          std::vector<double>& coefficients) const;

    double value(std::span<const double> field, const Vec<D>& x, double h) const;
    Vec<D> value(const std::vector<Vec<D>>& field, const Vec<D>& x, double h) const;

private:
    const NeighbourSearch<D>& search_;
    StencilSettings settings_;
};

extern template class Interpolation<2>;
extern template class Interpolation<3>;

} // namespace conflux
