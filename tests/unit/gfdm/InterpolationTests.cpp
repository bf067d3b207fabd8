// SPDX-License-Identifier: GPL-3.0-or-later
// Interpolation at arbitrary locations reproduces quadratics, follows the fallback chain and refuses
// empty regions (issue: GFDM operators, item 2).
#include "GfdmTestSupport.hpp"

#include "core/Error.hpp"
#include "gfdm/Interpolation.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace conflux;
using namespace conflux::test;

namespace {

/// Max relative error of interpolated quadratics at `samples` random locations of the unit box
/// (boundary layers included).
template <int D> double interpolationError(const Cloud<D>& cloud, double h, int samples, std::size_t& widened) {
    NeighbourSearch<D> search(cloud.positions());
    Interpolation<D> interpolate(search);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<std::uint32_t> cols;
    std::vector<double> c;
    double worst = 0;
    widened = 0;
    const auto qs = quadratics<D>();
    std::vector<std::vector<double>> phis;
    for (const auto& q : qs)
        phis.push_back(q.sample(cloud.positions()));
    for (int s = 0; s < samples; ++s) {
        Vec<D> x;
        for (int k = 0; k < D; ++k)
            x[k] = u(rng);
        const StencilStatus status = interpolate.stencil(x, h, cols, c);
        EXPECT_TRUE(status == StencilStatus::quadratic || status == StencilStatus::widened) << toString(status);
        widened += status == StencilStatus::widened;
        for (std::size_t k = 0; k < qs.size(); ++k) {
            worst = std::max(worst, relativeError(c, cols, phis[k], qs[k].value(x)));
            EXPECT_NEAR(interpolate.value(phis[k], x, h), qs[k].value(x), 1e-12);
        }
    }
    return worst;
}

class InterpolationAtPoints : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

} // namespace

TEST_F(InterpolationAtPoints, ReproducesQuadraticsAtOffPointLocationsIn2D) {
    std::size_t widened = 0;
    const double e = interpolationError(unitBoxCloud<2>(0.05, true), 0.05, 500, widened);
    std::printf("[ measured ] 2D interpolation: max relative error %.2e (%zu of 500 widened)\n", e, widened);
    EXPECT_LE(e, 1.5e-14); // measured 1.6e-15 (build/tests/gfdmTests --gtest_filter='InterpolationAtPoints.*')
}

TEST_F(InterpolationAtPoints, ReproducesQuadraticsAtOffPointLocationsIn3D) {
    std::size_t widened = 0;
    const double e = interpolationError(unitBoxCloud<3>(0.25, false), 0.25, 300, widened);
    std::printf("[ measured ] 3D interpolation: max relative error %.2e (%zu of 300 widened)\n", e, widened);
    EXPECT_LE(e, 1e-14); // measured 9.9e-16
}

TEST_F(InterpolationAtPoints, InterpolatesVectorFieldsComponentwise) {
    const Cloud<2> cloud = unitBoxCloud<2>(0.1, false);
    NeighbourSearch<2> search(cloud.positions());
    Interpolation<2> interpolate(search);
    std::vector<Vec<2>> u;
    for (const auto& x : cloud.positions())
        u.push_back(Vec<2>(x[0] * x[1], 1 - x[1] * x[1]));
    const Vec<2> x(0.33, 0.71);
    EXPECT_LE((interpolate.value(u, x, 0.1) - Vec<2>(x[0] * x[1], 1 - x[1] * x[1])).norm(), 1e-12);
}

TEST_F(InterpolationAtPoints, WidensNearSparseRegionsAndRefusesEmptyOnes) {
    Cloud<2> cloud;
    for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j)
            cloud.add(Vec<2>(0.1 * i, 0.1 * j), PointKind::interior, Vec<2>::Zero(), 0.27);
    NeighbourSearch<2> search(cloud.positions());
    Interpolation<2> interpolate(search);
    std::vector<std::uint32_t> cols;
    std::vector<double> c;
    // Radius 0.12 about a grid point holds 5 points, 1.25 × 0.12 reaches the 4 diagonal ones too.
    EXPECT_EQ(interpolate.stencil(Vec<2>(0.5, 0.5), 0.12, cols, c), StencilStatus::widened);
    EXPECT_EQ(cols.size(), 9u);
    for (const Quadratic<2>& q : quadratics<2>())
        EXPECT_LE(relativeError(c, cols, q.sample(cloud.positions()), q.value(Vec<2>(0.5, 0.5))), 1e-10);
    // Just beyond the corner 1.25 × 0.12 reaches only 3 grid points: a plane.
    EXPECT_EQ(interpolate.stencil(Vec<2>(1.03, 1.03), 0.12, cols, c), StencilStatus::linear);
    EXPECT_EQ(cols.size(), 3u);
    std::vector<double> plane;
    for (const auto& x : cloud.positions())
        plane.push_back(1 + 2 * x[0] - x[1]);
    EXPECT_NEAR(interpolate.value(plane, Vec<2>(1.03, 1.03), 0.12), 1 + 2 * 1.03 - 1.03, 1e-12);
    // Nothing near: isolated, and value() says so.
    EXPECT_EQ(interpolate.stencil(Vec<2>(3, 3), 0.27, cols, c), StencilStatus::isolated);
    EXPECT_TRUE(cols.empty());
    EXPECT_THROW(interpolate.value(plane, Vec<2>(3, 3), 0.27), RuntimeError);
}
