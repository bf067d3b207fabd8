// SPDX-License-Identifier: GPL-3.0-or-later
// Walls that move (Boundaries.hpp, constant/geometry): exact moving-tank solutions (validation-data §K) and
// the bad input of moving cases.
#include "FlowTestSupport.hpp"

#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

using namespace conflux;
using namespace conflux::test;

namespace {

const std::string pressureSolver =
    "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-10; reuseSetup 10; maxIterationGrowth 1.5; }\n";

std::string tank2D(double h) {
    return "dimension 2; spacing { h " + std::to_string(h) +
           "; } spacingRatio 0.37; seed 1;\n"
           "fluid { type box; min (0 0); max (0.5 0.3); }\n"
           "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.4); } fluidSide inside; } );\n";
}

std::string tank3D(double h) {
    return "dimension 3; spacing { h " + std::to_string(h) +
           "; } spacingRatio 0.37; seed 1;\n"
           "fluid { type box; min (0 0 0); max (0.2 0.1 0.1); }\n"
           "walls ( { name tank; shape { type box; min (0 0 0); max (0.2 0.15 0.1); } fluidSide inside; } );\n";
}

/// The largest |v - u| over the fluid points, and the highest fluid point's height.
template <int D> std::pair<double, double> deviationAndSurface(const Cloud<D>& c, const Vec<D>& u) {
    double dv = 0, top = -1e300;
    const auto& v = c.vectorField("velocity");
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] == PointKind::wall) continue;
        dv = std::max(dv, (v[i] - u).norm());
        top = std::max(top, c.positions()[i][1]); // y is up
    }
    return {dv, top};
}

/// Still water moving with its tank at u for `end` seconds; returns max |v - u|, the surface's change in the tank's
/// frame and the largest error of a wall point's displacement t u.
template <int D> void expectGalilean(TestCase& c, const Vec<D>& u, double end, double velocityBound, double surfaceBound) {
    c.setInitialVelocity<D>(u);
    SolverRun<D> run(c);
    const double top0 = deviationAndSurface(run.solver().cloud(), u).second;
    std::vector<Vec<D>> walls0;
    for (std::size_t i = 0; i < run.solver().cloud().size(); ++i)
        if (run.solver().cloud().kinds()[i] == PointKind::wall) walls0.push_back(run.solver().cloud().positions()[i]);
    run.toEnd();
    const Cloud<D>& cloud = run.solver().cloud();
    const auto [dv, top] = deviationAndSurface(cloud, u);
    const double t = run.time().time();
    EXPECT_NEAR(t, end, 1e-12);
    EXPECT_LT(dv, velocityBound) << "max |v - U| after " << t << " s";
    EXPECT_NEAR(top - u[1] * t, top0, surfaceBound) << "surface height in the tank's frame";
    double wallError = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] == PointKind::wall)
            wallError = std::max(wallError, (cloud.positions()[i] - walls0[k++] - t * u).norm());
    EXPECT_LT(wallError, 1.8e-14); // measured 2.1e-15 (2D) and 1.8e-15 m (3D)
    std::printf("Galilean %dD: max |v - U| %.2e m/s, surface %.2e m, walls %.1e m after %g s (%lld steps)\n", D, dv,
                top - u[1] * t - top0, wallError, t, static_cast<long long>(run.time().timeIndex()));
}

} // namespace

// validation-data §K: still water in a tank translating at U stays at rest relative to the tank. Measured (the
// "Galilean" lines; build/tests/flowTests --gtest_filter='MovingTank.*'): 2D 1.24e-8 m/s and the surface 3.9e-11 m,
// 3D 1.05e-9 m/s and 1.7e-11 m (the README: 1.2e-8 and 1.1e-9 m/s); bounds 10x (validation-data asks 1e-3 sqrt(gH)).
TEST(MovingTank, StillWaterInATankAtConstantVelocityStaysAtRestRelativeToIt) {
    TestCase c(tank2D(0.04), control(1.0, 0.5), "walls { tank { type movingWall; } }\n" + pressureSolver);
    c.write("constant/geometry", "bodies { tank { motion { type linearMotion; velocity (1 0.2); } } }");
    expectGalilean<2>(c, Vec<2>(1, 0.2), 1.0, 1.2e-7, 4e-10);
}

TEST(MovingTank, StillWaterInATankAtConstantVelocityStaysAtRestRelativeToIt3D) {
    TestCase c(tank3D(0.03), control(1.0, 0.5), "walls { tank { type movingWall; } }\n" + pressureSolver,
               "rho 1000; nu 1e-6;", "value (0 -9.81 0);");
    c.write("constant/geometry", "bodies { tank { motion { type linearMotion; velocity (1 0.2 0.5); } } }");
    expectGalilean<3>(c, Vec<3>(1, 0.2, 0.5), 1.0, 1.1e-8, 1.7e-10);
}

// ---- The fluid's normal acceleration at a moving wall -----------------------------------------------------

TEST(WallMotion, FluidAtRestBesideACylinderTurningAboutItsAxisDoesNotAccelerate) {
    // A container cylinder of radius 0.1 turning at omega = 12 about z, seen at its wall point (0.1, 0, z).
    const double omega = 12, r = 0.1;
    WallMotion<3> wall;
    wall.spin << 0, -omega, 0, omega, 0, 0, 0, 0, 0;
    wall.velocity = Vec<3>(0, omega * r, 0);
    wall.acceleration = Vec<3>(-omega * omega * r, 0, 0);
    wall.curvature = (Mat<3>::Identity() - Vec<3>::UnitZ() * Vec<3>::UnitZ().transpose() -
                      Vec<3>::UnitX() * Vec<3>::UnitX().transpose()) /
                     r;
    const Vec<3> n = Vec<3>::UnitX();
    EXPECT_NEAR(wall.fluidNormalAcceleration(n, Vec<3>::Zero()), 0.0, 1e-12);               // the fluid at rest
    EXPECT_NEAR(wall.fluidNormalAcceleration(n, wall.velocity), -omega * omega * r, 1e-12); // turning with it
    // A static cylinder with the fluid swirling at u along it: the centripetal -u^2/r.
    WallMotion<3> still;
    still.curvature = wall.curvature;
    EXPECT_NEAR(still.fluidNormalAcceleration(n, Vec<3>(0, 0.5, 0)), -0.25 / r, 1e-12);
    // A translating wall: its own acceleration, whatever slides along it (METHOD §4.3's a_wall).
    WallMotion<3> tank;
    tank.velocity = Vec<3>(1, 0, 0);
    tank.acceleration = Vec<3>(2, 0, 0);
    EXPECT_FALSE(tank.needsSliding());
    EXPECT_NEAR(tank.fluidNormalAcceleration(n, Vec<3>(1, 3, 0)), 2.0, 1e-15);
}

// A cylinder turning about its axis with slip walls leaves still water at rest: the wall's centripetal
// acceleration is not the fluid's (with dp/dn = rho (g - a_wall).n instead the water climbs out within 0.4 s).
TEST(RotatingTank, SlipWallsTurningAroundStillWaterLeaveItAtRest) {
    TestCase c("dimension 3; spacing { h 0.025; } spacingRatio 0.37; seed 1;\n"
               "fluid { type cylinder; point1 (0 0 0); point2 (0 0 0.08); radius 0.1; }\n"
               "walls ( { name tank; shape { type cylinder; point1 (0 0 0); point2 (0 0 0.15); radius 0.1; } "
               "fluidSide inside; } );\n",
               control(0.25, 0.25), "walls { tank { type slip; } }\n" + pressureSolver, "rho 1000; nu 1e-6;",
               "value (0 0 -9.81);");
    c.write("constant/geometry",
            "bodies { tank { motion { type rotatingMotion; origin (0 0 0); axis (0 0 1); omega 12; } } }");
    SolverRun<3> run(c);
    const double volume0 = run.solver().complex().volume();
    run.toEnd();
    const Cloud<3>& cloud = run.solver().cloud();
    double fluidSpeed = 0, wallSpeed = 0, top = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const double speed = cloud.vectorField("velocity")[i].norm();
        if (cloud.kinds()[i] == PointKind::wall) {
            wallSpeed = std::max(wallSpeed, speed);
            continue;
        }
        fluidSpeed = std::max(fluidSpeed, speed);
        top = std::max(top, cloud.positions()[i].z());
    }
    std::printf("turning slip walls: fluid |v|max %.2e m/s, top - 0.08 = %.2e m, volume %+.2e\n", fluidSpeed, top - 0.08,
                run.solver().complex().volume() / volume0 - 1);
    // Measured (build/tests/flowTests --gtest_filter='RotatingTank.*'): 9.7e-11 m/s (the README: 1e-10 m/s at h 0.025;
    // 1.4e-4 at h 0.02 over 0.5 s once), the top 1.1e-12 m off 0.08, the volume +5.3e-4; bounds 10x, the volume 4x.
    EXPECT_NEAR(wallSpeed, 1.2, 1e-9); // the wall turns (omega R)
    EXPECT_LT(fluidSpeed, 1e-9);
    EXPECT_NEAR(top, 0.08, 1e-11);
    EXPECT_NEAR(run.solver().complex().volume() / volume0, 1, 2e-3);
    std::printf("rotating slip tank: fluid |v|max %.2e m/s against the wall's %.2f, surface %.2e m, volume %.2e\n",
                fluidSpeed, wallSpeed, top - 0.08, run.solver().complex().volume() / volume0 - 1);
}

// ---- Walls that move over each other, bad input -------------------------------------------------------

namespace {

/// Water 0.2 deep in a tank whose left end is a piston (a half-plane wall at x = 0 that moves).
std::string pistonTank(double h) {
    return "dimension 2; spacing { h " + std::to_string(h) +
           "; } spacingRatio 0.37; seed 1;\n"
           "fluid { type box; min (0 0); max (1 0.2); }\n"
           "walls ( { name tank; shape { type box; min (-0.2 0); max (1 0.35); } fluidSide inside; }\n"
           "        { name piston; shape { type halfSpace; point (0 0); normal (-1 0); } fluidSide inside; } );\n";
}

const std::string pistonWalls = "walls { tank { type slip; } piston { type slip; } }\n";

} // namespace

// The floor under a piston that slides over it, and the piston below the floor, take no part; they do again
// once uncovered.
namespace {

/// The water of the forced vortex in a cylinder of radius R turning at omega (still depth H): a closed ASCII STL of
/// the solid r <= 1.2 R, -0.1 H <= z <= z_c + omega^2 r^2 / (2 g) (the tank's walls cut it to the tank), with
/// z_c = H - omega^2 R^2 / (4 g), so that its volume in the tank is the still water's.
std::string forcedVortexStl(double R, double H, double omega, double g) {
    const double zc = H - omega * omega * R * R / (4 * g), Rs = 1.2 * R, zb = -0.1 * H;
    const auto top = [&](double r) { return zc + omega * omega * r * r / (2 * g); };
    const int nt = 96, nr = 24;
    std::ostringstream out;
    out << std::setprecision(10) << "solid water\n";
    const auto facet = [&](const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
        const Vec<3> n = (b - a).cross(c - a).normalized();
        out << " facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n  outer loop\n";
        for (const Vec<3>* p : {&a, &b, &c})
            out << "   vertex " << p->x() << ' ' << p->y() << ' ' << p->z() << '\n';
        out << "  endloop\n endfacet\n";
    };
    const auto at = [&](double r, int i, double z) {
        const double t = 2 * std::numbers::pi * (i % nt) / nt;
        return Vec<3>(r * std::cos(t), r * std::sin(t), z);
    };
    for (int i = 0; i < nt; ++i) {
        for (int j = 0; j < nr; ++j) {
            const double r0 = Rs * j / nr, r1 = Rs * (j + 1) / nr;
            if (j == 0) {
                facet(at(0, 0, zb), at(r1, i + 1, zb), at(r1, i, zb));
                facet(at(0, 0, top(0)), at(r1, i, top(r1)), at(r1, i + 1, top(r1)));
                continue;
            }
            facet(at(r0, i, zb), at(r1, i + 1, zb), at(r1, i, zb));
            facet(at(r0, i, zb), at(r0, i + 1, zb), at(r1, i + 1, zb));
            facet(at(r0, i, top(r0)), at(r1, i, top(r1)), at(r1, i + 1, top(r1)));
            facet(at(r0, i, top(r0)), at(r1, i + 1, top(r1)), at(r0, i + 1, top(r0)));
        }
        facet(at(Rs, i, zb), at(Rs, i + 1, zb), at(Rs, i + 1, top(Rs)));
        facet(at(Rs, i, zb), at(Rs, i + 1, top(Rs)), at(Rs, i, top(Rs)));
    }
    out << "endsolid water\n";
    return out.str();
}

} // namespace

// validation-data §K: a tank turning with its water (no slip) holds the forced vortex, v = omega x r with the
// paraboloid surface, for ever; here started in it (tutorials/rotatingTank spins it up). Before the projection
// took a turning wall's acceleration (ActiveSystem::solveProjection; the hydrostatic system had it), the water
// swelled: at h 0.02 by 12.5 % in 0.25 s, 0.06 m/s rms off the rotation; since, -0.4 % and 0.017 m/s.
TEST(RotatingTank, TankTurningWithItsWaterKeepsTheForcedVortex) {
    const double R = 0.1, H = 0.08, omega = 6, g = 9.81;
    TestCase c("dimension 3; spacing { h 0.025; } spacingRatio 0.37; seed 1;\n"
               "fluid { type intersection; shapes ( { type stl; file \"water.stl\"; featureAngle 30; }\n"
               "  { type cylinder; point1 (0 0 0); point2 (0 0 0.15); radius 0.1; } ); }\n"
               "walls ( { name tank; shape { type cylinder; point1 (0 0 0); point2 (0 0 0.15); radius 0.1; } "
               "fluidSide inside; } );\n",
               control(0.1, 0.1), "walls { tank { type movingWall; } }\n" + pressureSolver, "rho 1000; nu 2e-3;",
               "value (0 0 -9.81);", {{"constant/triSurface/water.stl", forcedVortexStl(R, H, omega, g)}});
    c.write("constant/geometry",
            "bodies { tank { motion { type rotatingMotion; origin (0 0 0); axis (0 0 1); omega 6; } } }");
    c.setInitialVelocity<3>([&](const Vec<3>& x) { return Vec<3>(-omega * x.y(), omega * x.x(), 0); });
    SolverRun<3> run(c);
    const double volume0 = run.solver().complex().volume();
    run.toEnd();
    const Cloud<3>& cloud = run.solver().cloud();
    double sum = 0, rising = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] == PointKind::wall) continue;
        const Vec<3>& x = cloud.positions()[i];
        sum += (cloud.vectorField("velocity")[i] - Vec<3>(-omega * x.y(), omega * x.x(), 0)).squaredNorm();
        rising += cloud.vectorField("velocity")[i].z();
        ++n;
    }
    const double rms = std::sqrt(sum / static_cast<double>(n)), volume = run.solver().complex().volume() / volume0 - 1;
    std::printf("forced vortex after 0.1 s: |v - omega x r| rms %.2e m/s (omega R = %.2f), mean vz %+.2e m/s, volume "
                "%+.2e\n",
                rms, omega * R, rising / static_cast<double>(n), volume);
    // Measured (build/tests/flowTests --gtest_filter='RotatingTank.*'): rms 0.0187 m/s, mean vz +0.010 m/s, volume
    // -0.54 %; with the turning wall's acceleration in the hydrostatic system, 0.049 m/s, +0.043 m/s and +3.5 %.
    // Bounds: 0.03 m/s and 1.5 %, between the two.
    EXPECT_LT(rms, 0.03);
    EXPECT_LT(std::abs(volume), 0.015);
}

TEST(MovingWalls, WallPointsAMovingWallCoversAreHidden) {
    TestCase c(pistonTank(0.04), control(0.2, 0.2), pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (0.25 0); } } }");
    SolverRun<2> run(c);
    run.toEnd(); // the piston is at x = 0.05
    const Cloud<2>& cloud = run.solver().cloud();
    const Boundaries<2>& walls = run.solver().boundaries();
    std::vector<char> hidden;
    walls.hiddenWallPoints(cloud, 0.2, hidden);
    ASSERT_EQ(hidden.size(), cloud.size());
    const std::int32_t tank = 0, piston = 1;
    std::size_t floorHidden = 0, pistonHidden = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::wall) continue;
        const Vec<2>& x = cloud.positions()[i];
        const double reach = 0.2 * cloud.h()[i];
        const bool covered = cloud.patch()[i] == tank ? x.x() < 0.05 + reach : x.y() < reach || x.y() > 0.35 - reach;
        EXPECT_EQ(hidden[i] != 0, covered) << "patch " << cloud.patch()[i] << " at (" << x.transpose() << ")";
        if (hidden[i]) (cloud.patch()[i] == tank ? floorHidden : pistonHidden)++;
        if (hidden[i]) {
            EXPECT_FALSE(run.solver().complex().isActiveWall(i));
        }
    }
    EXPECT_GT(floorHidden, 0u);
    EXPECT_GT(pistonHidden, 0u);
    EXPECT_NEAR(walls.wallVelocity(piston, Vec<2>(0.05, 0.1)).x(), 0.25, 1e-15);
    EXPECT_EQ(walls.wallVelocity(tank, Vec<2>(0.5, 0)).norm(), 0);
}

// The time step keeps a fast wall from moving more than maxCo h per step into still water.
TEST(MovingWalls, TimeStepFollowsTheFastestWall) {
    TestCase c(pistonTank(0.04), control(0.05, 0.05), pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (2 0); } } }");
    SolverRun<2> run(c);
    EXPECT_NEAR(run.solver().stableDeltaT(), 0.2 * 0.04 / 2, 1e-12); // still water: the wall's speed decides
}

TEST(MovingWalls, NoSlipOnAMovingWallIsRejectedWithFileLine) {
    TestCase c(pistonTank(0.04), control(0.05, 0.05),
               "walls\n{\n tank { type slip; }\n piston { type noSlip; }\n}\n" + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (1 0); } } }");
    try {
        SolverRun<2> run(c);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.where().line, 4);
        EXPECT_NE(std::string(e.what()).find("movingWall"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("piston"), std::string::npos) << e.what();
    }
}

TEST(MovingWalls, FrozenPointsWithMovingWallsAreRejected) {
    TestCase c(pistonTank(0.04), control(0.05, 0.05), "movement frozen;\n" + pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (1 0); } } }");
    try {
        SolverRun<2> run(c);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.where().line, 1);
        EXPECT_EQ(e.keyword(), "movement");
    }
}

// A body moved into the water after the cloud was made: its fluid points go, and the log says how many.
TEST(MovingWalls, FluidInsideASolidBodyAtTheStartIsRemovedWithAWarning) {
    TestCase c(pistonTank(0.04), control(0.02, 0.02), pistonWalls + pressureSolver);
    const std::string withBlock =
        pistonTank(0.04).substr(0, pistonTank(0.04).rfind(");")) +
        "        { name block; shape { type box; min (0.4 0.1); max (0.6 0.5); } fluidSide outside; } );\n";
    c.write("system/pointCloudDict", withBlock);
    testing::internal::CaptureStderr();
    SolverRun<2> run(c);
    const std::string log = testing::internal::GetCapturedStderr();
    EXPECT_NE(log.find("fluid points inside solid body 'block'"), std::string::npos) << log;
    for (std::size_t i = 0; i < run.solver().cloud().size(); ++i) {
        const Vec<2>& x = run.solver().cloud().positions()[i];
        if (run.solver().cloud().kinds()[i] != PointKind::wall) {
            EXPECT_FALSE(x.x() > 0.4 && x.x() < 0.6 && x.y() > 0.1) << x.transpose();
        }
    }
}

// The cloud generator takes the fluid as the region around a solid body that dips into it, and says so.
TEST(MovingWalls, FluidRegionOverlappingASolidBodyIsGeneratedAroundIt) {
    const std::string dict =
        pistonTank(0.04).substr(0, pistonTank(0.04).rfind(");")) +
        "        { name block; shape { type box; min (0.4 0.1); max (0.6 0.5); } fluidSide outside; } );\n";
    testing::internal::CaptureStderr();
    const Cloud<2> cloud =
        generatePointCloud(readPointCloudSpec<2>(Dictionary::readString(dict, "system/pointCloudDict")));
    const std::string log = testing::internal::GetCapturedStderr();
    EXPECT_NE(log.find("overlaps solid body 'block'"), std::string::npos) << log;
    std::size_t onBlock = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<2>& x = cloud.positions()[i];
        if (cloud.kinds()[i] != PointKind::wall) {
            EXPECT_FALSE(x.x() > 0.4 + 1e-9 && x.x() < 0.6 - 1e-9 && x.y() > 0.1 + 1e-9);
        } else if (cloud.patch()[i] == 2 && x.y() < 0.2 + 1e-9) {
            ++onBlock;
        }
    }
    EXPECT_GT(onBlock, 20u); // the block's wetted faces carry wall points
}

// A restart carries the walls on from where they were written, as the uninterrupted run does.
TEST(MovingWalls, RestartContinuesTheWallsMotionExactly) {
    const std::string geometry =
        "bodies { piston { motion { type oscillatingLinearMotion; amplitude (0.01 0); omega 6.2832; } } }";
    TestCase whole(pistonTank(0.04), control(0.2, 0.1), pistonWalls + pressureSolver);
    whole.write("constant/geometry", geometry);
    {
        SolverRun<2> run(whole);
        run.toEnd();
    }
    TestCase split(pistonTank(0.04), control(0.1, 0.1), pistonWalls + pressureSolver);
    split.write("constant/geometry", geometry);
    {
        SolverRun<2> run(split);
        run.toEnd();
    }
    split.setControl(control(0.2, 0.1));
    {
        SolverRun<2> run(split);
        run.toEnd();
    }
    const Cloud<2> a = readCloud<2>(whole.path() / "0.2" / "cloud.vtp");
    const Cloud<2> b = readCloud<2>(split.path() / "0.2" / "cloud.vtp");
    ASSERT_EQ(a.size(), b.size());
    double worst = 0, pistonAt = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        worst = std::max(worst, (a.positions()[i] - b.positions()[i]).norm());
        if (a.kinds()[i] == PointKind::wall && a.patch()[i] == 1) pistonAt = a.positions()[i].x();
    }
    EXPECT_LE(worst, 1e-9);
    EXPECT_NEAR(pistonAt, 0.01 * std::sin(6.2832 * 0.2), 1e-12); // the piston where its motion puts it
}

TEST(MovingWalls, FrameOfAnUnknownBodyIsRejectedWithFileLine) {
    TestCase c(pistonTank(0.04),
               control(0.02, 0.02) +
                   "functions\n{\n surface { type extent; region { type box; min (0 0); max (1 1); }\n"
                   " axis y;\n frame pistn; }\n}\n",
               pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (0.1 0); } } }");
    try {
        SolverRun<2> run(c);
        run.step();
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "frame");
        EXPECT_EQ(e.where().line, 6);
        EXPECT_NE(std::string(e.what()).find("piston"), std::string::npos) << e.what();
    }
}

// ---- A tank that accelerates ---------------------------------------------------------------------------

namespace {

/// The table of a tank that accelerates along x from rest to a (after a half-cosine ramp over tr), 0.01 s apart.
std::string rampedAcceleration(double a, double tr, double end) {
    std::ostringstream table;
    table << std::setprecision(12) << "bodies { tank { motion { type tabulatedLinearMotion; table (";
    const double pi = std::numbers::pi;
    for (int i = 0; i * 0.01 <= end + 0.5; ++i) {
        const double t = i * 0.01;
        double x = 0;
        if (t < tr)
            x = a / 2 * (t * t / 2 + (tr / pi) * (tr / pi) * (std::cos(pi * t / tr) - 1));
        else
            x = a / 2 * (tr * tr / 2 - 2 * tr * tr / (pi * pi)) + a * tr / 2 * (t - tr) + a / 2 * (t - tr) * (t - tr);
        table << " (" << t << " " << x << " 0)";
    }
    table << " ); } } }";
    return table.str();
}

} // namespace

// validation-data §K: a tank accelerating at a_x along its floor tilts the water's surface to the slope a_x/g
// (here averaged over the sloshing the ramp leaves), without losing volume.
TEST(AcceleratedTank, TiltsTheSurfaceToTheSlopeOfItsAccelerationOverGravity) {
    const double a = 1, g = 9.81, end = 3;
    const std::string functions =
        "functions {\n"
        " left  { type extent; frame tank; region { type box; min (0.09 0); max (0.11 0.4); } axis y; }\n"
        " right { type extent; frame tank; region { type box; min (0.39 0); max (0.41 0.4); } axis y; }\n}\n";
    TestCase c("dimension 2; spacing { h 0.025; } spacingRatio 0.37; seed 1;\n"
               "fluid { type box; min (0 0); max (0.5 0.2); }\n"
               "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.4); } fluidSide inside; } );\n",
               control(end, end) + functions, "walls { tank { type slip; } }\n" + pressureSolver);
    c.write("constant/geometry", rampedAcceleration(a, 1.5, end));
    SolverRun<2> run(c);
    const auto* left = dynamic_cast<const Extent<2>*>(run.functions().find("left"));
    const auto* right = dynamic_cast<const Extent<2>*>(run.functions().find("right"));
    ASSERT_TRUE(left && right);
    // The surface's slope in the tank's frame: a least-squares line through the free-surface points away from
    // the walls (the extents of the frame function objects check the frame: they must give it as well).
    const auto surfaceSlope = [&] {
        const Cloud<2>& cloud = run.solver().cloud();
        const RigidState<2>& tank = *run.solver().boundaries().placement("tank");
        double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (cloud.kinds()[i] != PointKind::freeSurface || cloud.normals()[i].y() < 0.5) continue;
            const Vec<2> x = tank.origin(cloud.positions()[i]);
            if (x.x() < 0.05 || x.x() > 0.45) continue;
            n += 1, sx += x.x(), sy += x.y(), sxx += x.x() * x.x(), sxy += x.x() * x.y();
        }
        return -(n * sxy - sx * sy) / (n * sxx - sx * sx);
    };
    const double volume0 = run.solver().complex().volume();
    double sum = 0, span = 0, worstVolume = 0, last = 0, lastSlope = 0, worstFrame = 0;
    while (run.time().running()) {
        run.step();
        const double t = run.time().time(), slope = surfaceSlope();
        if (t > 1.75) worstFrame = std::max(worstFrame, std::abs((left->value() - right->value()) / 0.3 - slope));
        if (t > 1.75) sum += 0.5 * (slope + lastSlope) * (t - last), span += t - last;
        last = t, lastSlope = slope;
        worstVolume = std::max(worstVolume, std::abs(run.solver().complex().volume() / volume0 - 1));
    }
    const double slope = sum / span;
    std::printf("accelerated tank: mean slope %.5f over [1.75, %g] s against a/g %.5f (%+.2f %%), largest volume "
                "change %.2e\n",
                slope, end, a / g, 100 * (slope * g / a - 1), worstVolume);
    EXPECT_NEAR(slope, a / g, 0.02 * a / g);
    EXPECT_LT(worstVolume, 5e-3);
    EXPECT_LT(worstFrame, 0.2 * a / g); // the moving extents see the same surface (within their windows' spacing)
}

TEST(MovingWalls, MovingWallWithPointsOnlyWhereItIsWetIsRejected) {
    std::string dict = pistonTank(0.04);
    dict.replace(dict.find("fluidSide inside; } );"), std::string("fluidSide inside; } );").size(),
                 "fluidSide inside; wallPoints wetted; } );");
    TestCase c(dict, control(0.02, 0.02), pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (0.1 0); } } }");
    try {
        SolverRun<2> run(c);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "wallPoints");
        EXPECT_NE(std::string(e.what()).find("piston"), std::string::npos) << e.what();
    }
}

// The paper's method on a case with moving walls: masses, the correction and its volume budget (one more
// complex, on the cloud after point management, with the walls the piston covers hidden as in the step's).
TEST(MovingWalls, VolumeCorrectionAndItsBudgetRunWithMovingWalls) {
    TestCase c(pistonTank(0.04), control(0.3, 0.3) + "functions { budget { type volumeBudget; } }\n",
               pistonWalls + pressureSolver +
                   "representativeMass { enabled yes; }\nvolumeCorrection { enabled yes; gamma 0.03; }\n");
    c.write("constant/geometry",
            "bodies { piston { motion { type oscillatingLinearMotion; amplitude (0.02 0); omega 12.566; } } }");
    SolverRun<2> run(c);
    const double volume0 = run.solver().complex().volume();
    run.toEnd();
    EXPECT_NEAR(run.time().time(), 0.3, 1e-12);
    EXPECT_NEAR(run.solver().complex().volume() / volume0, 1, 0.01);
}

// Adaptive refinement near a moving part (a refinement zone with `frame piston;`): the zone, a band of water ahead of
// the piston, rides with it, h at every fluid point is the moved field's, and point management fills the water that
// enters the zone to its finer spacing (and merges what it leaves behind).
namespace {

/// pistonTank(0.04) with one refinement zone, `zone` the entries of its { ... }.
std::string pistonTankWithZone(const std::string& zone) {
    std::string tank = pistonTank(0.04);
    const std::string base = "spacing { h " + std::to_string(0.04) + "; }";
    tank.replace(tank.find(base), base.size(), "spacing { h 0.04; refinementZones ( { " + zone + " } ); }");
    return tank;
}

} // namespace

TEST(MovingWalls, ARefinementZoneMovesWithItsBodyAndTheWaterInItIsRefined) {
    const std::string tank =
        pistonTankWithZone("shape { type box; min (0.25 -0.1); max (0.35 0.5); } h 0.02; transition 0.1; frame piston;");
    ASSERT_NE(tank.find("frame piston"), std::string::npos);
    TestCase c(tank, control(0.4, 0.4), pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (0.5 0); } } }");
    SolverRun<2> run(c);
    // The fluid points in the strip 0.5 <= x <= 0.55: at the base spacing now (beyond the zone's transition), inside
    // the zone once it has moved 0.2 m (the water itself moves less: a fixed zone leaves the strip coarse). Hole
    // filling leaves empty balls of up to rMax h = 0.45 h, sparser than the generator's 0.37 h (a zone whose h is
    // 0.6 times the base adds almost none: tutorials/adaptiveRefinement/README.md); here half the base.
    const auto strip = [&] {
        std::size_t n = 0;
        const Cloud<2>& cloud = run.solver().cloud();
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (cloud.kinds()[i] != PointKind::wall && cloud.positions()[i].x() >= 0.5 && cloud.positions()[i].x() <= 0.55) ++n;
        return n;
    };
    const std::size_t before = strip();
    run.toEnd(); // the piston at x = 0.2, the zone's box from x = 0.45 to 0.55, its transition 0.35 to 0.65
    const std::size_t after = strip();
    const Cloud<2>& cloud = run.solver().cloud();
    std::size_t inside = 0, outside = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] == PointKind::wall) continue;
        const double x = cloud.positions()[i].x();
        if (x >= 0.45 && x <= 0.55) {
            EXPECT_DOUBLE_EQ(cloud.h()[i], 0.02) << "at x = " << x;
            ++inside;
        } else if (x <= 0.35 || x >= 0.65) {
            EXPECT_DOUBLE_EQ(cloud.h()[i], 0.04) << "at x = " << x;
            ++outside;
        }
    }
    std::printf("moving zone: the strip 0.5 <= x <= 0.55 held %zu fluid points at t = 0, %zu at 0.4 s (h 0.04 -> 0.02)\n",
                before, after);
    EXPECT_GT(inside, 0u);
    EXPECT_GT(outside, 0u);
    // Measured (build/tests/flowTests --gtest_filter='MovingWalls.ARefinementZone*'): 38 points, then 113 (2.97 times);
    // the zone left in place (no frame) 47, and h is the base beside the moved piston. Bound: 1.8 times.
    EXPECT_GT(static_cast<double>(after), 1.8 * static_cast<double>(before));
}

TEST(MovingWalls, ARefinementZoneOfAnUnknownBodyIsRejectedWithFileLine) {
    TestCase c(pistonTankWithZone("shape { type box; min (0 0); max (0.1 0.3); } h 0.03; frame pistn;"), control(0.05, 0.05),
               pistonWalls + pressureSolver);
    c.write("constant/geometry", "bodies { piston { motion { type linearMotion; velocity (1 0); } } }");
    try {
        SolverRun<2> run(c);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "frame");
        EXPECT_EQ(e.where().line, 1);
        EXPECT_NE(std::string(e.what()).find("pistn"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("piston"), std::string::npos) << e.what();
    }
}
