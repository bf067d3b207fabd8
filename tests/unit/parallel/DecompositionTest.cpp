// SPDX-License-Identifier: GPL-3.0-or-later
#include "ParallelTestSupport.hpp"

#include "parallel/CloudParts.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/Halo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

using namespace conflux;

namespace {

DecompositionSettings oneSubdomainPerRank(PartitionMethod method) {
    DecompositionSettings s;
    s.subdomains = Communicator::world().size();
    s.method = method;
    return s;
}

// Every rank's points: each in this rank's region, sorted by id; all ranks together: the ids given, once each.
template <int D>
void expectOwnedWhereTheyAre(const Decomposition<D>& d, const Cloud<D>& cloud, std::size_t total, const char* stage) {
    SCOPED_TRACE(stage);
    const Communicator world = Communicator::world();
    std::size_t elsewhere = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) elsewhere += d.ownerOf(cloud.positions()[i]) != world.rank();
    EXPECT_EQ(elsewhere, 0u);
    EXPECT_TRUE(std::is_sorted(cloud.ids().begin(), cloud.ids().end()));
    std::int64_t idSum = 0;
    for (std::int64_t id : cloud.ids()) idSum += id;
    EXPECT_EQ(world.sum(static_cast<std::int64_t>(cloud.size())), static_cast<std::int64_t>(total));
    const auto n = static_cast<std::int64_t>(total);
    EXPECT_EQ(world.sum(idSum), n * (n - 1) / 2); // ids 0 ... n-1, each once
}

} // namespace

// The cloud starts on rank 0 alone; balance spreads it by regions, a random move sends points across region
// borders and migrate brings each to its owner with its fields; a skewed move unbalances the ranks and balance
// evens them out again.
TEST(Decomposition, BalancesAndMigratesPointsWithTheirFieldsOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    for (PartitionMethod m : {PartitionMethod::rcb, PartitionMethod::rib, PartitionMethod::hsfc}) {
        SCOPED_TRACE(toString(m));
        Cloud<3> all = test::randomCloud<3>(2000);
        Cloud<3> cloud = world.rank() == 0 ? all : emptyLike(all);
        Decomposition<3> d(oneSubdomainPerRank(m), world);
        d.balance(cloud);
        expectOwnedWhereTheyAre(d, cloud, all.size(), "balanced");
        EXPECT_LE(d.imbalance(cloud), 1.02) << toString(m);

        std::mt19937 rng(static_cast<unsigned>(world.rank()) + 1);
        std::normal_distribution<double> step(0.0, 0.1);
        for (Vec<3>& x : cloud.positions())
            for (int k = 0; k < 3; ++k) x[k] += step(rng);
        const Migration moved = d.migrate(cloud);
        expectOwnedWhereTheyAre(d, cloud, all.size(), "migrated");
        EXPECT_EQ(world.sum(static_cast<std::int64_t>(moved.left)), world.sum(static_cast<std::int64_t>(moved.arrived)));
        for (std::size_t i = 0; i < cloud.size(); ++i) { // the fields travel with their points
            EXPECT_EQ(cloud.scalarField("p")[i], static_cast<double>(cloud.ids()[i]));
            EXPECT_EQ(cloud.vectorField("v")[i][1], -static_cast<double>(cloud.ids()[i]));
        }

        for (Vec<3>& x : cloud.positions()) x = 0.01 * x.cwiseAbs(); // everything into a corner of the first region
        d.migrate(cloud);
        expectOwnedWhereTheyAre(d, cloud, all.size(), "squeezed");
        if (world.size() > 1) {
            EXPECT_GT(d.imbalance(cloud), 1.5) << toString(m);
        }
        d.balance(cloud);
        expectOwnedWhereTheyAre(d, cloud, all.size(), "rebalanced");
        EXPECT_LE(d.imbalance(cloud), 1.02) << toString(m);
    }
}

// New points get ids no rank uses, after the largest counter of all ranks (a removed id is not reused).
TEST(Decomposition, NewPointsGetIdsNoRankUsesOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    Cloud<2> cloud;
    for (int k = 0; k < 5; ++k) cloud.add(Vec<2>::Zero(), PointKind::interior, Vec<2>::Zero(), 0.1, 10 * world.rank() + k, -1);
    const std::int64_t before = cloud.nextId() + (world.rank() == 0 ? 100 : 0); // rank 0 counted ids it removed
    const std::size_t first = cloud.size();
    for (int k = 0; k < world.rank() + 2; ++k) cloud.add(Vec<2>::Zero(), PointKind::interior, Vec<2>::Zero(), 0.1);
    const std::int64_t next = assignNewIds(cloud, first, before, world);
    const std::int64_t counter = world.max(before);
    std::int64_t fresh = 0;
    for (int r = 0; r < world.size(); ++r) fresh += r + 2;
    EXPECT_EQ(next, counter + fresh);
    EXPECT_EQ(cloud.nextId(), next);
    std::int64_t sum = 0;
    for (std::size_t i = first; i < cloud.size(); ++i) {
        EXPECT_GE(cloud.ids()[i], counter);
        EXPECT_LT(cloud.ids()[i], next);
        sum += cloud.ids()[i];
    }
    EXPECT_EQ(world.sum(sum), fresh * counter + fresh * (fresh - 1) / 2); // counter ... next - 1, each once
}

// addToOwners: every rank adds 1 to each of its halo points; an owned point then holds the number of ranks that
// have it in their halo, and the halo entries are 0.
TEST(Halo, AddsWhatTheHaloGotToTheOwnersOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const Cloud<2> all = test::randomCloud<2>(1500);
    Cloud<2> cloud = world.rank() == 0 ? all : emptyLike(all);
    Decomposition<2> d(oneSubdomainPerRank(PartitionMethod::rcb), world);
    d.balance(cloud);
    const Halo<2> halo = Halo<2>::append(cloud, 0.1, world);
    std::vector<double> gift(cloud.size(), 0.0);
    for (std::size_t i = halo.owned(); i < cloud.size(); ++i) gift[i] = 1.0;
    halo.addToOwners(gift);
    // What each owned point should get: the number of other ranks that hold it, found from everyone's halo ids.
    std::vector<double> held(all.size(), 0.0);
    for (std::size_t i = halo.owned(); i < cloud.size(); ++i) held[static_cast<std::size_t>(cloud.ids()[i])] = 1.0;
    double total = 0, expected = 0;
    for (std::size_t i = 0; i < halo.owned(); ++i) total += gift[i];
    for (double h : held) expected += h;
    EXPECT_EQ(world.sum(total), world.sum(expected));
    for (std::size_t i = halo.owned(); i < cloud.size(); ++i) EXPECT_EQ(gift[i], 0.0);
    for (std::size_t i = 0; i < halo.owned(); ++i) EXPECT_LE(gift[i], world.size() - 1.0);
}
