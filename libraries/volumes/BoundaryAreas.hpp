// SPDX-License-Identifier: GPL-3.0-or-later
// BoundaryAreas: the boundary area A_i of each point (METHOD.md §9.4), for the outflow mass flux of
// the seed's Eq. 23 (m̂_target = m̂_i - Δt ρ_i (v_i·n_i) A_i): the share of the complex's open faces
// that meet at i,
//     A_i = (1/D) Σ_{open faces f of the complex with corner i} |f|
// (2D: half the lengths of the boundary edges at i; 3D: a third of the areas of the boundary
// triangles at i), so Σ_i A_i is the length / area of the chosen part of the fluid's boundary.
//
// Usage:
//     std::vector<double> A = boundaryAreas(cloud, complex);                        // every open face
//     std::vector<double> Aout = boundaryAreas(cloud, complex, BoundaryFaces::open); // not on a wall
//     std::vector<double> Ain = boundaryAreas(cloud, complex, [&](const OpenFace<2>& f) { ... });  // chosen faces
//
// Notes: faces selects the open faces counted: all; wall (onWall: every corner a wall point, the
// wetted wall); open (the others: where the fluid ends on the free surface or at an inflow/outflow
// boundary, the faces a flux crosses). At a corner between an outflow and a wall only the open
// faces count for the flux. The split is the complex's: a face whose corners are all wall points is
// a wall face even where it is the free surface along the top edge of a wall (3D). Points on no face of the kind get 0,
// isolated points included (their spray carries no flux). Units: lengths (2D) / areas (3D) of the positions. The
// complex must have been built on this cloud (RuntimeError otherwise).
#pragma once

#include "cloud/FluidComplex.hpp"

#include <functional>
#include <vector>

namespace conflux {

enum class BoundaryFaces { all, wall, open };

template <int D>
std::vector<double> boundaryAreas(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                  BoundaryFaces faces = BoundaryFaces::all);
/// The same over the open faces for which counts(face) holds (an inflow's opening: flow/OpenBoundaries.hpp).
template <int D>
std::vector<double> boundaryAreas(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                  const std::function<bool(const OpenFace<D>&)>& counts);

extern template std::vector<double> boundaryAreas<2>(const Cloud<2>&, const FluidComplex<2>&, BoundaryFaces);
extern template std::vector<double> boundaryAreas<3>(const Cloud<3>&, const FluidComplex<3>&, BoundaryFaces);
extern template std::vector<double> boundaryAreas<2>(const Cloud<2>&, const FluidComplex<2>&,
                                                     const std::function<bool(const OpenFace<2>&)>&);
extern template std::vector<double> boundaryAreas<3>(const Cloud<3>&, const FluidComplex<3>&,
                                                     const std::function<bool(const OpenFace<3>&)>&);

} // namespace conflux
