// SPDX-License-Identifier: GPL-3.0-or-later
// Cloud: ids, named fields, and removal / reordering keeping every column in step.
#include "cloud/Cloud.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace conflux {
namespace {

// A 3D cloud whose every column encodes the point's original index i, so any column that falls out
// of step is visible.
Cloud<3> numbered(int n) {
    Cloud<3> c;
    c.wallPatches() = {"tank"};
    for (int i = 0; i < n; ++i) {
        const PointKind kind = static_cast<PointKind>(i % 5);
        c.add(Vec<3>(i, 0, 0), kind, Vec<3>(0, i, 0), 0.1 * i);
        c.patch().back() = kind == PointKind::wall ? 0 : -1;
    }
    for (int i = 0; i < n; ++i) {
        c.scalarField("p")[i] = 10.0 * i;
        c.vectorField("U")[i] = Vec<3>(0, 0, i);
    }
    return c;
}

// Every column of point k still describes the original point `original`.
void expectPoint(const Cloud<3>& c, std::size_t k, int original) {
    EXPECT_EQ(c.positions()[k].x(), original);
    EXPECT_EQ(c.kinds()[k], static_cast<PointKind>(original % 5));
    EXPECT_EQ(c.normals()[k].y(), original);
    EXPECT_DOUBLE_EQ(c.h()[k], 0.1 * original);
    EXPECT_EQ(c.ids()[k], original);
    EXPECT_EQ(c.patch()[k], original % 5 == 2 ? 0 : -1);
    EXPECT_EQ(c.scalarField("p")[k], 10.0 * original);
    EXPECT_EQ(c.vectorField("U")[k].z(), original);
}

TEST(Cloud, AddAssignsIdsInOrder) {
    Cloud<2> c;
    EXPECT_TRUE(c.empty());
    EXPECT_EQ(c.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 0.1), 0u);
    EXPECT_EQ(c.add(Vec<2>(1, 0), PointKind::wall, Vec<2>(0, -1), 0.1), 1u);
    EXPECT_EQ(c.add(Vec<2>(2, 0), PointKind::freeSurface, Vec<2>(0, 1), 0.1), 2u);
    EXPECT_EQ(c.size(), 3u);
    EXPECT_EQ(c.ids(), (std::vector<std::int64_t>{0, 1, 2}));
    EXPECT_EQ(c.patch(), (std::vector<std::int32_t>{-1, -1, -1}));
    EXPECT_EQ(c.nextId(), 3);
}

TEST(Cloud, AddWithAnExplicitIdMovesNextIdPastIt) {
    Cloud<2> c;
    c.add(Vec<2>(0, 0), PointKind::wall, Vec<2>(0, -1), 0.1, 41, 0);
    EXPECT_EQ(c.nextId(), 42);
    c.add(Vec<2>(1, 0), PointKind::interior, Vec<2>::Zero(), 0.1, 7, -1);
    EXPECT_EQ(c.nextId(), 42) << "a smaller explicit id must not move nextId back";
    c.add(Vec<2>(2, 0), PointKind::interior, Vec<2>::Zero(), 0.1);
    EXPECT_EQ(c.ids(), (std::vector<std::int64_t>{41, 7, 42}));
    EXPECT_EQ(c.patch(), (std::vector<std::int32_t>{0, -1, -1}));
}

TEST(Cloud, NamedFieldsAreCreatedWithZerosOfTheCloudSize) {
    Cloud<2> c;
    c.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 0.1);
    c.add(Vec<2>(1, 0), PointKind::interior, Vec<2>::Zero(), 0.1);
    EXPECT_FALSE(c.hasScalarField("pressure"));
    EXPECT_EQ(c.scalarField("pressure"), (std::vector<double>{0.0, 0.0}));
    EXPECT_TRUE(c.hasScalarField("pressure"));
    ASSERT_EQ(c.vectorField("velocity").size(), 2u);
    EXPECT_EQ(c.vectorField("velocity")[1], Vec<2>::Zero());
    EXPECT_TRUE(c.hasVectorField("velocity"));
    EXPECT_FALSE(c.hasScalarField("velocity"));
}

TEST(Cloud, AddAppendsZerosToEveryNamedField) {
    Cloud<2> c;
    c.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 0.1);
    c.scalarField("pressure")[0] = 5.0;
    c.vectorField("velocity")[0] = Vec<2>(1, 2);
    c.add(Vec<2>(1, 0), PointKind::interior, Vec<2>::Zero(), 0.1);
    EXPECT_EQ(c.scalarField("pressure"), (std::vector<double>{5.0, 0.0}));
    ASSERT_EQ(c.vectorField("velocity").size(), 2u);
    EXPECT_EQ(c.vectorField("velocity")[0], Vec<2>(1, 2));
    EXPECT_EQ(c.vectorField("velocity")[1], Vec<2>::Zero());
}

TEST(Cloud, ConstFieldLookUpOfAMissingFieldThrowsNamingIt) {
    const Cloud<3> c = numbered(3);
    EXPECT_EQ(c.scalarField("p").size(), 3u);
    EXPECT_EQ(c.vectorField("U").size(), 3u);
    try {
        (void)c.scalarField("temperature");
        FAIL() << "expected std::out_of_range";
    } catch (const std::out_of_range& e) {
        EXPECT_NE(std::string(e.what()).find("temperature"), std::string::npos) << e.what();
    }
    try {
        (void)c.vectorField("vorticity");
        FAIL() << "expected std::out_of_range";
    } catch (const std::out_of_range& e) {
        EXPECT_NE(std::string(e.what()).find("vorticity"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(c.hasScalarField("temperature")) << "a const look-up must not create the field";
}

TEST(Cloud, RemoveKeepsEveryColumnAndFieldInStep) {
    Cloud<3> c = numbered(10);
    std::vector<bool> flags(10, false);
    flags[0] = flags[3] = flags[4] = flags[9] = true;
    c.remove(flags);
    ASSERT_EQ(c.size(), 6u);
    const int kept[] = {1, 2, 5, 6, 7, 8};
    for (std::size_t k = 0; k < 6; ++k)
        expectPoint(c, k, kept[k]);
    EXPECT_EQ(c.kinds().size(), 6u);
    EXPECT_EQ(c.scalarField("p").size(), 6u);
    EXPECT_EQ(c.vectorField("U").size(), 6u);
}

TEST(Cloud, RemovedIdsAreNotReused) {
    Cloud<3> c = numbered(4);
    c.remove({false, false, false, true});
    const std::size_t i = c.add(Vec<3>::Zero(), PointKind::interior, Vec<3>::Zero(), 0.1);
    EXPECT_EQ(c.ids()[i], 4);
    EXPECT_EQ(c.scalarField("p")[i], 0.0);
}

TEST(Cloud, ReorderPermutesEveryColumnAndField) {
    Cloud<3> c = numbered(6);
    const std::vector<std::size_t> order = {5, 0, 3, 1, 4, 2};
    c.reorder(order);
    ASSERT_EQ(c.size(), 6u);
    for (std::size_t k = 0; k < order.size(); ++k)
        expectPoint(c, k, static_cast<int>(order[k]));
    EXPECT_EQ(c.nextId(), 6);
}

TEST(Cloud, CountCountsPointsOfOneKind) {
    const Cloud<3> c = numbered(12); // kinds cycle 0..4
    EXPECT_EQ(c.count(PointKind::interior), 3u);
    EXPECT_EQ(c.count(PointKind::freeSurface), 3u);
    EXPECT_EQ(c.count(PointKind::wall), 2u);
    EXPECT_EQ(c.count(PointKind::inflow), 2u);
    EXPECT_EQ(c.count(PointKind::outflow), 2u);
}

TEST(Cloud, ClearRemovesThePointsButKeepsFieldsPatchesAndIds) {
    Cloud<3> c = numbered(5);
    c.reserve(100);
    c.clear();
    EXPECT_TRUE(c.empty());
    EXPECT_TRUE(c.ids().empty());
    EXPECT_TRUE(c.hasScalarField("p"));
    EXPECT_TRUE(c.scalarField("p").empty());
    EXPECT_TRUE(c.vectorField("U").empty());
    EXPECT_EQ(c.wallPatches(), (std::vector<std::string>{"tank"}));
    EXPECT_EQ(c.nextId(), 5);
    c.add(Vec<3>::Zero(), PointKind::interior, Vec<3>::Zero(), 0.1);
    EXPECT_EQ(c.ids()[0], 5);
    EXPECT_EQ(c.scalarField("p").size(), 1u);
}

TEST(PointKind, NamesAreTheDictionarySpellings) {
    EXPECT_STREQ(toString(PointKind::interior), "interior");
    EXPECT_STREQ(toString(PointKind::freeSurface), "freeSurface");
    EXPECT_STREQ(toString(PointKind::wall), "wall");
    EXPECT_STREQ(toString(PointKind::inflow), "inflow");
    EXPECT_STREQ(toString(PointKind::outflow), "outflow");
    EXPECT_FALSE(isBoundary(PointKind::interior));
    EXPECT_TRUE(isBoundary(PointKind::freeSurface));
    EXPECT_TRUE(isBoundary(PointKind::outflow));
}

TEST(PointKind, IntegerValuesAreTheFileContract) {
    EXPECT_EQ(static_cast<int>(PointKind::interior), 0);
    EXPECT_EQ(static_cast<int>(PointKind::freeSurface), 1);
    EXPECT_EQ(static_cast<int>(PointKind::wall), 2);
    EXPECT_EQ(static_cast<int>(PointKind::inflow), 3);
    EXPECT_EQ(static_cast<int>(PointKind::outflow), 4);
}

} // namespace
} // namespace conflux
