// SPDX-License-Identifier: GPL-3.0-or-later
// The volume correction of the paper's §6 with the sign of METHOD §10.3: a drop at rest (no gravity)
// whose points were squeezed (or stretched) by 1 % after its representative masses were set must get its
// volume back within a few steps, without moving otherwise; Σ m̂ stays exact.
#include "FlowTestSupport.hpp"

#include "flow/FunctionObjects.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

namespace conflux::test {
namespace {

const std::string dropCloud = "dimension 2; spacing { h 0.02; } spacingRatio 0.37;\n"
                              "fluid { type sphere; centre (0.25 0.25); radius 0.1; }\n"
                              "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.5); } fluidSide inside; } );\n";
const std::string corrected = "walls { tank { type slip; } }\n"
                              "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-10; }\n"
                              "representativeMass { enabled yes; } volumeCorrection { enabled yes; }\n";

// Masses of the drop as generated, then its fluid points scaled about the centre so that its area changes
// by the factor `area`; returns the case, ready to restart from time 0.
void squeeze(const TestCase& c, double area) {
    {
        SolverRun<2> first(c);
        first.solver().write(); // 0/cloud.vtp with m̂ = ρV of the generated drop, 0/uniform/time with V0
    }
    const auto file = c.path() / "0" / "cloud.vtp";
    Cloud<2> cloud = readCloud<2>(file);
    const Vec<2> centre(0.25, 0.25);
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] != PointKind::wall)
            cloud.positions()[i] = centre + std::sqrt(area) * (cloud.positions()[i] - centre);
    writeCloud(cloud, file, 0.0);
}

const std::string geometric = "walls { tank { type slip; } }\n"
                              "pressure { solver gmres; preconditioner boomerAMG; tolerance 1e-10; }\n"
                              "representativeMass { enabled yes; } volumeCorrection { enabled yes; method geometric; }\n";

void recovers(double area, const std::string& solution = corrected, double bound = 3e-6) {
    TestCase c(dropCloud, control(0.05, 1), solution, "rho 1000; nu 1e-6;", "value (0 0);");
    squeeze(c, area);
    SolverRun<2> run(c);
    const double v0 = run.solver().initialVolume();
    const double m0 = totalMass(run.solver().cloud());
    std::vector<double> errors;
    for (int k = 0; k < 10; ++k) {
        run.step();
        errors.push_back(run.functions().conservation().volume() / v0 - 1);
    }
    std::printf("    area x %.2f: volume error after steps 1..10:", area);
    for (double e : errors) std::printf(" %.1e", e);
    std::printf("\n    mass drift %.1e\n", totalMass(run.solver().cloud()) / m0 - 1);
    // Measured after 10 steps (the lines printed; build/tests/flowTests --gtest_filter='VolumeCorrection.*'): 3.5e-7
    // squeezed and 3.7e-7 stretched (README: 4e-7), the mass drift 6.7e-16 and 8.9e-16 (README: exact to 1e-15); the
    // bounds keep a margin of 8 and 5.6. Method geometric: 7.8e-10 and 1.7e-10, the mass drift 0 and 8.9e-16;
    // its bound 1e-8 keeps a margin of 13.
    EXPECT_GT(std::abs(errors.front()), 0.005) << "the first step measures the squeezed volume";
    EXPECT_LE(std::abs(errors.back()), bound);
    EXPECT_NEAR(totalMass(run.solver().cloud()) / m0, 1.0, 5e-15);
}

} // namespace

TEST(VolumeCorrection, SqueezedDropExpandsBackToItsVolume) { recovers(0.99); }
TEST(VolumeCorrection, StretchedDropContractsBackToItsVolume) { recovers(1.01); }
TEST(VolumeCorrection, SqueezedDropExpandsBackToItsVolumeByTheGeometricMethod) { recovers(0.99, geometric, 1e-8); }
TEST(VolumeCorrection, StretchedDropContractsBackToItsVolumeByTheGeometricMethod) { recovers(1.01, geometric, 1e-8); }

// A step whose displacement would move a point further than maxDisplacement h is skipped whole (the
// dam break's near-null projection modes asked up to 20 h); below the bound the correction acts as before.
// The volumeBudget function object on the squeezed drop: the recovery is the correction's, the drop at rest
// hardly moves, and the columns add up to the volume. Measuring does not change the run.
TEST(VolumeCorrection, VolumeBudgetPutsTheRecoveryInTheCorrectionColumn) {
    const std::string budget = "functions { budget { type volumeBudget; } }\n";
    TestCase c(dropCloud, control(0.05, 1) + budget, corrected, "rho 1000; nu 1e-6;", "value (0 0);");
    squeeze(c, 0.99);
    TestCase plain(dropCloud, control(0.05, 1), corrected, "rho 1000; nu 1e-6;", "value (0 0);");
    squeeze(plain, 0.99);
    SolverRun<2> run(c), unmeasured(plain);
    const double squeezed = run.solver().complex().volume();
    run.steps(10);
    unmeasured.steps(10);
    EXPECT_EQ(run.solver().cloud().positions(), unmeasured.solver().cloud().positions());

    const auto* b = dynamic_cast<const VolumeBudget<2>*>(run.functions().find("budget"));
    ASSERT_NE(b, nullptr);
    const VolumeChanges& sums = b->sums();
    const double v0 = run.solver().initialVolume(); // the unsqueezed drop's, from 0/uniform/time
    std::printf("    squeezed by %.2e; sums: movement %.2e, management %.2e, correction %.2e (of its simplices %.2e), asked "
                "%.2e (at the surface %.2e, at walls %.2e), deficit at the end %.2e (of V0)\n",
                squeezed / v0 - 1, sums.movement / v0, sums.management / v0, sums.correction / v0,
                sums.correctionOfSimplices / v0, sums.asked / v0, sums.askedAtSurface / v0, sums.askedAtWalls / v0,
                sums.deficit / v0);
    EXPECT_NEAR(sums.volume, squeezed + sums.movement + sums.management + sums.correction, 1e-14 * v0);
    EXPECT_NEAR(sums.correction / v0, 1 - squeezed / v0, 1e-3);
    std::printf("    correction less its simplices' part: %.1e of the correction\n",
                (sums.correction - sums.correctionOfSimplices) / sums.correction);
    EXPECT_NEAR(sums.correctionOfSimplices, sums.correction, 1e-9 * sums.correction); // 2.8e-13: no simplex changed
    EXPECT_LE(std::abs(sums.movement) + std::abs(sums.management), 1e-3 * v0);
    // What was asked: 1.10e-2 V0 for 1.00e-2 delivered (0.9e-3 of it at the surface, whose rows hold q = 0), and
    // the deficit the masses saw at the end 3.5e-7 V0.
    EXPECT_GE(sums.asked, sums.correction);
    EXPECT_LE(sums.asked, 1.2 * sums.correction);
    EXPECT_GT(sums.askedAtSurface, 0.0);
    EXPECT_EQ(sums.askedAtWalls, 0.0); // a free drop
    EXPECT_LE(std::abs(sums.deficit), 1e-5 * v0);
    // The file: the same sums in its last row, volume(t0) in its header.
    std::ifstream in(c.path() / "postProcessing" / "budget" / "0" / "budget.dat");
    std::string header, comment, line, last;
    std::getline(in, header);
    std::getline(in, comment);
    while (std::getline(in, line)) last = line;
    EXPECT_EQ(header, "# time volume movement management correction movementAtSurface movementAtWalls movementInside "
                      "closedGaps asked askedAtSurface askedAtWalls deficit correctionOfSimplices");
    std::istringstream row(last);
    double t, volume, movement, management, correction, atSurface, atWalls, inside, closedGaps, asked, askedAtSurface,
        askedAtWalls, deficit, ofSimplices;
    row >> t >> volume >> movement >> management >> correction >> atSurface >> atWalls >> inside >> closedGaps >> asked >>
        askedAtSurface >> askedAtWalls >> deficit >> ofSimplices;
    EXPECT_NEAR(ofSimplices, sums.correctionOfSimplices, 1e-8 * std::abs(sums.correctionOfSimplices));
    EXPECT_EQ(closedGaps, 0.0); // a drop at rest
    EXPECT_NEAR(asked, sums.asked, 1e-8 * std::abs(sums.asked));
    EXPECT_NEAR(deficit, sums.deficit, 1e-8 * v0);
    EXPECT_NEAR(correction, sums.correction, 1e-8 * std::abs(sums.correction));
    EXPECT_NEAR(volume, sums.volume, 1e-8 * sums.volume);
}

// The budget's correctionOfSimplices: what the step's own simplices take at the displaced points. The geometric
// method moves the points so that each fluid point's share of them changes by its ask, so on the squeezed drop
// (no walls in its complex) their change is the ask to the solve's tolerance; building the complex again on the
// displaced points changes little more on a drop at rest.
TEST(VolumeCorrection, VolumeBudgetShowsTheGeometricDisplacementDeliversItsAskOnTheSimplices) {
    TestCase c(dropCloud, control(0.05, 1) + "functions { budget { type volumeBudget; } }\n", geometric,
               "rho 1000; nu 1e-6;", "value (0 0);");
    squeeze(c, 0.99);
    SolverRun<2> run(c);
    run.step();
    const auto* b = dynamic_cast<const VolumeBudget<2>*>(run.functions().find("budget"));
    ASSERT_NE(b, nullptr);
    const VolumeChanges& sums = b->sums();
    std::printf("    first step: asked %.6e, of the simplices %.6e (%+.1e of the ask), correction %.6e (%+.1e)\n",
                sums.asked, sums.correctionOfSimplices, sums.correctionOfSimplices / sums.asked - 1, sums.correction,
                sums.correction / sums.asked - 1);
    // Measured: +2.4e-3 of the ask on the simplices (the displacement's second-order term: the ask is 0.5 % of the
    // drop), the correction the same to 1e-16 of V0.
    EXPECT_GT(sums.asked, 0.0);
    EXPECT_NEAR(sums.correctionOfSimplices / sums.asked, 1.0, 5e-3);
    EXPECT_NEAR(sums.correction, sums.correctionOfSimplices, 1e-3 * sums.asked);
}

// surfaceDisplacement: the squeezed drop's free-surface points ask as its interior does, but their rows of the
// artificial-pressure solve hold q = 0; moved along their normals by what they ask, the drop gets more of its
// volume back in the first step (delivered / asked from the budget's columns).
TEST(VolumeCorrection, SurfaceDisplacementDeliversWhatTheSurfacePointsAsk) {
    const auto firstStep = [](double surface) {
        std::string solution = corrected;
        solution.replace(solution.find("volumeCorrection { enabled yes; }"), std::string("volumeCorrection { enabled yes; }").size(),
                         "volumeCorrection { enabled yes; surfaceDisplacement " + std::to_string(surface) + "; }");
        TestCase c(dropCloud, control(0.05, 1) + "functions { budget { type volumeBudget; } }\n", solution,
                   "rho 1000; nu 1e-6;", "value (0 0);");
        squeeze(c, 0.99);
        SolverRun<2> run(c);
        run.step();
        const VolumeChanges& sums = dynamic_cast<const VolumeBudget<2>*>(run.functions().find("budget"))->sums();
        return std::array<double, 3>{sums.correction / sums.asked, sums.askedAtSurface / sums.asked,
                                     sums.volume / run.solver().initialVolume() - 1};
    };
    const auto off = firstStep(0), on = firstStep(1);
    std::printf("    delivered / asked in the first step: %.3f without, %.3f with (surface rows ask %.3f of it); volume "
                "error after it (the complex's, after the correction) %.2e and %.2e\n", off[0], on[0], off[1], off[2], on[2]);
    // Measured: 0.927 without, 0.999 with (the surface rows ask 0.071 of it); the volume after it -8.7e-4 and
    // -1.7e-4 off V0 (squeezed by 1e-2).
    EXPECT_NEAR(off[0], 0.927, 0.02);
    EXPECT_NEAR(on[0], 1.0, 0.02);
    EXPECT_LT(std::abs(on[2]), 0.3 * std::abs(off[2]));
}

TEST(VolumeCorrection, StepAskingMoreThanMaxDisplacementIsSkipped) {
    std::string bounded = corrected;
    bounded.replace(bounded.find("volumeCorrection { enabled yes; }"), std::string("volumeCorrection { enabled yes; }").size(),
                    "volumeCorrection { enabled yes; maxDisplacement 1e-6; }");
    TestCase c(dropCloud, control(0.05, 1), bounded, "rho 1000; nu 1e-6;", "value (0 0);");
    squeeze(c, 0.99);
    SolverRun<2> run(c);
    const double v0 = run.solver().initialVolume();
    for (int k = 0; k < 5; ++k) run.step();
    EXPECT_EQ(run.solver().report().correctionsSkipped, 5u);
    EXPECT_EQ(run.solver().report().maxDisplacement, 0.0);
    EXPECT_GT(std::abs(run.functions().conservation().volume() / v0 - 1), 0.005) << "nothing restored the volume";

    TestCase free(dropCloud, control(0.05, 1), corrected, "rho 1000; nu 1e-6;", "value (0 0);");
    squeeze(free, 0.99);
    SolverRun<2> unbounded(free);
    unbounded.step();
    EXPECT_EQ(unbounded.solver().report().correctionsSkipped, 0u);
    EXPECT_GT(unbounded.solver().report().maxDisplacement, 1e-6) << "the bound above must be below what is asked";
    EXPECT_LT(unbounded.solver().report().maxDisplacement, 0.5);
}

// The artificial-pressure solve stops at its own tolerance (default 1e-4), not the projection's: the drop gets
// the same volume back as with a solve to 1e-10, in fewer iterations.
TEST(VolumeCorrection, SolvedToItsOwnToleranceRecoversTheSameVolumeInFewerIterations) {
    auto recovery = [](const std::string& correction) {
        std::string settings = corrected;
        settings.replace(settings.find("volumeCorrection { enabled yes; }"),
                         std::string("volumeCorrection { enabled yes; }").size(), correction);
        TestCase c(dropCloud, control(0.05, 1), settings, "rho 1000; nu 1e-6;", "value (0 0);");
        squeeze(c, 0.99);
        SolverRun<2> run(c);
        const double v0 = run.solver().initialVolume();
        std::pair<std::vector<double>, int> r{{}, 0};
        for (int k = 0; k < 5; ++k) {
            run.step();
            r.first.push_back(run.functions().conservation().volume() / v0 - 1);
            r.second += run.solver().report().artificial.iterations;
        }
        return r;
    };
    const auto [tight, tightIterations] = recovery("volumeCorrection { enabled yes; tolerance 1e-10; }");
    const auto [loose, looseIterations] = recovery("volumeCorrection { enabled yes; }");
    std::printf("    artificial-pressure iterations over 5 steps: %d at 1e-10, %d at the default 1e-4\n",
                tightIterations, looseIterations);
    EXPECT_LT(looseIterations, tightIterations);
    for (std::size_t k = 0; k < tight.size(); ++k)
        EXPECT_NEAR(loose[k], tight[k], 1e-6) << "step " << k + 1;
}

TEST(VolumeCorrection, SolveToleranceOutsideItsRangeIsRejectedWithFileLine) {
    for (const std::string value : {"0", "0.5"}) {
        std::string bad = corrected;
        bad.replace(bad.find("volumeCorrection { enabled yes; }"),
                    std::string("volumeCorrection { enabled yes; }").size(),
                    "volumeCorrection { enabled yes; tolerance " + value + "; }");
        TestCase c(dropCloud, control(0.05, 1), bad, "rho 1000; nu 1e-6;", "value (0 0);");
        try {
            SolverRun<2> run(c);
            ADD_FAILURE() << "tolerance " << value << " was accepted";
        } catch (const InputError& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("gfdmSolution:"), std::string::npos) << what;
            EXPECT_NE(what.find("tolerance"), std::string::npos) << what;
        }
    }
}

TEST(VolumeCorrection, NonPositiveMaxDisplacementIsRejectedWithFileLine) {
    std::string bad = corrected;
    bad.replace(bad.find("volumeCorrection { enabled yes; }"), std::string("volumeCorrection { enabled yes; }").size(),
                "volumeCorrection { enabled yes; maxDisplacement 0; }");
    TestCase c(dropCloud, control(0.05, 1), bad, "rho 1000; nu 1e-6;", "value (0 0);");
    try {
        SolverRun<2> run(c);
        FAIL() << "maxDisplacement 0 was accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("gfdmSolution"), std::string::npos) << what;
        EXPECT_NE(what.find("maxDisplacement"), std::string::npos) << what;
    }
}

// boundaryAsks: a layer 0.04 m deep on the floor (five points; no gravity) shortened by 1 % along the floor after
// its masses were set. Its wall and free-surface rows ask a fifth of what it asks, which the solve drops (the
// paper's way); handed to the interior rows of their supports, the first step delivers more of it. Method geometric
// moves the free-surface points too, and with the wall points' asks handed to the fluid delivers all of it.
TEST(VolumeCorrection, BoundaryAsksHandedToInteriorRowsAreDelivered) {
    const std::string layer = "dimension 2; spacing { h 0.02; } spacingRatio 0.37;\n"
                              "fluid { type box; min (0.1 0); max (0.4 0.04); }\n"
                              "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.5); } fluidSide inside; } );\n";
    const auto firstStep = [&](const std::string& asks) {
        std::string solution = corrected;
        solution.replace(solution.find("volumeCorrection { enabled yes; }"), std::string("volumeCorrection { enabled yes; }").size(),
                         "volumeCorrection { enabled yes; boundaryAsks " + asks + "; }");
        TestCase c(layer, control(0.05, 1) + "functions { budget { type volumeBudget; } }\n", solution,
                   "rho 1000; nu 1e-6;", "value (0 0);");
        {
            SolverRun<2> first(c);
            first.solver().write();
        }
        const auto file = c.path() / "0" / "cloud.vtp";
        Cloud<2> cloud = readCloud<2>(file);
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (cloud.kinds()[i] != PointKind::wall) cloud.positions()[i].x() = 0.25 + 0.99 * (cloud.positions()[i].x() - 0.25);
        writeCloud(cloud, file, 0.0);
        SolverRun<2> run(c);
        run.step();
        const VolumeChanges& sums = dynamic_cast<const VolumeBudget<2>*>(run.functions().find("budget"))->sums();
        return std::array<double, 3>{sums.correction / sums.asked, (sums.askedAtSurface + sums.askedAtWalls) / sums.asked,
                                     sums.volume / run.solver().initialVolume() - 1};
    };
    const auto dropped = firstStep("dropped"), walls = firstStep("walls"), both = firstStep("wallsAndSurface");
    const auto geometricDropped = firstStep("dropped; method geometric"), geometricWalls = firstStep("walls; method geometric");
    std::printf("    method geometric: delivered / asked %.3f dropped, %.3f walls; volume error after it %.2e, %.2e\n",
                geometricDropped[0], geometricWalls[0], geometricDropped[2], geometricWalls[2]);
    std::printf("    delivered / asked in the first step: %.3f dropped, %.3f walls, %.3f wallsAndSurface (wall and surface "
                "rows ask %.3f of it); volume error after it %.2e, %.2e, %.2e\n",
                dropped[0], walls[0], both[0], dropped[1], dropped[2], walls[2], both[2]);
    // Measured: 0.700 dropped, 0.758 walls, 0.875 wallsAndSurface (the wall and surface rows ask 0.208); the volume
    // after it -2.57e-3, -2.04e-3 and -9.75e-4 off V0 (shortened by 1e-2). Bounds: half the measured gains.
    EXPECT_GT(dropped[1], 0.15); // the boundary rows ask a fifth
    EXPECT_GT(walls[0], dropped[0] + 0.03);
    EXPECT_GT(both[0], walls[0] + 0.06);
    EXPECT_LT(std::abs(both[2]), 0.5 * std::abs(dropped[2]));
    // Method geometric, measured: 0.917 with the wall points' asks dropped (what the fluid points ask arrives), 1.000
    // with them handed to the fluid corners of their simplices; the volume after it -5.96e-4 and +1.63e-4 off V0.
    EXPECT_GT(geometricDropped[0], dropped[0] + 0.1);
    EXPECT_NEAR(geometricWalls[0], 1.0, 0.02);
    EXPECT_LT(std::abs(geometricWalls[2]), 0.5 * std::abs(both[2]));
}

} // namespace conflux::test
