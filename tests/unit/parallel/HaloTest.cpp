// SPDX-License-Identifier: GPL-3.0-or-later
#include "ParallelTestSupport.hpp"

#include "parallel/CloudParts.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/Halo.hpp"
#include "parallel/Partitioner.hpp"
#include "parallel/PointExchange.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

using namespace conflux;

namespace {

// This rank's share of the common random cloud (rank 0 starts with all of it), cut by RCB into one part per rank.
template <int D> Cloud<D> myShare(const Cloud<D>& all, const Communicator& world) {
    DecompositionSettings s;
    s.subdomains = world.size();
    Cloud<D> cloud = world.rank() == 0 ? all : emptyLike(all);
    Decomposition<D>(s, world).balance(cloud);
    return cloud;
}

template <int D> void checkHalo() {
    const Communicator world = Communicator::world();
    const Cloud<D> all = test::randomCloud<D>(D == 2 ? 3000 : 4000);
    Cloud<D> cloud = myShare(all, world);
    const std::size_t owned = cloud.size();
    const double width = 0.12;
    const Halo<D> halo = Halo<D>::append(cloud, width, world);
    ASSERT_EQ(halo.owned(), owned);
    ASSERT_EQ(cloud.size(), owned + halo.size());
    EXPECT_EQ(world.sum(static_cast<std::int64_t>(owned)), static_cast<std::int64_t>(all.size()));

    // Every point of the whole cloud within `width` of an owned point is here (owned or halo), with its columns.
    std::set<std::int64_t> here(cloud.ids().begin(), cloud.ids().end());
    EXPECT_EQ(here.size(), cloud.size()) << "a point is both owned and in the halo, or twice in the halo";
    std::size_t needed = 0;
    for (std::size_t j = 0; j < all.size(); ++j) {
        bool near = false;
        for (std::size_t i = 0; i < owned && !near; ++i) near = (all.positions()[j] - cloud.positions()[i]).norm() <= width;
        if (!near) continue;
        ++needed;
        EXPECT_TRUE(here.count(all.ids()[j])) << "id " << all.ids()[j] << " missing on rank " << world.rank();
    }
    // And no other: the cells' points beyond the width are trimmed.
    EXPECT_EQ(cloud.size(), needed); // the own points among them
    for (std::size_t j = owned; j < cloud.size(); ++j) {
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < owned; ++i) nearest = std::min(nearest, (cloud.positions()[j] - cloud.positions()[i]).norm());
        EXPECT_LE(nearest, width) << "halo id " << cloud.ids()[j] << " on rank " << world.rank();
    }
    for (std::size_t i = owned; i < cloud.size(); ++i) {
        const auto id = static_cast<std::size_t>(cloud.ids()[i]);
        EXPECT_EQ(cloud.positions()[i], all.positions()[id]);
        EXPECT_EQ(cloud.kinds()[i], all.kinds()[id]);
        EXPECT_EQ(cloud.patch()[i], all.patch()[id]);
        EXPECT_EQ(cloud.scalarField("p")[i], all.scalarField("p")[id]);
        EXPECT_EQ(cloud.vectorField("v")[i], all.vectorField("v")[id]);
        EXPECT_NE(halo.owners()[i - owned], world.rank());
    }

    // update: the owners' new values reach the halo, in scalars, vectors and integers.
    std::vector<double> s(cloud.size(), -1.0);
    std::vector<Vec<D>> v(cloud.size(), Vec<D>::Constant(-1.0));
    std::vector<std::int32_t> k(cloud.size(), -1);
    for (std::size_t i = 0; i < owned; ++i) {
        s[i] = 2.0 * static_cast<double>(cloud.ids()[i]);
        v[i] = Vec<D>::Constant(3.0 * static_cast<double>(cloud.ids()[i]));
        k[i] = static_cast<std::int32_t>(cloud.ids()[i]) + world.rank() * 100000;
    }
    halo.update(s);
    halo.update(v);
    halo.update(k);
    for (std::size_t i = owned; i < cloud.size(); ++i) {
        EXPECT_EQ(s[i], 2.0 * static_cast<double>(cloud.ids()[i]));
        EXPECT_EQ(v[i], Vec<D>::Constant(3.0 * static_cast<double>(cloud.ids()[i])));
        EXPECT_EQ(k[i], static_cast<std::int32_t>(cloud.ids()[i]) + halo.owners()[i - owned] * 100000);
    }
    // near: the own points and the halo points within a narrower width (and none far beyond it).
    const double narrow = 0.05;
    const std::vector<char> near = halo.near(cloud, narrow);
    ASSERT_EQ(near.size(), cloud.size());
    for (std::size_t j = 0; j < cloud.size(); ++j) {
        double nearest = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < owned; ++i) nearest = std::min(nearest, (cloud.positions()[j] - cloud.positions()[i]).norm());
        if (j < owned || nearest <= narrow) {
            EXPECT_EQ(near[j], 1) << "point " << j << " at " << nearest;
        }
        if (near[j]) {
            EXPECT_LE(nearest, 1.5 * std::sqrt(double(D)) * narrow) << "point " << j;
        }
    }
    halo.remove(cloud);
    EXPECT_EQ(cloud.size(), owned);
}

} // namespace

TEST(Halo, HoldsEveryPointWithinItsWidthAndUpdatesItOnAnyNumberOfRanks) {
    checkHalo<2>();
    checkHalo<3>();
}

// A subdomain whose box is loose (walls along two sides of a tank, as an RIB cut leaves them): the halo takes the
// other rank's points near its points, not every point in its box. Rank 0: the floor y = 0 and the wall x = 0 of a
// 4 m tank; rank 1: a block of water in the middle, a point 0.2 m above the floor and one 0.9 m above it.
TEST(Halo, TakesThePointsNearTheRanksPointsNotEveryPointInItsBoxOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    Cloud<2> cloud;
    cloud.wallPatches() = {"walls"};
    auto add = [&](double x, double y, PointKind kind) {
        const std::size_t k = cloud.add(Vec<2>(x, y), kind, Vec<2>::Zero(), 0.05);
        cloud.ids()[k] = 100000 * world.rank() + static_cast<std::int64_t>(k);
    };
    if (world.rank() == 0)
        for (int i = 0; i <= 80; ++i) add(0.05 * i, 0, PointKind::wall), add(0, 0.05 * i, PointKind::wall);
    const bool water = world.rank() == (world.size() > 1 ? 1 : 0);
    if (water) {
        for (int i = 0; i <= 20; ++i)
            for (int j = 0; j <= 20; ++j) add(1.5 + 0.05 * i, 1.5 + 0.05 * j, PointKind::interior);
        add(1, 0.2, PointKind::interior);
        add(2, 0.9, PointKind::interior);
    }
    const std::size_t owned = cloud.size();
    const Halo<2> halo = Halo<2>::append(cloud, 0.3, world);
    std::set<std::int64_t> here(cloud.ids().begin() + static_cast<std::ptrdiff_t>(owned), cloud.ids().end());
    if (world.size() == 1) {
        EXPECT_EQ(halo.size(), 0u);
    } else if (world.rank() == 0) {
        EXPECT_EQ(here.size(), 1u) << "the floor's box holds all 443 points of the water";
        EXPECT_TRUE(here.count(100000 + 441)) << "the point 0.2 m above the floor";
    } else if (world.rank() == 1) {
        // The floor within 0.3 of the point above it (x from 0.8 to 1.2: 9 points), and no more.
        for (std::int64_t id : here) EXPECT_LT(id, 100000);
        EXPECT_EQ(here.size(), 9u);
    }
}

// Migration: every rank sends all its points to rank 0, which then holds the whole cloud with its columns.
TEST(PointExchange, SendsPointsWithEveryColumnOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const Cloud<2> all = test::randomCloud<2>(1000);
    Cloud<2> cloud = myShare(all, world);
    std::vector<std::vector<std::size_t>> to(static_cast<std::size_t>(world.size()));
    for (std::size_t i = 0; i < cloud.size(); ++i) to[0].push_back(i);
    const std::size_t before = cloud.size();
    const std::size_t first = receivePoints(cloud, to, world);
    EXPECT_EQ(first, before);
    if (world.rank() == 0) {
        ASSERT_EQ(cloud.size() - first, all.size());
        std::vector<bool> seen(all.size(), false);
        for (std::size_t i = first; i < cloud.size(); ++i) {
            const auto id = static_cast<std::size_t>(cloud.ids()[i]);
            ASSERT_LT(id, all.size());
            EXPECT_FALSE(seen[id]);
            seen[id] = true;
            EXPECT_EQ(cloud.positions()[i], all.positions()[id]);
            EXPECT_EQ(cloud.vectorField("v")[i], all.vectorField("v")[id]);
        }
    } else {
        EXPECT_EQ(cloud.size(), before);
    }
}
