// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

namespace {

const Vec<2> holeCentre(0.5, 0.5);
const double holeRadius = 0.2;

/// The unit square with a circular hole: the fluid region around an obstacle.
Difference<2> squareWithHole() {
    return Difference<2>(
        {std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1)), std::make_shared<Sphere<2>>(holeCentre, holeRadius)});
}

bool inFluid(const Vec<2>& x) {
    return x.x() > 0 && x.x() < 1 && x.y() > 0 && x.y() < 1 && (x - holeCentre).norm() > holeRadius;
}

/// The square's edges and the hole's rim, densely.
std::vector<Vec<2>> squareWithHoleSamples(double spacing) {
    std::vector<Vec<2>> s;
    const Vec<2> v[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int i = 0; i < 4; ++i)
        sampleSegment<2>(v[i], v[(i + 1) % 4], spacing, s);
    const int n = static_cast<int>(std::ceil(2 * std::numbers::pi * holeRadius / spacing));
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n;
        s.push_back(holeCentre + holeRadius * Vec<2>(std::cos(a), std::sin(a)));
    }
    return s;
}

} // namespace

TEST(Csg, PrimitivesHeaderUsageBuildsATankWithAHole) {
    auto tank = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 0.7));
    auto hole = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.35), 0.1);
    Difference<2> fluid({tank, hole}); // the tank minus the hole
    double d = fluid.signedDistance(Vec<2>(0.5, 0.5));
    EXPECT_LT(d, 0);
    EXPECT_NEAR(d, -0.05, 1e-15);
    EXPECT_EQ(fluid.operands().size(), 2u);
    EXPECT_FALSE(fluid.subtracted(0));
    EXPECT_TRUE(fluid.subtracted(1));
}

TEST(Csg, DifferenceSignMatchesTheFluidRegion) {
    const Difference<2> fluid = squareWithHole();
    for (const Vec<2>& x : randomPoints<2>({Vec<2>(-0.5, -0.5), Vec<2>(1.5, 1.5)}, 1000)) {
        if (std::abs(fluid.signedDistance(x)) < 1e-9) continue;
        EXPECT_EQ(fluid.inside(x), inFluid(x)) << x.transpose();
    }
    EXPECT_DOUBLE_EQ(fluid.signedDistance(holeCentre), holeRadius);     // centre of the hole: outside
    EXPECT_NEAR(fluid.signedDistance(Vec<2>(0.5, 0.8)), -0.1, 1e-15);   // between hole and wall
    EXPECT_NEAR(fluid.signedDistance(Vec<2>(0.5, 0.95)), -0.05, 1e-15); // nearer the wall
}

TEST(Csg, NormalsOnTheHolePointTowardsItsCentre) {
    const Difference<2> fluid = squareWithHole();
    for (int i = 0; i < 36; ++i) {
        const double a = 2 * std::numbers::pi * i / 36;
        const Vec<2> radial(std::cos(a), std::sin(a));
        for (double r : {0.9 * holeRadius, holeRadius, 1.1 * holeRadius}) {
            const Vec<2> x = holeCentre + r * radial;
            EXPECT_TRUE(fluid.normal(x).isApprox(-radial, 1e-12)) << x.transpose();
        }
    }
    EXPECT_TRUE(fluid.normal(Vec<2>(0.5, 0.97)).isApprox(Vec<2>(0, 1))); // the wall's own normal
    EXPECT_TRUE(fluid.normal(Vec<2>(0.02, 0.5)).isApprox(Vec<2>(-1, 0)));
}

TEST(Csg, DifferenceClosestPointIsTheNearestBoundaryPoint) {
    const Difference<2> fluid = squareWithHole();
    const std::vector<Vec<2>> samples = squareWithHoleSamples(1e-3);
    for (const Vec<2>& x : randomPoints<2>({Vec<2>(0, 0), Vec<2>(1, 1)}, 400)) {
        const Vec<2> c = fluid.closestPoint(x);
        EXPECT_LT(std::abs(fluid.signedDistance(c)), 1e-12) << x.transpose();
        const double brute = nearestSampleDistance(samples, x);
        EXPECT_LE((c - x).norm(), brute + 1e-12) << x.transpose();
        EXPECT_GE((c - x).norm(), brute - 1e-3) << x.transpose();
    }
    // From inside the hole: the hole's rim.
    EXPECT_TRUE(fluid.closestPoint(Vec<2>(0.55, 0.5)).isApprox(Vec<2>(0.7, 0.5)));
}

TEST(Csg, BoundsOfDifferenceAreTheFirstOperands) {
    const Difference<2> fluid = squareWithHole();
    EXPECT_EQ(fluid.bounds().min, Vec<2>(0, 0));
    EXPECT_EQ(fluid.bounds().max, Vec<2>(1, 1));
}

TEST(Csg, UnionIsTheMinimumAndItsBoundsTheUnion) {
    const Union<3> u({std::make_shared<Sphere<3>>(Vec<3>(0, 0, 0), 1),
                      std::make_shared<Box<3>>(Vec<3>(0.5, -0.5, -0.5), Vec<3>(3, 0.5, 0.5))});
    EXPECT_DOUBLE_EQ(u.signedDistance(Vec<3>(-2, 0, 0)), 1.0);
    EXPECT_DOUBLE_EQ(u.signedDistance(Vec<3>(4, 0, 0)), 1.0);
    EXPECT_TRUE(u.inside(Vec<3>(2.5, 0, 0)));
    EXPECT_TRUE(u.inside(Vec<3>(0, 0.9, 0)));
    EXPECT_FALSE(u.inside(Vec<3>(2.5, 0.9, 0)));
    EXPECT_TRUE(u.normal(Vec<3>(3.2, 0, 0)).isApprox(Vec<3>(1, 0, 0)));
    EXPECT_TRUE(u.normal(Vec<3>(-1.2, 0, 0)).isApprox(Vec<3>(-1, 0, 0)));
    EXPECT_TRUE(u.bounds().min.isApprox(Vec<3>(-1, -1, -1)));
    EXPECT_TRUE(u.bounds().max.isApprox(Vec<3>(3, 1, 1)));
}

TEST(Csg, UnionClosestPointNearACrossingIsTheCrossing) {
    // Two overlapping circles cross at (0.5, +-sqrt(0.24)); from just below a crossing both
    // circles' nearest points are hidden inside the other circle.
    const Union<2> u({std::make_shared<Sphere<2>>(Vec<2>(0, 0), 0.7), std::make_shared<Sphere<2>>(Vec<2>(1, 0), 0.7)});
    const Vec<2> crossing(0.5, std::sqrt(0.24));
    const Vec<2> c = u.closestPoint(Vec<2>(0.5, 0.45));
    EXPECT_LT(std::abs(u.signedDistance(c)), 1e-9);
    EXPECT_LT((c - crossing).norm(), 1e-8);
    // Deep in the overlap, on the symmetry axis: still a point of the composite boundary.
    const Vec<2> deep = u.closestPoint(Vec<2>(0.5, 0));
    EXPECT_LT(std::abs(u.signedDistance(deep)), 1e-9);
}

TEST(Csg, UnionClosestPointLiesOnTheBoundaryEverywhere) {
    const Union<2> u({std::make_shared<Sphere<2>>(Vec<2>(0, 0), 0.7),
                      std::make_shared<Box<2>>(Vec<2>(0.2, -0.3), Vec<2>(1.5, 0.4)),
                      std::make_shared<Sphere<2>>(Vec<2>(1, 0.5), 0.4)});
    for (const Vec<2>& x : randomPoints<2>(grown(u.bounds(), 0.3), 500)) {
        const Vec<2> c = u.closestPoint(x);
        EXPECT_LT(std::abs(u.signedDistance(c)), 1e-9) << x.transpose();
        EXPECT_GE((c - x).norm(), std::abs(u.signedDistance(x)) - 1e-12) << x.transpose(); // sdf is a lower bound
    }
}

TEST(Csg, IntersectionIsTheMaximumAndItsBoundsTheIntersection) {
    // The damBreak water column: a tank cut by a free-surface plane.
    const Intersection<2> water({std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 2)),
                                 std::make_shared<HalfSpace<2>>(Vec<2>(0, 0.7), Vec<2>(0, 1))});
    EXPECT_NEAR(water.signedDistance(Vec<2>(0.5, 0.6)), -0.1, 1e-15);
    EXPECT_NEAR(water.signedDistance(Vec<2>(0.5, 1.0)), 0.3, 1e-15);
    EXPECT_TRUE(water.inside(Vec<2>(0.9, 0.1)));
    EXPECT_FALSE(water.inside(Vec<2>(0.9, 0.8)));
    EXPECT_TRUE(water.normal(Vec<2>(0.5, 0.65)).isApprox(Vec<2>(0, 1)));
    EXPECT_TRUE(water.normal(Vec<2>(0.98, 0.3)).isApprox(Vec<2>(1, 0)));
    EXPECT_TRUE(water.closestPoint(Vec<2>(0.5, 0.65)).isApprox(Vec<2>(0.5, 0.7)));
    EXPECT_TRUE(water.closestPoint(Vec<2>(0.5, 1.5)).isApprox(Vec<2>(0.5, 0.7)));
    // An outside point above the tank's top-right corner: nearest the column's corner.
    EXPECT_TRUE(water.closestPoint(Vec<2>(1.5, 1.5)).isApprox(Vec<2>(1, 0.7)));
    EXPECT_EQ(water.bounds().min, Vec<2>(0, 0));
    EXPECT_EQ(water.bounds().max, Vec<2>(1, 0.7));
}

TEST(Csg, NestedCombinationsCompose) {
    // (box minus sphere) united with a small sphere inside the hole.
    auto box = std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    auto hole = std::make_shared<Sphere<3>>(Vec<3>(0.5, 0.5, 0.5), 0.3);
    auto core = std::make_shared<Sphere<3>>(Vec<3>(0.5, 0.5, 0.5), 0.1);
    const Union<3> s({std::make_shared<Difference<3>>(std::vector<Csg<3>::Operand>{box, hole}), core});
    EXPECT_TRUE(s.inside(Vec<3>(0.5, 0.5, 0.5)));
    EXPECT_FALSE(s.inside(Vec<3>(0.5, 0.5, 0.7)));
    EXPECT_TRUE(s.inside(Vec<3>(0.5, 0.5, 0.9)));
    EXPECT_NEAR(s.signedDistance(Vec<3>(0.5, 0.5, 0.7)), 0.1, 1e-15);
    // Between the core and the hole's rim, nearer the rim: the hole's normal, pointing inwards.
    EXPECT_TRUE(s.normal(Vec<3>(0.5, 0.5, 0.75)).isApprox(Vec<3>(0, 0, -1)));
    EXPECT_TRUE(s.normal(Vec<3>(0.5, 0.5, 0.65)).isApprox(Vec<3>(0, 0, 1)));
}

TEST(Csg, RejectsTooFewOperands) {
    EXPECT_THROW(Union<2>({}), std::invalid_argument);
    EXPECT_THROW(Intersection<3>({}), std::invalid_argument);
    EXPECT_THROW(Difference<2>({std::make_shared<Sphere<2>>(Vec<2>(0, 0), 1)}), std::invalid_argument);
    EXPECT_THROW(Union<2>({nullptr}), std::invalid_argument);
    EXPECT_NO_THROW(Union<2>({std::make_shared<Sphere<2>>(Vec<2>(0, 0), 1)}));
}
