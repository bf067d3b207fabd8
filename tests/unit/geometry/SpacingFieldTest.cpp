// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

#include "geometry/SpacingField.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

namespace {

/// h = 0.01 with a zone of h = 0.005 inside a circle of radius 0.1 at (0.5, 0.5), blending over 0.05.
SpacingField<2> refinedCircle(double transition = 0.05) {
    return SpacingField<2>(0.01, {{std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.1), 0.005, transition}});
}

/// h along the ray from the zone's centre at distance r.
double alongRay(const SpacingField<2>& h, double r) {
    return h(Vec<2>(0.5 + r, 0.5));
}

} // namespace

TEST(SpacingField, UniformWithoutZones) {
    const SpacingField<3> h(0.02);
    EXPECT_DOUBLE_EQ(h(Vec<3>(1, 2, 3)), 0.02);
    EXPECT_DOUBLE_EQ(h.minimum(), 0.02);
    EXPECT_DOUBLE_EQ(h.maximum(), 0.02);
    EXPECT_DOUBLE_EQ(h.base(), 0.02);
}

TEST(SpacingField, IsTheZoneValueInsideAndTheBaseBeyondTheTransition) {
    const SpacingField<2> h = refinedCircle();
    EXPECT_DOUBLE_EQ(alongRay(h, 0.0), 0.005);
    EXPECT_DOUBLE_EQ(alongRay(h, 0.099), 0.005);
    EXPECT_DOUBLE_EQ(alongRay(h, 0.1), 0.005);
    EXPECT_DOUBLE_EQ(alongRay(h, 0.15), 0.01);
    EXPECT_DOUBLE_EQ(alongRay(h, 0.3), 0.01);
    EXPECT_DOUBLE_EQ(h(Vec<2>(5, 5)), 0.01);
}

TEST(SpacingField, BlendsWithSmoothstepOverTheTransition) {
    const SpacingField<2> h = refinedCircle();
    for (double t : {0.1, 0.25, 0.5, 0.75, 0.9}) {
        const double s = 3 * t * t - 2 * t * t * t;
        EXPECT_NEAR(alongRay(h, 0.1 + 0.05 * t), 0.005 + 0.005 * s, 1e-15) << "t " << t;
    }
    // Monotone from the zone's edge outwards.
    double previous = alongRay(h, 0.1);
    for (double r = 0.1; r <= 0.16; r += 0.001) {
        EXPECT_GE(alongRay(h, r), previous - 1e-16);
        previous = alongRay(h, r);
    }
}

TEST(SpacingField, IsContinuouslyDifferentiableAtBothEndsOfTheTransition) {
    const SpacingField<2> h = refinedCircle();
    const double e = 1e-6;
    for (double edge : {0.1, 0.15}) {
        const double left = (alongRay(h, edge) - alongRay(h, edge - e)) / e;
        const double right = (alongRay(h, edge + e) - alongRay(h, edge)) / e;
        // The slope is 0 on both sides (smoothstep has zero end slopes); a jump in slope would
        // show as O(1) here, the smoothstep's curvature only as O(e).
        EXPECT_NEAR(left, 0.0, 1e-3) << "edge " << edge;
        EXPECT_NEAR(right, 0.0, 1e-3) << "edge " << edge;
        EXPECT_NEAR(left, right, 1e-3) << "edge " << edge;
    }
    // Mid-transition the slope is the largest, 1.5 (h_base - h_zone) / transition.
    const double mid = (alongRay(h, 0.125 + e) - alongRay(h, 0.125 - e)) / (2 * e);
    EXPECT_NEAR(mid, 1.5 * 0.005 / 0.05, 1e-6);
}

TEST(SpacingField, SharpZoneJumpsAtItsBoundary) {
    const SpacingField<2> h = refinedCircle(0.0);
    EXPECT_DOUBLE_EQ(alongRay(h, 0.1), 0.005);
    EXPECT_DOUBLE_EQ(alongRay(h, 0.1 + 1e-9), 0.01);
}

TEST(SpacingField, TakesTheMinimumOverZonesAndRefinesOnly) {
    const SpacingField<2> h(0.01, {{std::make_shared<Sphere<2>>(Vec<2>(0, 0), 1), 0.004, 0.5},
                                   {std::make_shared<Box<2>>(Vec<2>(0.5, -0.5), Vec<2>(2, 0.5)), 0.002, 0.0},
                                   {std::make_shared<Sphere<2>>(Vec<2>(5, 5), 1), 0.05, 1.0}}); // coarser: no effect
    EXPECT_DOUBLE_EQ(h(Vec<2>(0, 0)), 0.004);
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.7, 0)), 0.002);
    EXPECT_DOUBLE_EQ(h(Vec<2>(1.8, 0)), 0.002);
    EXPECT_DOUBLE_EQ(h(Vec<2>(5, 5)), 0.01);
    EXPECT_DOUBLE_EQ(h.minimum(), 0.002);
    EXPECT_DOUBLE_EQ(h.maximum(), 0.01);
    for (const Vec<2>& x : randomPoints<2>({Vec<2>(-3, -3), Vec<2>(7, 7)}, 500)) {
        EXPECT_LE(h(x), h.maximum());
        EXPECT_GE(h(x), h.minimum());
    }
}

TEST(SpacingField, RejectsNonPositiveSpacings) {
    auto circle = std::make_shared<Sphere<2>>(Vec<2>(0, 0), 1);
    EXPECT_THROW(SpacingField<2>(0.0), std::invalid_argument);
    EXPECT_THROW(SpacingField<2>(0.01, {{circle, -0.001, 0.1}}), std::invalid_argument);
    EXPECT_THROW(SpacingField<2>(0.01, {{circle, 0.001, -0.1}}), std::invalid_argument);
    EXPECT_THROW(SpacingField<2>(0.01, {{nullptr, 0.001, 0.1}}), std::invalid_argument);
}
