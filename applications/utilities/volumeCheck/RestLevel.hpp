// SPDX-License-Identifier: GPL-3.0-or-later
// RestLevel: the rest-height volume of the paper's §7.2 — the height of the fluid at rest times the
// width of the tank (its floor area in 3D) — which does not depend on any numerical volume definition.
//
// The rest height is the level of the free surface above the tank floor: the median height (along -g)
// of the upward-facing free-surface points (fluid points on the free surface of the Delaunay complex,
// not isolated, outward normal within 60° of -g), minus the floor. Why this choice:
//   - the highest fluid point is whatever droplet or splash is highest: one point decides;
//   - a volume-weighted mean height (H = 2 ȳ_V for a flat pool) weighs by the very point volumes V_i
//     the measurement is meant to be independent of, and a few points still in the air bias it;
//   - the free-surface points of a pool at rest all lie on its level, and the median of them ignores
//     the few that are not (spray not yet isolated, the meniscus points at the walls); the spread
//     (interquartile range of those heights) is written beside it, so a surface that is not yet flat
//     shows.
// The tank is the intersection of the bounds of the container walls (fluidSide inside) of
// system/pointCloudDict; gravity (constant/g) must point along a coordinate axis.
#pragma once

#include "linearSolvers/Communicator.hpp"

#include "cloud/FluidComplex.hpp"
#include "core/Case.hpp"

namespace conflux {

template <int D> struct Tank {
    AxisBox<D> box;
    int axis = D - 1; ///< the vertical axis (along g)
    double up = 1;    ///< +1: up is +axis (g points to -axis); -1: the other way
    double width = 0; ///< product of the horizontal extents [m, m² in 3D]
    double floor() const { return up > 0 ? box.min[axis] : -box.max[axis]; } ///< in "up" coordinates
};

/// The tank of the case (InputError at pointCloudDict `walls` or constant/g `value` when there is no
/// bounded container wall or g is not along an axis).
template <int D> Tank<D> readTank(const Case& theCase, const Vec<D>& g);

struct RestLevelResult {
    double height = 0;      ///< rest height above the floor [m]
    double spread = 0;      ///< interquartile range of the surface heights [m]
    std::size_t points = 0; ///< upward-facing free-surface points used
};

/// The level of the fluid of `cloud` (complex built on it) from its first `owned` points and those of the other
/// ranks (collective; the median of all ranks' heights); RuntimeError when no free surface faces up.
template <int D>
RestLevelResult restLevel(const Cloud<D>& cloud, std::size_t owned, const FluidComplex<D>& complex, const Tank<D>& tank,
                          const Communicator& world);

} // namespace conflux
