// SPDX-License-Identifier: GPL-3.0-or-later
// Thin walls (fluidSide both): a plate of zero thickness from an STL file keeps the fluid on its two sides apart —
// different water levels on either side stay hydrostatic, and a dam break against it never reaches the dry side.
#include "FlowTestSupport.hpp"

#include "../geometry/Tessellations.hpp"

#include "geometry/StlFile.hpp"

#include <cmath>

using namespace conflux;
using namespace conflux::test;

namespace {

const std::string pressureSolver =
    "pressure { solver pcg; preconditioner boomerAMG; tolerance 1e-10; }\n";

/// The STL of the plate x = xPlate (the whole height and, in 3D, depth of the tank), in its own folder.
std::string plateFile(const TempDir& dir, double xPlate, double height, double depth) {
    const auto file = dir.path() / "plate.stl";
    writeStl(plateStl(Vec<3>(xPlate, 0, depth > 0 ? 0 : -0.05), Vec<3>(0, height, 0), Vec<3>(0, 0, depth > 0 ? depth : 0.1)), file);
    return file.string();
}

/// The largest |p - rho g (H_side - y)| over the wetted points of the plate's two sides (H = leftLevel where
/// the point faces the left, its normal pointing +x into the plate).
template <int D> double worstColumnError(SolverRun<D>& run, double leftLevel, double rightLevel, std::size_t& points) {
    const Cloud<D>& cloud = run.solver().cloud();
    const auto& p = cloud.scalarField("pressure");
    double worst = 0;
    points = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::wall || cloud.patch()[i] != 0 || !run.solver().complex().isActiveWall(i)) continue;
        const double level = cloud.normals()[i].x() > 0 ? leftLevel : rightLevel;
        const double y = cloud.positions()[i].y();
        if (y > std::min(leftLevel, rightLevel) - 0.02) continue; // below both water lines
        worst = std::max(worst, std::abs(p[i] - 1000 * 9.81 * (level - y)));
        ++points;
    }
    return worst;
}

/// The largest speed of a fluid point.
template <int D> double fastestFluid(const Cloud<D>& cloud) {
    double v = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] != PointKind::wall) v = std::max(v, cloud.vectorField("velocity")[i].norm());
    return v;
}

} // namespace

TEST(ThinWall, TwoWaterLevelsOnEitherSideOfAPlateStayHydrostatic) {
    TempDir stl;
    const std::string plate = plateFile(stl, 0.25, 0.4, 0);
    TestCase c("dimension 2; spacing { h 0.025; } spacingRatio 0.37; seed 1;\n"
               "fluid { type union; shapes ( { type box; min (0 0); max (0.25 0.3); } { type box; min (0.25 0); max (0.5 0.1); } ); }\n"
               "walls ( { name plate; shape { type stl; file \"" + plate + "\"; } fluidSide both; }\n"
               "        { name tank; shape { type box; min (0 0); max (0.5 0.4); } } );\n",
               control(0.2, 0.2), "walls { tank { type slip; } plate { type slip; } }\n" + pressureSolver);
    SolverRun<2> run(c);
    const double volume0 = run.solver().complex().volume();
    run.toEnd();
    const double vMax = fastestFluid(run.solver().cloud());
    std::size_t points = 0;
    const double error = worstColumnError(run, 0.3, 0.1, points);
    std::printf("two levels beside a plate, 2D: |v|max %.2e m/s, columns off by %.2e Pa at %zu plate points, volume %+.2e\n", vMax,
                error, points, run.solver().complex().volume() / volume0 - 1);
    // Measured (the line printed; build/tests/flowTests --gtest_filter='ThinWall.*'): 1.4e-12 m/s, 5.9e-10 Pa, the
    // volume -3.3e-14 (1.3e-8 m/s and 1e-9 Pa once); a leak through the plate moves the lower side's surface by
    // cm/s at once. Bounds 10x.
    EXPECT_LT(vMax, 1.4e-11);
    EXPECT_GT(points, 10u);
    EXPECT_LT(error, 6e-9);
    EXPECT_LT(std::abs(run.solver().complex().volume() / volume0 - 1), 3.3e-13);
}

TEST(ThinWall, APlateSlidingAlongItselfKeepsTheTwoLevelsApart) {
    // The plate reaches through the floor and above the tank and oscillates up and down by 0.02 m (0.13 m/s at most):
    // its points ride with it (twins and all), the floor's points under it are covered and uncovered, and the
    // water on its two sides must neither leak nor be dragged (slip).
    TempDir stl;
    const auto file = stl.path() / "plate.stl";
    writeStl(plateStl(Vec<3>(0.25, -0.1, -0.05), Vec<3>(0, 0.6, 0), Vec<3>(0, 0, 0.1)), file);
    TestCase c("dimension 2; spacing { h 0.025; } spacingRatio 0.37; seed 1;\n"
               "fluid { type union; shapes ( { type box; min (0 0); max (0.25 0.3); } { type box; min (0.25 0); max (0.5 0.1); } ); }\n"
               "walls ( { name plate; shape { type stl; file \"" + file.string() + "\"; } fluidSide both; }\n"
               "        { name tank; shape { type box; min (0 0); max (0.5 0.4); } } );\n",
               control(0.5, 0.5), "walls { tank { type slip; } plate { type slip; } }\n" + pressureSolver);
    c.write("constant/geometry", "bodies { plate { motion { type oscillatingLinearMotion; amplitude (0 0.02); omega 6.2832; } } }\n");
    SolverRun<2> run(c);
    const double volume0 = run.solver().complex().volume();
    double vMax = 0;
    while (run.time().running()) {
        run.step();
        vMax = std::max(vMax, fastestFluid(run.solver().cloud()));
    }
    std::size_t points = 0;
    const double error = worstColumnError(run, 0.3, 0.1, points);
    const double dv = run.solver().complex().volume() / volume0 - 1;
    std::printf("two levels beside a plate sliding along itself: fluid |v|max %.2e m/s, columns off by %.2f Pa at %zu plate "
                "points, volume %+.2e\n",
                vMax, error, points, dv);
    // Measured (h 0.025, 0.5 s): the columns within 7.9 Pa of 2943 and 981 Pa at the end, volume +2.1e-3. Not at rest:
    // where the plate passes through the floor (the floor's points covered and uncovered as it goes) the fluid moves at
    // up to 0.10 m/s at times (0.011 m/s at 0.5 s), near the plate's own peak speed of 0.126 m/s; a leak would drive the
    // two levels together at a m/s. So: no leak, and no faster than the plate.
    EXPECT_LT(vMax, 0.02 * 6.2832);
    EXPECT_GT(points, 10u);
    EXPECT_LT(error, 0.01 * 1000 * 9.81 * 0.3);
    EXPECT_LT(std::abs(dv), 5e-3);
}

TEST(ThinWall, TwoWaterLevelsOnEitherSideOfAPlateStayHydrostatic3D) {
    TempDir stl;
    const std::string plate = plateFile(stl, 0.15, 0.3, 0.06);
    TestCase c("dimension 3; spacing { h 0.03; } spacingRatio 0.37; seed 1;\n"
               "fluid { type union; shapes ( { type box; min (0 0 0); max (0.15 0.2 0.06); } { type box; min (0.15 0 0); max (0.3 0.08 0.06); } ); }\n"
               "walls ( { name plate; shape { type stl; file \"" + plate + "\"; } fluidSide both; }\n"
               "        { name tank; shape { type box; min (0 0 0); max (0.3 0.3 0.06); } } );\n",
               control(0.05, 0.05), "walls { tank { type slip; } plate { type slip; } }\n" + pressureSolver, "rho 1000; nu 1e-6;",
               "value (0 -9.81 0);");
    SolverRun<3> run(c);
    run.toEnd();
    const double vMax = fastestFluid(run.solver().cloud());
    std::size_t points = 0;
    const double error = worstColumnError(run, 0.2, 0.08, points);
    std::printf("two levels beside a plate, 3D: |v|max %.2e m/s, columns off by %.2e Pa at %zu plate points\n", vMax, error, points);
    // Measured: 1.1e-11 m/s, 1.5e-9 Pa; bounds 10x.
    EXPECT_LT(vMax, 1.1e-10);
    EXPECT_GT(points, 10u);
    EXPECT_LT(error, 1.5e-8);
}

TEST(ThinWall, ADamBreakAgainstAPlateNeverReachesTheDrySideBehindIt) {
    TempDir stl;
    const double xPlate = 0.17;
    const std::string plate = plateFile(stl, xPlate, 0.2286, 0);
    for (const char* method : {"no", "yes"}) {
        const std::string solution = "walls { tank { type slip; } plate { type slip; } }\n" + pressureSolver +
                                     "representativeMass { enabled " + std::string(method) + "; } volumeCorrection { enabled " +
                                     method + "; gamma 0.03; }\n";
        const std::string head = "dimension 2; spacing { h 0.012; } spacingRatio 0.37; seed 1;\n"
                                 "fluid { type box; min (0 0); max (0.05715 0.1143); }\n";
        // The reference: the same water against a tank wall where the plate stands.
        double vWall = 0;
        {
            TestCase wall(head + "walls ( { name tank; shape { type box; min (0 0); max (0.17 0.2286); } } );\n", control(0.5, 0.5),
                          "walls { tank { type slip; } }\n" + pressureSolver + "representativeMass { enabled " + method +
                              "; } volumeCorrection { enabled " + method + "; gamma 0.03; }\n");
            SolverRun<2> run(wall);
            while (run.time().running()) {
                run.step();
                vWall = std::max(vWall, fastestFluid(run.solver().cloud()));
            }
        }
        TestCase c(head + "walls ( { name plate; shape { type stl; file \"" + plate + "\"; } fluidSide both; }\n"
                          "        { name tank; shape { type box; min (0 0); max (0.28575 0.2286); } } );\n",
                   control(0.5, 0.5), solution);
        SolverRun<2> run(c);
        std::size_t crossed = 0, wetBehind = 0;
        double vMax = 0;
        while (run.time().running()) {
            run.step();
            const Cloud<2>& cloud = run.solver().cloud();
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                const bool wall = cloud.kinds()[i] == PointKind::wall;
                if (!wall && cloud.positions()[i].x() > xPlate) ++crossed;
                if (!wall) vMax = std::max(vMax, cloud.vectorField("velocity")[i].norm());
                // The dry side's own points: the plate's right twins and the floor beyond it.
                if (wall && cloud.positions()[i].x() > xPlate && run.solver().complex().isActiveWall(i)) ++wetBehind;
            }
        }
        std::printf("dam break against a plate (masses and correction %s): %zu fluid points behind it, %zu wetted wall "
                    "points behind it, |v|max %.2f m/s (against a tank wall there: %.2f)\n",
                    method, crossed, wetBehind, vMax, vWall);
        EXPECT_EQ(crossed, 0u);
        EXPECT_EQ(wetBehind, 0u);
        // The impact on the plate is about the impact on a wall (measured: the peak, one point's, 1.2 and 1.6 times
        // the wall's without and with the correction); the leaks and the points put onto the floor under the plate's
        // edge that this guards against gave 7-9 m/s (4.8e6 without the correction) against 2.2.
        EXPECT_LT(vMax, 2 * vWall);
    }
}

TEST(ThinWall, AnOpenSurfaceIsATwoSidedWallOnlyAndAClosedOneNever) {
    TempDir stl;
    const std::string plate = plateFile(stl, 0.25, 0.4, 0);
    writeStl(boxStl(Vec<3>(0, 0, -0.05), Vec<3>(0.5, 0.4, 0.05)), stl.path() / "tank.stl");
    const std::string tank = (stl.path() / "tank.stl").string();
    auto errorOf = [](const std::string& text) {
        try {
            readPointCloudSpec<2>(Dictionary::readString(text, "system/pointCloudDict"));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    const std::string head = "dimension 2; spacing { h 0.025; }\nfluid { type box; min (0 0); max (0.2 0.3); }\n";
    std::string message = errorOf(head + "walls ( { name plate; shape { type stl; file \"" + plate + "\"; } fluidSide inside; } );\n");
    EXPECT_NE(message.find("a closed surface for a wall with fluid inside (a container)"), std::string::npos) << message;
    EXPECT_NE(message.find("is open: 4 boundary edges"), std::string::npos) << message;
    message = errorOf(head + "walls ( { name plate; shape { type stl; file \"" + plate + "\"; } fluidSide outside; } );\n");
    EXPECT_NE(message.find("(a solid body)"), std::string::npos) << message;
    message = errorOf(head + "walls ( { name tank; shape { type stl; file \"" + tank + "\"; } fluidSide both; } );\n");
    EXPECT_NE(message.find("both is for an open surface"), std::string::npos) << message;
    message = errorOf("dimension 2; spacing { h 0.025; }\nfluid { type stl; file \"" + plate + "\"; }\n");
    EXPECT_NE(message.find("a closed region"), std::string::npos) << message;
}
