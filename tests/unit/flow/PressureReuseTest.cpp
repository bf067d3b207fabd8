// SPDX-License-Identifier: GPL-3.0-or-later
// The pressure systems' AMG hierarchies re-used across steps whose points changed (LinearSolver's row keys)
// and shared by the projection within a step, on the start of tutorials/damBreak (coarser): the flow must be
// the one of fresh hierarchies to the solver tolerance, and the rebuild rules must hold in the time loop. The
// same run checks the projection's divergence figure.
#include "FlowTestSupport.hpp"

#include "flow/ActiveSystem.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace conflux::test {
namespace {

// The dam break of the tutorial (a = 0.05715 m) at h = 0.01, to t = 0.06 (into the surge).
const std::string damBreakCloud = "dimension 2; spacing { h 0.01; } spacingRatio 0.37; seed 1;\n"
                                  "fluid { type box; min (0 0); max (0.05715 0.1143); }\n"
                                  "walls ( { name tank; shape { type box; min (0 0); max (0.28575 0.2286); } "
                                  "fluidSide inside; wallPoints whole; } );\n";

// The correction's solve to 1e-11 (not its default 1e-4), so that the comparisons of fresh and re-used
// hierarchies below see what the pressure solver leaves.
std::string damBreakSolution(const std::string& pressure) {
    return "movement secondOrder; walls { tank { type slip; } }\n"
           "representativeMass { enabled yes; } volumeCorrection { enabled yes; gamma 0.03; tolerance 1e-11; }\n"
           "pointManagement { rMin 0.25; }\n"
           "pressure { solver gmres; preconditioner boomerAMG; " +
           pressure + " }\n";
}

struct DamBreakRun {
    Cloud<2> cloud;
    int steps = 0, setups = 0, mapped = 0;
    std::size_t freshSetups = 0, directSolves = 0, added = 0, removed = 0;
    double divergenceError = 0; ///< the largest of the log's "div" over the steps
};

DamBreakRun damBreak(const std::string& pressure) {
    TestCase c(damBreakCloud, control(0.06, 0.06), damBreakSolution(pressure));
    SolverRun<2> run(c);
    DamBreakRun r;
    while (run.time().running()) {
        run.step();
        ++r.steps;
        r.added += run.solver().report().added;
        r.removed += run.solver().report().removed;
        r.divergenceError = std::max(r.divergenceError, run.solver().report().divergenceError);
    }
    const ActiveSystem<2>& active = run.solver().activeSystem();
    r.cloud = run.solver().cloud();
    r.setups = active.pressureSolver.setupsDone();
    r.mapped = active.pressureSolver.mappedMatrices();
    r.freshSetups = active.freshSetups;
    r.directSolves = active.directSolves;
    return r;
}

TEST(PressureReuse, HierarchiesReusedAcrossChangingPointsGiveTheFlowOfFreshOnes) {
    const DamBreakRun fresh = damBreak("tolerance 1e-11; reuseSetup 1;");
    const DamBreakRun reused = damBreak("tolerance 1e-11; reuseSetup 4;");
    // Points were added and removed and walls wetted, so the hierarchies served other row sets than their own
    // (measured: 1 point added, 15 removed, 52 of 75 matrices mapped).
    EXPECT_GT(fresh.added + fresh.removed, 0u);
    EXPECT_GT(reused.mapped, reused.steps);
    // reuseSetup 1: a hierarchy for the hydrostatic and one for the projection of (nearly) every step; 4: one
    // every fourth step, shared by the projection, unless a re-used one failed.
    EXPECT_GE(fresh.setups, fresh.steps);
    EXPECT_LE(reused.setups, (reused.steps + 1 + 3) / 4 + static_cast<int>(reused.freshSetups) + 1);
    // The same points (point management took the same decisions) in the same places and with the same
    // velocities, to what the tolerance leaves after 37 steps (measured: 1.7e-14 m and 4.3e-13 m/s, the line printed;
    // 6e-15 m once; bounds within 10x).
    ASSERT_EQ(fresh.cloud.ids(), reused.cloud.ids());
    const auto& vf = fresh.cloud.vectorField("velocity");
    const auto& vr = reused.cloud.vectorField("velocity");
    double dx = 0, dv = 0, vmax = 0;
    for (std::size_t i = 0; i < fresh.cloud.size(); ++i) {
        dx = std::max(dx, (fresh.cloud.positions()[i] - reused.cloud.positions()[i]).norm());
        dv = std::max(dv, (vf[i] - vr[i]).norm());
        vmax = std::max(vmax, vf[i].norm());
    }
    std::printf("    reused against fresh hierarchies: positions %.1e m, velocities %.1e m/s (|v|max %.2f m/s)\n", dx, dv, vmax);
    EXPECT_LT(dx, 1.5e-13);
    EXPECT_LT(dv, 4e-12);
}

// The log's "div" (max |div v| h / max |v|) counts the rows where the projection enforces div v = 0. Measured
// over these 74 steps: median 0.16, largest 0.32, at interior points next to the bottom wall under the
// column's toe. Counting the wall points too, whose velocity is imposed, gave 0.54 and 2.3.
TEST(Projection, LoggedDivergenceIsTheInteriorsAndSmall) {
    const DamBreakRun r = damBreak("tolerance 1e-8;");
    EXPECT_GT(r.divergenceError, 0.0);
    EXPECT_LE(r.divergenceError, 0.5);
}

TEST(PressureReuse, AFailedSolveWithAReusedHierarchyIsRetriedWithAFreshOne) {
    // maxIter just above a fresh hierarchy's iterations: the stale ones of later steps fail and are retried
    // with a fresh set-up, which converges (the run would stop otherwise), without the LU.
    const DamBreakRun r = damBreak("tolerance 1e-8; reuseSetup 8; maxIter 14; directFallback no;");
    EXPECT_GT(r.freshSetups, 0u);
    EXPECT_EQ(r.directSolves, 0u);
    EXPECT_EQ(r.steps, damBreak("tolerance 1e-8; reuseSetup 1;").steps);
}

} // namespace
} // namespace conflux::test
