// SPDX-License-Identifier: GPL-3.0-or-later
// PointManagement: keeping the Lagrangian point cloud fit for GFDM while it moves (METHOD.md §7.1-7.3,
// §7.6): fluid points that crossed a wall are put back, points that came too close are merged, points
// too close to a wetted wall point are deleted, and points are added in interior holes and in gaps of
// the free surface.
//
// Usage (system/gfdmSolution; -printDict gfdmSolution shows every key):
//     pointManagement { rMin 0.2; wallDistance 0.2; rMax 0.45; }
//
//     PointManagementSettings s = readPointManagementSettings(gfdmSolution.subDict("pointManagement"));
//     // every step, after moving the points:
//     std::size_t pushed = keepInsideWalls(cloud, walls, s.wallDistance);
//     complex.build(cloud, alphaFS);
//     PointChanges<2> changes = managePoints(cloud, complex, walls, spacing, s);
//     changes.report.pushedInside = pushed;
//     // ... masses of flagged points go to their neighbours (METHOD §10.2), fields of the points
//     // [changes.firstAdded, cloud.size()) are interpolated (§7.4), then:
//     cloud.remove(changes.remove);
//     complex.build(cloud, alphaFS);                               // the cloud changed (§7.3 step 5)
//
// Definitions (h_i = cloud.h()[i]; h_ij = sqrt((h_i² + h_j²)/2); fluid = kind interior or freeSurface):
// - keepInsideWalls: a fluid point (interior or freeSurface; inflow and outflow points are Eulerian
//   and stay) on the wrong side of a wall, or closer than 0.5 wallDistance h_i to it, is moved to closestPoint
//   + 0.5 wallDistance h_i along the wall's inward normal (the fluid side, as fluidInside says). The walls
//   are applied in turn, up to 4 passes, so a point pushed out of a corner ends 0.5 wallDistance h_i from
//   both faces.
// - managePoints, in this order (a point flagged in a is not looked at in b):
//   a. merge: fluid pairs with |x_i - x_j| < rMin h_ij, greedy by increasing distance (ties by id), each point in
//      at most one merge: the lower id i is kept and moved to the midpoint, or to the free-surface
//      point's position when only one of the two is a free-surface point (the midpoint would notch the
//      surface), its named scalar and vector fields become the means of the two (except the extensive
//      "mass" and "volume": j's mass is handed over by the caller, METHOD §10.2), its h becomes the
//      spacing there, its kind freeSurface if either was (normal: normalised sum of the free-surface
//      normals), j is flagged;
//   b. near walls: a fluid point (the kept point of a at its new position) closer than wallDistance h_ij to
//      an active wall point (complex.isActiveWall), or closer than wallDistance h to a wall surface, is
//      flagged. Point management never moves, merges or removes wall points;
//   c. holes: a simplex T of complex.simplices() with circumradius > rMax T.h is a hole when it has
//      no open face that is not onWall (the free surface is not filled, or a front would creep
//      forward), at least as many fluid as wall corners, and not both a wall corner and a
//      free-surface or contact-line corner (kind or complex; next to the contact line the complex
//      seals the wetted wall above the water, and filling there would make the fluid climb the
//      wall). It proposes its circumcentre, or its centroid when the circumcentre lies neither in T
//      nor in a simplex sharing a face with T, or not on the fluid side of every wall (a centroid not
//      on the fluid side is dropped). Kind interior, normal zero;
//   d. surface gaps: an open face with no wall corner (faces with one are the contact line) and
//      circumradius > rMax h_F (h_F the mean h of its corners; in 2D: length > 2 rMax h_F) proposes
//      a freeSurface point at face.centre with normal face.normal, if on the fluid side of every wall.
//   Proposals of c, then of d, are taken by decreasing circumradius; one is accepted when no accepted
//   new point lies within rMax h(x) of it, and (a guard for centroids and obtuse faces, whose centres
//   are not empty-ball centres) no fluid or active wall point within rMin h(x), h(x) = spacing(x).
//   New points are appended with cloud.add(x, kind, normal, spacing(x)): named fields are zero (the
//   caller interpolates them, §7.4), patch -1. inflow, outflow and wall points are never merged,
//   flagged or moved.
//
// Notes: managePoints needs the complex built on this very cloud (complex.size() == cloud.size(),
// else RuntimeError); flagged points are not removed (the caller adapts masses first). The cost is
// O(N log N): k-d trees for the merge and wall pairs, one pass over the simplices and open faces
// (measured at N = 2e4, jittered tank: 0.5 µs/point in 2D, 0.7 µs/point in 3D, against 3.3 and 15
// µs/point for FluidComplex::build).
// Distances are plain (not squared), in the units of the positions.
#pragma once

#include "cloud/Cloud.hpp"
#include "cloud/FluidComplex.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Keys.hpp"
#include "geometry/SpacingField.hpp"

#include <cstddef>
#include <vector>

namespace conflux {

struct PointManagementSettings {
    double rMin = 0.2;  ///< fluid points closer than rMin h are merged (METHOD §7.1)
    double wallDistance = 0.2; ///< fluid points closer than this (in h) to a wall or a wet wall point are deleted
    double rMax = 0.45; ///< largest admitted empty-ball radius / h; larger holes are filled
};

/// The declared keys of the `pointManagement` sub-dictionary of system/gfdmSolution.
const Keys& pointManagementKeys();

/// Check the `pointManagement` dictionary against pointManagementKeys() and read it; InputError with
/// file:line on bad input, including rMin >= rMax.
PointManagementSettings readPointManagementSettings(const Dictionary& pointManagement);

/// What one step of point management did (counts of points).
struct PointManagementReport {
    std::size_t pushedInside = 0; ///< moved back by keepInsideWalls (managePoints leaves it to the caller)
    std::size_t merged = 0;       ///< merges (= points flagged by a)
    std::size_t nearWall = 0;     ///< fluid points flagged by b
    std::size_t holesFilled = 0;  ///< interior points added by c
    std::size_t surfaceAdded = 0; ///< free-surface points added by d
};

template <int D> struct PointChanges {
    std::size_t firstAdded = 0; ///< cloud points [firstAdded, cloud.size()) were added by this call
    std::vector<bool> remove;   ///< cloud.size() entries: flagged for deletion (not removed yet)
    std::vector<std::uint32_t> merged; ///< the point each merge kept (moved, its fields averaged), in merge order
    PointManagementReport report;
};

/// Move fluid points that are outside the fluid side of a wall, or closer to it than 0.5 rMin h,
/// back to 0.5 rMin h inside (see above). Returns how many points were moved.
template <int D>
std::size_t keepInsideWalls(Cloud<D>& cloud, const std::vector<WallSurface<D>>& walls, double wallDistance);

/// Merge, flag near-wall points and fill holes and surface gaps (a-d above); `complex` was built on
/// `cloud` as it is now. Merged points are moved and their fields averaged in place; new points are
/// appended; flagged points stay until the caller removes them.
template <int D>
PointChanges<D> managePoints(Cloud<D>& cloud, const FluidComplex<D>& complex, const std::vector<WallSurface<D>>& walls,
                             const SpacingField<D>& spacing, const PointManagementSettings& settings);

extern template std::size_t keepInsideWalls<2>(Cloud<2>&, const std::vector<WallSurface<2>>&, double);
extern template std::size_t keepInsideWalls<3>(Cloud<3>&, const std::vector<WallSurface<3>>&, double);
extern template PointChanges<2> managePoints<2>(Cloud<2>&, const FluidComplex<2>&, const std::vector<WallSurface<2>>&,
                                                const SpacingField<2>&, const PointManagementSettings&);
extern template PointChanges<3> managePoints<3>(Cloud<3>&, const FluidComplex<3>&, const std::vector<WallSurface<3>>&,
                                                const SpacingField<3>&, const PointManagementSettings&);

} // namespace conflux
