// SPDX-License-Identifier: GPL-3.0-or-later
// A curved container from an STL file: the generated wall points lie on the tessellation (within its distance from
// the true cylinder), and still water in it stays at rest to the hydrostatic tutorial's tolerances.
#include "FlowTestSupport.hpp"

#include "../geometry/Tessellations.hpp"

#include "geometry/StlFile.hpp"

#include <cmath>
#include <numbers>

using namespace conflux;
using namespace conflux::test;

TEST(StlContainer, StillWaterInATessellatedCylinderStaysAtRest) {
    const double radius = 0.1, depth = 0.08;
    for (const int sides : {16, 32, 64}) {
        TempDir stl;
        writeStl(cylinderStl(radius, 0, 0.15, sides), stl.path() / "tank.stl");
        const std::string tank = "{ type stl; file \"" + (stl.path() / "tank.stl").string() + "\"; }";
        TestCase c("dimension 3; spacing { h 0.025; } spacingRatio 0.37; seed 1;\n"
                   "fluid { type intersection; shapes ( " + tank + " { type halfSpace; point (0 0 0.08); normal (0 0 1); } ); }\n"
                   "walls ( { name tank; shape " + tank + " } );\n",
                   control(0.3, 0.3), "walls { tank { type slip; } }\npressure { solver pcg; preconditioner boomerAMG; tolerance 1e-10; }\n",
                   "rho 1000; nu 1e-6;", "value (0 0 -9.81);");
        // The water is the tessellated tank below z = 0.08 (an STL surface in CSG).
        SolverRun<3> run(c);
        // The tessellation's distance from the true cylinder: the sagitta of a side.
        const double sagitta = radius * (1 - std::cos(std::numbers::pi / sides));
        const Cloud<3>& start = run.solver().cloud();
        double off = 0;
        std::size_t wall = 0;
        for (std::size_t i = 0; i < start.size(); ++i) {
            if (start.kinds()[i] != PointKind::wall) continue;
            const Vec<3>& x = start.positions()[i];
            const double r = std::hypot(x.x(), x.y());
            if (x.z() > 1e-9 && x.z() < 0.15 - 1e-9) off = std::max(off, std::max(r - radius, radius - sagitta - r));
            ++wall;
        }
        const double volume0 = run.solver().complex().volume();
        run.toEnd();
        double vMax = 0, top0 = 0;
        const Cloud<3>& cloud = run.solver().cloud();
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (cloud.kinds()[i] != PointKind::wall) {
                vMax = std::max(vMax, cloud.vectorField("velocity")[i].norm());
                top0 = std::max(top0, cloud.positions()[i].z());
            }
        const double dv = run.solver().complex().volume() / volume0 - 1;
        std::printf("still water in a %d-sided STL cylinder: wall points off the tessellation by %.2e m (sagitta %.2e), "
                    "|v|max %.2e m/s after 0.3 s, volume %+.2e, top %.5f m\n",
                    sides, off, sagitta, vMax, dv, top0);
        // Measured (the lines printed; build/tests/flowTests --gtest_filter='StlContainer.*'): |v|max 4.8e-13, 5.5e-13
        // and 5.1e-13 m/s with 16, 32 and 64 sides, the volume -6.0e-14, -6.8e-5 and -3.2e-14, the top 0.08000 m at the
        // 5 digits printed. Bounds: 10x the largest (validation-data §E: 1e-3 sqrt(gH), 1e-3, 0.1 dx), the top 10x
        // the print's resolution.
        EXPECT_GT(wall, 500u);
        EXPECT_LE(off, 1e-12); // the side's wall points lie between the cylinder and its tessellation
        EXPECT_LT(vMax, 5.5e-12);
        EXPECT_LT(std::abs(dv), 6.8e-4);
        EXPECT_NEAR(top0, depth, 5e-5);
    }
}
