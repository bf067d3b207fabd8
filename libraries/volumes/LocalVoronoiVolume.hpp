// SPDX-License-Identifier: GPL-3.0-or-later
// LocalVoronoiVolume: the seed's literal definition (METHOD.md §9.1, §9.3): V_i is the volume of the
// Voronoi cell of point i among its own support S_i = {j : |x_j - x_i| <= h_i}, closed at the
// boundary of the fluid by tangent planes. The cells are local, so they need not stitch: Σ V_i is
// the fluid volume up to their small overlaps and gaps.
//
// Usage (the `volume` sub-dictionary):
//     volume { type localVoronoi; }
//
//     LocalVoronoiVolume<3> def;
//     def.compute(cloud, complex, volumes);
//
// The cell of point i (METHOD §9.3):
// - start from the box [x_i ± h_i]^D;
// - where the fluid ends at i (i is a corner of open faces that are not on a wall: a free-surface
//   point, or a wall point on the contact line), cut by the tangent half-space {(y - x_i)·n_i <= 0},
//   n_i the normalised Σ size·normal of those faces (for a fluid point the complex's surface
//   normal); a fluid point also by the tangent half-spaces of the other corners of those faces;
// - a wall point: by its wall's tangent half-space (the cloud's normal) and by those of the active
//   wall points and the free-surface points in S_i (METHOD's "corners by all adjacent wall planes":
//   at an edge or corner of a tank the other walls and the surface need not share a face with it),
//   each only if x_i lies in it (up to 1e-9 h_i): otherwise it belongs to another piece of boundary
//   (the far side of a thin plate; the surface below a wetted wall point above it) and would cut the
//   whole cell away;
// - cut by the bisectors of the neighbours j in S_i, nearest first, until the next one is farther
//   than twice the farthest vertex of the cell (its bisector can no longer cut).
// Neighbours are the points that are in some simplex of the complex (fluid points that are not
// isolated and active wall points); the others neither get a cell nor cut one.
//
// Notes: no keys. Isolated points (complex.isIsolated) and fluid points in no simplex keep their
// previous volume (§6.5); inactive wall points get 0. The tangent planes assume a convex boundary
// locally: near a re-entrant (concave) edge of a wall the other wall's planes cut a little fluid off
// the cells of the wall points there. A cell that still touches its initial box (an open cell: a surface point
// whose normal misses the void) has the volume of that box part. Cost: a neighbour search and O(|S_i|)
// cuts per point (3D cells are voro++ cells).
#pragma once

#include "volumes/VolumeDefinition.hpp"

namespace conflux {

template <int D> class LocalVoronoiVolume final : public VolumeDefinition<D> {
public:
    static constexpr const char* typeName = "localVoronoi";

    const char* name() const override { return typeName; }
    void compute(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::vector<double>& volumes) const override;
};

extern template class LocalVoronoiVolume<2>;
extern template class LocalVoronoiVolume<3>;

} // namespace conflux
