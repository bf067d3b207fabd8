// SPDX-License-Identifier: GPL-3.0-or-later
// PointGenerator: the initial point cloud of a case — boundary points first (corners, curves, and in
// 3D surface patches: the fluid's boundary, then the dry rest of every wall), then the interior by the
// advancing front of Slak & Kosec (METHOD.md §8).
//
// Usage (system/pointCloudDict; -printDict pointCloudDict shows every key):
//     dimension     2;
//     spacing       { h 0.005; }                  // the smoothing length h(x), see SpacingField.hpp
//     spacingRatio  0.37;                         // point spacing / h
//     fluid         { type box; min (0 0); max (0.05715 0.1143); }
//     walls
//     (
//         { name tank; shape { type box; min (0 0); max (0.28575 0.2286); } fluidSide inside; wallPoints whole; }
//     );
//
//     PointCloudSpec<2> spec = readPointCloudSpec<2>(dict);
//     Cloud<2> cloud = generatePointCloud(spec);
//
// Notes: a fluid-boundary point that lies on a wall's boundary becomes a `wall` point (patch = the
// wall's index), every other fluid-boundary point a `freeSurface` point. Boundary normals are the
// fluid's outward unit normals; at corners and edges the normalised sum of the meeting pieces'
// normals. With `wallPoints whole` (the default) the dry rest of the wall's boundary is discretised
// too (METHOD.md §7.6: the solver activates wall points as the fluid reaches them): `wall` points at
// the local spacing, every corner of the wall included, with the normal pointing out of the fluid
// side (the shape's outward normal for fluidSide inside, its negation for outside). An unbounded wall
// (a half-space) is clipped to the bounding box of the fluid and the bounded walls, enlarged by 3 h.
// `wallPoints wetted` places wall points only where the fluid touches the wall. Dry wall points lie
// outside the fluid: they keep interior points at a distance but do not seed the interior fill.
// A thin wall (`fluidSide both`, an open surface such as a plate from an STL file) gets wall points on its whole
// surface, each twice: one 1e-3 Δx off either side, the normal pointing from that side into the wall; the
// fluid's own boundary points there give way to them. The interior fill does not reach across it (a
// candidate whose segment from its parent passes through the wall is rejected, as is one within Δx/2 of it).
// Every accepted point is at least ζ·Δx(parent) from all others (ζ = 1 − 1e-10), with
// Δx = spacingRatio·h(x). The result is deterministic for a given seed. Points are sorted along a
// Morton curve, so neighbours in space are near in memory.
#pragma once

#include "cloud/Cloud.hpp"
#include "geometry/SpacingField.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

/// Which part of a wall's boundary gets wall points (spelt as in the dictionary).
enum class WallPoints { whole, wetted };

template <int D>
struct WallSurface {
    std::string name;
    std::shared_ptr<const Shape<D>> shape;
    bool fluidInside = true; ///< true: a container (the fluid is inside the shape); false: a solid body
    SourceLocation where;
    WallPoints points = WallPoints::whole; ///< whole: the entire boundary; wetted: where the fluid touches it
    bool twoSided = false; ///< an open surface (a plate) with fluid on either side: a thin wall (fluidInside false)
};

template <int D>
struct PointCloudSpec {
    std::shared_ptr<const Shape<D>> fluid;
    std::vector<WallSurface<D>> walls;
    SpacingField<D> spacing{1.0};
    double spacingRatio = 0.37; ///< point spacing Δx / h
    int candidates = 15;        ///< candidates per expanded point (2D; ≈ 4–5× more in 3D)
    std::uint64_t seed = 1;
    SourceLocation fluidWhere; ///< for error messages
    double maxPoints = 2e7;      ///< the most fluid points the spacing may ask for (estimatedFluidPoints)
    SourceLocation spacingWhere;
};

/// About how many fluid points the spacing asks for: ∫ dV / (spacingRatio h(x))^D over the fluid, sampled on
/// a 48^D grid of its bounds (within a factor of about 1.5 for the generator's packing; wall points not
/// counted). pointCloudGenerate stops with an InputError at `spacing` beyond maxPoints.
template <int D>
double estimatedFluidPoints(const PointCloudSpec<D>& spec);

/// The declared keys of system/pointCloudDict in D dimensions (dimension itself included).
template <int D>
const Keys& pointCloudDictKeys();

/// Check `dict` against pointCloudDictKeys<D>() and build the specification (InputError on bad input).
template <int D>
PointCloudSpec<D> readPointCloudSpec(const Dictionary& dict);

/// Generate the cloud. InputError (at the fluid's dictionary) when the fluid region is empty or
/// unbounded, or when it is not on the fluid side of every wall.
template <int D>
Cloud<D> generatePointCloud(const PointCloudSpec<D>& spec);

extern template const Keys& pointCloudDictKeys<2>();
extern template const Keys& pointCloudDictKeys<3>();
extern template PointCloudSpec<2> readPointCloudSpec<2>(const Dictionary&);
extern template PointCloudSpec<3> readPointCloudSpec<3>(const Dictionary&);
extern template Cloud<2> generatePointCloud<2>(const PointCloudSpec<2>&);
extern template Cloud<3> generatePointCloud<3>(const PointCloudSpec<3>&);

} // namespace conflux
