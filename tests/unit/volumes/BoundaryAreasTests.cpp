// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary areas A_i (METHOD.md §9.4): summed over the points they are the perimeter / surface area
// of the fluid, split into its wetted wall and its open (free-surface, outflow) part.
#include "VolumeTestSupport.hpp"

#include "volumes/BoundaryAreas.hpp"

#include <gtest/gtest.h>

using namespace conflux;
using namespace conflux::test;

TEST(BoundaryAreas, SumToThePerimeterOfTheWaterInTheSquareTank) {
    // 1 x 0.7 of water: walls 0.7 + 1 + 0.7, free surface 1.
    for (double dx : {0.05, 0.025}) {
        const Cloud<2> c = tankCloud<2>(dx);
        FluidComplex<2> complex;
        complex.build(c, 0.75);
        EXPECT_NEAR(sum(boundaryAreas(c, complex)), 3.4, 1e-12) << dx;
        EXPECT_NEAR(sum(boundaryAreas(c, complex, BoundaryFaces::wall)), 2.4, 1e-12) << dx;
        EXPECT_NEAR(sum(boundaryAreas(c, complex, BoundaryFaces::open)), 1.0, 1e-12) << dx;
    }
}

TEST(BoundaryAreas, SumToTheSurfaceOfTheWaterInTheCubeTank) {
    // 1 x 1 x 0.7 of water: bottom 1, four sides 0.7 each, free surface 1. A surface triangle whose
    // three corners are wall points (along the top edges of the walls) is a wall face of the complex
    // (FluidComplex's onWall), so the open part falls short by a strip along the edges: measured
    // 0.2 dx (dx 0.1) and 0.15 dx (dx 0.07).
    for (double dx : {0.1, 0.07}) {
        const Cloud<3> c = tankCloud<3>(dx);
        FluidComplex<3> complex;
        complex.build(c, 0.75);
        const double all = sum(boundaryAreas(c, complex));
        const double wall = sum(boundaryAreas(c, complex, BoundaryFaces::wall));
        const double open = sum(boundaryAreas(c, complex, BoundaryFaces::open));
        EXPECT_NEAR(all, 4.8, 1e-12) << dx;
        EXPECT_NEAR(wall + open, all, 1e-12) << dx;
        EXPECT_LE(open, 1.0 + 1e-12) << dx;
        EXPECT_GT(open, 1.0 - 0.3 * dx) << dx;
    }
}

TEST(BoundaryAreas, AreHalfTheEdgesOfALatticeSurfacePoint) {
    // On the grid every surface point away from the corners has two edges of length dx: A_i = dx;
    // interior points have none.
    const double dx = 0.05;
    const Cloud<2> c = latticeTank<2>(dx);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    const std::vector<double> a = boundaryAreas(c, complex, BoundaryFaces::open);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<2>& x = c.positions()[i];
        if (c.kinds()[i] == PointKind::interior)
            EXPECT_EQ(a[i], 0.0) << x.transpose();
        else if (c.kinds()[i] == PointKind::freeSurface)
            EXPECT_NEAR(a[i], dx, 1e-14) << x.transpose();
        else if (std::abs(x.y() - 0.7) < 1e-9)
            EXPECT_NEAR(a[i], dx / 2, 1e-14) << x.transpose(); // contact line
        else
            EXPECT_EQ(a[i], 0.0) << x.transpose(); // wet wall
    }
}

TEST(BoundaryAreas, SumToThePerimeterOfTheDiskWithinTheInscribedPolygonsDeficit) {
    for (double dx : {0.05, 0.025}) {
        const Cloud<2> c = ballCloud<2>(dx);
        FluidComplex<2> complex;
        complex.build(c, 0.75);
        const double error = sum(boundaryAreas(c, complex)) / (2 * std::numbers::pi) - 1;
        // The inscribed polygon's perimeter: -(dx)^2/24 relative for chords of length dx.
        EXPECT_LT(error, 0) << dx;
        EXPECT_GT(error, -0.1 * dx * dx) << dx;
        EXPECT_EQ(sum(boundaryAreas(c, complex, BoundaryFaces::wall)), 0.0);
    }
}

TEST(BoundaryAreas, RejectAComplexOfAnotherCloud) {
    const Cloud<2> c = tankCloud<2>(0.1);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    const Cloud<2> other = tankCloud<2>(0.05);
    try {
        boundaryAreas(other, complex);
        ADD_FAILURE() << "a complex of another cloud accepted";
    } catch (const RuntimeError& e) {
        const std::string expected = "the cloud has " + std::to_string(other.size()) + " points, the complex " +
                                     std::to_string(c.size());
        EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
}
