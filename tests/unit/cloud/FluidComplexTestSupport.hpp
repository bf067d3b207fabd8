// SPDX-License-Identifier: GPL-3.0-or-later
// Clouds shared by the fluid-complex and volume tests: a tank partly filled with water (2D and 3D),
// a disk and a ball of free fluid, extra dry wall points above the water, and random jitter.
#pragma once

#include "cloud/FluidComplex.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace conflux::test {

constexpr double spacingRatio = 0.37; ///< the generator's default Δx / h

template <int D> Cloud<D> generateQuietly(const PointCloudSpec<D>& spec) {
    const bool quiet = Log::quiet();
    Log::setQuiet(true);
    Cloud<D> c = generatePointCloud(spec);
    Log::setQuiet(quiet);
    return c;
}

/// Water of depth 0.7 in a unit tank (walls on the bottom and the sides, free surface on top); spacing dx.
/// The wall points are the generated fluid-boundary points on the tank's walls, made wall points by
/// hand, so the cloud has wall points only where the water touches the walls (dry ones: addDryWalls).
template <int D> Cloud<D> tankCloud(double dx) {
    Vec<D> top = Vec<D>::Ones();
    top[D - 1] = 0.7;
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), top);
    spec.spacing = SpacingField<D>(dx / spacingRatio);
    Cloud<D> c = generateQuietly(spec);
    c.wallPatches() = {"tank"};
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<D>& x = c.positions()[i];
        bool onWall = x[D - 1] < 1e-12;
        for (int k = 0; k < D - 1; ++k)
            onWall = onWall || x[k] < 1e-12 || x[k] > 1 - 1e-12;
        if (!onWall) continue;
        c.kinds()[i] = PointKind::wall;
        c.patch()[i] = 0;
    }
    return c;
}

/// Remove the interior points closer than `fraction` dx to the faces of the unit tank. The 3D
/// generator places a few interior points within 0.2 dx of a wall face (between wall points up to
/// ~1.5 dx apart); their Delaunay simplices against the wall are flat slivers whose circumradius
/// exceeds alpha_FS h, so the complex has a thin hole there (a false free-surface point).
template <int D> void removeInteriorNearTankWalls(Cloud<D>& c, double dx, double fraction = 0.5) {
    std::vector<bool> near(c.size(), false);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] != PointKind::interior) continue;
        const Vec<D>& x = c.positions()[i];
        double d = std::min(x[D - 1], 0.7 - x[D - 1]);
        for (int k = 0; k < D - 1; ++k)
            d = std::min({d, x[k], 1 - x[k]});
        near[i] = d < fraction * dx;
    }
    c.remove(near);
}

/// A disk (2D) / ball (3D) of radius 1 at the origin, all free surface; spacing dx.
template <int D> Cloud<D> ballCloud(double dx) {
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Sphere<D>>(Vec<D>::Zero(), 1.0);
    spec.spacing = SpacingField<D>(dx / spacingRatio);
    return generateQuietly(spec);
}

/// Dry wall points on the side walls x = 0 and x = 1 of the 2D tank, every dx from 0.7 + dx to 1.
inline void addDryWalls(Cloud<2>& c, double dx) {
    const double h = dx / spacingRatio;
    for (int k = 1; 0.7 + k * dx <= 1 + 1e-12; ++k) {
        c.add(Vec<2>(0, 0.7 + k * dx), PointKind::wall, Vec<2>(-1, 0), h, c.nextId(), 0);
        c.add(Vec<2>(1, 0.7 + k * dx), PointKind::wall, Vec<2>(1, 0), h, c.nextId(), 0);
    }
}

/// Move the points of the given kind by a uniform random offset of at most `amplitude` per component.
template <int D> void jitter(Cloud<D>& c, PointKind kind, double amplitude, std::uint64_t seed = 3) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] != kind) continue;
        for (int k = 0; k < D; ++k)
            c.positions()[i][k] += amplitude * u(rng);
    }
}

/// The disk of ballCloud<2>(dx) with interior and free-surface points jittered by `amplitude` (the two
/// kinds with their own random streams, as validation-data.md §H.3's jittered-disk checks).
inline Cloud<2> jitteredDisk(double dx, double amplitude) {
    Cloud<2> c = ballCloud<2>(dx);
    jitter(c, PointKind::interior, amplitude);
    jitter(c, PointKind::freeSurface, amplitude, 5);
    return c;
}

/// Angle between two vectors in degrees.
template <int D> double angleDegrees(const Vec<D>& a, const Vec<D>& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / std::numbers::pi;
}

} // namespace conflux::test
