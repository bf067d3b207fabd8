// SPDX-License-Identifier: GPL-3.0-or-later
// Shared helpers of the geometry tests: random points, dense boundary samples and the brute-force
// property checks every primitive goes through.
#pragma once

#include "geometry/Primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

namespace conflux::test {

template <int D> std::vector<Vec<D>> randomPoints(const AxisBox<D>& region, int n, unsigned seed = 12345) {
    std::mt19937 random(seed);
    std::vector<Vec<D>> points(n);
    for (Vec<D>& p : points)
        for (int i = 0; i < D; ++i)
            p[i] = std::uniform_real_distribution<double>(region.min[i], region.max[i])(random);
    return points;
}

template <int D> AxisBox<D> grown(const AxisBox<D>& b, double margin) {
    return {b.min.array() - margin, b.max.array() + margin};
}

/// Points every `spacing` (or closer) along the segment ab, ends included.
template <int D> void sampleSegment(const Vec<D>& a, const Vec<D>& b, double spacing, std::vector<Vec<D>>& out) {
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int i = 0; i <= n; ++i)
        out.push_back(a + (b - a) * (static_cast<double>(i) / n));
}

/// A grid over the parallelogram origin + s u + t v, s, t in [0, 1], at most `spacing` apart.
inline void sampleParallelogram(const Vec<3>& origin, const Vec<3>& u, const Vec<3>& v, double spacing,
                                std::vector<Vec<3>>& out) {
    const int nu = std::max(1, static_cast<int>(std::ceil(u.norm() / spacing)));
    const int nv = std::max(1, static_cast<int>(std::ceil(v.norm() / spacing)));
    for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j)
            out.push_back(origin + u * (static_cast<double>(i) / nu) + v * (static_cast<double>(j) / nv));
}

/// A nearly uniform set of points on a sphere (Fibonacci lattice).
inline std::vector<Vec<3>> sampleSphere(const Vec<3>& centre, double radius, int n) {
    std::vector<Vec<3>> out;
    const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
        const double z = 1 - 2 * (i + 0.5) / n;
        const double r = std::sqrt(1 - z * z);
        out.push_back(centre + radius * Vec<3>(r * std::cos(golden * i), r * std::sin(golden * i), z));
    }
    return out;
}

template <int D> double nearestSampleDistance(const std::vector<Vec<D>>& samples, const Vec<D>& x) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec<D>& s : samples)
        best = std::min(best, (s - x).squaredNorm());
    return std::sqrt(best);
}

/// The brute-force checks of a primitive at random points around it:
/// - the sign of signedDistance agrees with an independent inside test,
/// - |signedDistance| is the distance to the dense boundary samples, within their spacing
///   (and never more than it: the samples are on the boundary),
/// - closestPoint is on the boundary (|sdf| < 1e-12), at distance |sdf|, and no farther than any sample.
/// `coverage`: every boundary point is within this distance of a sample.
template <int D>
void expectExactDistances(const Shape<D>& shape, const std::vector<Vec<D>>& samples, double coverage,
                          const std::function<bool(const Vec<D>&)>& insideTruth, const std::vector<Vec<D>>& points) {
    for (const Vec<D>& x : points) {
        const double sdf = shape.signedDistance(x);
        const double brute = nearestSampleDistance(samples, x);
        EXPECT_LE(std::abs(sdf), brute + 1e-12) << "at " << x.transpose();
        EXPECT_GE(std::abs(sdf), brute - coverage) << "at " << x.transpose();
        if (std::abs(sdf) > 1e-9) {
            EXPECT_EQ(sdf < 0, insideTruth(x)) << "at " << x.transpose();
            EXPECT_EQ(shape.inside(x), insideTruth(x)) << "at " << x.transpose();
        }
        const Vec<D> c = shape.closestPoint(x);
        EXPECT_LT(std::abs(shape.signedDistance(c)), 1e-12) << "closest point of " << x.transpose();
        EXPECT_NEAR((c - x).norm(), std::abs(sdf), 1e-12) << "at " << x.transpose();
        EXPECT_LE((c - x).norm(), brute + 1e-12) << "at " << x.transpose();
    }
}

} // namespace conflux::test
