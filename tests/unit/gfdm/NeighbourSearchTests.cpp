// SPDX-License-Identifier: GPL-3.0-or-later
// Neighbour search against brute force: supports, symmetric pairs, arbitrary queries, rebuild (issue:
// GFDM operators, item 1).
#include "GfdmTestSupport.hpp"

#include "gfdm/NeighbourSearch.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <set>

using namespace conflux;

namespace {

template <int D> struct RandomCloud {
    std::vector<Vec<D>> x;
    std::vector<double> h;
};

/// n uniform points in the unit square/cube with h uniform in [hMin, hMax].
template <int D> RandomCloud<D> randomCloud(std::size_t n, double hMin, double hMax, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1), uh(hMin, hMax);
    RandomCloud<D> c;
    for (std::size_t i = 0; i < n; ++i) {
        Vec<D> p;
        for (int k = 0; k < D; ++k)
            p[k] = u(rng);
        c.x.push_back(p);
        c.h.push_back(uh(rng));
    }
    return c;
}

/// The squared distance summed axis by axis, as any k-d tree computes it.
template <int D> double distanceSquared(const Vec<D>& a, const Vec<D>& b) {
    double s = 0;
    for (int k = 0; k < D; ++k)
        s += (a[k] - b[k]) * (a[k] - b[k]);
    return s;
}

/// The cloud reordered along rows of cells (a space-filling order like the generator's Morton curve),
/// so that consecutive points are near each other and the lists are found by multi-point runs.
template <int D> RandomCloud<D> spatiallySorted(const RandomCloud<D>& c, double cell) {
    std::vector<std::size_t> order(c.x.size());
    for (std::size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    auto key = [&](std::size_t i) {
        std::array<long, D> k;
        for (int a = 0; a < D; ++a)
            k[static_cast<std::size_t>(D - 1 - a)] = static_cast<long>(std::floor(c.x[i][a] / cell));
        return k;
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    RandomCloud<D> s;
    for (std::size_t i : order) {
        s.x.push_back(c.x[i]);
        s.h.push_back(c.h[i]);
    }
    return s;
}

std::vector<std::uint32_t> sorted(std::span<const std::uint32_t> s) {
    std::vector<std::uint32_t> v(s.begin(), s.end());
    std::sort(v.begin(), v.end());
    return v;
}

template <int D> void expectSupportsMatchBruteForce(const RandomCloud<D>& c, double factor, double minMeanCount = 10) {
    NeighbourSearch<D> search(c.x);
    const NeighbourLists s = search.supports(c.h, factor);
    ASSERT_EQ(s.size(), c.x.size());
    std::size_t total = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        std::vector<std::uint32_t> expected;
        const double r = factor * c.h[i];
        for (std::size_t j = 0; j < c.x.size(); ++j)
            if (distanceSquared<D>(c.x[i], c.x[j]) <= r * r) expected.push_back(static_cast<std::uint32_t>(j));
        ASSERT_EQ(sorted(s[i]), expected) << "point " << i;
        total += expected.size();
    }
    EXPECT_EQ(s.entries(), total);
    EXPECT_GT(static_cast<double>(total) / static_cast<double>(c.x.size()), minMeanCount); // a meaningful test
}

template <int D> void expectPairsMatchBruteForce(const RandomCloud<D>& c) {
    NeighbourSearch<D> search(c.x);
    const NeighbourLists p = search.pairs(c.h);
    ASSERT_EQ(p.size(), c.x.size());
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        std::vector<std::uint32_t> expected;
        for (std::size_t j = 0; j < c.x.size(); ++j)
            if (j != i && distanceSquared<D>(c.x[i], c.x[j]) <= 0.5 * (c.h[i] * c.h[i] + c.h[j] * c.h[j]))
                expected.push_back(static_cast<std::uint32_t>(j));
        ASSERT_EQ(sorted(p[i]), expected) << "point " << i;
        for (std::uint32_t j : p[i])
            listed.insert({static_cast<std::uint32_t>(i), j});
    }
    for (const auto& [i, j] : listed)
        EXPECT_TRUE(listed.count({j, i})) << i << " " << j;
}

} // namespace

TEST(NeighbourSearch, SupportsMatchBruteForceIn2DWithVariableH) {
    expectSupportsMatchBruteForce(randomCloud<2>(2000, 0.03, 0.08, 1), 1.0);
}

TEST(NeighbourSearch, SupportsMatchBruteForceIn3DWithVariableH) {
    expectSupportsMatchBruteForce(randomCloud<3>(2500, 0.1, 0.2, 2), 1.0);
}

TEST(NeighbourSearch, SupportsOfSpatiallySortedCloudsMatchBruteForce) {
    // Consecutive points share tree queries (runs); random order above exercises single-point runs.
    expectSupportsMatchBruteForce(spatiallySorted(randomCloud<2>(3000, 0.02, 0.06, 21), 0.02), 1.0);
    expectSupportsMatchBruteForce(spatiallySorted(randomCloud<3>(3000, 0.08, 0.16, 22), 0.1), 1.0);
    expectSupportsMatchBruteForce(spatiallySorted(randomCloud<3>(2000, 0.1, 0.1, 23), 0.05), 1.25);
}

TEST(NeighbourSearch, SymmetricPairsOfSpatiallySortedCloudsMatchBruteForce) {
    expectPairsMatchBruteForce(spatiallySorted(randomCloud<2>(3000, 0.01, 0.08, 24), 0.03));
    expectPairsMatchBruteForce(spatiallySorted(randomCloud<3>(2500, 0.06, 0.2, 25), 0.1));
}

TEST(NeighbourSearch, SupportsOfAGeneratedCloudMatchBruteForce) {
    const Cloud<2> cloud = test::unitBoxCloud<2>(0.03, true);
    expectSupportsMatchBruteForce(RandomCloud<2>{cloud.positions(), cloud.h()}, 1.0);
    const Cloud<3> cloud3 = test::unitBoxCloud<3>(0.2, false);
    expectSupportsMatchBruteForce(RandomCloud<3>{cloud3.positions(), cloud3.h()}, 1.0);
}

TEST(NeighbourSearch, WidenedSupportsMatchBruteForce) {
    expectSupportsMatchBruteForce(randomCloud<2>(1500, 0.03, 0.08, 3), 1.25);
    expectSupportsMatchBruteForce(randomCloud<3>(1500, 0.1, 0.2, 4), 1.25);
}

TEST(NeighbourSearch, LargeCloudsFilledInParallelMatchBruteForce) {
    // Above the threshold where the lists are filled by several threads and spliced.
    expectSupportsMatchBruteForce(randomCloud<2>(9000, 0.01, 0.03, 5), 1.0);
    expectSupportsMatchBruteForce(spatiallySorted(randomCloud<2>(9000, 0.01, 0.03, 5), 0.01), 1.0);
}

TEST(NeighbourSearch, SymmetricPairsMatchBruteForceAndAreSymmetricIn2D) {
    expectPairsMatchBruteForce(randomCloud<2>(2000, 0.02, 0.1, 6));
}

TEST(NeighbourSearch, SymmetricPairsMatchBruteForceAndAreSymmetricIn3D) {
    expectPairsMatchBruteForce(randomCloud<3>(2500, 0.08, 0.25, 7));
}

// pairsOf: exactly the pairs of pairs() with an involved point, listed at both ends, and nothing else.
template <int D> void expectPairsOfMatchPairs(const RandomCloud<D>& c, unsigned every) {
    NeighbourSearch<D> search(c.x);
    const NeighbourLists all = search.pairs(c.h);
    std::vector<char> involved(c.x.size(), 0);
    std::size_t nInvolved = 0;
    for (std::size_t i = 0; i < involved.size(); i += every) involved[i] = 1, ++nInvolved;
    NeighbourLists some;
    search.pairsOf(c.h, involved, some);
    ASSERT_EQ(some.size(), c.x.size());
    std::size_t entries = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        std::vector<std::uint32_t> expected;
        for (std::uint32_t j : all[i])
            if (involved[i] || involved[j]) expected.push_back(j);
        std::sort(expected.begin(), expected.end());
        ASSERT_EQ(sorted(some[i]), expected) << "point " << i;
        entries += expected.size();
    }
    EXPECT_EQ(some.entries(), entries);
    EXPECT_GT(nInvolved, 10u);
    if (every > 1)
        EXPECT_LT(some.entries(), all.entries()); // a meaningful test: not every pair
    else
        EXPECT_EQ(some.entries(), all.entries());
}

TEST(NeighbourSearch, PairsOfInvolvedPointsAreThePairsThatHaveOne) {
    expectPairsOfMatchPairs(randomCloud<2>(2000, 0.02, 0.1, 6), 17);
    expectPairsOfMatchPairs(randomCloud<3>(2500, 0.08, 0.25, 7), 3);
    expectPairsOfMatchPairs(randomCloud<2>(500, 0.05, 0.05, 9), 1); // all involved: pairs() itself
}

TEST(NeighbourSearch, WithinFindsExactlyThePointsInsideThePlainRadius) {
    const auto c = randomCloud<3>(3000, 0.1, 0.1, 8);
    NeighbourSearch<3> search(c.x);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-0.1, 1.1), ur(0.01, 0.3);
    std::vector<std::uint32_t> found;
    for (int q = 0; q < 200; ++q) {
        const Vec<3> x(u(rng), u(rng), u(rng));
        const double r = ur(rng);
        search.within(x, r, found);
        std::vector<std::uint32_t> expected;
        for (std::size_t j = 0; j < c.x.size(); ++j)
            if (distanceSquared<3>(x, c.x[j]) <= r * r) expected.push_back(static_cast<std::uint32_t>(j));
        ASSERT_EQ(sorted(found), expected);
    }
}

TEST(NeighbourSearch, CountsAPointExactlyAtTheRadiusAsInside) {
    const std::vector<Vec<2>> x{Vec<2>(0, 0), Vec<2>(0.5, 0), Vec<2>(0, 0.25), Vec<2>(0.75, 0)};
    NeighbourSearch<2> search(x);
    std::vector<std::uint32_t> found;
    search.within(Vec<2>(0, 0), 0.5, found);
    EXPECT_EQ(sorted(found), (std::vector<std::uint32_t>{0, 1, 2}));
    // A row-major grid of spacing 1/8 with h = 1/8 (all distances exact): self and 4 grid neighbours.
    RandomCloud<3> grid;
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 9; ++j)
            for (int i = 0; i < 9; ++i) {
                grid.x.push_back(Vec<3>(i, j, k) / 8);
                grid.h.push_back(0.125);
            }
    NeighbourSearch<3> gridSearch(grid.x);
    const NeighbourLists s = gridSearch.supports(grid.h);
    EXPECT_EQ(s.count(9 * 9 * 4 + 9 * 4 + 4), 7u);
    EXPECT_EQ(s.count(0), 4u);
    expectSupportsMatchBruteForce(grid, 1.0, 6);
}

TEST(NeighbourSearch, RebuildFollowsMovedAddedAndRemovedPoints) {
    auto c = randomCloud<2>(1500, 0.04, 0.06, 10);
    NeighbourSearch<2> search(c.x);
    std::mt19937_64 rng(11);
    std::normal_distribution<double> jitter(0, 0.01);
    for (auto& p : c.x)
        p += Vec<2>(jitter(rng), jitter(rng));
    c.x.resize(1200); // remove some points...
    c.h.resize(1200);
    const auto more = randomCloud<2>(400, 0.04, 0.06, 12); // ...and add others
    c.x.insert(c.x.end(), more.x.begin(), more.x.end());
    c.h.insert(c.h.end(), more.h.begin(), more.h.end());
    EXPECT_EQ(search.size(), 1500u); // the old snapshot until rebuilt
    search.rebuild();
    EXPECT_EQ(search.size(), c.x.size());
    EXPECT_THROW(search.supports(std::vector<double>(c.h.begin(), c.h.end() - 1)), std::invalid_argument);
    expectSupportsMatchBruteForce(c, 1.0);
    const NeighbourLists s = search.supports(c.h);
    for (std::size_t i = 0; i < c.x.size(); ++i)
        for (std::uint32_t j : s[i])
            ASSERT_LE(distanceSquared<2>(c.x[i], c.x[j]), c.h[i] * c.h[i]);
}

TEST(NeighbourSearch, EmptyCloudGivesEmptyLists) {
    const std::vector<Vec<2>> x;
    NeighbourSearch<2> search(x);
    std::vector<std::uint32_t> found{7};
    search.within(Vec<2>(0, 0), 1, found);
    EXPECT_TRUE(found.empty());
    const NeighbourLists s = search.supports({});
    EXPECT_EQ(s.size(), 0u);
    EXPECT_EQ(s.entries(), 0u);
}

TEST(NeighbourSearch, ReusedListsGiveTheSameResult) {
    const auto c = randomCloud<2>(5000, 0.02, 0.03, 13);
    NeighbourSearch<2> search(c.x);
    NeighbourLists reused = search.supports(c.h, 2.0); // larger lists first
    search.supports(c.h, reused);
    const NeighbourLists fresh = search.supports(c.h);
    EXPECT_EQ(reused.offsets, fresh.offsets);
    EXPECT_EQ(reused.indices, fresh.indices);
}

namespace {

/// A thin wall: the segment x = 0.5 of the plane (a test double of an open surface).
class LineWall final : public conflux::Shape<2> {
public:
    double signedDistance(const Vec<2>& x) const override { return (x - closestPoint(x)).norm(); }
    Vec<2> closestPoint(const Vec<2>& x) const override { return Vec<2>(0.5, std::clamp(x.y(), 0.0, 0.6)); }
    Vec<2> normal(const Vec<2>&) const override { return Vec<2>(1, 0); }
    Mat<2> curvature(const Vec<2>&) const override { return Mat<2>::Zero(); }
    conflux::AxisBox<2> bounds() const override { return {Vec<2>(0.5, 0), Vec<2>(0.5, 0.6)}; }
    void boundaryPieces(const conflux::AxisBox<2>&, bool, conflux::BoundaryPieces<2>&) const override {}
    bool open() const override { return true; }
    bool separates(const Vec<2>& a, const Vec<2>& b) const override {
        if ((a.x() - 0.5) * (b.x() - 0.5) > 0 || a.x() == b.x()) return false;
        const double t = (0.5 - a.x()) / (b.x() - a.x());
        const double y = a.y() + t * (b.y() - a.y());
        return y >= 0 && y <= 0.6;
    }
};

} // namespace

TEST(NeighbourSearch, AThinWallHidesThePointsBehindItFromEveryQuery) {
    std::mt19937 random(3);
    std::uniform_real_distribution<double> unit(0, 1);
    std::vector<Vec<2>> x(3000);
    for (auto& p : x) p = Vec<2>(unit(random), unit(random));
    const std::vector<double> h(x.size(), 0.06);
    NeighbourSearch<2> search(x);
    const NeighbourLists open = search.supports(h);
    const auto wall = std::make_shared<LineWall>();
    search.setWallCrossing(WallCrossing<2>({wall}));
    const NeighbourLists supports = search.supports(h), pairs = search.pairs(h);
    std::size_t hidden = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        std::set<std::uint32_t> expected;
        for (const std::uint32_t j : open[i])
            if (!wall->separates(x[i], x[j])) expected.insert(j);
        hidden += open.count(i) - expected.size();
        EXPECT_EQ(std::set<std::uint32_t>(supports[i].begin(), supports[i].end()), expected) << i;
        std::vector<std::uint32_t> found;
        search.within(x[i], 0.06, found);
        EXPECT_EQ(std::set<std::uint32_t>(found.begin(), found.end()), expected) << i;
        for (const std::uint32_t j : pairs[i]) EXPECT_FALSE(wall->separates(x[i], x[j]));
    }
    EXPECT_GT(hidden, 500u) << "the wall hides some pairs";
    // Past the wall's upper end (y > 0.6) the two sides still see each other.
    std::vector<std::uint32_t> found;
    search.within(Vec<2>(0.49, 0.62), 0.06, found);
    EXPECT_TRUE(std::any_of(found.begin(), found.end(), [&](std::uint32_t j) { return x[j].x() > 0.5; }));
}
