// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

TEST(Sphere, SignedDistanceIsDistanceToCentreMinusRadius) {
    const Sphere<2> c(Vec<2>(1, 2), 0.5);
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<2>(1, 2)), -0.5);
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<2>(4, 6)), 4.5);
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<2>(1.5, 2)), 0.0);
    const Sphere<3> s(Vec<3>(0, 0, 1), 2);
    EXPECT_DOUBLE_EQ(s.signedDistance(Vec<3>(2, 3, 7)), 5.0);
    EXPECT_DOUBLE_EQ(s.signedDistance(Vec<3>(0, 1, 1)), -1.0);
}

TEST(Sphere, SignedDistanceMatchesBruteForceIn2D) {
    const Sphere<2> c(Vec<2>(0.2, -0.1), 0.4);
    std::vector<Vec<2>> samples;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double a = 2 * std::numbers::pi * i / n;
        samples.push_back(c.centre() + c.radius() * Vec<2>(std::cos(a), std::sin(a)));
    }
    expectExactDistances<2>(
        c, samples, 2 * std::numbers::pi * c.radius() / n,
        [&](const Vec<2>& x) { return (x - c.centre()).norm() < c.radius(); },
        randomPoints<2>(grown(c.bounds(), 0.5), 400));
}

TEST(Sphere, SignedDistanceMatchesBruteForceIn3D) {
    const Sphere<3> s(Vec<3>(0.2, -0.1, 0.3), 0.4);
    const int n = 40000;
    // The Fibonacci lattice's points are about sqrt(4 pi / n) r apart.
    const double coverage = 2 * std::sqrt(4 * std::numbers::pi / n) * s.radius();
    expectExactDistances<3>(
        s, sampleSphere(s.centre(), s.radius(), n), coverage,
        [&](const Vec<3>& x) { return (x - s.centre()).norm() < s.radius(); },
        randomPoints<3>(grown(s.bounds(), 0.5), 200));
}

TEST(Sphere, NormalIsRadial) {
    const Sphere<3> s(Vec<3>(1, 1, 1), 0.5);
    for (const Vec<3>& x : randomPoints<3>(grown(s.bounds(), 1.0), 100)) {
        const Vec<3> expected = (x - s.centre()).normalized();
        EXPECT_TRUE(s.normal(x).isApprox(expected, 1e-14));
        EXPECT_TRUE(s.closestPoint(x).isApprox(s.centre() + s.radius() * expected, 1e-14));
    }
    const Sphere<2> c(Vec<2>(0, 0), 1);
    EXPECT_TRUE(c.normal(Vec<2>(0, -3)).isApprox(Vec<2>(0, -1)));
}

TEST(Sphere, CentreHasAWellDefinedClosestPointAndNormal) {
    const Sphere<2> c(Vec<2>(1, 2), 0.5);
    EXPECT_NEAR(c.signedDistance(c.closestPoint(c.centre())), 0.0, 1e-15);
    EXPECT_DOUBLE_EQ(c.normal(c.centre()).norm(), 1.0);
}

TEST(Sphere, BoundsAreTheCentreGrownByTheRadius) {
    const Sphere<3> s(Vec<3>(1, 2, 3), 0.5);
    EXPECT_TRUE(s.bounds().min.isApprox(Vec<3>(0.5, 1.5, 2.5)));
    EXPECT_TRUE(s.bounds().max.isApprox(Vec<3>(1.5, 2.5, 3.5)));
}

TEST(Sphere, RejectsNonPositiveRadius) {
    EXPECT_THROW(Sphere<2>(Vec<2>(0, 0), 0), std::invalid_argument);
    EXPECT_THROW(Sphere<3>(Vec<3>(0, 0, 0), -1), std::invalid_argument);
}
