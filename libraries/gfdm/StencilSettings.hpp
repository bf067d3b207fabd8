// SPDX-License-Identifier: GPL-3.0-or-later
// StencilSettings: the GFDM stencil parameters of system/gfdmSchemes (METHOD.md §3), declared with
// their documentation, defaults and ranges.
//
// Usage (system/gfdmSchemes; -printDict gfdmSchemes shows every key):
//     stencil { basis quadratic; weightCoeff 10; widenFactor 1.25; maxCondition 1e10; neumann embedded; }
//
//     StencilSettings s = readStencilSettings(Case(root).readSystem("gfdmSchemes"));
//     Stencils<2> stencils(s);
//
// Notes: every key has a documented default, so an empty gfdmSchemes (or none at all: pass an empty
// Dictionary) gives the recommended method; each default used is logged. weightCoeff c_W is
// dimensionless (W = exp(-c_W r²/h²)). maxCondition bounds the 2-norm condition number of the
// column-equilibrated weighted monomial matrix W^½Pᵀ of a point's least-squares problem (its QR
// factor R in METHOD §3.2); points beyond it take the fallbacks of §3.2. neumann selects how
// Neumann and Robin data enter a matrix row (Stencils::laplacianRow): `embedded` (the default, §3.5
// (b)) or `rowReplacement` (the ∂n stencil as the row; erratic on one-sided stencils, kept for
// comparison).
#pragma once

#include "core/Keys.hpp"

namespace conflux {

enum class NeumannTreatment { embedded, rowReplacement };

const char* toString(NeumannTreatment treatment);

struct StencilSettings {
    double weightCoeff = 10;    ///< c_W of the Gaussian weight
    double widenFactor = 1.25;  ///< support radius of the first fallback, in units of h_i
    double maxCondition = 1e10; ///< largest accepted condition number of a point's scaled problem
    NeumannTreatment neumann = NeumannTreatment::embedded;
};

/// The declared keys of system/gfdmSchemes.
const Keys& gfdmSchemesKeys();

/// Check a gfdmSchemes dictionary against gfdmSchemesKeys() (InputError with file:line on bad input)
/// and read its `stencil` settings.
StencilSettings readStencilSettings(const Dictionary& gfdmSchemes);

} // namespace conflux
