// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/RowMap.hpp"

#include "LinearSolversTestSupport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

using namespace conflux;

TEST(RowMap, MatchesRowsByKeyWhateverTheirOrder) {
    RowMap map;
    map.setReference(std::vector<RowKey>{10, 20, 30, 40});
    map.match(std::vector<RowKey>{40, 5, 10, 30, 7});
    EXPECT_FALSE(map.identical());
    EXPECT_EQ(map.rows(), 5);
    EXPECT_EQ(map.referenceRows(), 4);
    EXPECT_EQ(map.referenceRow(0), 3);
    EXPECT_EQ(map.referenceRow(1), RowMap::none);
    EXPECT_EQ(map.referenceRow(2), 0);
    EXPECT_EQ(map.referenceRow(3), 2);
    EXPECT_EQ(map.referenceRow(4), RowMap::none);
    EXPECT_EQ(map.newRows(), 2);
    EXPECT_EQ(map.vanishedRows(), 1); // key 20
}

TEST(RowMap, TheSameKeysInTheSameOrderAreIdentical) {
    RowMap map;
    const std::vector<RowKey> keys{3, 1, 2};
    map.setReference(keys);
    map.match(keys);
    EXPECT_TRUE(map.identical());
    EXPECT_TRUE(map.referenceRowsOfCurrent().empty());
    for (LocalIndex i = 0; i < 3; ++i)
        EXPECT_EQ(map.referenceRow(i), i);
    EXPECT_EQ(map.newRows(), 0);
    EXPECT_EQ(map.vanishedRows(), 0);
    // The same set in another order is a permutation, not identical.
    map.match(std::vector<RowKey>{1, 2, 3});
    EXPECT_FALSE(map.identical());
    EXPECT_EQ(map.referenceRow(0), 1);
    EXPECT_EQ(map.referenceRow(1), 2);
    EXPECT_EQ(map.referenceRow(2), 0);
    EXPECT_EQ(map.newRows(), 0);
}

TEST(RowMap, AgreesWithABruteForceSearchOnShuffledPartlyNewKeys) {
    std::mt19937 random(7);
    std::vector<RowKey> reference(500);
    std::iota(reference.begin(), reference.end(), RowKey(1000));
    std::shuffle(reference.begin(), reference.end(), random);
    std::vector<RowKey> current(reference.begin() + 50, reference.end()); // 50 vanished
    for (RowKey k = 0; k < 30; ++k)
        current.push_back(5000 + 3 * k); // 30 new
    std::shuffle(current.begin(), current.end(), random);
    RowMap map;
    map.setReference(reference);
    map.match(current);
    for (std::size_t i = 0; i < current.size(); ++i) {
        const auto at = std::find(reference.begin(), reference.end(), current[i]);
        const LocalIndex expected = at == reference.end() ? RowMap::none : LocalIndex(at - reference.begin());
        ASSERT_EQ(map.referenceRow(LocalIndex(i)), expected) << "row " << i;
    }
    EXPECT_EQ(map.newRows(), 30);
    EXPECT_EQ(map.vanishedRows(), 50);
}

TEST(RowMap, RejectsARepeatedKeyNamingBothRows) {
    RowMap map;
    const std::string reference = runtimeError([&] { map.setReference(std::vector<RowKey>{4, 8, 4}); });
    EXPECT_NE(reference.find("reference rows 0 and 2 have the same key 4"), std::string::npos) << reference;
    map.setReference(std::vector<RowKey>{4, 8});
    const std::string current = runtimeError([&] { map.match(std::vector<RowKey>{8, 1, 8}); });
    EXPECT_NE(current.find("current rows 0 and 2 have the same key 8"), std::string::npos) << current;
}
