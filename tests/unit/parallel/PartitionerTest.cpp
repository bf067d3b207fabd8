// SPDX-License-Identifier: GPL-3.0-or-later
#include "ParallelTestSupport.hpp"

#include "core/Error.hpp"
#include "parallel/Partitioner.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace conflux;

namespace {

DecompositionSettings settings(int parts, PartitionMethod method) {
    DecompositionSettings s;
    s.subdomains = parts;
    s.method = method;
    return s;
}

} // namespace

// ctest's parallelTests.np2 and .np4 run the *OnAnyNumberOfRanks* tests with CONFLUX_TEST_RANKS: they must run on
// that many ranks (singletons would pass them as the serial case).
TEST(Partitioner, HasTheRanksCtestStartedOnAnyNumberOfRanks) {
    const char* asked = std::getenv("CONFLUX_TEST_RANKS");
    EXPECT_EQ(Communicator::world().size(), asked ? std::stoi(asked) : 1);
}

// Every method splits 4000 points into 5 parts of 800 within Zoltan's tolerance (1 %), the same way twice.
TEST(Partitioner, EveryMethodBalancesThePointsAndRepeatsItself) {
    const Cloud<2> c = test::randomCloud<2>(4000);
    for (PartitionMethod m : {PartitionMethod::rcb, PartitionMethod::rib, PartitionMethod::hsfc}) {
        const std::vector<int> part = partitionPoints<2>(c.positions(), c.ids(), {}, settings(5, m), Communicator::world());
        std::vector<int> count(5, 0);
        for (int p : part) ++count.at(static_cast<std::size_t>(p));
        for (int k : count) {
            EXPECT_GE(k, 800 * 0.98) << toString(m);
            EXPECT_LE(k, 800 * 1.0101) << toString(m);
        }
        EXPECT_EQ(part, partitionPoints<2>(c.positions(), c.ids(), {}, settings(5, m), Communicator::world()));
    }
}

// RCB cuts space: in 3D the parts' bounding boxes along the first cut overlap by no more than a point's gap.
TEST(Partitioner, RcbPartsOfA3DCloudAreSlabsSeparatedByItsCut) {
    const Cloud<3> c = test::randomCloud<3>(3000);
    const std::vector<int> part =
        partitionPoints<3>(c.positions(), c.ids(), {}, settings(2, PartitionMethod::rcb), Communicator::world());
    double hi0 = -1e9, lo1 = 1e9;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (part[i] == 0) hi0 = std::max(hi0, c.positions()[i][0]);
        else lo1 = std::min(lo1, c.positions()[i][0]);
    // The domain is longest in x (2 m): the first bisection is a plane x = const between the two parts.
    EXPECT_LE(hi0, lo1);
    EXPECT_NEAR(hi0, 1.0, 0.05);
}

// Weights: wall points of weight 0 leave the fluid points balanced however the walls lie.
TEST(Partitioner, WallPointsOfWeightZeroBalanceTheFluidAlone) {
    Cloud<2> c = test::randomCloud<2>(2000);
    std::vector<double> w;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const bool wall = c.positions()[i][0] < 0.5; // a quarter of the domain is "wall"
        c.kinds()[i] = wall ? PointKind::wall : PointKind::interior;
        w.push_back(wall ? 0.0 : 1.0);
    }
    const std::vector<int> part =
        partitionPoints<2>(c.positions(), c.ids(), w, settings(2, PartitionMethod::rcb), Communicator::world());
    int fluid[2] = {0, 0};
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.kinds()[i] != PointKind::wall) ++fluid[part[i]];
    EXPECT_NEAR(fluid[0], fluid[1], 0.03 * (fluid[0] + fluid[1]));
}

TEST(Partitioner, ReadsTheDictionaryAndNamesWhatIsWrong) {
    const auto dir = std::filesystem::temp_directory_path() / "confluxPartitionerTest";
    std::filesystem::create_directories(dir);
    const auto file = dir / "decomposeCloudDict";
    std::ofstream(file) << "numberOfSubdomains 4;\nmethod hsfc;\n";
    const DecompositionSettings s = readDecompositionSettings(file);
    EXPECT_EQ(s.subdomains, 4);
    EXPECT_EQ(s.method, PartitionMethod::hsfc);
    EXPECT_EQ(s.imbalanceTolerance, 1.01);
    EXPECT_EQ(s.wallPointWeight, 1.0);
    std::ofstream(file) << "numberOfSubdomains 4;\nmethod scotch;\n";
    try {
        readDecompositionSettings(file);
        FAIL() << "an unknown method was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("decomposeCloudDict:2"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("rcb"), std::string::npos) << e.what();
    }
    std::ofstream(file) << "numberOfSubdomains 0;\nmethod rcb;\n";
    EXPECT_THROW(readDecompositionSettings(file), InputError);
    std::ofstream(file) << "method rcb;\n";
    EXPECT_THROW(readDecompositionSettings(file), InputError);
    EXPECT_THROW(readDecompositionSettings(dir / "none"), InputError);
    std::filesystem::remove_all(dir);
}

// On any number of ranks, each holding a share of the points, every part holds about n / parts points
// (Zoltan's tolerance), whichever rank held them.
TEST(Partitioner, SplitsPointsSpreadOverTheRanksOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const Cloud<2> all = test::randomCloud<2>(3000);
    std::vector<Vec<2>> x;
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (static_cast<int>(i % static_cast<std::size_t>(world.size())) == world.rank()) {
            x.push_back(all.positions()[i]);
            ids.push_back(all.ids()[i]);
        }
    const std::vector<int> part = partitionPoints<2>(x, ids, {}, settings(3, PartitionMethod::rcb), world);
    ASSERT_EQ(part.size(), x.size());
    for (int p = 0; p < 3; ++p) {
        std::int64_t mine = 0;
        for (int q : part) mine += q == p;
        const std::int64_t total = world.sum(mine);
        EXPECT_GE(total, 1000 * 0.98);
        EXPECT_LE(total, 1000 * 1.0101);
    }
}
