// SPDX-License-Identifier: GPL-3.0-or-later
// The solver on small cases built in a temporary directory, stepped as meshfreeFoam's main does:
// still water (validation-data.md §E) with frozen and with moving points, a short dam break, restart.
#include "FlowTestSupport.hpp"
#include "flow/ActiveSystem.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

namespace conflux::test {
namespace {

constexpr double depth = 0.3; // still water: tank 0.5 x 0.4, water to y = 0.3
constexpr double gravity = 9.81;

inline std::string stillWaterCloud(double h) {
    return "dimension 2; spacing { h " + std::to_string(h) +
           "; } spacingRatio 0.37; fluid { type box; min (0 0); max (0.5 0.3); }\n"
           "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.4); } fluidSide inside; } );\n";
}

inline std::string solution(const std::string& movement) {
    return "movement " + movement + "; walls { tank { type slip; } }\n"
           "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-12; }\n";
}

double maxFluidSpeed(const Cloud<2>& cloud) {
    double m = 0;
    const auto& v = cloud.vectorField("velocity");
    for (std::size_t i = 0; i < cloud.size(); ++i) m = std::max(m, v[i].norm());
    return m;
}

TEST(StillWater, FrozenPointsStayAtRestUnderTheExactHydrostaticPressure) {
    TestCase c(stillWaterCloud(0.03), control(0.05, 0.05), solution("frozen"));
    SolverRun<2> run(c);
    run.steps(5);
    const Cloud<2>& cloud = run.solver().cloud();
    // Measured (build/tests/flowTests --gtest_filter='StillWater*', the lines printed): 4.9e-15 m/s and the pressure
    // within 1.9e-13 of rho g H (README: at rest); bounds 10x.
    std::printf("    after 5 steps: fastest point %.2e m/s\n", maxFluidSpeed(cloud));
    EXPECT_LE(maxFluidSpeed(cloud), 5e-14);
    const double rho = 1000;
    double worst = 0;
    std::size_t where = 0;
    const auto& p = cloud.scalarField("pressure");
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        // The fluid and the wetted walls under the water line (wetted wall points above it may be left out of
        // the systems when their stencils fail; they carry no pressure then).
        const bool fluid = run.solver().complex().isFluid(i);
        const bool wetWall = run.solver().complex().isActiveWall(i) && cloud.positions()[i].y() <= depth;
        if (!fluid && !wetWall) continue;
        const double exact = rho * gravity * (depth - cloud.positions()[i].y());
        const double e = std::abs(p[i] - exact) / (rho * gravity * depth);
        if (e > worst) worst = e, where = i;
    }
    std::printf("    pressure within %.2e of rho g (H - y)\n", worst);
    EXPECT_LE(worst, 2e-12) << "at point " << where << " (" << cloud.positions()[where].transpose() << "), kind "
                           << toString(cloud.kinds()[where]);
}

// 3D: the tank 0.2 x 0.1 x 0.1, water to y = 0.05. The wall points of the side walls 0.5 h and more above the
// water line carry p_hyd = min(0, rho g.(x_w - x_s)), not 0: with 0 the water next to the side walls moved at
// 0.023 m/s after 5 frozen steps (h = 0.01; 0.15 m/s after 20 moving ones).
TEST(StillWater3D, FrozenPointsStayAtRestUnderTheExactHydrostaticPressure) {
    const double depth3 = 0.05;
    TestCase c("dimension 3; spacing { h 0.02; } spacingRatio 0.37;\n"
               "fluid { type box; min (0 0 0); max (0.2 0.05 0.1); }\n"
               "walls ( { name tank; shape { type box; min (0 0 0); max (0.2 0.1 0.1); } fluidSide inside; "
               "wallPoints whole; } );\n",
               control(0.005, 0.005), solution("frozen"), "rho 1000; nu 1e-6;", "value (0 -9.81 0);");
    SolverRun<3> run(c);
    run.steps(5);
    const Cloud<3>& cloud = run.solver().cloud();
    double fastest = 0, worst = 0;
    const auto& v = cloud.vectorField("velocity");
    const auto& p = cloud.scalarField("pressure");
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        fastest = std::max(fastest, v[i].norm());
        if (!run.solver().complex().isFluid(i)) continue;
        worst = std::max(worst, std::abs(p[i] - 1000 * gravity * (depth3 - cloud.positions()[i].y())) / (1000 * gravity * depth3));
    }
    // Measured: 4.5e-14 m/s and the pressure within 6.7e-12 of rho g H (the README's figures); bounds 10x.
    std::printf("    after 5 steps: fastest point %.2e m/s, pressure within %.2e of rho g (H - y)\n", fastest, worst);
    EXPECT_LE(fastest, 4.5e-13);
    EXPECT_LE(worst, 6.7e-11);
}

// 3D still water with moving points, the acceptance lines of the 2D test below, over 1 s at a fixed step of
// 1 ms: a tank 0.1 x 0.08 x 0.06 m, water to y = 0.05, c_W 6.25 as the 3D tutorial. With the quadratic
// stencil's pressure gradient at interior points the projection amplified a velocity next to the tank's
// vertical edges by about 1.08 per step: here 0.12 m/s, the surface 1.0 mm off and 1.5 % of the volume gone
// after 1 s. With the linear fit's gradient (Stencils::gradientPreferringLinearFit): 5.7e-8 m/s, 4e-11 m, 9e-10.
TEST(StillWater3D, MovingPointsStayAtRestAndKeepSurfaceAndVolume) {
    TestCase c("dimension 3; spacing { h 0.02; } spacingRatio 0.37;\n"
               "fluid { type box; min (0 0 0); max (0.1 0.05 0.06); }\n"
               "walls ( { name tank; shape { type box; min (0 0 0); max (0.1 0.08 0.06); } fluidSide inside; "
               "wallPoints whole; } );\n",
               "startFrom latestTime; endTime 1; deltaT 0.001; adjustTimeStep no; writeControl adjustableRunTime; "
               "writeInterval 1;\n",
               solution("secondOrder"), "rho 1000; nu 1e-6;", "value (0 -9.81 0);");
    c.write("system/gfdmSchemes", "stencil { weightCoeff 6.25; }");
    SolverRun<3> run(c);
    const auto surfaceHeight = [&] {
        const Cloud<3>& cloud = run.solver().cloud();
        double top = -1e300;
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (cloud.kinds()[i] != PointKind::wall) top = std::max(top, cloud.positions()[i].y());
        return top;
    };
    const double v0 = run.solver().complex().volume(), top0 = surfaceHeight();
    run.toEnd();
    const Cloud<3>& cloud = run.solver().cloud();
    double fastest = 0;
    for (const Vec<3>& v : cloud.vectorField("velocity")) fastest = std::max(fastest, v.norm());
    const double dTop = std::abs(surfaceHeight() - top0), dV = std::abs(run.solver().complex().volume() / v0 - 1);
    std::printf("    after 1 s: fastest point %.2e m/s, surface moved %.2e m, volume changed by %.2e\n", fastest, dTop, dV);
    // Measured: 5.6e-8 m/s, 3.6e-11 m, 8.9e-10 (the README cites 5.7e-8, 4e-11, 9e-10); bounds 10x the README's
    // (validation-data §E asks only 1e-3 sqrt(gH) = 7e-4 m/s, 0.1 dx = 7.4e-4 m and 1e-3).
    EXPECT_NEAR(run.solver().fields().time, 1.0, 1e-12);
    EXPECT_LE(fastest, 5.7e-7);
    EXPECT_LE(dTop, 4e-10);
    EXPECT_LE(dV, 9e-9);
}

TEST(StillWater, MovingPointsStayAtRestAndKeepSurfaceAndVolume) {
    const double h = 0.04;
    TestCase c(stillWaterCloud(h), control(1.0, 0.25), solution("secondOrder"));
    SolverRun<2> run(c);
    const double v0 = run.solver().complex().volume();
    double top0 = run.highestFluidPoint();
    run.toEnd();
    const Cloud<2>& cloud = run.solver().cloud();
    const double dTop = std::abs(run.highestFluidPoint() - top0), dV = std::abs(run.solver().complex().volume() / v0 - 1);
    std::printf("    after 1 s: fastest point %.2e m/s, surface moved %.2e m, volume changed by %.2e\n", maxFluidSpeed(cloud),
                dTop, dV);
    // Measured: 1.1e-11 m/s, the surface 4.8e-14 m, the volume 1.3e-13 (README: at rest); bounds 10x (validation-data
    // §E asks only 1e-3 sqrt(gH), 0.1 dx and 1e-3).
    EXPECT_NEAR(run.solver().fields().time, 1.0, 1e-12);
    EXPECT_LE(maxFluidSpeed(cloud), 1.1e-10);
    EXPECT_LE(dTop, 5e-13);
    EXPECT_LE(dV, 1.3e-12);
}

// A restart reads the representative masses back instead of setting m̂ = ρV again: masses changed in the
// written state (all by +1 %) must be what the restarted run carries, to round-off.
TEST(Restart, ReadsTheRepresentativeMassesBack) {
    TestCase c(stillWaterCloud(0.04), control(0.03, 0.03),
               solution("secondOrder") + "representativeMass { enabled yes; } volumeCorrection { enabled yes; }");
    {
        SolverRun<2> run(c);
        run.toEnd();
    }
    const auto file = c.path() / "0.03" / "cloud.vtp";
    Cloud<2> cloud = readCloud<2>(file);
    double total = 0;
    for (double& m : cloud.scalarField("mass")) total += (m *= 1.01);
    writeCloud(cloud, file, 0.03);
    c.setControl(control(0.06, 0.03));
    SolverRun<2> run(c);
    run.toEnd();
    double after = 0;
    for (double m : run.solver().cloud().scalarField("mass")) after += m;
    EXPECT_NEAR(after / total, 1.0, 1e-12);
    EXPECT_NEAR(run.functions().conservation().mass() / total, 1.0, 1e-12);
}

TEST(Restart, FromTheLatestTimeGivesTheUninterruptedResult) {
    const std::string cloudDict = stillWaterCloud(0.04);
    TestCase whole(cloudDict, control(0.06, 0.03), solution("secondOrder"));
    {
        SolverRun<2> run(whole);
        run.toEnd();
    }
    TestCase split(cloudDict, control(0.03, 0.03), solution("secondOrder"));
    {
        SolverRun<2> run(split);
        run.toEnd();
    }
    split.setControl(control(0.06, 0.03));
    {
        SolverRun<2> run(split);
        EXPECT_NEAR(run.time().time(), 0.03, 1e-12);
        run.toEnd();
    }
    const Cloud<2> a = readCloud<2>(whole.path() / "0.06" / "cloud.vtp");
    const Cloud<2> b = readCloud<2>(split.path() / "0.06" / "cloud.vtp");
    ASSERT_EQ(a.size(), b.size());
    double worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, (a.positions()[i] - b.positions()[i]).norm());
    EXPECT_LE(worst, 1e-9); // solver tolerance only (the points of still water barely move: a weak check)
    const auto& va = a.vectorField("velocity");
    const auto& vb = b.vectorField("velocity");
    double worstV = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worstV = std::max(worstV, (va[i] - vb[i]).norm());
    EXPECT_LE(worstV, 1e-9);
    EXPECT_EQ(a.ids(), b.ids());
}

// A written state whose fluid dwindled to three points (first-order movement without correction leaves the
// dam break so), at rest: the fluid point nearest to each of `near`, or with `together` the one nearest to
// near[0] and its two nearest fluid neighbours. Returns how many points took part in the flow at the restart,
// and checks that the three fall freely to t = 0.03 (p = 0, v = g t).
std::size_t restartFromThreePoints(const std::array<Vec<2>, 3>& near, bool together) {
    TestCase c(stillWaterCloud(0.04), control(0.01, 0.01), solution("secondOrder"));
    {
        SolverRun<2> run(c);
        run.toEnd();
    }
    const auto file = c.path() / "0.01" / "cloud.vtp";
    Cloud<2> cloud = readCloud<2>(file);
    std::vector<bool> remove(cloud.size(), false);
    for (std::size_t i = 0; i < cloud.size(); ++i) remove[i] = cloud.kinds()[i] != PointKind::wall;
    const auto keepNearest = [&](const Vec<2>& x) {
        std::size_t nearest = 0;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (remove[i] && (cloud.positions()[i] - x).norm() < best) best = (cloud.positions()[i] - x).norm(), nearest = i;
        remove[nearest] = false;
        return nearest;
    };
    const std::size_t first = keepNearest(near[0]);
    for (int k = 1; k < 3; ++k) keepNearest(together ? cloud.positions()[first] : near[k]);
    cloud.remove(remove);
    for (auto& v : cloud.vectorField("velocity")) v.setZero();
    writeCloud(cloud, file, 0.01);
    c.setControl(control(0.03, 0.01));
    SolverRun<2> run(c);
    const std::size_t taking = run.solver().report().points;
    run.toEnd();
    const Cloud<2>& after = run.solver().cloud();
    std::size_t drops = 0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        if (after.kinds()[i] == PointKind::wall) continue;
        ++drops;
        const Vec<2> v = after.vectorField("velocity")[i];
        EXPECT_NEAR(v.x(), 0.0, 1e-12);
        EXPECT_NEAR(v.y(), -gravity * 0.02, 1e-9);
        EXPECT_EQ(after.scalarField("pressure")[i], 0.0);
    }
    EXPECT_EQ(drops, 3u);
    return taking;
}

// Three neighbours form an admissible triangle and take part, but none has a quadratic stencil: a fresh
// start would stop there (h too small for the spacing), a restart runs on.
TEST(Restart, FromAFluidTooSmallForAStencilFallsFreely) {
    EXPECT_EQ(restartFromThreePoints({Vec<2>(0.25, 0.15)}, true), 3u);
}

// Three lone points are spray: nothing takes part, and the empty systems are not solved.
TEST(Restart, FromSprayAloneFallsFreely) {
    EXPECT_EQ(restartFromThreePoints({Vec<2>(0.1, 0.15), Vec<2>(0.25, 0.15), Vec<2>(0.4, 0.15)}, false), 0u);
}

// Issue 28's probe: a restart from a time whose cloud has no points crashed (the log line indexed the fastest
// point of none); now an InputError naming the file.
TEST(Restart, FromACloudWithoutPointsIsAnError) {
    TestCase c(stillWaterCloud(0.05), control(0.01, 0.01), solution("secondOrder"));
    Cloud<2> empty;
    empty.wallPatches() = {"tank"};
    writeCloud(empty, c.path() / "0" / "cloud.vtp", 0.0);
    std::string message;
    try {
        SolverRun<2> run(c);
    } catch (const InputError& e) {
        message = e.what();
    }
    EXPECT_NE(message.find("0/cloud.vtp: the cloud has no points: nothing to run from"), std::string::npos) << message;
}

// The column of tutorials/damBreak3D over its first 10 steps. The wall points of the side walls beyond the
// column carry p_hyd = 0 (aboveWater): with Neumann rows there GMRES stalled at a relative residual of 6e-2
// after 300 iterations on every step and left the system to the LU. The water-line wall points whose rows have
// lost their diagonal carry the extended surface pressure (weakRowShare): with Neumann rows there the solves
// took up to 27 iterations in these steps (and 30-220 at 1e4 points, with LU fallbacks); with it, up to 6.
TEST(DamBreak3D, HydrostaticSolvesOfTheSurgeConvergeInAFewIterations) {
    TestCase c("dimension 3; spacing { h 0.016; } spacingRatio 0.37;\n"
               "fluid { type box; min (0 0 0); max (0.05715 0.1143 0.05715); }\n"
               "walls ( { name tank; shape { type box; min (0 0 0); max (0.28575 0.2286 0.05715); } fluidSide inside; "
               "wallPoints whole; } );\n",
               control(0.05, 0.05),
               "movement secondOrder; walls { tank { type slip; } }\n"
               "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-8; }\n",
               "rho 1000; nu 1e-6;", "value (0 -9.81 0);");
    c.write("system/gfdmSchemes", "stencil { weightCoeff 6.25; }"); // as the tutorial
    SolverRun<3> run(c);
    int most = 0;
    for (int k = 0; k < 10; ++k) {
        const SolveResult& r = run.solver().report().hydrostatic;
        EXPECT_TRUE(r.converged) << "step " << k;
        EXPECT_LE(r.finalRelativeResidual, 1e-8) << "step " << k;
        most = std::max(most, r.iterations);
        run.step();
    }
    EXPECT_LE(most, 12);
    EXPECT_EQ(run.solver().activeSystem().directSolves, 0u);
}

// A wall point just below the free surface is on the water line (p_dyn = 0; waterLineDepth) even when it shares a
// simplex with an interior point. In the 2D dam break (seed 8, first-order movement) such a left-wall point 0.18 h
// below the column's surface kept a Neumann row in the projection with 7 points in its stencil: p_dyn reached
// -1.15 MPa and the water climbed the wall at 3.7 m/s.
TEST(StillWater, WallPointJustBelowTheSurfaceIsOnTheWaterLine) {
    const double h = 0.02;
    TestCase c(stillWaterCloud(h), control(0.05, 0.05), solution("frozen"));
    Cloud<2> cloud = readCloud<2>(c.path() / "0" / "cloud.vtp");
    std::size_t wall = cloud.size();
    // The next wall point down, lifted to 0.05 h below the surface. Its height over the surface point next to it,
    // along that point's normal (tilted towards the wall at the corner), is then -0.22 h.
    const Vec<2> target(0.0, depth - 0.05 * h);
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] == PointKind::wall && std::abs(cloud.positions()[i].x()) < 1e-12 &&
            cloud.positions()[i].y() < depth - 0.2 * h && // not the wall point at the water line
            (wall == cloud.size() ||
             (cloud.positions()[i] - target).norm() < (cloud.positions()[wall] - target).norm()))
            wall = i;
    ASSERT_LT(wall, cloud.size());
    cloud.positions()[wall] = target;
    // The wall point at the water line goes up out of the water, so that the lifted one shares its simplices with
    // the surface points next to the wall, as well as with interior ones.
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] == PointKind::wall && std::abs(cloud.positions()[i].x()) < 1e-12 &&
            std::abs(cloud.positions()[i].y() - depth) < 1e-9)
            cloud.positions()[i].y() = depth + 0.3 * h;
    writeCloud(cloud, c.path() / "0" / "cloud.vtp", 0.0);
    SolverRun<2> run(c);
    const ActiveSystem<2>& active = run.solver().activeSystem();
    const auto k = std::find(active.toFull.begin(), active.toFull.end(), wall);
    ASSERT_NE(k, active.toFull.end()) << "the wall point is not wetted";
    EXPECT_TRUE(active.contactLine[static_cast<std::size_t>(k - active.toFull.begin())]);
    run.steps(2);
    EXPECT_LE(maxFluidSpeed(run.solver().cloud()), 1e-8 * std::sqrt(gravity * depth));
}

TEST(StillWater, RaisedSurfacePointIsPulledBack) {
    TestCase c(stillWaterCloud(0.02), control(0.05, 0.05), solution("frozen"));
    Cloud<2> cloud = readCloud<2>(c.path() / "0" / "cloud.vtp");
    auto nearest = [&](double x, double y) {
        std::size_t best = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if ((cloud.positions()[i] - Vec<2>(x, y)).norm() < (cloud.positions()[best] - Vec<2>(x, y)).norm()) best = i;
        return best;
    };
    const std::size_t corner = nearest(0.4925, 0.3), middle = nearest(0.25, 0.3);
    const double delta = 1e-4;
    cloud.positions()[corner].y() += delta;
    cloud.positions()[middle].y() += delta;
    writeCloud(cloud, c.path() / "0" / "cloud.vtp", 0.0);
    SolverRun<2> run(c);
    run.steps(1);
    const auto& v = run.solver().cloud().vectorField("velocity");
    EXPECT_LT(v[corner].y(), 0.0);
    EXPECT_LT(v[middle].y(), 0.0);
}

// README (walls as objects): `noSlip` is v = 0, `slip` takes the wall's normal velocity and keeps the fluid's
// tangential one. The first sloshing mode of the tank, v = A (-cosh(ky) sin(kx), sinh(ky) cos(kx)) with k = pi/L
// and A = 0.05 m/s (as tutorials/standingWave, whose walls are slip), run 3 steps under each: with noSlip every
// wall point has v = 0 exactly while the water moves; with slip the wetted walls slide (so the noSlip check is not
// vacuous). Measured (h 0.04): slip, the fastest wall point 0.156 m/s; noSlip 0 exactly; the water's fastest point
// 0.17 m/s in both.
std::pair<double, double> fastestWallAndFluid(const std::string& wallType) {
    TestCase c(stillWaterCloud(0.04), control(1.0, 1.0),
               "movement secondOrder; walls { tank { type " + wallType + "; } }\n"
               "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-12; }\n");
    const auto file = c.path() / "0" / "cloud.vtp";
    Cloud<2> cloud = readCloud<2>(file);
    const double k = 3.14159265358979 / 0.5, a = 0.05;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] == PointKind::wall) continue;
        const Vec<2>& x = cloud.positions()[i];
        cloud.vectorField("velocity")[i] = a * Vec<2>(-std::cosh(k * x.y()) * std::sin(k * x.x()),
                                                      std::sinh(k * x.y()) * std::cos(k * x.x()));
    }
    writeCloud(cloud, file, 0.0);
    SolverRun<2> run(c);
    run.steps(3);
    const Cloud<2>& after = run.solver().cloud();
    double wall = 0, fluid = 0;
    for (std::size_t i = 0; i < after.size(); ++i) {
        const double speed = after.vectorField("velocity")[i].norm();
        if (after.kinds()[i] == PointKind::wall) wall = std::max(wall, speed);
        else fluid = std::max(fluid, speed);
    }
    std::printf("    %s walls: fastest wall point %.3g m/s, fastest fluid point %.3g m/s\n", wallType.c_str(), wall, fluid);
    return {wall, fluid};
}

TEST(Walls, NoSlipHoldsEveryWallPointAtRestWhileSlipLetsTheWaterSlide) {
    const auto [noSlipWall, noSlipFluid] = fastestWallAndFluid("noSlip");
    const auto [slipWall, slipFluid] = fastestWallAndFluid("slip");
    EXPECT_EQ(noSlipWall, 0.0);
    EXPECT_GT(noSlipFluid, 0.1);
    EXPECT_GT(slipWall, 0.1);
    EXPECT_GT(slipFluid, 0.1);
}

} // namespace
} // namespace conflux::test
