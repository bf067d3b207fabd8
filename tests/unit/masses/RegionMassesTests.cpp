// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMasses and MassLedger: the total and per-region masses against a brute-force sum, closed
// regions (boundary points count), every region type, the header's Usage snippet, and bad input.
#include "masses/RegionMasses.hpp"

#include "geometry/Primitives.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace conflux;

namespace {

// The Usage block of RegionMasses.hpp, verbatim.
const char* const usageSnippet = R"(
regions
{
    column   { type box; min (0 0); max (0.06 0.12); }
    drop     { type sphere; centre (0.2 0.1); radius 0.02; }
    right    { type halfSpace; point (0.15 0); normal (-1 0); }     // x > 0.15
    basin    { type difference; shapes ( { type box; min (0 0); max (0.3 0.1); }
                                         { type sphere; centre (0.15 0); radius 0.05; } ); }
}
)";

// Random points in [0, 0.3] x [0, 0.15] with random masses, h = 0.01.
Cloud<2> randomCloud(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> x(0, 0.3), y(0, 0.15), m(0.01, 1.0);
    Cloud<2> cloud;
    auto& mass = cloud.scalarField("mass");
    for (std::size_t i = 0; i < n; ++i) {
        cloud.add(Vec<2>(x(rng), y(rng)), PointKind::interior, Vec<2>::Zero(), 0.01);
        mass.back() = m(rng); // add() appended a zero to every field
    }
    return cloud;
}

/// A box-typed region of that name and shape (its entry and frame left empty).
MassRegion<2> regionOf(std::string name, std::shared_ptr<const Shape<2>> shape) {
    MassRegion<2> r;
    r.name = std::move(name);
    r.shape = std::move(shape);
    r.type = "box";
    return r;
}

// One overload, so a braced list of regions is never mistaken for a RegionMasses to copy.
RegionMasses<2> regionsOf(std::vector<MassRegion<2>> regions) {
    return RegionMasses<2>(std::move(regions));
}

template <class E, class F> std::string messageOf(F f) {
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "(no exception)";
}

} // namespace

TEST(RegionMasses, UsageSnippetReadsEveryRegionInOrder) {
    const auto regions = RegionMasses<2>::read(Dictionary::readString(usageSnippet, "massRegions"));
    ASSERT_EQ(regions.regions().size(), 4u);
    EXPECT_EQ(regions.regions()[0].name, "column");
    EXPECT_EQ(regions.regions()[1].type, "sphere");
    EXPECT_EQ(regions.regions()[3].name, "basin");
    EXPECT_EQ(regions.regions()[3].where.line, 7);
    EXPECT_EQ(regions.regions()[3].frame, "");
    EXPECT_FALSE(regions.moving());
}

// A region with a frame moves with its body: given where the body is at t = 0, it holds the points that sit in it
// where the body has moved to (turned and shifted), exactly the points the fixed region would hold at the body's
// t = 0 placement; without the body's placement measure() refuses.
TEST(RegionMasses, ARegionWithAFrameMovesWithItsBody) {
    const auto regions = RegionMasses<2>::read(Dictionary::readString(
        "regions { fixed { type box; min (0.05 0.02); max (0.1 0.08); } "
        "riding { type box; min (0.05 0.02); max (0.1 0.08); frame car; } }", "massRegions"));
    const Cloud<2> cloud = randomCloud(4000, 7);
    const std::vector<double>& m = cloud.scalarField("mass");
    // The car turned by 0.3 rad and moved by (0.12, 0.03): carry the cloud with it, so that in the car's frame every
    // point sits where it was.
    RigidState<2> car;
    car.R << std::cos(0.3), -std::sin(0.3), std::sin(0.3), std::cos(0.3);
    car.c = Vec<2>(0.12, 0.03);
    Cloud<2> carried = cloud;
    for (Vec<2>& x : carried.positions()) x = car.place(x);
    const RigidState<2> start; // the car where it was at t = 0
    const std::vector<const RigidState<2>*> atStart{nullptr, &start}, now{nullptr, &car};
    const RegionMassTally before = regions.measure(cloud, m, nullptr, &atStart);
    const RegionMassTally after = regions.measure(carried, m, nullptr, &now);
    ASSERT_GT(before.count[0], 50u);
    EXPECT_EQ(before.count[1], before.count[0]); // at t = 0 the riding region is the fixed one
    EXPECT_EQ(before.mass[1], before.mass[0]);
    EXPECT_EQ(after.count[1], before.count[0]); // it went with the car and its points
    EXPECT_NEAR(after.mass[1], before.mass[0], 1e-12 * before.mass[0]);
    EXPECT_LT(after.count[0], before.count[0] / 2); // the fixed one stayed behind
    EXPECT_DOUBLE_EQ(after.total, before.total);
    EXPECT_TRUE(regions.moving());
    EXPECT_EQ(regions.regions()[1].frame, "car");
    EXPECT_EQ(regions.regions()[1].frameWhere.line, 1);
    const std::string message = messageOf<RuntimeError>([&] { regions.measure(carried, m); });
    EXPECT_NE(message.find("region 'riding' moves with body 'car'"), std::string::npos) << message;
}

TEST(RegionMasses, TotalsAndRegionMassesMatchABruteForceSum) {
    const Cloud<2> cloud = randomCloud(2000, 7);
    const auto regions = RegionMasses<2>::read(Dictionary::readString(usageSnippet, "massRegions"));
    const auto& m = cloud.scalarField("mass");
    const RegionMassTally t = regions.measure(cloud, m);

    double total = 0, column = 0, drop = 0, right = 0, basin = 0;
    std::size_t nColumn = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<2> x = cloud.positions()[i];
        total += m[i];
        if (x[0] <= 0.06 && x[1] <= 0.12) column += m[i], ++nColumn;
        if ((x - Vec<2>(0.2, 0.1)).norm() <= 0.02) drop += m[i];
        if (x[0] >= 0.15) right += m[i];
        if (x[1] <= 0.1 && (x - Vec<2>(0.15, 0)).norm() >= 0.05) basin += m[i];
    }
    EXPECT_EQ(t.points, cloud.size());
    EXPECT_NEAR(t.total, total, 1e-12 * total);
    EXPECT_NEAR(t.mass[0], column, 1e-12 * total);
    EXPECT_EQ(t.count[0], nColumn);
    EXPECT_NEAR(t.mass[1], drop, 1e-12 * total);
    EXPECT_NEAR(t.mass[2], right, 1e-12 * total);
    EXPECT_NEAR(t.mass[3], basin, 1e-12 * total);
    EXPECT_GT(drop, 0); // the regions are not trivially empty
}

TEST(RegionMasses, RegionsAreClosedSoBoundaryPointsCount) {
    Cloud<2> cloud;
    cloud.add(Vec<2>(0, 0.5), PointKind::wall, Vec<2>(-1, 0), 0.1);             // on the left edge
    cloud.add(Vec<2>(1, 1), PointKind::wall, Vec<2>(1, 1), 0.1);                // a corner
    cloud.add(Vec<2>(1 + 1e-6, 0.5), PointKind::interior, Vec<2>::Zero(), 0.1); // 1e-5 h outside
    cloud.scalarField("mass") = {1, 2, 4};
    const RegionMasses<2> regions =
        regionsOf({regionOf("tank", std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1)))});
    const RegionMassTally t = regions.measure(cloud, cloud.scalarField("mass"));
    EXPECT_DOUBLE_EQ(t.mass[0], 3);
    EXPECT_EQ(t.count[0], 2u);
    EXPECT_DOUBLE_EQ(t.total, 7);
}

TEST(RegionMasses, AMaskLeavesPointsOut) {
    const Cloud<2> cloud = randomCloud(50, 3);
    const auto& m = cloud.scalarField("mass");
    std::vector<char> counted(cloud.size(), 1);
    counted[0] = counted[10] = 0;
    const RegionMasses<2> regions =
        regionsOf({regionOf("all", std::make_shared<Box<2>>(Vec<2>(-1, -1), Vec<2>(1, 1)))});
    const RegionMassTally t = regions.measure(cloud, m, &counted);
    double expected = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        expected += counted[i] ? m[i] : 0.0;
    EXPECT_NEAR(t.total, expected, 1e-14);
    EXPECT_NEAR(t.mass[0], expected, 1e-14);
    EXPECT_EQ(t.points, cloud.size() - 2);
}

TEST(RegionMasses, ThreeDimensionalCylinderAndSphere) {
    Cloud<3> cloud;
    cloud.add(Vec<3>(0, 0, 0.5), PointKind::interior, Vec<3>::Zero(), 0.1);   // on the axis
    cloud.add(Vec<3>(0.3, 0, 0.5), PointKind::interior, Vec<3>::Zero(), 0.1); // outside the radius
    cloud.add(Vec<3>(2, 2, 2), PointKind::interior, Vec<3>::Zero(), 0.1);     // in the sphere
    cloud.scalarField("mass") = {1, 10, 100};
    const auto regions = RegionMasses<3>::read(
        Dictionary::readString("regions { pipe { type cylinder; point1 (0 0 0); point2 (0 0 1); radius 0.2; }"
                               " ball { type sphere; centre (2 2 2); radius 0.1; } }"));
    const RegionMassTally t = regions.measure(cloud, cloud.scalarField("mass"));
    EXPECT_DOUBLE_EQ(t.mass[0], 1);
    EXPECT_DOUBLE_EQ(t.mass[1], 100);
    EXPECT_DOUBLE_EQ(t.total, 111);
}

TEST(RegionMasses, AnEmptyRegionListGivesTheTotalOnly) {
    const Cloud<2> cloud = randomCloud(10, 1);
    const auto regions = RegionMasses<2>::read(Dictionary::readString("regions { }"));
    const RegionMassTally t = regions.measure(cloud, cloud.scalarField("mass"));
    EXPECT_TRUE(t.mass.empty());
    EXPECT_GT(t.total, 0);
}

TEST(RegionMasses, AnUnknownRegionTypeNamesTheLineAndTheValidTypes) {
    const std::string m = messageOf<InputError>([] {
        RegionMasses<2>::read(Dictionary::readString("regions\n{\n    a { type box; min (0 0); max (1 1); }\n"
                                                     "    b { type blob; }\n}\n",
                                                     "system/massRegions"));
    });
    EXPECT_NE(m.find("system/massRegions:4"), std::string::npos) << m;
    EXPECT_NE(m.find("blob"), std::string::npos) << m;
    EXPECT_NE(m.find("halfSpace"), std::string::npos) << m;
}

TEST(RegionMasses, BadEntriesAreInputErrors) {
    // Not a sub-dictionary.
    EXPECT_NE(messageOf<InputError>([] {
                  RegionMasses<2>::read(Dictionary::readString("regions\n{\n    a 1;\n}\n", "system/massRegions"));
              }).find("system/massRegions:3"),
              std::string::npos);
    // No `regions`.
    EXPECT_NE(messageOf<InputError>([] {
                  RegionMasses<2>::read(Dictionary::readString("", "system/massRegions"));
              }).find("regions"),
              std::string::npos);
    // A misspelt key, a 3D vector in 2D, a 3D-only shape in 2D.
    EXPECT_NE(messageOf<InputError>([] {
                  RegionMasses<2>::read(
                      Dictionary::readString("regions { a { type sphere; centre (0 0); radus 1; } }"));
              }).find("radius"),
              std::string::npos);
    EXPECT_NE(messageOf<InputError>([] {
                  RegionMasses<2>::read(Dictionary::readString("regions { a { type box; min (0 0 0); max (1 1); } }"));
              }).find("min"),
              std::string::npos);
    EXPECT_NE(messageOf<InputError>([] {
                  RegionMasses<2>::read(
                      Dictionary::readString("regions { a { type cylinder; point1 (0 0); point2 (0 1); radius 1; } }"));
              }).find("cylinder"),
              std::string::npos);
}

TEST(RegionMasses, MismatchedMassesAndRepeatedNamesAreRejected) {
    const Cloud<2> cloud = randomCloud(5, 2);
    const RegionMasses<2> regions(std::vector<MassRegion<2>>{});
    EXPECT_NE(messageOf<RuntimeError>([&] { regions.measure(cloud, std::vector<double>(4, 1.0)); })
                  .find("the cloud has 5 points, the masses 4"),
              std::string::npos);
    const auto box = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    EXPECT_NE(messageOf<std::invalid_argument>([&] { regionsOf({regionOf("a", box), regionOf("a", box)}); })
                  .find("two regions named 'a'"),
              std::string::npos);
    EXPECT_NE(messageOf<std::invalid_argument>([] { regionsOf({regionOf("a", nullptr)}); }).find("'a' has no shape"),
              std::string::npos);
}

TEST(MassLedger, ClosureErrorIsRelativeToTheLedger) {
    MassLedger ledger(10);
    EXPECT_DOUBLE_EQ(ledger.closureError(10), 0);
    EXPECT_DOUBLE_EQ(ledger.closureError(9), 0.1);
    ledger.add(2, 1);
    EXPECT_DOUBLE_EQ(ledger.expected(), 11);
    EXPECT_DOUBLE_EQ(ledger.closureError(11), 0);
    EXPECT_NEAR(ledger.closureError(12.1), 0.1, 1e-15);
    EXPECT_NE(messageOf<RuntimeError>([&] { ledger.add(-1, 0); }).find("inflow and outflow must be finite and >= 0"),
              std::string::npos);
    EXPECT_NE(messageOf<RuntimeError>([] { MassLedger(0).closureError(0); }).find("the expected mass"),
              std::string::npos);
    EXPECT_NE(messageOf<RuntimeError>([] { MassLedger(std::nan("")); }).find("is not a mass >= 0"), std::string::npos);
}

TEST(RegionMasses, KeysServeAsAFunctionObjectTypeAndFromRegionsReadsItsRegions) {
    // How an in-run function object reuses the class: its type declares keys(), its factory calls fromRegions.
    TypeTable table("functionObject", "test");
    table.addType("regionMass", RegionMasses<2>::keys());
    const Dictionary checked =
        table.check(Dictionary::readString("type regionMass; regions { tank { type box; min (0 0); max (1 1); } }"),
                    {.dimension = 2});
    const auto regions = RegionMasses<2>::fromRegions(checked.subDict("regions"));
    ASSERT_EQ(regions.regions().size(), 1u);
    EXPECT_EQ(regions.regions()[0].name, "tank");
    EXPECT_TRUE(regions.contains(0, Vec<2>(0.5, 0.5), 0.01));
    EXPECT_FALSE(regions.contains(0, Vec<2>(1.5, 0.5), 0.01));
}
