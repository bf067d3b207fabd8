// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

namespace {

std::vector<Vec<2>> rectangleSamples(const Box<2>& b, double spacing) {
    std::vector<Vec<2>> s;
    const Vec<2> v[4] = {b.min(), {b.max().x(), b.min().y()}, b.max(), {b.min().x(), b.max().y()}};
    for (int i = 0; i < 4; ++i)
        sampleSegment<2>(v[i], v[(i + 1) % 4], spacing, s);
    return s;
}

std::vector<Vec<3>> boxSamples(const Box<3>& b, double spacing) {
    std::vector<Vec<3>> s;
    const Vec<3> size = b.max() - b.min();
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        Vec<3> u = Vec<3>::Zero(), v = Vec<3>::Zero();
        u[i] = size[i];
        v[j] = size[j];
        for (int side = 0; side < 2; ++side) {
            Vec<3> origin = b.min();
            origin[k] += side * size[k];
            sampleParallelogram(origin, u, v, spacing, s);
        }
    }
    return s;
}

template <int D> bool strictlyInside(const Box<D>& b, const Vec<D>& x) {
    return (x.array() > b.min().array()).all() && (x.array() < b.max().array()).all();
}

} // namespace

TEST(Box, SignedDistanceIsExactOutsideCorners) {
    const Box<2> r(Vec<2>(0, 0), Vec<2>(1, 2));
    EXPECT_DOUBLE_EQ(r.signedDistance(Vec<2>(2, 3)), std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(r.signedDistance(Vec<2>(-3, -4)), 5.0);
    EXPECT_DOUBLE_EQ(r.signedDistance(Vec<2>(0.5, -3)), 3.0);
    EXPECT_DOUBLE_EQ(r.signedDistance(Vec<2>(0.5, 1)), -0.5);
    EXPECT_DOUBLE_EQ(r.signedDistance(Vec<2>(0.9, 1)), -0.1);
    EXPECT_DOUBLE_EQ(r.signedDistance(Vec<2>(1, 1)), 0.0);

    const Box<3> b(Vec<3>(0, 0, 0), Vec<3>(1, 2, 3));
    EXPECT_DOUBLE_EQ(b.signedDistance(Vec<3>(2, 3, 4)), std::sqrt(3.0));
    EXPECT_DOUBLE_EQ(b.signedDistance(Vec<3>(2, 3, 1)), std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(b.signedDistance(Vec<3>(0.5, 1, 1.5)), -0.5);
}

TEST(Box, SignedDistanceMatchesBruteForceIn2D) {
    const Box<2> r(Vec<2>(-0.3, 0.1), Vec<2>(0.7, 0.6));
    const double spacing = 1e-3;
    expectExactDistances<2>(
        r, rectangleSamples(r, spacing), spacing, [&](const Vec<2>& x) { return strictlyInside(r, x); },
        randomPoints<2>(grown(r.bounds(), 0.5), 400));
}

TEST(Box, SignedDistanceMatchesBruteForceIn3D) {
    const Box<3> b(Vec<3>(-0.3, 0.1, 0.2), Vec<3>(0.7, 0.6, 1.0));
    const double spacing = 0.01;
    expectExactDistances<3>(
        b, boxSamples(b, spacing), spacing, [&](const Vec<3>& x) { return strictlyInside(b, x); },
        randomPoints<3>(grown(b.bounds(), 0.5), 300));
}

TEST(Box, InsideIsStrictlyWithinTheFaces) {
    const Box<3> b(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    EXPECT_TRUE(b.inside(Vec<3>(0.5, 0.5, 0.5)));
    EXPECT_TRUE(b.inside(Vec<3>(1e-9, 0.5, 0.999)));
    EXPECT_FALSE(b.inside(Vec<3>(1, 0.5, 0.5))); // on a face: not inside
    EXPECT_FALSE(b.inside(Vec<3>(1.1, 0.5, 0.5)));
    EXPECT_FALSE(b.inside(Vec<3>(-0.1, -0.1, -0.1)));
}

TEST(Box, ClosestPointOfInteriorPointIsOnNearestFace) {
    const Box<2> r(Vec<2>(0, 0), Vec<2>(2, 1));
    EXPECT_TRUE(r.closestPoint(Vec<2>(0.5, 0.8)).isApprox(Vec<2>(0.5, 1)));
    EXPECT_TRUE(r.closestPoint(Vec<2>(0.1, 0.5)).isApprox(Vec<2>(0, 0.5)));
    EXPECT_TRUE(r.closestPoint(Vec<2>(3, 3)).isApprox(Vec<2>(2, 1)));
}

TEST(Box, NormalIsOfTheFaceWithLargestSignedDistance) {
    const Box<2> r(Vec<2>(0, 0), Vec<2>(2, 1));
    EXPECT_EQ(r.normal(Vec<2>(1.9, 0.5)), Vec<2>(1, 0));
    EXPECT_EQ(r.normal(Vec<2>(0.1, 0.5)), Vec<2>(-1, 0));
    EXPECT_EQ(r.normal(Vec<2>(1.0, 0.05)), Vec<2>(0, -1));
    EXPECT_EQ(r.normal(Vec<2>(1.0, 1.5)), Vec<2>(0, 1));
    // Beyond a corner: the face x is farther out of decides.
    EXPECT_EQ(r.normal(Vec<2>(2.5, 1.1)), Vec<2>(1, 0));
    EXPECT_EQ(r.normal(Vec<2>(2.1, 1.5)), Vec<2>(0, 1));

    const Box<3> b(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    EXPECT_EQ(b.normal(Vec<3>(0.5, 0.5, 0.9)), Vec<3>(0, 0, 1));
    EXPECT_EQ(b.normal(Vec<3>(0.5, -0.2, 1.1)), Vec<3>(0, -1, 0));
    EXPECT_EQ(b.normal(Vec<3>(0.5, 0.5, -3)), Vec<3>(0, 0, -1));
}

TEST(Box, NormalsAreOutwardAtRandomPoints) {
    const Box<3> b(Vec<3>(0, 0, 0), Vec<3>(1, 2, 3));
    for (const Vec<3>& x : randomPoints<3>(grown(b.bounds(), 0.5), 200)) {
        const Vec<3> n = b.normal(x);
        EXPECT_DOUBLE_EQ(n.norm(), 1.0);
        // A small step along the normal from the boundary point leaves the box.
        const Vec<3> c = b.closestPoint(x);
        EXPECT_GT(b.signedDistance(c + 1e-6 * n), 0) << x.transpose();
    }
}

TEST(Box, BoundsAreTheBox) {
    const Box<3> b(Vec<3>(0, -1, 2), Vec<3>(1, 2, 3));
    EXPECT_EQ(b.bounds().min, Vec<3>(0, -1, 2));
    EXPECT_EQ(b.bounds().max, Vec<3>(1, 2, 3));
}

TEST(Box, RejectsMaxNotAboveMin) {
    EXPECT_THROW(Box<2>(Vec<2>(0, 0), Vec<2>(1, 0)), std::invalid_argument);
    EXPECT_THROW(Box<3>(Vec<3>(0, 0, 0), Vec<3>(1, 1, -1)), std::invalid_argument);
    EXPECT_THROW(Box<2>(Vec<2>(0, 0), Vec<2>(1, std::numeric_limits<double>::infinity())), std::invalid_argument);
}
