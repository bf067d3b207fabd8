// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include "geometry/Patches.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

TEST(HalfSpace, SignedDistanceIsTheProjectionOnTheNormalizedNormal) {
    const HalfSpace<2> h(Vec<2>(0, 0.7), Vec<2>(0, 3)); // normalised on input
    EXPECT_TRUE(h.normal(Vec<2>(5, 5)).isApprox(Vec<2>(0, 1)));
    EXPECT_NEAR(h.signedDistance(Vec<2>(4, 1.0)), 0.3, 1e-15);
    EXPECT_DOUBLE_EQ(h.signedDistance(Vec<2>(-2, 0.2)), -0.5);
    EXPECT_TRUE(h.inside(Vec<2>(100, 0.69)));
    EXPECT_FALSE(h.inside(Vec<2>(100, 0.71)));

    const HalfSpace<3> tilted(Vec<3>(1, 0, 0), Vec<3>(1, 1, 1));
    for (const Vec<3>& x : randomPoints<3>({Vec<3>::Constant(-2), Vec<3>::Constant(2)}, 100)) {
        EXPECT_NEAR(tilted.signedDistance(x), (x[0] + x[1] + x[2] - 1) / std::sqrt(3.0), 1e-14);
        const Vec<3> c = tilted.closestPoint(x);
        EXPECT_NEAR(tilted.signedDistance(c), 0.0, 1e-14);
        EXPECT_NEAR((x - c).norm(), std::abs(tilted.signedDistance(x)), 1e-14);
        EXPECT_TRUE(tilted.normal(x).isApprox(Vec<3>(1, 1, 1).normalized()));
    }
}

TEST(HalfSpace, RejectsZeroNormal) {
    EXPECT_THROW(HalfSpace<2>(Vec<2>(0, 0), Vec<2>(0, 0)), std::invalid_argument);
    EXPECT_THROW(HalfSpace<3>(Vec<3>(0, 0, 0), Vec<3>(0, 0, 0)), std::invalid_argument);
}

TEST(HalfSpace, BoundsAreInfiniteExceptAlongAnAxisAlignedNormal) {
    const HalfSpace<2> below(Vec<2>(0, 0.7), Vec<2>(0, 1));
    EXPECT_FALSE(below.bounds().finite());
    EXPECT_DOUBLE_EQ(below.bounds().max.y(), 0.7);
    EXPECT_EQ(below.bounds().min.y(), -std::numeric_limits<double>::infinity());
    EXPECT_EQ(below.bounds().max.x(), std::numeric_limits<double>::infinity());
    const HalfSpace<3> right(Vec<3>(0.2, 0, 0), Vec<3>(-1, 0, 0));
    EXPECT_DOUBLE_EQ(right.bounds().min.x(), 0.2);
    EXPECT_EQ(right.bounds().max.x(), std::numeric_limits<double>::infinity());
    const HalfSpace<3> tilted(Vec<3>(0, 0, 0), Vec<3>(1, 1, 0));
    EXPECT_TRUE((tilted.bounds().min.array() == -std::numeric_limits<double>::infinity()).all());
    EXPECT_TRUE((tilted.bounds().max.array() == std::numeric_limits<double>::infinity()).all());
}

TEST(HalfSpace, LineIsClippedToTheBoxIn2D) {
    const HalfSpace<2> h(Vec<2>(0.5, 0.5), Vec<2>(1, 1));
    BoundaryPieces<2> pieces;
    h.boundaryPieces({Vec<2>(0, 0), Vec<2>(1, 1)}, false, pieces);
    ASSERT_EQ(pieces.curves.size(), 1u);
    EXPECT_TRUE(pieces.corners.empty());
    const BoundaryCurve<2>& line = pieces.curves[0];
    EXPECT_FALSE(line.closed);
    // The diagonal x + y = 1 meets the unit square at (0, 1) and (1, 0).
    const Vec<2> a = line.point(0), b = line.point(1);
    EXPECT_NEAR((a - b).norm(), std::sqrt(2.0), 1e-14);
    EXPECT_NEAR(std::min((a - Vec<2>(1, 0)).norm(), (a - Vec<2>(0, 1)).norm()), 0.0, 1e-14);
    for (double t : {0.0, 0.3, 1.0}) {
        EXPECT_NEAR(h.signedDistance(line.point(t)), 0.0, 1e-14);
        EXPECT_TRUE(line.normal(t).isApprox(Vec<2>(1, 1).normalized()));
    }

    BoundaryPieces<2> flipped;
    h.boundaryPieces({Vec<2>(0, 0), Vec<2>(1, 1)}, true, flipped);
    ASSERT_EQ(flipped.curves.size(), 1u);
    EXPECT_TRUE(flipped.curves[0].normal(0.5).isApprox(-Vec<2>(1, 1).normalized()));
}

TEST(HalfSpace, BoundaryMissingTheBoxOrAnInfiniteBoxGivesNoPieces) {
    const HalfSpace<2> h(Vec<2>(0, 3), Vec<2>(0, 1));
    BoundaryPieces<2> pieces;
    h.boundaryPieces({Vec<2>(0, 0), Vec<2>(1, 1)}, false, pieces);
    EXPECT_TRUE(pieces.curves.empty());
    HalfSpace<2>(Vec<2>(0, 0.5), Vec<2>(0, 1)).boundaryPieces(AxisBox<2>::everything(), false, pieces);
    EXPECT_TRUE(pieces.curves.empty());
    BoundaryPieces<3> pieces3;
    HalfSpace<3>(Vec<3>(0, 0, 5), Vec<3>(1, 1, 1)).boundaryPieces({Vec<3>::Zero(), Vec<3>::Ones()}, false, pieces3);
    EXPECT_TRUE(pieces3.patches.empty());
}

TEST(HalfSpace, PlaneIsClippedToTheBoxIn3D) {
    const AxisBox<3> cube{Vec<3>::Zero(), Vec<3>::Ones()};
    // x + y + z = 1.5 cuts the unit cube in a regular hexagon of side sqrt(2)/2.
    const HalfSpace<3> h(Vec<3>(0.5, 0.5, 0.5), Vec<3>(1, 1, 1));
    BoundaryPieces<3> pieces;
    h.boundaryPieces(cube, false, pieces);
    ASSERT_EQ(pieces.patches.size(), 1u);
    const SurfacePatch& patch = *pieces.patches[0];
    EXPECT_NEAR(patch.area(), 3 * std::sqrt(3.0) / 4, 1e-12);
    EXPECT_TRUE(patch.seed().isApprox(Vec<3>(0.5, 0.5, 0.5)));
    EXPECT_TRUE(patch.normal(patch.seed()).isApprox(Vec<3>(1, 1, 1).normalized()));
    // Brute force: the in-cube points of the plane on a fine grid.
    std::vector<Vec<3>> samples;
    const int n = 200;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            const Vec<3> q(double(i) / n, double(j) / n, 1.5 - double(i) / n - double(j) / n);
            if (q.z() >= 0 && q.z() <= 1) samples.push_back(q);
        }
    for (const Vec<3>& x : randomPoints<3>(grown(cube, 1.0), 300)) {
        const Vec<3> p = patch.project(x);
        EXPECT_NEAR(h.signedDistance(p), 0.0, 1e-12);
        EXPECT_TRUE(grown(cube, 1e-12).contains(p)) << p.transpose();
        const double brute = nearestSampleDistance(samples, x);
        EXPECT_LE((p - x).norm(), brute + 1e-12);
        EXPECT_GE((p - x).norm(), brute - 2.0 / n);
    }

    // An axis-aligned plane: the clipped face is the cube's cross-section, area 1.
    BoundaryPieces<3> flat;
    HalfSpace<3>(Vec<3>(0, 0, 0.3), Vec<3>(0, 0, -2)).boundaryPieces(cube, true, flat);
    ASSERT_EQ(flat.patches.size(), 1u);
    EXPECT_NEAR(flat.patches[0]->area(), 1.0, 1e-12);
    EXPECT_TRUE(flat.patches[0]->normal(Vec<3>(0.5, 0.5, 0.3)).isApprox(Vec<3>(0, 0, 1))); // flipped
    EXPECT_TRUE(flat.patches[0]->project(Vec<3>(2, -1, 4)).isApprox(Vec<3>(1, 0, 0.3)));
}
