// SPDX-License-Identifier: GPL-3.0-or-later
// A given initial velocity (setCloudFields): a free drop thrown sideways falls as a rigid body, to round-off,
// in 2D and 3D; a spinning drop starts with its centripetal acceleration and the pressure that holds it; a
// velocity that is not divergence-free is projected at the start.
#include "FlowTestSupport.hpp"

#include "cloud/InitialFields.hpp"
#include "flow/FunctionObjects.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <cstdio>
#include <map>
#include <sstream>

namespace conflux::test {
namespace {

std::string dropCloud(int D, double h, double radius) {
    return "dimension " + std::to_string(D) + "; spacing { h " + std::to_string(h) + "; } spacingRatio 0.37;\n"
           "fluid { type sphere; centre " + std::string(D == 2 ? "(0 0)" : "(0 0 0)") + "; radius " + std::to_string(radius) +
           "; }\nwalls ();\n";
}

const std::string solution = "walls { }\npressure { solver gmres; preconditioner boomerAMG; tolerance 1e-12; }\n";

// setCloudFields on the test case's 0/cloud.vtp.
template <int D>
void setFields(const TestCase& c, const std::string& setFieldsDict) {
    const auto file = c.path() / "0" / "cloud.vtp";
    Cloud<D> cloud = readCloud<D>(file);
    readInitialFields<D>(Dictionary::readString(setFieldsDict, "system/setFieldsDict"), cloud).apply(cloud);
    writeCloud(cloud, file, 0.0);
}

template <int D>
std::map<std::int64_t, Vec<D>> positionsById(const Cloud<D>& c) {
    std::map<std::int64_t, Vec<D>> x;
    for (std::size_t i = 0; i < c.size(); ++i) x[c.ids()[i]] = c.positions()[i];
    return x;
}

// Every point of the drop at x0 + v0 t + g t²/2 with the velocity v0 + g t: the largest deviations.
template <int D>
void expectRigidFall(double h, const Vec<D>& v0, const Vec<D>& g, int steps, double positionTolerance, double velocityTolerance) {
    const std::string gText = D == 2 ? "value (0 -9.81);" : "value (0 -9.81 0);";
    TestCase c(dropCloud(D, h, 0.075), control(1.0, 1.0), solution, "rho 1000; nu 1e-6;", gText);
    std::ostringstream fields;
    fields << "defaultFieldValues { velocity (" << v0.transpose() << "); }";
    setFields<D>(c, fields.str());
    const std::map<std::int64_t, Vec<D>> x0 = positionsById(readCloud<D>(c.path() / "0" / "cloud.vtp"));

    SolverRun<D> run(c);
    run.step();
    {
        const Cloud<D>& cloud = run.solver().cloud();
        const double t = run.time().time();
        double worst = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i)
            worst = std::max(worst, (cloud.vectorField("velocity")[i] - (v0 + t * g)).norm());
        EXPECT_LE(worst, velocityTolerance) << "the first step's velocity";
    }
    run.steps(steps - 1);
    const Cloud<D>& cloud = run.solver().cloud();
    ASSERT_EQ(cloud.size(), x0.size()) << "no point added or merged";
    const double t = run.time().time();
    double dx = 0, dv = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<D> expected = x0.at(cloud.ids()[i]) + t * v0 + 0.5 * t * t * g;
        dx = std::max(dx, (cloud.positions()[i] - expected).norm());
        dv = std::max(dv, (cloud.vectorField("velocity")[i] - (v0 + t * g)).norm());
    }
    std::printf("    %dD after %d steps (t = %.3f s): positions within %.1e m, velocities within %.1e m/s\n", D, steps, t, dx,
                dv);
    EXPECT_GT(t, 0.05);
    EXPECT_LE(dx, positionTolerance) << "after " << steps << " steps, t = " << t;
    EXPECT_LE(dv, velocityTolerance) << "after " << steps << " steps, t = " << t;
}

// Measured: 2D (309 points) positions within 1.3e-15 m and velocities within 1.7e-14 m/s after 100 steps
// (t = 0.21 s); 3D (588 points, h 0.04) 1.0e-15 m and 1.4e-14 m/s after 40 (t = 0.12 s). Bounds within 10x.
TEST(InitialVelocity, AThrownDropFallsAsARigidBody2D) {
    expectRigidFall<2>(0.02, Vec<2>(1.5, 0.5), Vec<2>(0, -9.81), 100, 1e-14, 1.4e-13);
}

TEST(InitialVelocity, AThrownDropFallsAsARigidBody3D) {
    expectRigidFall<3>(0.04, Vec<3>(1.5, 0.5, -0.25), Vec<3>(0, -9.81, 0), 40, 1e-14, 1.4e-13);
}

// movement firstOrder (M1, x^{n+1} = x^n + dt v^n; README: `movement secondOrder|firstOrder|frozen`): the thrown
// drop follows explicit Euler's path, behind the parabola by g Σ dt_n²/2 exactly (v^n = v0 + g t_n), where second
// order (above) is exact. 50 steps (t = 0.097 s): the lag is 1.16e-3 m (measured: every point within 3.4e-16 m of
// it, the velocities within 6.3e-15 m/s of v0 + g t: the line printed); bounds 9x.
TEST(InitialVelocity, AThrownDropWithFirstOrderMovementLagsTheParabolaByHalfGTimesTheSumOfSquaredSteps) {
    const Vec<2> v0(1.5, 0.5), g(0, -9.81);
    TestCase c(dropCloud(2, 0.02, 0.075), control(1.0, 1.0), "movement firstOrder;\n" + solution, "rho 1000; nu 1e-6;",
               "value (0 -9.81);");
    setFields<2>(c, "defaultFieldValues { velocity (1.5 0.5); }");
    const std::map<std::int64_t, Vec<2>> x0 = positionsById(readCloud<2>(c.path() / "0" / "cloud.vtp"));
    SolverRun<2> run(c);
    double sumDt2 = 0;
    for (int k = 0; k < 50; ++k) {
        run.step();
        sumDt2 += run.time().deltaT() * run.time().deltaT();
    }
    const Cloud<2>& cloud = run.solver().cloud();
    ASSERT_EQ(cloud.size(), x0.size()) << "no point added or merged";
    const double t = run.time().time();
    const Vec<2> lag = -0.5 * sumDt2 * g;
    double dx = 0, dv = 0, dSecondOrder = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<2> parabola = x0.at(cloud.ids()[i]) + t * v0 + 0.5 * t * t * g;
        dx = std::max(dx, (cloud.positions()[i] - (parabola + lag)).norm());
        dSecondOrder = std::max(dSecondOrder, (cloud.positions()[i] - parabola).norm());
        dv = std::max(dv, (cloud.vectorField("velocity")[i] - (v0 + t * g)).norm());
    }
    std::printf("    t = %.4f s, lag g sum(dt^2)/2 = %.3e m: positions within %.1e m of it, velocities within %.1e m/s\n", t,
                lag.norm(), dx, dv);
    EXPECT_GT(lag.norm(), 1e-3) << "a lag far above the tolerance";
    EXPECT_NEAR(dSecondOrder, lag.norm(), 3e-15);
    EXPECT_LE(dx, 3e-15);
    EXPECT_LE(dv, 6e-14);
}

// A disc of radius R spinning at ω without gravity: a = -ω² r, p = ρ ω² (r² - R²)/2 (the surface at p = 0).
TEST(InitialVelocity, ASpinningDropStartsWithItsCentripetalAccelerationAndPressure) {
    const double R = 0.1, omega = 4, rho = 1000;
    TestCase c(dropCloud(2, 0.01, R), control(1.0, 1.0), solution, "rho 1000; nu 1e-6;", "value (0 0);");
    setFields<2>(c, "defaultFieldValues { velocity (\"-4*y\" \"4*x\"); }");
    SolverRun<2> run(c);
    const Cloud<2>& cloud = run.solver().cloud();
    const auto& a = cloud.vectorField("acceleration");
    const auto& v = cloud.vectorField("velocity");
    const auto& p = cloud.scalarField("pressure");
    double da = 0, dp = 0, dv = 0, daInterior = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<2> r = cloud.positions()[i];
        dv = std::max(dv, (v[i] - omega * Vec<2>(-r.y(), r.x())).norm());
        da = std::max(da, (a[i] + omega * omega * r).norm());
        if (cloud.kinds()[i] == PointKind::interior) daInterior = std::max(daInterior, (a[i] + omega * omega * r).norm());
        dp = std::max(dp, std::abs(p[i] - 0.5 * rho * omega * omega * (r.squaredNorm() - R * R)));
    }
    // Measured (2074 points): the rotation unchanged by the start's projection to 2.5e-16 m/s; the acceleration
    // of the interior points within 2.2e-13 m/s² and the pressure within 3e-11 Pa (the quadratic stencils are
    // exact for p = ρ ω² r²/2); at the surface points, whose gradients are linear fits, within 0.071 m/s², 4.5 %
    // of ω² R = 1.6 m/s². Before the start solved for it, a = 0 and p = 0: errors of 100 %.
    EXPECT_LE(dv, 2e-15);
    EXPECT_LE(daInterior, 2e-12);
    EXPECT_LE(da, 0.1);
    EXPECT_LE(dp, 3e-10);
}

// v = (x, 0) in a free disc of radius R: div v = 1/s. Its projection with p = 0 on the surface is v - ∇φ,
// Δφ = 1, φ(R) = 0: φ = (r² - R²)/4 and the projected field (x/2, -y/2), which the start must give.
TEST(InitialVelocity, ADivergentVelocityIsProjectedAtTheStart) {
    TestCase c(dropCloud(2, 0.01, 0.1), control(1.0, 1.0), solution, "rho 1000; nu 1e-6;", "value (0 0);");
    setFields<2>(c, "defaultFieldValues { velocity (x 0); }");
    SolverRun<2> run(c);
    const Cloud<2>& cloud = run.solver().cloud();
    const auto& v = cloud.vectorField("velocity");
    double interior = 0, surface = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<2> x = cloud.positions()[i];
        const double e = (v[i] - Vec<2>(x.x() / 2, -x.y() / 2)).norm();
        (cloud.kinds()[i] == PointKind::interior ? interior : surface) = std::max(cloud.kinds()[i] == PointKind::interior ? interior : surface, e);
    }
    // Measured: 6.9e-15 m/s at the interior points (quadratic stencils, exact for φ), 2.1e-3 m/s at the surface
    // points (linear fits; 4 % of the speed there, 0.05 m/s).
    EXPECT_LE(interior, 7e-14);
    EXPECT_LE(surface, 4e-3);
}

// volumeBudget's split of the movement: in the plane strain v = (x/2, -y/2) (divergence-free, so the start's
// projection keeps it), a first-order move x + dt v maps every simplex linearly, and its area changes by
// det(I + dt ∇v) - 1 = -dt²/4 exactly: the last complex's simplices at the moved points must say so, all of it
// in the simplices with a surface corner and those without, none at walls (a free drop).
TEST(VolumeBudget, TheMovedSimplicesOfAStrainedDropShrinkByTheMapsDeterminant) {
    const double dt = 2e-3;
    TestCase c(dropCloud(2, 0.01, 0.1),
               "startFrom latestTime; endTime 1; deltaT " + std::to_string(dt) +
                   "; adjustTimeStep no; writeControl timeStep; writeInterval 100;\n"
                   "functions { budget { type volumeBudget; } }\n",
               "movement firstOrder;\n" + solution, "rho 1000; nu 1e-6;", "value (0 0);");
    setFields<2>(c, "defaultFieldValues { velocity (\"x/2\" \"-y/2\"); }");
    SolverRun<2> run(c);
    const double v0 = run.solver().complex().volume();
    run.step();
    const auto* budget = dynamic_cast<const VolumeBudget<2>*>(run.functions().find("budget"));
    ASSERT_NE(budget, nullptr);
    const VolumeChanges& sums = budget->sums();
    const double simplices = sums.movementAtSurface + sums.movementAtWalls + sums.movementInside;
    // Measured: 1.000000000 dt²/4 of the volume (to 1e-9 of it), 8 % of it in the simplices with a surface corner;
    // the movement as a whole (the complex after the move) the same.
    EXPECT_NEAR(simplices / v0, -dt * dt / 4, 1e-10 * dt * dt);
    EXPECT_EQ(sums.movementAtWalls, 0.0);
    EXPECT_LT(sums.movementAtSurface, 0.0);
    EXPECT_LT(sums.movementInside, 0.0);
    std::printf("    simplices %.9e of dt^2/4 (surface %.3e, inside %.3e), movement %.3e\n", -simplices / v0 / (dt * dt / 4),
                sums.movementAtSurface / v0, sums.movementInside / v0, sums.movement / v0);
}

// A dye of the user's own in still water whose h shrinks in a zone (hole filling adds points): the new points
// take the dye of their donors, bounded by theirs (0 and 1), and deep inside either side its value.
TEST(InitialFields, ADyeIsCarriedToTheNewPointsOfHoleFilling) {
    TestCase c("dimension 2; spacing { h 0.04; refinementZones ( { shape { type box; min (0.1 0.05); max (0.4 0.25); } "
               "hTable ((0 0.04) (0.02 0.025)); transition 0.05; } ); } spacingRatio 0.37;\n"
               "fluid { type box; min (0 0); max (0.5 0.3); }\n"
               "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.4); } fluidSide inside; } );\n",
               "startFrom latestTime; endTime 0.03; deltaT 2e-3; adjustTimeStep no; writeControl timeStep; writeInterval 100;\n",
               "movement secondOrder; walls { tank { type slip; } }\n"
               "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-10; }\n");
    setFields<2>(c, "defaultFieldValues { dye 0; } regions ( { shape { type box; min (-1 -1); max (0.25 1); } fieldValues { dye 1; } } );");
    const std::size_t before = readCloud<2>(c.path() / "0" / "cloud.vtp").size();
    SolverRun<2> run(c);
    run.toEnd();
    const Cloud<2>& cloud = run.solver().cloud();
    ASSERT_GT(cloud.size(), before + 20) << "hole filling added points";
    const auto& dye = cloud.scalarField("dye");
    std::size_t deepLeft = 0, deepRight = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.ids()[i] < static_cast<std::int64_t>(before) || cloud.kinds()[i] == PointKind::wall) continue;
        EXPECT_GE(dye[i], 0.0);
        EXPECT_LE(dye[i], 1.0);
        const double x = cloud.positions()[i].x();
        if (x < 0.2) {
            EXPECT_EQ(dye[i], 1.0) << "at x = " << x;
            ++deepLeft;
        }
        if (x > 0.3) {
            EXPECT_EQ(dye[i], 0.0) << "at x = " << x;
            ++deepRight;
        }
    }
    EXPECT_GT(deepLeft, 5u);
    EXPECT_GT(deepRight, 5u);
}

} // namespace
} // namespace conflux::test
