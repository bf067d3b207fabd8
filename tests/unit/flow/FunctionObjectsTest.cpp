// SPDX-License-Identifier: GPL-3.0-or-later
// FunctionObjects: conservation, extent and probes on a hand-made cloud; files, headers, bad input.
#include "flow/FunctionObjects.hpp"
#include "flow/InterfaceHeight.hpp"

#include "../core/TestSupport.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>


using namespace conflux;

namespace {

/// A fresh case directory per test (core's TempDir), with its system/ folder.
struct CaseDir : test::TempDir {
    CaseDir() { std::filesystem::create_directories(path() / "system"); }
};

/// A 0.2 × 0.1 rectangle of 20 × 10 interior points at the centres of 0.01 cells (volume 1e-4 each,
/// 0.02 in all), under it a row of 20 wall points of volume 5e-5: the first 4 wetted (in the fluid), the
/// others dry. Fields: pressure p = 2 + 3x - 5y, velocity (x + y, 2x - y).
struct Rectangle {
    Cloud<2> cloud;
    std::vector<char> inFluid;

    explicit Rectangle(double h = 0.035) {
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 20; ++i) {
                const PointKind kind = j == 9 ? PointKind::freeSurface : PointKind::interior;
                const Vec<2> normal = j == 9 ? Vec<2>(0, 1) : Vec<2>::Zero();
                cloud.add(Vec<2>(0.005 + 0.01 * i, 0.005 + 0.01 * j), kind, normal, h);
                inFluid.push_back(1);
            }
        for (int i = 0; i < 20; ++i) {
            cloud.add(Vec<2>(0.005 + 0.01 * i, 0.0), PointKind::wall, Vec<2>(0, -1), h);
            inFluid.push_back(i < 4 ? 1 : 0);
        }
        auto& volume = cloud.scalarField("volume");
        auto& p = cloud.scalarField("pressure");
        auto& u = cloud.vectorField("velocity");
        for (std::size_t k = 0; k < cloud.size(); ++k) {
            const Vec<2>& x = cloud.positions()[k];
            volume[k] = cloud.kinds()[k] == PointKind::wall ? 5e-5 : 1e-4;
            p[k] = 2 + 3 * x[0] - 5 * x[1];
            u[k] = Vec<2>(x[0] + x[1], 2 * x[0] - x[1]);
        }
    }
    FlowFields<2> fields(double time, std::int64_t index = 1) const {
        return FlowFields<2>{cloud, inFluid, time, 1e-3, index, 1000.0, nullptr};
    }
};

Dictionary functionsDict(const std::string& text) {
    return Dictionary::readString(text, "controlDict");
}

std::vector<std::string> lines(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);)
        out.push_back(line);
    return out;
}

std::vector<double> numbers(const std::string& line) {
    std::istringstream in(line);
    std::vector<double> out;
    for (std::string word; in >> word;)
        out.push_back(word == "nan" ? std::nan("") : std::stod(word));
    return out;
}

std::filesystem::path datFile(const CaseDir& dir, const std::string& name, const std::string& t0) {
    return dir.path() / "postProcessing" / name / t0 / (name + ".dat");
}

using test::contains;
using test::inputError;

} // namespace

TEST(FunctionObjects, ParsesTheFunctionsOfItsHeader) {
    CaseDir dir;
    const Dictionary controlDict = functionsDict(R"(
    functions
    {
        conservation { type conservation; volumeExpected 0.08; }   // optional: always on anyway
        front  { type extent; region { type box; min (0 0); max (1 0.02); } axis x; direction max; }
        probes { type probes; locations ((0.1 0.01) (0.2 0.01)); fields (pressure velocity); }
    }
    )");
    const FunctionObjects<2> functions(Case(dir.path()), &controlDict.subDict("functions"), 0, 0.02);
    ASSERT_EQ(functions.size(), 3u);
    EXPECT_NE(functions.find("front"), nullptr);
    EXPECT_NE(functions.find("probes"), nullptr);
    EXPECT_EQ(functions.find("missing"), nullptr);
    EXPECT_EQ(functions.find("conservation"), &functions.conservation());
    EXPECT_EQ(functions.conservation().volumeExpected(), 0.08); // the option wins over the initial volume
    EXPECT_EQ(functions.find("front")->file(), datFile(dir, "front", "0"));
}

TEST(FunctionObjects, KeepsConservationOnWhenNotListed) {
    CaseDir dir;
    const FunctionObjects<2> none(Case(dir.path()), nullptr, 0, 0.02);
    ASSERT_EQ(none.size(), 1u);
    EXPECT_EQ(none.find("conservation"), &none.conservation());
    EXPECT_EQ(none.conservation().volumeExpected(), 0.02);

    const Dictionary d =
        functionsDict("f { front { type extent; region { type box; min (0 0); max (1 1); } axis y; } }");
    const FunctionObjects<2> some(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    ASSERT_EQ(some.size(), 2u);
    EXPECT_NE(some.find("conservation"), nullptr);
    EXPECT_NE(some.find("front"), nullptr);
}

TEST(FunctionObjects, BalancesVolumeAndMassOfTheFluidPoints) {
    CaseDir dir;
    const Rectangle r;
    FunctionObjects<2> functions(Case(dir.path()), nullptr, 0, 0.021);
    functions.execute(r.fields(0.05));

    // In the fluid: 200 interior points (0.02 m³) and 4 wetted wall points (2e-4 m³).
    const Conservation<2>& c = functions.conservation();
    EXPECT_EQ(c.points(), 204u);
    EXPECT_NEAR(c.volume(), 0.0202, 1e-15);
    EXPECT_EQ(c.volumeExpected(), 0.021);
    EXPECT_NEAR(c.volumeError(), 0.0008 / 0.021, 1e-12);
    EXPECT_NEAR(c.mass(), 20.2, 1e-11);
    EXPECT_NEAR(c.massExpected(), 21, 1e-12);
    EXPECT_NEAR(c.massError(), 0.0008 / 0.021, 1e-12);

    const std::vector<std::string> text = lines(datFile(dir, "conservation", "0"));
    ASSERT_EQ(text.size(), 3u);
    EXPECT_EQ(text[0], "# time nPoints volume volumeExpected volumeError mass massExpected massError");
    EXPECT_EQ(text[1], "# mass = rho*volume (representative masses not enabled)");
    const std::vector<double> row = numbers(text[2]);
    ASSERT_EQ(row.size(), 8u);
    const std::vector<double> expected = {0.05, 204, 0.0202, 0.021, 0.0008 / 0.021, 20.2, 21, 0.0008 / 0.021};
    for (std::size_t k = 0; k < row.size(); ++k)
        EXPECT_NEAR(row[k], expected[k], 1e-8 * std::abs(expected[k])) << "column " << k; // %.9g
}

TEST(FunctionObjects, ConservationSumsTheRepresentativeMassesWhenTheCaseCarriesThem) {
    CaseDir dir;
    const Rectangle r;
    std::vector<double> mass(r.cloud.size(), 0.05); // 204 points in the fluid, the dry walls' 0.05 left out
    FlowFields<2> f = r.fields(0.05);
    f.mass = &mass;
    FunctionObjects<2> functions(Case(dir.path()), nullptr, 0, 0.021);
    functions.execute(f);
    EXPECT_NEAR(functions.conservation().mass(), 204 * 0.05, 1e-12);
    EXPECT_NEAR(functions.conservation().massError(), std::abs(21 - 10.2) / 21, 1e-12);
    const std::vector<std::string> text = lines(datFile(dir, "conservation", "0"));
    ASSERT_GE(text.size(), 2u);
    EXPECT_EQ(text[1], "# mass = sum of the representative masses; massExpected = rho*volumeExpected");
}

TEST(FunctionObjects, RegionMassSumsEveryPointAndEachRegionAndClosesTheLedger) {
    CaseDir dir;
    const Rectangle r;
    std::vector<double> mass(r.cloud.size(), 0.05); // 220 points; the dry walls hold mass too and count
    FlowFields<2> f = r.fields(0.05);
    f.mass = &mass;
    const Dictionary d = functionsDict("f { budget { type regionMass; regions {\n"
                                       "  left { type box; min (0 -1); max (0.05 1); }\n"       // 5 columns + 5 walls
                                       "  top { type halfSpace; point (0 0.08); normal (0 -1); } } } }"); // y >= 0.08: 2 rows
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    functions.execute(f);
    const auto* budget = dynamic_cast<const RegionMass<2>*>(functions.find("budget"));
    ASSERT_NE(budget, nullptr);
    EXPECT_NEAR(budget->tally().total, 220 * 0.05, 1e-12);
    ASSERT_EQ(budget->tally().mass.size(), 2u);
    EXPECT_EQ(budget->tally().count[0], 55u);
    EXPECT_NEAR(budget->tally().mass[0], 55 * 0.05, 1e-12);
    EXPECT_EQ(budget->tally().count[1], 40u);
    EXPECT_EQ(budget->closureError(), 0.0);
    // Mass appearing from nowhere opens the ledger by exactly that much.
    mass[0] += 0.11;
    f.time = 0.06;
    functions.execute(f);
    EXPECT_NEAR(budget->closureError(), 0.11 / 11.0, 1e-12);
    const std::vector<std::string> text = lines(datFile(dir, "budget", "0"));
    ASSERT_GE(text.size(), 4u);
    EXPECT_EQ(text[0], "# time mass massLedger closureError leftMass leftPoints topMass topPoints");
    const std::vector<double> row = numbers(text.back());
    ASSERT_EQ(row.size(), 8u);
    EXPECT_NEAR(row[2], 11.0, 1e-9);
    EXPECT_NEAR(row[4], 55 * 0.05 + 0.11, 1e-9);
}

TEST(FunctionObjects, RegionMassNeedsRepresentativeMasses) {
    CaseDir dir;
    const Rectangle r;
    const Dictionary d = functionsDict("f { budget { type regionMass; regions { all { type box; min (0 0); max (1 1); } } } }");
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    try {
        functions.execute(r.fields(0.05));
        FAIL() << "no error without masses";
    } catch (const RuntimeError& e) {
        EXPECT_TRUE(contains(e.what(), "representativeMass { enabled yes; }")) << e.what();
    }
}

TEST(FunctionObjects, EnergyOfTheFluidPointsWithoutTheWalls) {
    CaseDir dir;
    const Rectangle r;
    FlowFields<2> f = r.fields(0.05);
    f.g = Vec<2>(0, -9.81);
    const Dictionary d = functionsDict("f { energy { type energy; } }");
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    functions.execute(f);
    // 200 interior and surface points of volume 1e-4 (m = 0.1 kg), v = (x + y, 2x - y); walls excluded.
    double kinetic = 0, potential = 0;
    for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 20; ++i) {
            const double x = 0.005 + 0.01 * i, y = 0.005 + 0.01 * j;
            kinetic += 0.5 * 0.1 * ((x + y) * (x + y) + (2 * x - y) * (2 * x - y));
            potential += 0.1 * 9.81 * y;
        }
    const auto* energy = dynamic_cast<const Energy<2>*>(functions.find("energy"));
    ASSERT_NE(energy, nullptr);
    EXPECT_NEAR(energy->kinetic(), kinetic, 1e-12 * kinetic);
    EXPECT_NEAR(energy->potential(), potential, 1e-12 * potential);
    const std::vector<double> row = numbers(lines(datFile(dir, "energy", "0")).back());
    ASSERT_EQ(row.size(), 3u);
    EXPECT_NEAR(row[1], kinetic, 1e-8 * kinetic);
}

TEST(FunctionObjects, VolumeBudgetSumsTheStepsChangesAndNeedsThem) {
    CaseDir dir;
    const Rectangle r;
    const Dictionary d = functionsDict("f { budget { type volumeBudget; } }");
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    EXPECT_TRUE(functions.needVolumeChanges());
    try {
        functions.execute(r.fields(0.001));
        FAIL() << "no error without the solver's volume changes";
    } catch (const RuntimeError& e) {
        EXPECT_TRUE(contains(e.what(), "budget")) << e.what();
    }
    VolumeChanges step{0.0201, -0.0002, 0.0001, 0.0002, -0.0001, 0.00002, -0.00003, 0.00001, 0.0003, 0.0001, 0.00005, 0.0004,
                       0.00015}; // from 0.02
    FlowFields<2> f = r.fields(0.001);
    f.volumeChanges = &step;
    functions.execute(f);
    step = {0.0198, -0.0004, 0.0001, 0.0, -0.0002, 0.0, 0.0, 0.00002, 0.0002, 0.0, 0.0, 0.0005, 0.00001}; // from 0.0201
    f.time = 0.002;
    functions.execute(f);
    const std::vector<std::string> text = lines(datFile(dir, "budget", "0"));
    ASSERT_EQ(text.size(), 6u);
    EXPECT_EQ(text[0], "# time volume movement management correction movementAtSurface movementAtWalls movementInside "
                       "closedGaps asked askedAtSurface askedAtWalls deficit correctionOfSimplices");
    EXPECT_TRUE(contains(text[1], "volume = 0.02 + movement + management + correction")) << text[1];
    const std::vector<double> row = numbers(text[5]);
    ASSERT_EQ(row.size(), 14u);
    EXPECT_DOUBLE_EQ(row[0], 0.002);
    EXPECT_DOUBLE_EQ(row[1], 0.0198);
    EXPECT_NEAR(row[2], -0.0006, 1e-15);
    EXPECT_NEAR(row[3], 0.0002, 1e-15);
    EXPECT_NEAR(row[4], 0.0002, 1e-15);
    EXPECT_NEAR(row[5], -0.0003, 1e-15); // movementAtSurface: summed
    EXPECT_NEAR(row[6], 0.00002, 1e-15);
    EXPECT_NEAR(row[7], -0.00003, 1e-15);
    EXPECT_NEAR(row[8], 0.00003, 1e-15); // closedGaps: summed
    EXPECT_NEAR(row[9], 0.0005, 1e-15);  // asked: summed
    EXPECT_NEAR(row[10], 0.0001, 1e-15);
    EXPECT_NEAR(row[11], 0.00005, 1e-15);
    EXPECT_NEAR(row[12], 0.0005, 1e-15); // deficit: this step's
    EXPECT_NEAR(row[13], 0.00016, 1e-15); // correctionOfSimplices: summed
    EXPECT_FALSE(FunctionObjects<2>(Case(dir.path()), nullptr, 0, 0.02).needVolumeChanges());
}

TEST(FunctionObjects, WritesOneFlushedRowPerExecute) {
    CaseDir dir;
    const Rectangle r;
    const Dictionary d = functionsDict("f { conservation { type conservation; volumeExpected 0.0202; } }");
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 1.0);
    for (int step = 1; step <= 3; ++step)
        functions.execute(r.fields(0.001 * step, step));
    const std::vector<std::string> text = lines(datFile(dir, "conservation", "0")); // still open: flushed
    ASSERT_EQ(text.size(), 5u);
    EXPECT_EQ(numbers(text[4])[0], 0.003);
    EXPECT_NEAR(numbers(text[4])[4], 0, 1e-13); // the expected volume (round-off of the sum: 3e-15)
}

TEST(FunctionObjects, WritesARestartIntoANewTimeFolder) {
    CaseDir dir;
    const Rectangle r;
    const Dictionary d =
        functionsDict("f { front { type extent; region { type box; min (0 0); max (1 1); } axis x; } }");
    {
        FunctionObjects<2> first(Case(dir.path()), &d.subDict("f"), 0, 0.02);
        first.execute(r.fields(0.1));
    }
    FunctionObjects<2> restarted(Case(dir.path()), &d.subDict("f"), 0.25, 0.02);
    restarted.execute(r.fields(0.26));
    EXPECT_EQ(lines(datFile(dir, "front", "0")).size(), 3u);
    EXPECT_EQ(lines(datFile(dir, "front", "0.25")).size(), 3u);
    EXPECT_EQ(lines(datFile(dir, "conservation", "0.25")).size(), 3u);
    EXPECT_EQ(numbers(lines(datFile(dir, "front", "0.25"))[2])[0], 0.26);
}

TEST(FunctionObjects, ExtentFindsTheFrontOfTheFluidInsideTheRegion) {
    CaseDir dir;
    Rectangle r;
    // A dry interior point beyond the front, and a wetted wall point: neither counts.
    r.cloud.add(Vec<2>(0.5, 0.01), PointKind::interior, Vec<2>::Zero(), 0.035);
    r.inFluid.push_back(0);
    r.cloud.add(Vec<2>(0.6, 0.01), PointKind::wall, Vec<2>(0, -1), 0.035);
    r.inFluid.push_back(1);
    const Dictionary d = functionsDict(R"(f {
        front { type extent; region { type box; min (0 0); max (1 0.02); } axis x; direction max; }
        back  { type extent; region { type box; min (0 0); max (1 0.02); } axis x; direction min; }
        top   { type extent; region { type box; min (0.1 -1); max (0.12 1); } axis y; }
        none  { type extent; region { type box; min (0.3 0.2); max (1 0.3); } axis x; }
        below { type extent; region { type halfSpace; point (0 -1); normal (0 1); } axis y; }
    })");
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    functions.execute(r.fields(0.1));
    auto extent = [&](const std::string& name) { return dynamic_cast<const Extent<2>*>(functions.find(name)); };
    ASSERT_NE(extent("front"), nullptr);
    EXPECT_DOUBLE_EQ(extent("front")->value(), 0.195); // rows y = 0.005 and 0.015: 40 points
    EXPECT_EQ(extent("front")->count(), 40u);
    EXPECT_DOUBLE_EQ(extent("back")->value(), 0.005);
    EXPECT_DOUBLE_EQ(extent("top")->value(), 0.095); // the free surface of columns x = 0.105, 0.115
    EXPECT_EQ(extent("top")->count(), 20u);
    EXPECT_EQ(extent("none")->value(), 0.3); // no point inside: the region's lower x
    EXPECT_EQ(extent("none")->count(), 0u);
    // empty, and unbounded below in y (direction max): the lowest y of the cloud (the wall row)
    EXPECT_EQ(extent("below")->value(), 0.0);
    EXPECT_EQ(extent("below")->count(), 0u);

    const std::vector<std::string> text = lines(datFile(dir, "none", "0"));
    ASSERT_EQ(text.size(), 3u);
    EXPECT_EQ(text[0], "# time value count");
    EXPECT_EQ(numbers(text[2]), (std::vector<double>{0.1, 0.3, 0}));
}

TEST(FunctionObjects, ProbesInterpolateLinearFieldsExactly) {
    CaseDir dir;
    const Rectangle r;
    const Dictionary d = functionsDict(R"(f {
        probes { type probes; locations ((0.1 0.05) (0.0532 0.0317) (0.19 0.093) (5 5)); fields (pressure velocity volume); }
    })");
    FunctionObjects<2> functions(Case(dir.path()), &d.subDict("f"), 0, 0.02);
    functions.execute(r.fields(0.1));
    const auto* probes = dynamic_cast<const Probes<2>*>(functions.find("probes"));
    ASSERT_NE(probes, nullptr);
    const std::vector<std::string> expectedColumns = {"p_0",      "p_1",      "p_2",      "p_3",     "Ux_0", "Uy_0",
                                                      "Ux_1",     "Uy_1",     "Ux_2",     "Uy_2",    "Ux_3", "Uy_3",
                                                      "volume_0", "volume_1", "volume_2", "volume_3"};
    EXPECT_EQ(probes->columns(), expectedColumns);
    const std::vector<double>& v = probes->values();
    ASSERT_EQ(v.size(), expectedColumns.size());
    for (std::size_t k = 0; k < 3; ++k) {
        const Vec<2> x = probes->locations()[k];
        EXPECT_NEAR(v[k], 2 + 3 * x[0] - 5 * x[1], 1e-12) << k;
        EXPECT_NEAR(v[4 + 2 * k], x[0] + x[1], 1e-12) << k;
        EXPECT_NEAR(v[5 + 2 * k], 2 * x[0] - x[1], 1e-12) << k;
    }
    // far outside the fluid: no stencil
    EXPECT_TRUE(std::isnan(v[3]));
    EXPECT_TRUE(std::isnan(v[10]) && std::isnan(v[11]));
    EXPECT_TRUE(std::isnan(v[15]));
    // (0.1, 0.05) is surrounded by interior points of volume 1e-4 (walls, 5e-5, are 0.05 away: out of h)
    EXPECT_NEAR(v[12], 1e-4, 1e-15);

    const std::vector<std::string> text = lines(datFile(dir, "probes", "0"));
    ASSERT_GE(text.size(), 2u);
    std::string header = "# time";
    for (const std::string& c : expectedColumns)
        header += " " + c;
    EXPECT_EQ(text[0], header);
    EXPECT_EQ(text[1], "# location 0: (0.1 0.05)");
    const std::vector<double> row = numbers(text.back());
    ASSERT_EQ(row.size(), 1 + expectedColumns.size());
    EXPECT_NEAR(row[1], 2 + 0.3 - 0.25, 1e-8);
    EXPECT_TRUE(contains(text.back(), " nan"));
}

TEST(FunctionObjects, RejectsBadInputWithFileAndLine) {
    CaseDir dir;
    const Case c(dir.path());
    auto make = [&](const std::string& text) {
        const Dictionary d = functionsDict(text);
        FunctionObjects<2>(c, &d.subDict("functions"), 0, 0.02);
    };
    std::string msg = inputError([&] { make("functions\n{\n    front { type extnt; }\n}\n"); });
    EXPECT_TRUE(contains(msg, "controlDict:3:")) << msg;
    EXPECT_TRUE(contains(msg, "conservation energy extent interfaceHeight ledger probes")) << msg;
    EXPECT_TRUE(contains(msg, "did you mean 'extent'?")) << msg;

    msg = inputError([&] {
        make("functions\n{\n    front { type extent; region { type box; min (0 0); max (1 1); }\n axis z; }\n}\n");
    });
    EXPECT_TRUE(contains(msg, "controlDict:4:")) << msg;
    EXPECT_TRUE(contains(msg, "keyword 'axis'")) << msg;
    EXPECT_TRUE(contains(msg, "one of: x y")) << msg;

    msg = inputError([&] {
        make("functions\n{\n    p { type probes;\n locations ((0.1 0.2) (0.1 0.2 0.3)); fields (pressure); }\n}\n");
    });
    EXPECT_TRUE(contains(msg, "controlDict:4:")) << msg;
    EXPECT_TRUE(contains(msg, "keyword 'locations'")) << msg;
    EXPECT_TRUE(contains(msg, "2 components")) << msg;

    msg = inputError([&] { make("functions\n{\n    p { type probes; locations ((0.1 0.2)); }\n}\n"); });
    EXPECT_TRUE(contains(msg, "keyword 'fields'")) << msg;
    EXPECT_TRUE(contains(msg, "required")) << msg;

    msg = inputError([&] { make("functions\n{\n    front { type extent; axis x; regoin { type box; } }\n}\n"); });
    EXPECT_TRUE(contains(msg, "did you mean 'region'?")) << msg;

    msg = inputError([&] { make("functions\n{\n    front 3;\n}\n"); });
    EXPECT_TRUE(contains(msg, "controlDict:3:")) << msg;
    EXPECT_TRUE(contains(msg, "keyword 'front'")) << msg;

    msg = inputError([&] {
        make("functions\n{\n    conservation { type extent; region { type box; min (0 0); max (1 1); } axis x; }\n}\n");
    });
    EXPECT_TRUE(contains(msg, "controlDict:3:")) << msg;
    EXPECT_TRUE(contains(msg, "kept for the always-on balance")) << msg;

    msg = inputError([&] { make("functions\n{\n    c { type conservation; volumeExpected -1; }\n}\n"); });
    EXPECT_TRUE(contains(msg, "keyword 'volumeExpected'")) << msg;

    // A field the cloud does not have: found at the first execute, reported at the `fields` entry.
    const Dictionary d =
        functionsDict("functions\n{\n    p { type probes; locations ((0.1 0.05));\n fields (presure); }\n}\n");
    FunctionObjects<2> functions(c, &d.subDict("functions"), 0, 0.02);
    const Rectangle r;
    msg = inputError([&] { functions.execute(r.fields(0.1)); });
    EXPECT_TRUE(contains(msg, "controlDict:4:")) << msg;
    EXPECT_TRUE(contains(msg, "did you mean 'pressure'?")) << msg;

    EXPECT_THROW(FunctionObjects<2>(c, nullptr, 0, 0.0), RuntimeError); // no fluid volume to compare with
}

TEST(FunctionObjects, ListsItsTypesForPrintDict) {
    const TypeTable& table = functionObjectSelector<3>();
    EXPECT_EQ(table.family(), "functionObject");
    EXPECT_EQ(table.typeNames(),
              (std::vector<std::string>{"conservation", "energy", "extent", "interfaceHeight", "ledger", "probes", "regionMass", "volumeBudget"}));
    EXPECT_TRUE(contains(table.annotated(), "volumeExpected")) << table.annotated();
}

TEST(FunctionObjects, WorksInThreeDimensions) {
    CaseDir dir;
    Cloud<3> cloud;
    std::vector<char> inFluid;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                const std::size_t n =
                    cloud.add(Vec<3>(0.1 * i, 0.1 * j, 0.1 * k), PointKind::interior, Vec<3>::Zero(), 0.35);
                cloud.scalarField("volume")[n] = 1e-3;
                cloud.scalarField("pressure")[n] = 1 + 2 * 0.1 * i - 0.1 * j + 4 * 0.1 * k;
                inFluid.push_back(1);
            }
    const Dictionary d = functionsDict(R"(f {
        top { type extent; region { type sphere; centre (0.25 0.25 0.25); radius 1; } axis z; }
        p   { type probes; locations ((0.25 0.25 0.25)); fields (pressure); }
    })");
    FunctionObjects<3> functions(Case(dir.path()), &d.subDict("f"), 0, 0.216);
    functions.execute(FlowFields<3>{cloud, inFluid, 0.1, 1e-3, 1, 1000.0, nullptr});
    EXPECT_NEAR(functions.conservation().volumeError(), 0, 1e-12);
    EXPECT_DOUBLE_EQ(dynamic_cast<const Extent<3>*>(functions.find("top"))->value(), 0.5);
    EXPECT_NEAR(dynamic_cast<const Probes<3>*>(functions.find("p"))->values()[0], 1 + 0.5 - 0.25 + 1.0, 1e-11);
}

namespace {

/// Free-surface points on the plane z = 0.3 + 0.2 x - 0.1 y (their normals its own), scattered unevenly about
/// the lines of interfaceHeight, over a sheet z = 0.1 facing up below it, and interior points in between.
Cloud<3> tiltedSurface(std::vector<char>& inFluid) {
    Cloud<3> cloud;
    const Vec<3> n = Vec<3>(-0.2, 0.1, 1).normalized();
    for (int j = 0; j < 12; ++j)
        for (int i = 0; i < 12; ++i) {
            const double x = 0.021 * i + 0.004 * std::sin(7.0 * j), y = 0.019 * j + 0.005 * std::cos(3.0 * i);
            cloud.add(Vec<3>(x, y, 0.3 + 0.2 * x - 0.1 * y), PointKind::freeSurface, n, 0.04);
            cloud.add(Vec<3>(x, y, 0.1), PointKind::freeSurface, Vec<3>(0, 0, 1), 0.04);
            cloud.add(Vec<3>(x, y, 0.2), PointKind::interior, Vec<3>::Zero(), 0.04);
        }
    inFluid.assign(cloud.size(), 1);
    cloud.scalarField("volume").assign(cloud.size(), 1e-5); // for conservation, always on
    return cloud;
}

} // namespace

TEST(FunctionObjects, InterfaceHeightIsExactOnAPlaneSurfaceAndTakesTheTopOne) {
    CaseDir dir;
    std::vector<char> inFluid;
    const Cloud<3> cloud = tiltedSurface(inFluid);
    const Dictionary d = functionsDict(R"(f {
        height { type interfaceHeight; locations ((0.1 0.1 0) (0.205 0.03 5) (3 3 0)); }
        along  { type interfaceHeight; locations ((0.1 0.1 0)); direction (0 0 2); radius 0.5; }
    })");
    FunctionObjects<3> functions(Case(dir.path()), &d.subDict("f"), 0, 1);
    FlowFields<3> fields{cloud, inFluid, 0.1, 1e-3, 1, 1000.0, nullptr};
    fields.g = Vec<3>(0, 0, -9.81);
    functions.execute(fields);
    const auto* height = dynamic_cast<const InterfaceHeight<3>*>(functions.find("height"));
    ASSERT_NE(height, nullptr);
    // The tangent planes meet the line on the plane, whatever the points' scatter about it (a plain mean of
    // their heights would be off by the slope times their mean offset).
    EXPECT_NEAR(height->heights()[0], 0.3 + 0.02 - 0.01, 1e-12);
    EXPECT_NEAR(height->heights()[1], 0.3 + 0.041 - 0.003, 1e-12);
    EXPECT_GT(height->counts()[0], 3u);
    EXPECT_TRUE(std::isnan(height->heights()[2])); // no surface near the line
    EXPECT_EQ(height->counts()[2], 0u);
    const auto* along = dynamic_cast<const InterfaceHeight<3>*>(functions.find("along"));
    EXPECT_NEAR(along->heights()[0], 0.31, 1e-12);
    EXPECT_LT(along->counts()[0], height->counts()[0]); // half the radius: fewer points

    const std::vector<std::string> text = lines(datFile(dir, "height", "0"));
    ASSERT_GE(text.size(), 3u);
    EXPECT_EQ(text[0], "# time height_0 height_1 height_2 count_0 count_1 count_2");
    const std::vector<double> row = numbers(text.back());
    ASSERT_EQ(row.size(), 7u);
    EXPECT_NEAR(row[1], 0.31, 1e-8);
    EXPECT_TRUE(std::isnan(row[3]));
}

TEST(FunctionObjects, InterfaceHeightWithoutGravityNeedsADirection) {
    CaseDir dir;
    std::vector<char> inFluid;
    const Cloud<3> cloud = tiltedSurface(inFluid);
    const Dictionary d = functionsDict("f {\n height { type interfaceHeight; locations ((0.1 0.1 0)); }\n}\n");
    FunctionObjects<3> functions(Case(dir.path()), &d.subDict("f"), 0, 1);
    try {
        functions.execute(FlowFields<3>{cloud, inFluid, 0.1, 1e-3, 1, 1000.0, nullptr});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "direction");
        EXPECT_NE(std::string(e.what()).find("controlDict:2"), std::string::npos) << e.what();
    }
    const Dictionary zero = functionsDict("f {\n h { type interfaceHeight; locations ((0 0 0));\n direction (0 0 0); }\n}\n");
    try {
        FunctionObjects<3> bad(Case(dir.path()), &zero.subDict("f"), 0, 1);
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "direction");
        EXPECT_NE(std::string(e.what()).find("controlDict:3"), std::string::npos) << e.what();
    }
}
