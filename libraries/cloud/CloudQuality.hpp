// SPDX-License-Identifier: GPL-3.0-or-later
// CloudQuality: the measures that say whether a point cloud is fit for GFDM stencils.
//
// Usage:
//     CloudQuality q = assessCloud(cloud, *spec.fluid, spec.spacingRatio);
//     std::cout << q.table();
//
// Measures (Δx = spacingRatio·h is the local target spacing):
//   - points of each kind;
//   - nearest-neighbour distance / Δx: min and mean, with Δx = min(Δx_i, Δx_j) of the pair;
//   - largest empty ball inside the fluid / h: the largest Delaunay circumradius whose centre lies in the
//     fluid, divided by h at that centre (a hole-free cloud has ≈ 0.39 at spacingRatio 0.37);
//   - neighbours within h_i per point, the point itself included: min, mean, max;
//   - the fluid volume covered by the Delaunay simplices whose centroid lies in the fluid, and the packing
//     factor Σ Δx_i^d / volume (≈ 0.8–1 for Slak–Kosec clouds).
#pragma once

#include "cloud/Cloud.hpp"

#include <array>
#include <string>

namespace conflux {

struct CloudQuality {
    std::array<std::size_t, 5> counts{}; ///< by PointKind
    std::size_t points = 0;
    std::size_t dry = 0; ///< wall points outside the fluid (whole-wall discretisation); not in neighbours or packing
    double minSpacingRatio = 0, meanSpacingRatio = 0;
    double maxEmptyBall = 0;
    double minNeighbours = 0, meanNeighbours = 0, maxNeighbours = 0;
    double volume = 0;
    double packing = 0;

    /// The report as a printed table.
    std::string table() const;
};

template <int D>
CloudQuality assessCloud(const Cloud<D>& cloud, const Shape<D>& fluid, double spacingRatio);

extern template CloudQuality assessCloud<2>(const Cloud<2>&, const Shape<2>&, double);
extern template CloudQuality assessCloud<3>(const Cloud<3>&, const Shape<3>&, double);

} // namespace conflux
