// SPDX-License-Identifier: GPL-3.0-or-later
// Drops that enter a case (constant/injectionProperties, flow/Injectors.hpp): the releases, the ledger that books
// them, restarts that continue the sequence, and the errors for drops that cannot be released.
#include "FlowTestSupport.hpp"

#include "flow/Injectors.hpp"
#include "geometry/Primitives.hpp"

#include <cmath>
#include <numbers>

using namespace conflux;
using namespace conflux::test;

namespace {

// A 2D tank with no fluid at the start; h 0.04 as the paper's coarsest drops (85 points per drop of 0.15 m).
const char* emptyTank = R"(
dimension 2;
spacing { h 0.04; }
walls ( { name tank; shape { type box; min (0 0); max (1 1.2); } fluidSide inside; } );
)";

std::string solution(bool masses) {
    const std::string on = masses ? "yes" : "no";
    return "walls { tank { type slip; } }\nrepresentativeMass { enabled " + on + "; }\nvolumeCorrection { enabled " +
           on + "; gamma 0.03; }\npressure { solver gmres; preconditioner boomerAMG; tolerance 1e-8; }\n";
}

const char* rain = R"(
injectors
{
    rain { type drops; diameter 0.15; positions ((0.4 0.9) (0.6 0.9)); period 0.2; }
}
)";

// The paper's fluid (rho 1, nu 0.051: Re about 15 for its drops).
const char* viscous = "rho 1; nu 0.051;";

std::unique_ptr<TestCase> dropsCase(bool masses, const std::string& injection = rain, double endTime = 0.45,
                                    double writeInterval = 0.1) {
    auto c = std::make_unique<TestCase>(emptyTank, control(endTime, writeInterval), solution(masses), viscous);
    c->write("constant/injectionProperties", injection);
    return c;
}


} // namespace

TEST(Injection, DropVolumesAreTheExactOnes) {
    EXPECT_DOUBLE_EQ(dropVolume<3>(0.15), std::numbers::pi * 0.15 * 0.15 * 0.15 / 6);
    EXPECT_DOUBLE_EQ(dropVolume<2>(0.15), std::numbers::pi * 0.15 * 0.15 / 4);
}

TEST(Injection, ACaseWithoutFluidGeneratesOnlyItsWalls) {
    const TestCase c(emptyTank, control(0.1, 0.1), solution(false), viscous);
    const Cloud<2> cloud = readCloud<2>(c.path() / "0" / "cloud.vtp");
    ASSERT_GT(cloud.size(), 100u);
    for (PointKind k : cloud.kinds()) EXPECT_EQ(k, PointKind::wall);
}

// Each release appends one drop of the generator's cloud at its centre, at rest, with a = g; the expected volume
// counts the drops at their exact volume; the masses they get add up to rho V_drop each, so that the total mass
// is what entered, to round-off, at every step.
TEST(Injection, DropsEnterAtTheirPeriodAndTheLedgerCloses) {
    const auto c = dropsCase(true);
    SolverRun<2> run(*c);
    const double vDrop = dropVolume<2>(0.15);
    // Release k: the generator's drop at its centre with the seed 1 + k, as pointCloudGenerate would make it.
    auto drop = [](std::int64_t k) {
        PointCloudSpec<2> spec;
        spec.fluid = std::make_shared<Sphere<2>>(Vec<2>(k % 2 == 0 ? 0.4 : 0.6, 0.9), 0.075);
        spec.spacing = SpacingField<2>(0.04);
        spec.seed = 1 + static_cast<std::uint64_t>(k);
        return generatePointCloud(spec);
    };
    ASSERT_EQ(run.solver().ledger().volumeIn, vDrop);
    const std::size_t perDrop = drop(0).size();
    std::size_t fluid = 0;
    for (PointKind k : run.solver().cloud().kinds()) fluid += k != PointKind::wall;
    EXPECT_EQ(fluid, perDrop);
    EXPECT_NEAR(totalMass(run.solver().cloud()), vDrop, 1e-15); // rho = 1

    std::size_t injected = perDrop, releases = 1;
    while (run.time().running()) {
        run.step();
        for (const Release& r : run.solver().releases()) {
            ++releases;
            injected += r.count;
            EXPECT_EQ(r.volume, vDrop);
            // The generator's drop, released at rest (no velocity given) in this step, whose flow solve gave it
            // dt g (a drop in free fall has no pressure) and whose correction moved its points by far less than h.
            const Cloud<2> expected = drop(r.index);
            ASSERT_EQ(r.count, expected.size());
            const double dt = run.time().deltaT();
            for (std::size_t j = 0; j < r.count; ++j) {
                EXPECT_LT((run.solver().cloud().positions()[r.first + j] - expected.positions()[j]).norm(), 0.01 * 0.04);
                EXPECT_LT((run.solver().cloud().vectorField("velocity")[r.first + j] - Vec<2>(0, -9.81 * dt)).norm(), 1e-9);
            }
        }
        const double m = totalMass(run.solver().cloud());
        EXPECT_NEAR(m, run.solver().ledger().massIn, 1e-12 * m) << "t = " << run.time().time();
        EXPECT_NEAR(run.solver().ledger().massIn, releases * vDrop, 1e-14 * releases);
        EXPECT_DOUBLE_EQ(run.functions().conservation().volumeExpected(), releases * vDrop);
    }
    EXPECT_EQ(releases, 3u); // t = 0, 0.2, 0.4 by t = 0.45
    EXPECT_EQ(run.solver().injectors().state().at("rain"), 3);
    EXPECT_EQ(injected, perDrop + drop(1).size() + drop(2).size());
}

// The standard method books the drops at rho V_drop as well (its mass column is rho V).
TEST(Injection, TheStandardMethodBooksTheSameVolume) {
    const auto c = dropsCase(false, rain, 0.25);
    SolverRun<2> run(*c);
    run.toEnd();
    EXPECT_DOUBLE_EQ(run.solver().ledger().volumeIn, 2 * dropVolume<2>(0.15));
    EXPECT_DOUBLE_EQ(run.solver().ledger().massIn, 2 * dropVolume<2>(0.15));
    EXPECT_DOUBLE_EQ(run.functions().conservation().volumeExpected(), 2 * dropVolume<2>(0.15));
}

// A run stopped at a written time continues the release sequence, the ledger and the ids: the restart from 0.2
// writes the same cloud at 0.3 as the run that went on.
TEST(Injection, ARestartContinuesTheReleases) {
    const auto whole = dropsCase(true, rain, 0.3, 0.1);
    {
        SolverRun<2> run(*whole);
        run.toEnd();
    }
    const auto part = dropsCase(true, rain, 0.2, 0.1);
    {
        SolverRun<2> run(*part);
        run.toEnd();
    }
    part->write("system/controlDict", control(0.3, 0.1));
    {
        SolverRun<2> run(*part);
        EXPECT_EQ(run.solver().injectors().state().at("rain"), 2); // 0 and 0.2 were released before
        run.toEnd();
        EXPECT_EQ(run.solver().injectors().state().at("rain"), 2);
        EXPECT_DOUBLE_EQ(run.solver().ledger().volumeIn, 2 * dropVolume<2>(0.15));
    }
    const CloudDifference d = difference(readCloud<2>(whole->path() / "0.3" / "cloud.vtp"),
                                         readCloud<2>(part->path() / "0.3" / "cloud.vtp"));
    EXPECT_TRUE(d.sameIds);
    EXPECT_LE(d.position, 1e-12);
    EXPECT_LE(d.mass, 1e-15);
}

// Centres drawn in a region: inside it, the same for a given seed, and apart for another seed.
TEST(Injection, RandomCentresComeFromTheSeed) {
    auto centres = [](int seed) {
        const auto c = dropsCase(false,
                                     "injectors { rain { type drops; diameter 0.15; region { type box; min (0.2 0.8); "
                                     "max (0.8 1.0); } seed " + std::to_string(seed) + "; period 0.3; } }",
                                     0.35, 1.0);
        SolverRun<2> run(*c);
        std::vector<Vec<2>> out;
        auto record = [&](const Cloud<2>& cloud, std::size_t first, std::size_t count) {
            Vec<2> m = Vec<2>::Zero();
            for (std::size_t i = first; i < first + count; ++i) m += cloud.positions()[i];
            out.push_back(m / static_cast<double>(count));
        };
        std::size_t walls = 0;
        for (PointKind k : run.solver().cloud().kinds()) walls += k == PointKind::wall;
        record(run.solver().cloud(), walls, run.solver().cloud().size() - walls);
        while (run.time().running()) {
            run.step();
            for (const Release& r : run.solver().releases()) record(run.solver().cloud(), r.first, r.count);
        }
        return out;
    };
    const auto a = centres(1), b = centres(1), c = centres(2);
    ASSERT_EQ(a.size(), 2u);
    ASSERT_EQ(c.size(), 2u);
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k], b[k]);
        EXPECT_GT((a[k] - c[k]).norm(), 1e-3);
        // Within the region (the mean of a drop's points is its centre to within a few per cent of h).
        EXPECT_GT(a[k].x(), 0.2 - 2e-3);
        EXPECT_LT(a[k].x(), 0.8 + 2e-3);
        EXPECT_GT(a[k].y(), 0.8 - 2e-3);
        EXPECT_LT(a[k].y(), 1.0 + 2e-3);
    }
}

TEST(Injection, ADropThatWouldOverlapTheLastOneStopsTheRunNamingTheInjector) {
    // A period of 0.05 s: the first drop has fallen 1.2 cm when the third is due at its place.
    const auto c = dropsCase(false, "injectors\n{\n    rain { type drops; diameter 0.15; positions ((0.5 0.9)); period 0.05; }\n}\n", 0.2);
    SolverRun<2> run(*c);
    try {
        run.toEnd();
        FAIL() << "no error";
    } catch (const RuntimeError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("injectionProperties:3"), std::string::npos) << what;
        EXPECT_NE(what.find("drop 1 at t = 0.05"), std::string::npos) << what;
        EXPECT_NE(what.find("overlap the fluid"), std::string::npos) << what;
        EXPECT_NE(what.find("lower the rate"), std::string::npos) << what;
    }
}

TEST(Injection, BadInjectorsAreInputErrors) {
    auto message = [](const std::string& injector) {
        const auto c = dropsCase(false, "injectors\n{\n    rain { type drops; " + injector + " }\n}\n");
        try {
            SolverRun<2> run(*c);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    auto expectIn = [](const std::string& text, const std::string& part) {
        EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
    };
    std::string m = message("diameter 0.15; positions ((0.5 1.15)); period 0.1;"); // 5 cm from the lid
    expectIn(m, "injectionProperties:3");
    expectIn(m, "positions");
    expectIn(m, "wall 'tank'");
    m = message("diameter 0.15; positions ((1.5 0.5)); period 0.1;"); // outside the tank
    expectIn(m, "wrong side of wall 'tank'");
    m = message("diameter -0.15; positions ((0.5 0.5)); period 0.1;");
    expectIn(m, "diameter");
    m = message("diameter 0.15; positions ((0.5 0.5)); rate -3;");
    expectIn(m, "rate");
    m = message("diameter 0.15; positions ((0.5 0.5)); period 0.1; rate 10;");
    expectIn(m, "either period");
    m = message("diameter 0.15; period 0.1;");
    expectIn(m, "either positions");
    m = message("diameter 0.15; positions ((0.5 0.5)); period 0.1; start 1; end 0.5;");
    expectIn(m, "not before start");
    m = message("diameter 0.15; positions ((0.5 0.5 0.5)); period 0.1;");
    expectIn(m, "positions");
    m = message("diameter 0.15; positions ((0.5 0.5)); period 0.1; colour red;");
    expectIn(m, "colour");
}

TEST(Injection, NoFluidAtTheStartAndNoReleaseThenIsAnError) {
    const auto c = dropsCase(false, "injectors { rain { type drops; diameter 0.15; positions ((0.5 0.5)); period 0.1; start 0.5; } }");
    try {
        SolverRun<2> run(*c);
        FAIL() << "no error";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("no fluid point at the start time 0"), std::string::npos) << what;
        EXPECT_NE(what.find("first release is at t = 0.5"), std::string::npos) << what;
    }
    const TestCase none(emptyTank, control(0.1, 0.1), solution(false), viscous);
    try {
        SolverRun<2> run(none);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no constant/injectionProperties"), std::string::npos) << e.what();
    }
}

TEST(Injection, WettedWallsNeedAFluidRegion) {
    try {
        readPointCloudSpec<2>(Dictionary::readString(
            "dimension 2; spacing { h 0.04; } walls ( { name tank; shape { type box; min (0 0); max (1 1); } "
            "fluidSide inside; wallPoints wetted; } );",
            "pointCloudDict"));
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("wallPoints"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("no fluid region"), std::string::npos) << e.what();
    }
}
