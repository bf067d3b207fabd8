// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

namespace {

/// An L: the square [0, 2]^2 without its upper right quarter (concave at (1, 1)).
std::vector<Vec<2>> lShape() {
    return {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
}

bool insideL(const Vec<2>& x) {
    return (x.x() > 0 && x.x() < 2 && x.y() > 0 && x.y() < 1) || (x.x() > 0 && x.x() < 1 && x.y() > 0 && x.y() < 2);
}

std::vector<Vec<2>> edgeSamples(const std::vector<Vec<2>>& points, double spacing) {
    std::vector<Vec<2>> s;
    for (std::size_t i = 0; i < points.size(); ++i)
        sampleSegment<2>(points[i], points[(i + 1) % points.size()], spacing, s);
    return s;
}

} // namespace

TEST(Polygon, SignedDistanceMatchesBruteForceForAConcavePolygon) {
    const Polygon p(lShape());
    const double spacing = 1e-3;
    expectExactDistances<2>(p, edgeSamples(lShape(), spacing), spacing, insideL,
                            randomPoints<2>({Vec<2>(-1, -1), Vec<2>(3, 3)}, 400));
    EXPECT_DOUBLE_EQ(p.signedDistance(Vec<2>(1.5, 1.5)), 0.5);
    EXPECT_DOUBLE_EQ(p.signedDistance(Vec<2>(3, 2)), std::sqrt(2.0));
    EXPECT_DOUBLE_EQ(p.signedDistance(Vec<2>(0.5, 1.5)), -0.5);
}

TEST(Polygon, ClockwiseInputIsStoredCounterClockwise) {
    std::vector<Vec<2>> clockwise = lShape();
    std::reverse(clockwise.begin(), clockwise.end());
    const Polygon p(clockwise), q(lShape());
    EXPECT_DOUBLE_EQ(p.area(), 3.0);
    double twiceArea = 0;
    for (std::size_t i = 0; i < p.points().size(); ++i) {
        const Vec<2>& a = p.points()[i];
        const Vec<2>& b = p.points()[(i + 1) % p.points().size()];
        twiceArea += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_DOUBLE_EQ(twiceArea, 6.0);
    for (const Vec<2>& x : randomPoints<2>({Vec<2>(-1, -1), Vec<2>(3, 3)}, 100)) {
        EXPECT_DOUBLE_EQ(p.signedDistance(x), q.signedDistance(x));
        EXPECT_TRUE(p.normal(x).isApprox(q.normal(x)));
    }
}

TEST(Polygon, NormalIsTheNearestEdgesOutwardNormal) {
    const Polygon p(lShape());
    EXPECT_TRUE(p.normal(Vec<2>(1.9, 0.5)).isApprox(Vec<2>(1, 0)));
    EXPECT_TRUE(p.normal(Vec<2>(0.5, -0.5)).isApprox(Vec<2>(0, -1)));
    EXPECT_TRUE(p.normal(Vec<2>(1.5, 1.2)).isApprox(Vec<2>(0, 1))); // in the notch, above the lower arm
    EXPECT_TRUE(p.normal(Vec<2>(1.2, 1.5)).isApprox(Vec<2>(1, 0))); // in the notch, beside the upper arm
    EXPECT_TRUE(p.normal(Vec<2>(-0.5, 1.5)).isApprox(Vec<2>(-1, 0)));
    // Beyond a convex vertex: the edge whose line x is farther out of decides.
    EXPECT_TRUE(p.normal(Vec<2>(2.5, -0.1)).isApprox(Vec<2>(1, 0)));
}

TEST(Polygon, ClosingVertexMayBeRepeated) {
    std::vector<Vec<2>> closed = lShape();
    closed.push_back(closed.front());
    const Polygon p(closed);
    EXPECT_EQ(p.points().size(), 6u);
    EXPECT_DOUBLE_EQ(p.area(), 3.0);
}

TEST(Polygon, BoundsAreThoseOfTheVertices) {
    const Polygon p({{0, -1}, {3, 0}, {1, 2}});
    EXPECT_EQ(p.bounds().min, Vec<2>(0, -1));
    EXPECT_EQ(p.bounds().max, Vec<2>(3, 2));
}

TEST(Polygon, RejectsFewerThanThreePoints) {
    EXPECT_THROW(Polygon({{0, 0}, {1, 0}}), std::invalid_argument);
    EXPECT_THROW(Polygon({{0, 0}, {1, 0}, {0, 0}}), std::invalid_argument); // closing repeat leaves 2
}

TEST(Polygon, RejectsZeroArea) {
    EXPECT_THROW(Polygon({{0, 0}, {1, 1}, {2, 2}}), std::invalid_argument);
}

TEST(Polygon, RejectsSelfIntersectionAndRepeatedVertices) {
    EXPECT_THROW(Polygon({{0, 0}, {2, 2}, {2, 0}, {0, 1}}), std::invalid_argument);         // bow tie
    EXPECT_THROW(Polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}), std::invalid_argument);         // repeated vertex
    EXPECT_THROW(Polygon({{0, 0}, {2, 0}, {1, 0}, {1, 1}, {0, 1}}), std::invalid_argument); // folds back on itself
    EXPECT_THROW(Polygon({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}), std::invalid_argument); // vertex on an edge
    try {
        Polygon({{0, 0}, {2, 2}, {2, 0}, {0, 1}});
        ADD_FAILURE() << "a bow tie was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("simple polygon"), std::string::npos) << e.what();
    }
}
