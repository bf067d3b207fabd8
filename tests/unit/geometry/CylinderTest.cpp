// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include <Eigen/Geometry>

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

namespace {

/// Side and caps of the cylinder, every `spacing` or closer.
std::vector<Vec<3>> cylinderSamples(const Cylinder& c, double spacing) {
    const Vec<3> axis = (c.point2() - c.point1()).normalized();
    const double length = (c.point2() - c.point1()).norm();
    const Vec<3> u = axis.unitOrthogonal(), v = axis.cross(u);
    std::vector<Vec<3>> s;
    const int nAngle = static_cast<int>(std::ceil(2 * std::numbers::pi * c.radius() / spacing));
    const int nAxial = static_cast<int>(std::ceil(length / spacing));
    for (int i = 0; i < nAngle; ++i) {
        const double a = 2 * std::numbers::pi * i / nAngle;
        const Vec<3> radial = std::cos(a) * u + std::sin(a) * v;
        for (int j = 0; j <= nAxial; ++j)
            s.push_back(c.point1() + length * j / nAxial * axis + c.radius() * radial);
        const int nRadial = static_cast<int>(std::ceil(c.radius() / spacing));
        for (int j = 0; j < nRadial; ++j) {
            const double rho = c.radius() * j / nRadial;
            s.push_back(c.point1() + rho * radial);
            s.push_back(c.point2() + rho * radial);
        }
    }
    return s;
}

bool insideCylinder(const Cylinder& c, const Vec<3>& x) {
    const Vec<3> d = c.point2() - c.point1();
    const double t = (x - c.point1()).dot(d) / d.squaredNorm();
    const Vec<3> foot = c.point1() + t * d;
    return t > 0 && t < 1 && (x - foot).norm() < c.radius();
}

} // namespace

TEST(Cylinder, SignedDistanceIsExactCappedCylinder) {
    const Cylinder c(Vec<3>(0, 0, 0), Vec<3>(0, 0, 2), 1);
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<3>(2, 0, 3)), std::sqrt(2.0)); // beyond the rim
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<3>(0, 0, 3)), 1.0);            // beyond a cap
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<3>(0, 3, 1)), 2.0);            // beside the side
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<3>(0.5, 0, 1)), -0.5);         // nearest the side
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<3>(0, 0, 0.2)), -0.2);         // nearest a cap
    EXPECT_DOUBLE_EQ(c.signedDistance(Vec<3>(0.6, 0.8, 2)), 0.0);        // on the rim
}

TEST(Cylinder, SignedDistanceMatchesBruteForceForAnyAxis) {
    const Cylinder c(Vec<3>(0.1, -0.2, 0.3), Vec<3>(0.8, 0.5, 1.2), 0.3);
    const double spacing = 0.005;
    expectExactDistances<3>(
        c, cylinderSamples(c, spacing), 2 * spacing, [&](const Vec<3>& x) { return insideCylinder(c, x); },
        randomPoints<3>(grown(c.bounds(), 0.4), 200));
}

TEST(Cylinder, NormalIsRadialOnTheSideAndAxialOnTheCaps) {
    const Cylinder c(Vec<3>(0, 0, 0), Vec<3>(0, 0, 2), 1);
    EXPECT_TRUE(c.normal(Vec<3>(0.9, 0, 1)).isApprox(Vec<3>(1, 0, 0)));
    EXPECT_TRUE(c.normal(Vec<3>(0, -3, 1.5)).isApprox(Vec<3>(0, -1, 0)));
    EXPECT_TRUE(c.normal(Vec<3>(0.1, 0, 0.05)).isApprox(Vec<3>(0, 0, -1)));
    EXPECT_TRUE(c.normal(Vec<3>(0, 0, 5)).isApprox(Vec<3>(0, 0, 1)));
    const Cylinder tilted(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1), 0.2);
    EXPECT_TRUE(tilted.normal(Vec<3>(2, 2, 2)).isApprox(Vec<3>(1, 1, 1).normalized()));
    const Vec<3> side = tilted.normal(Vec<3>(0.6, 0.5, 0.4));
    EXPECT_NEAR(side.dot(Vec<3>(1, 1, 1)), 0.0, 1e-14);
    EXPECT_TRUE(side.isApprox(Vec<3>(0.1, 0, -0.1).normalized()));
}

TEST(Cylinder, ClosestPointOnAxisIsOnTheNearerSurface) {
    const Cylinder c(Vec<3>(0, 0, 0), Vec<3>(0, 0, 10), 1);
    const Vec<3> onSide = c.closestPoint(Vec<3>(0, 0, 5));
    EXPECT_NEAR((onSide - Vec<3>(0, 0, 5)).norm(), 1.0, 1e-14);
    EXPECT_NEAR(c.signedDistance(onSide), 0.0, 1e-14);
    EXPECT_TRUE(c.closestPoint(Vec<3>(0, 0, 0.3)).isApprox(Vec<3>(0, 0, 0)));
}

TEST(Cylinder, BoundsAreTight) {
    const Cylinder c(Vec<3>(0, 0, 0), Vec<3>(0, 0, 2), 1);
    EXPECT_TRUE(c.bounds().min.isApprox(Vec<3>(-1, -1, 0)));
    EXPECT_TRUE(c.bounds().max.isApprox(Vec<3>(1, 1, 2)));
    const Cylinder tilted(Vec<3>(0.1, -0.2, 0.3), Vec<3>(0.8, 0.5, 1.2), 0.3);
    AxisBox<3> sampled;
    for (const Vec<3>& s : cylinderSamples(tilted, 0.002))
        sampled = sampled.unite({s, s});
    EXPECT_TRUE((tilted.bounds().min.array() <= sampled.min.array() + 1e-12).all());
    EXPECT_TRUE((tilted.bounds().max.array() >= sampled.max.array() - 1e-12).all());
    EXPECT_LT((tilted.bounds().min - sampled.min).norm(), 1e-3);
    EXPECT_LT((tilted.bounds().max - sampled.max).norm(), 1e-3);
}

TEST(Cylinder, RejectsCoincidentEndsAndNonPositiveRadius) {
    EXPECT_THROW(Cylinder(Vec<3>(1, 1, 1), Vec<3>(1, 1, 1), 1), std::invalid_argument);
    EXPECT_THROW(Cylinder(Vec<3>(0, 0, 0), Vec<3>(0, 0, 1), 0), std::invalid_argument);
}
