// SPDX-License-Identifier: GPL-3.0-or-later
// Representative masses (the paper's §5, METHOD §10.1-10.2): one adaptation sweep conserves the total to
// round-off, never makes a mass negative, drives ρV - m̂ down; added points take their share, flagged points
// give theirs away, frozen points keep theirs; ρ̂ of consistent masses is ρ.
#include "masses/RepresentativeMasses.hpp"

#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

using namespace conflux;

namespace {

constexpr double rho = 1000;

// A jittered grid in the unit square: spacing dx, h = dx / 0.37, V = dx².
struct Block {
    explicit Block(double dx = 0.05, unsigned seed = 1) : spacing(dx) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> jitter(-0.15 * dx, 0.15 * dx);
        for (double x = 0.5 * dx; x < 1; x += dx)
            for (double y = 0.5 * dx; y < 1; y += dx) positions.push_back(Vec<2>(x + jitter(rng), y + jitter(rng)));
        h.assign(positions.size(), dx / 0.37);
        volume.assign(positions.size(), dx * dx);
        NeighbourSearch<2> search(positions);
        pairs = search.pairs(h);
    }
    std::size_t size() const { return positions.size(); }
    std::vector<double> targets() const {
        std::vector<double> t(size());
        for (std::size_t i = 0; i < size(); ++i) t[i] = rho * volume[i];
        return t;
    }
    std::size_t nearest(const Vec<2>& x) const {
        std::size_t best = 0;
        for (std::size_t i = 1; i < size(); ++i)
            if ((positions[i] - x).norm() < (positions[best] - x).norm()) best = i;
        return best;
    }
    double spacing;
    std::vector<Vec<2>> positions;
    std::vector<double> h, volume;
    NeighbourLists pairs;
};

// A block with consistent masses m = ρV, targets ρV and every point regular, for the role tests.
struct Consistent {
    Block b;
    MassExchange<2> exchange{b.positions, b.h, b.pairs, 2.0};
    std::vector<double> m = b.targets(), target = b.targets();
    std::vector<MassRole> role = std::vector<MassRole>(b.size(), MassRole::regular);
};

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

double mismatch(const std::vector<double>& m, const std::vector<double>& target) {
    double e = 0, t = 0;
    for (std::size_t i = 0; i < m.size(); ++i) e += (m[i] - target[i]) * (m[i] - target[i]), t += target[i] * target[i];
    return std::sqrt(e / t);
}

} // namespace

TEST(MassExchange, ConservesTheTotalAndKeepsMassesNonNegative) {
    const Block b;
    const MassExchange<2> exchange(b.positions, b.h, b.pairs, 2.0);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 2.0);
    std::vector<double> m(b.size()), target(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) m[i] = u(rng) * rho * b.volume[i], target[i] = u(rng) * rho * b.volume[i];
    const std::vector<MassRole> role(b.size(), MassRole::regular);
    const double before = sum(m);
    for (int sweep = 0; sweep < 5; ++sweep) {
        exchange.adapt(role, target, m);
        EXPECT_NEAR(sum(m) / before, 1.0, 1e-12) << "sweep " << sweep;
        for (double mi : m) ASSERT_GE(mi, 0.0);
    }
}

TEST(MassExchange, NoMassGoesNegativeWhenNeighboursAskForMoreThanThereIs) {
    const Block b;
    const MassExchange<2> exchange(b.positions, b.h, b.pairs, 2.0);
    const std::vector<double> target(b.size(), 0.0);
    std::vector<double> m(b.size(), 1.0), wanting = b.targets();
    const std::size_t poor = b.nearest(Vec<2>(0.5, 0.5));
    m[poor] = 1e-3;
    // Everybody else wants 100 times its mass: the poor point is asked for far more than it has.
    std::vector<double> t(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) t[i] = i == poor ? m[i] : 100 * m[i];
    const std::vector<MassRole> role(b.size(), MassRole::regular);
    const double before = sum(m);
    const MassAdaptation report = exchange.adapt(role, t, m);
    EXPECT_GE(m[poor], 0.0);
    EXPECT_GT(report.capped, 0u);
    EXPECT_NEAR(sum(m) / before, 1.0, 1e-12);
}

TEST(MassExchange, DrivesARandomMismatchDown) {
    const Block b;
    const MassExchange<2> exchange(b.positions, b.h, b.pairs, 2.0);
    const std::vector<double> target = b.targets();
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> m(b.size());
    for (std::size_t i = 0; i < b.size(); ++i) m[i] = target[i] * (1 + noise(rng));
    // The total is kept, so compare with the targets scaled to the same total.
    std::vector<double> scaled = target;
    for (double& t : scaled) t *= sum(m) / sum(target);
    const std::vector<MassRole> role(b.size(), MassRole::regular);
    const double e0 = mismatch(m, scaled);
    exchange.adapt(role, target, m);
    const double e1 = mismatch(m, scaled);
    exchange.adapt(role, target, m);
    const double e2 = mismatch(m, scaled);
    std::printf("    relative L2 mismatch %.2e -> %.2e -> %.2e\n", e0, e1, e2);
    EXPECT_LT(e1, 0.5 * e0);
    EXPECT_LT(e2, e1);
}

TEST(MassExchange, AnAddedPointTakesItsShareAndAFlaggedPointGivesAllOfItsMass) {
    Consistent c;
    auto& [b, exchange, m, target, role] = c;
    const std::size_t added = b.nearest(Vec<2>(0.3, 0.3)), flagged = b.nearest(Vec<2>(0.7, 0.7));
    m[added] = 0;
    role[added] = MassRole::added;
    role[flagged] = MassRole::flagged;
    target[flagged] = 0;
    const double before = sum(m);
    exchange.adapt(role, target, m, false);
    EXPECT_NEAR(m[added], target[added], 1e-9 * target[added]);
    EXPECT_NEAR(m[flagged], 0.0, 1e-12 * target[added]);
    EXPECT_NEAR(sum(m) / before, 1.0, 1e-12);
}

TEST(MassExchange, TwoFlaggedPointsDoNotTradeAndFrozenPointsKeepTheirMass) {
    Consistent c;
    auto& [b, exchange, m, target, role] = c;
    // A flagged point whose only pairs are flagged or frozen keeps its mass (unmatched); the frozen one
    // neither gives nor takes.
    const std::size_t centre = b.nearest(Vec<2>(0.5, 0.5)), frozen = b.nearest(Vec<2>(0.2, 0.8));
    role[centre] = MassRole::flagged;
    target[centre] = 0;
    for (std::uint32_t j : b.pairs[centre]) role[j] = MassRole::flagged, target[j] = 0;
    role[frozen] = MassRole::frozen;
    m[frozen] *= 3;
    for (std::uint32_t j : b.pairs[frozen]) target[j] *= 2; // its neighbours want more, but not from it
    const double frozenMass = m[frozen], centreMass = m[centre];
    const MassAdaptation report = exchange.adapt(role, target, m, true);
    EXPECT_EQ(m[centre], centreMass);
    EXPECT_GE(report.unmatched, 1u);
    EXPECT_EQ(m[frozen], frozenMass);
}

TEST(MassExchange, RepresentativeDensityOfConsistentMassesIsTheDensity) {
    const Block b;
    const MassExchange<2> exchange(b.positions, b.h, b.pairs, 2.0);
    const std::vector<double> m = b.targets();
    std::vector<char> inside(b.size(), 1);
    std::vector<double> rhoHat;
    exchange.representativeDensity(m, b.volume, inside, rhoHat);
    for (double r : rhoHat) EXPECT_NEAR(r / rho, 1.0, 1e-12);
    // Squeezed by 1 % (volumes smaller, masses kept): ρ̂ = ρ / 0.99.
    std::vector<double> squeezed = b.volume;
    for (double& v : squeezed) v *= 0.99;
    exchange.representativeDensity(m, squeezed, inside, rhoHat);
    for (double r : rhoHat) EXPECT_NEAR(r * 0.99 / rho, 1.0, 1e-12);
}

TEST(MassSettings, ReadsTheDictionaryWithItsDefaults) {
    const Dictionary d = representativeMassKeys().check(Dictionary::readString("enabled yes;", "representativeMass"), {.dimension = 2});
    const MassSettings s = readMassSettings(d);
    EXPECT_TRUE(s.enabled);
    EXPECT_EQ(s.alphaK, 2.0);
    EXPECT_TRUE(s.smoothing);
    // Every key at a value other than its default (an ignored key would pass the defaults above).
    const MassSettings other = readMassSettings(representativeMassKeys().check(
        Dictionary::readString("enabled yes; alphaK 3.5; smoothing no;", "representativeMass"), {.dimension = 2}));
    EXPECT_TRUE(other.enabled);
    EXPECT_EQ(other.alphaK, 3.5);
    EXPECT_FALSE(other.smoothing);
    EXPECT_FALSE(readMassSettings(representativeMassKeys().check(Dictionary::readString("", "representativeMass"),
                                                                 {.dimension = 2}))
                     .enabled);
    try {
        representativeMassKeys().check(Dictionary::readString("enabled yes;\nalphaK -1;", "system/gfdmSolution"),
                                       {.dimension = 2});
        ADD_FAILURE() << "alphaK -1 accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "alphaK") << e.what();
        EXPECT_EQ(e.where().str(), "system/gfdmSolution:2") << e.what();
    }
}
