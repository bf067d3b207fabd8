// Walls that move (Boundaries.hpp, constant/geometry): exact moving-tank solutions (validation-data §K) and
// the bad input of moving cases.
#include "FlowTestSupport.hpp"

#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"

#include <cmath>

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
template <int D> void expectGalilean(TestCase& c, const Vec<D>& u, double end, double dx) {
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
    EXPECT_LT(dv, 1e-6 * std::sqrt(9.81 * 0.1)) << "max |v - U| after " << t << " s";
    EXPECT_NEAR(top - u[1] * t, top0, 0.1 * dx) << "surface height in the tank's frame";
    double wallError = 0;
    std::size_t k = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] == PointKind::wall)
            wallError = std::max(wallError, (cloud.positions()[i] - walls0[k++] - t * u).norm());
    EXPECT_LT(wallError, 1e-12);
    std::printf("Galilean %dD: max |v - U| %.2e m/s, surface %.2e m, walls %.1e m after %g s (%lld steps)\n", D, dv,
                top - u[1] * t - top0, wallError, t, static_cast<long long>(run.time().timeIndex()));
}

} // namespace

// validation-data §K: still water in a tank translating at U stays at rest relative to the tank.
TEST(MovingTank, StillWaterInATankAtConstantVelocityStaysAtRestRelativeToIt) {
    TestCase c(tank2D(0.04), control(1.0, 0.5), "walls { tank { type movingWall; } }\n" + pressureSolver);
    c.write("constant/geometry", "bodies { tank { motion { type linearMotion; velocity (1 0.2); } } }");
    expectGalilean<2>(c, Vec<2>(1, 0.2), 1.0, 0.37 * 0.04);
}

TEST(MovingTank, StillWaterInATankAtConstantVelocityStaysAtRestRelativeToIt3D) {
    TestCase c(tank3D(0.03), control(1.0, 0.5), "walls { tank { type movingWall; } }\n" + pressureSolver,
               "rho 1000; nu 1e-6;", "value (0 -9.81 0);");
    c.write("constant/geometry", "bodies { tank { motion { type linearMotion; velocity (1 0.2 0.5); } } }");
    expectGalilean<3>(c, Vec<3>(1, 0.2, 0.5), 1.0, 0.37 * 0.03);
}
