// SPDX-License-Identifier: GPL-3.0-or-later
// GlobalVoronoiVolume: V_i is the part of the fluid closer to point i than to any other point: the
// cell of i in one Voronoi tessellation of all the points of the complex, intersected with the
// admissible complex itself (the fluid region as METHOD.md §6.2/§9.2 define it),
//     V_i = |Vor_i ∩ ∪_T T| = Σ_{T in complex.simplices()} |Vor_i ∩ T| .
// The cells partition space, so Σ_i V_i is the volume of the complex exactly, as for delaunayDual;
// what differs is how that volume is shared out (by nearest point rather than by simplex thirds).
//
// Usage (the `volume` sub-dictionary):
//     volume { type globalVoronoi; }
//
//     GlobalVoronoiVolume<3> def;
//     def.compute(cloud, complex, volumes);
//
// Why this clip: METHOD §9 has no rule for closing a global cell at a boundary. Clipping to a ball
// of radius ~h (the other candidate) would leave surface cells bulging out by up to h and make the
// total depend on that radius; the complex is the region the other definitions and the free-surface
// detection already call fluid, and its boundary passes through the wall and free-surface points.
//
// Notes: no keys. The tessellation is of the points in some simplex (fluid points that are not
// isolated and active wall points): 2D from a CGAL Delaunay triangulation (a cell is cut by the
// bisectors of its Delaunay neighbours), 3D a voro++ container. Vor_i ∩ T is computed for the
// simplices of the fans of i and of its fan neighbours (the two-ring; a simplex whose circumball
// misses the cell's bounding ball is skipped), which holds every simplex a cell reaches in a cloud
// of admissible simplices (the unit tests check Σ V_i = complex.volume() to round-off). When none of
// the simplices that may meet a cell has an open face, the cell lies inside the complex and is not
// clipped at all (the interior points: the clipping costs only near the boundary). Isolated
// points keep their previous volume (§6.5), inactive wall points get 0. Cost: one global
// tessellation, and near the boundary a few dozen convex clips per point.
#pragma once

#include "volumes/VolumeDefinition.hpp"

namespace conflux {

template <int D> class GlobalVoronoiVolume final : public VolumeDefinition<D> {
public:
    static constexpr const char* typeName = "globalVoronoi";

    const char* name() const override { return typeName; }
    void compute(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::vector<double>& volumes) const override;
};

extern template class GlobalVoronoiVolume<2>;
extern template class GlobalVoronoiVolume<3>;

} // namespace conflux
