// SPDX-License-Identifier: GPL-3.0-or-later
// system/gfdmSolution, constant/transportProperties and constant/g as readFlowSettings reads them: every key at a
// value other than its default arrives where the solver takes it (issue 28, item 5: a key the reader ignored would
// pass a test of the defaults), and the defaults are the documented ones.
#include "flow/FlowSettings.hpp"

#include "core/Case.hpp"
#include "core/Log.hpp"

#include "../core/TestSupport.hpp"

#include <gtest/gtest.h>

#include <string>

namespace conflux::test {
namespace {

FlowSettings<2> readCase(const std::string& gfdmSolution, const std::string& transport, const std::string& g) {
    TempDir dir;
    dir.write("system/gfdmSolution", gfdmSolution);
    dir.write("constant/transportProperties", transport);
    dir.write("constant/g", g);
    Log::setQuiet(true);
    FlowSettings<2> s = readFlowSettings<2>(Case(dir.path()), {"tank", "lid"});
    Log::setQuiet(false);
    return s;
}

TEST(FlowSettings, EveryKeyArrivesWhenSetToANonDefaultValue) {
    const FlowSettings<2> s = readCase(
        "movement firstOrder;\n"
        "divergenceFeedback 0.3;\n"
        "correctionLimit 3;\n"
        "freeSurface { alpha 0.7; closingAlpha 0.5; }\n"
        "pointManagement { enabled no; rMin 0.15; wallDistance 0.3; rMax 0.4; }\n"
        "volume { type localVoronoi; }\n"
        "representativeMass { enabled yes; alphaK 3; smoothing no; }\n"
        "volumeCorrection { enabled yes; gamma 0.02; method pressure; maxDisplacement 0.25; surfaceDisplacement 0.5; "
        "tolerance 1e-3; }\n"
        "walls { tank { type noSlip; } lid { type movingWall; } }\n"
        "pressure { solver pcg; tolerance 1e-7; }\n"
        "velocity { solver gmres; preconditioner none; tolerance 1e-9; }\n",
        "rho 998; nu 2e-6;", "value (1 -9.7);");
    const FlowSettings<2> d;
    EXPECT_EQ(s.movement, Movement::firstOrder);
    EXPECT_EQ(s.divergenceFeedback, 0.3);
    EXPECT_EQ(s.correctionLimit, 3);
    EXPECT_EQ(s.alphaFS, 0.7);
    EXPECT_EQ(s.closingAlphaFS, 0.5);
    EXPECT_FALSE(s.managePoints);
    EXPECT_EQ(s.management.rMin, 0.15);
    EXPECT_EQ(s.management.wallDistance, 0.3);
    EXPECT_EQ(s.management.rMax, 0.4);
    EXPECT_EQ(s.volume.get<std::string>("type"), "localVoronoi");
    EXPECT_TRUE(s.masses.enabled);
    EXPECT_EQ(s.masses.alphaK, 3);
    EXPECT_FALSE(s.masses.smoothing);
    EXPECT_TRUE(s.correction.enabled);
    EXPECT_EQ(s.correction.gamma, 0.02);
    EXPECT_EQ(s.correction.method, CorrectionMethod::pressure);
    EXPECT_EQ(s.correction.maxDisplacement, 0.25);
    EXPECT_EQ(s.correction.surfaceDisplacement, 0.5);
    EXPECT_EQ(s.correction.tolerance, 1e-3);
    ASSERT_EQ(s.wallConditions.size(), 2u);
    EXPECT_STREQ(s.wallConditions[0]->type(), "noSlip");
    EXPECT_STREQ(s.wallConditions[1]->type(), "movingWall");
    EXPECT_EQ(s.wallConditionsAt[0].line, 9);
    EXPECT_EQ(s.pressure.solver, SolverType::pcg);
    EXPECT_EQ(s.pressure.tolerance, 1e-7);
    EXPECT_EQ(s.velocity.solver, SolverType::gmres);
    EXPECT_EQ(s.velocity.preconditioner, PreconditionerType::none);
    EXPECT_EQ(s.velocity.tolerance, 1e-9);
    EXPECT_EQ(s.rho, 998);
    EXPECT_EQ(s.nu, 2e-6);
    EXPECT_EQ(s.g, Vec<2>(1, -9.7));
    // None of them is the default.
    EXPECT_NE(d.movement, s.movement);
    EXPECT_NE(d.divergenceFeedback, s.divergenceFeedback);
    EXPECT_NE(d.correctionLimit, s.correctionLimit);
    EXPECT_NE(d.alphaFS, s.alphaFS);
    EXPECT_NE(d.closingAlphaFS, s.closingAlphaFS);
    EXPECT_NE(d.managePoints, s.managePoints);
    EXPECT_NE(d.masses.alphaK, s.masses.alphaK);
    EXPECT_NE(d.correction.gamma, s.correction.gamma);
    EXPECT_NE(d.correction.method, s.correction.method);
    EXPECT_NE(d.correction.maxDisplacement, s.correction.maxDisplacement);
    EXPECT_NE(d.correction.surfaceDisplacement, s.correction.surfaceDisplacement);
    EXPECT_NE(d.correction.tolerance, s.correction.tolerance);
    EXPECT_NE(d.rho, s.rho);
    EXPECT_NE(d.nu, s.nu);
}

TEST(FlowSettings, OnlyWallsAndPressureAreRequiredAndTheRestTakeTheirDefaults) {
    const FlowSettings<2> s = readCase("walls { tank { type slip; } lid { type slip; } }\npressure { solver gmres; }\n",
                                       "rho 1000; nu 1e-6;", "value (0 -9.81);");
    const FlowSettings<2> d;
    EXPECT_EQ(s.movement, d.movement);
    EXPECT_EQ(s.divergenceFeedback, d.divergenceFeedback);
    EXPECT_EQ(s.correctionLimit, d.correctionLimit);
    EXPECT_EQ(s.alphaFS, d.alphaFS);
    EXPECT_EQ(s.closingAlphaFS, d.closingAlphaFS);
    EXPECT_EQ(s.managePoints, d.managePoints);
    EXPECT_EQ(s.volume.get<std::string>("type"), "delaunayDual");
    EXPECT_EQ(s.masses.enabled, false);
    EXPECT_EQ(s.correction.enabled, false);
    EXPECT_EQ(s.correction.gamma, d.correction.gamma);
    EXPECT_EQ(s.correction.tolerance, d.correction.tolerance);
    EXPECT_EQ(s.velocity.solver, SolverType::bicgstab);
    EXPECT_EQ(s.velocity.preconditioner, PreconditionerType::jacobi);
    EXPECT_EQ(s.velocity.tolerance, 1e-10);
    EXPECT_STREQ(s.wallConditions[0]->type(), "slip");
}

// boundaryAsks wallsAndSurface gives the surface rows' asks to the interior rows before surfaceDisplacement reads
// them: together they would move no surface point, which a user asking for both would not know.
TEST(FlowSettings, SurfaceDisplacementWithTheSurfaceAsksHandedOverIsRejectedWithFileLine) {
    const std::string rest = "walls { tank { type slip; } lid { type slip; } }\npressure { solver gmres; }\n"
                             "representativeMass { enabled yes; }\n";
    try {
        readCase(rest + "volumeCorrection\n{\n    enabled yes;\n    boundaryAsks wallsAndSurface;\n    surfaceDisplacement 1;\n}\n",
                 "rho 1000; nu 1e-6;", "value (0 -9.81);");
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.where().line, 8) << e.what();
        EXPECT_EQ(e.keyword(), "surfaceDisplacement");
        EXPECT_NE(std::string(e.what()).find("gfdmSolution"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("boundaryAsks walls"), std::string::npos) << e.what();
    }
    // Each alone, and surfaceDisplacement with the wall rows' asks handed over, are accepted.
    const FlowSettings<2> walls = readCase(
        rest + "volumeCorrection { enabled yes; boundaryAsks walls; surfaceDisplacement 1; }\n", "rho 1000; nu 1e-6;",
        "value (0 -9.81);");
    EXPECT_EQ(walls.correction.surfaceDisplacement, 1);
    EXPECT_EQ(walls.correction.boundaryAsks, VolumeCorrectionSettings::BoundaryAsks::walls);
    const FlowSettings<2> handOver = readCase(rest + "volumeCorrection { enabled yes; boundaryAsks wallsAndSurface; }\n",
                                              "rho 1000; nu 1e-6;", "value (0 -9.81);");
    EXPECT_EQ(handOver.correction.boundaryAsks, VolumeCorrectionSettings::BoundaryAsks::wallsAndSurface);
}

// method geometric moves the free-surface points by what they ask itself: surfaceDisplacement and boundaryAsks
// wallsAndSurface, which only the GFDM displacement reads, are refused with it rather than ignored.
TEST(FlowSettings, GeometricCorrectionRefusesTheGfdmDisplacementsSurfaceSettingsWithFileLine) {
    const std::string rest = "walls { tank { type slip; } lid { type slip; } }\npressure { solver gmres; }\n"
                             "representativeMass { enabled yes; }\n";
    const auto refused = [&](const std::string& entry, const std::string& keyword) {
        try {
            readCase(rest + "volumeCorrection\n{\n    enabled yes;\n    method geometric;\n    " + entry + "\n}\n",
                     "rho 1000; nu 1e-6;", "value (0 -9.81);");
            ADD_FAILURE() << "no error for " << entry;
        } catch (const InputError& e) {
            EXPECT_EQ(e.where().line, 8) << e.what();
            EXPECT_EQ(e.keyword(), keyword);
            EXPECT_NE(std::string(e.what()).find("method geometric"), std::string::npos) << e.what();
        }
    };
    refused("surfaceDisplacement 0.5;", "surfaceDisplacement");
    refused("boundaryAsks wallsAndSurface;", "boundaryAsks");
    const FlowSettings<2> walls = readCase(rest + "volumeCorrection { enabled yes; method geometric; boundaryAsks walls; }\n",
                                           "rho 1000; nu 1e-6;", "value (0 -9.81);");
    EXPECT_EQ(walls.correction.method, CorrectionMethod::geometric);
    EXPECT_EQ(walls.correction.boundaryAsks, VolumeCorrectionSettings::BoundaryAsks::walls);
}

} // namespace
} // namespace conflux::test
