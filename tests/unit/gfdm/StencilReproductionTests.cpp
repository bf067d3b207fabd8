// SPDX-License-Identifier: GPL-3.0-or-later
// Every stored operator reproduces every quadratic (METHOD.md §3.1, verification ladder step 1), at
// interior and boundary points, in 2D and 3D, also on widened supports (issue: GFDM operators, item 2); the
// linear fit's gradient is exact for linear fields and is the weighted least-squares fit.
#include "GfdmTestSupport.hpp"

#include "gfdm/Stencils.hpp"

#include <Eigen/LU>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

using namespace conflux;
using namespace conflux::test;

namespace {

// Measured maxima (relative to the scale round-off acts on, see relativeError; the [ measured ] lines of
// build/tests/gfdmTests --gtest_filter='StencilReproduction.*'): 1.6e-15 at interior points, 2.6e-14 at boundary
// points and 1.4e-14 in the embedded Neumann rows (3D, widened), 2D and 3D, widened or not; the linear fit's
// gradient 5.1e-14 (2D linear fields). The bounds keep a margin of 6-10 (issue 28: within 10x of what is measured).
constexpr double interiorTolerance = 1e-14;
constexpr double boundaryTolerance = 2e-13;
constexpr double linearFitTolerance = 5e-13;

struct Worst {
    double interior = 0, boundary = 0, neumann = 0;
};

/// Max relative error of every operator at every point with a Laplacian, for every quadratic.
template <int D> Worst reproductionErrors(const Cloud<D>& cloud, const Stencils<D>& stencils) {
    Worst worst;
    const auto& x = cloud.positions();
    for (const Quadratic<D>& q : quadratics<D>()) {
        const std::vector<double> phi = q.sample(x);
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!stencils.hasLaplacian(i)) continue;
            const auto cols = stencils.columns(i);
            const Vec<D> g = q.gradient(x[i]);
            double e = relativeError(stencils.coefficients(Operator::laplacian, i), cols, phi, q.laplacian());
            for (int a = 0; a < D; ++a)
                e = std::max(e, relativeError(stencils.coefficients(derivative(a), i), cols, phi, g[a]));
            if (!stencils.hasBoundaryStencils(i)) {
                worst.interior = std::max(worst.interior, e);
                continue;
            }
            const Vec<D> n = stencils.normal(i);
            e = std::max(e, relativeError(stencils.coefficients(Operator::normalDerivative, i), cols, phi, n.dot(g)));
            worst.boundary = std::max(worst.boundary, e);
            // Embedded Neumann: Σ L^N φ + c_N ∂nφ = Δφ given the exact Neumann datum.
            const double cN = stencils.neumannCoefficient(i);
            worst.neumann =
                std::max(worst.neumann, relativeError(stencils.coefficients(Operator::neumannLaplacian, i), cols, phi,
                                                      q.laplacian(), cN * n.dot(g), cN * n.dot(g)));
        }
    }
    return worst;
}

template <int D> void expectReproduction(const Cloud<D>& cloud, const Stencils<D>& stencils, const char* what) {
    const Worst w = reproductionErrors(cloud, stencils);
    std::printf("[ measured ] %s: max relative error interior %.2e, boundary %.2e, embedded Neumann %.2e "
                "(%zu points, %zu widened, %zu QR)\n",
                what, w.interior, w.boundary, w.neumann, cloud.size(), stencils.report().widened, stencils.report().qr);
    EXPECT_LE(w.interior, interiorTolerance);
    EXPECT_LE(w.boundary, boundaryTolerance);
    EXPECT_LE(w.neumann, boundaryTolerance);
}

template <int D> std::size_t boundaryStencilCount(const Stencils<D>& s) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        n += s.hasBoundaryStencils(i) && s.hasLaplacian(i);
    return n;
}

class StencilReproduction : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

} // namespace

TEST_F(StencilReproduction, ReproducesQuadraticsAtInteriorAndWallPointsIn2D) {
    const Cloud<2> cloud = unitBoxCloud<2>(0.05, true);
    NeighbourSearch<2> search(cloud.positions());
    Stencils<2> stencils;
    stencils.compute(cloud, search);
    ASSERT_EQ(stencils.size(), cloud.size());
    EXPECT_GT(boundaryStencilCount(stencils), 100u);
    EXPECT_EQ(stencils.report().isolated + stencils.report().linear, 0u);
    expectReproduction(cloud, stencils, "2D unit square with walls, h = 0.05");
}

TEST_F(StencilReproduction, ReproducesQuadraticsAtFreeSurfacePointsIn2D) {
    const Cloud<2> cloud = unitBoxCloud<2>(0.05, false, 4);
    NeighbourSearch<2> search(cloud.positions());
    Stencils<2> stencils;
    stencils.compute(cloud, search);
    EXPECT_GT(boundaryStencilCount(stencils), 100u);
    expectReproduction(cloud, stencils, "2D unit square, free surface, h = 0.05");
}

TEST_F(StencilReproduction, ReproducesQuadraticsAtInteriorAndWallPointsIn3D) {
    const Cloud<3> cloud = unitBoxCloud<3>(0.25, true);
    NeighbourSearch<3> search(cloud.positions());
    Stencils<3> stencils;
    stencils.compute(cloud, search);
    EXPECT_GT(boundaryStencilCount(stencils), 300u);
    EXPECT_EQ(stencils.report().isolated + stencils.report().linear, 0u);
    expectReproduction(cloud, stencils, "3D unit cube with walls, h = 0.25");
}

/// Points whose own h holds too few neighbours (h_i = 0.4 h: about 4 of them in 2D and 3D) take the
/// widened radius; widenFactor 2 makes that 0.8 h, where the quadratic stencil exists.
template <int D> Cloud<D> cloudWithShrunkSupports(double h, std::size_t& shrunk) {
    Cloud<D> cloud = unitBoxCloud<D>(h, true, 5);
    shrunk = 0;
    for (std::size_t i = 0; i < cloud.size(); i += 7, ++shrunk)
        cloud.h()[i] *= 0.4;
    return cloud;
}

StencilSettings widenedTwice() {
    StencilSettings settings;
    settings.widenFactor = 2;
    return settings;
}

template <int D> void expectReproductionOnWidenedSupports(double h, const char* what) {
    std::size_t shrunk = 0;
    const Cloud<D> cloud = cloudWithShrunkSupports<D>(h, shrunk);
    NeighbourSearch<D> search(cloud.positions());
    Stencils<D> stencils(widenedTwice());
    stencils.compute(cloud, search);
    std::size_t widened = 0, widenedAll = 0;
    for (std::size_t i = 0; i < cloud.size(); i += 7)
        widened += stencils.status(i) == StencilStatus::widened;
    // Besides the shrunk points, a few corner points with fewer than minimumSupport neighbours.
    for (std::size_t i = 0; i < cloud.size(); ++i)
        widenedAll += stencils.status(i) == StencilStatus::widened;
    EXPECT_GT(widened, shrunk * 9 / 10);
    EXPECT_EQ(stencils.report().widened, widenedAll);
    EXPECT_LE(widenedAll - widened, cloud.size() / 100);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (stencils.status(i) != StencilStatus::widened) continue;
        for (std::uint32_t j : stencils.columns(i))
            ASSERT_LE((cloud.positions()[j] - cloud.positions()[i]).norm(), 2 * cloud.h()[i] * (1 + 1e-12));
        ASSERT_GE(stencils.columns(i).size(), static_cast<std::size_t>(D == 2 ? 6 : 10));
    }
    expectReproduction(cloud, stencils, what);
}

TEST_F(StencilReproduction, ReproducesQuadraticsOnWidenedSupportsIn2D) {
    expectReproductionOnWidenedSupports<2>(0.05, "2D, every 7th point widened");
}

TEST_F(StencilReproduction, ReproducesQuadraticsOnWidenedSupportsIn3D) {
    expectReproductionOnWidenedSupports<3>(0.25, "3D, every 7th point widened");
}

/// The linear fit's gradient (setLinearFitKinds) at every point, also on widened supports: exact for linear
/// fields, and for a quadratic field the weighted least-squares fit M⁻¹ Σ W_j (φ_j - φ_i) d_j computed here
/// directly with the weight W_j = exp(-c_W |d_j / h_i|²) (the point's own h, on widened supports too).
template <int D> void expectLinearFitGradients(double h, const char* what) {
    std::size_t shrunk = 0;
    const Cloud<D> cloud = cloudWithShrunkSupports<D>(h, shrunk);
    NeighbourSearch<D> search(cloud.positions());
    const StencilSettings settings = widenedTwice();
    Stencils<D> none(settings);
    none.compute(cloud, search);
    for (std::size_t i = 0; i < cloud.size(); ++i)
        ASSERT_FALSE(none.hasLinearFitGradient(i)) << "not asked for";
    Stencils<D> stencils(settings);
    stencils.setLinearFitKinds({PointKind::interior, PointKind::wall});
    stencils.compute(cloud, search);
    const auto& x = cloud.positions();
    Quadratic<D> linear, quadratic;
    linear.c0 = 0.3;
    for (int a = 0; a < D; ++a) linear.c[a] = 1.0 + 0.5 * a;
    quadratic = linear;
    quadratic.a = Eigen::Matrix<double, D, D>::Identity();
    quadratic.a(0, D - 1) = quadratic.a(D - 1, 0) = 0.7;
    const std::vector<double> phi = linear.sample(x), psi = quadratic.sample(x);
    double worstLinear = 0, worstFit = 0;
    std::size_t widened = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        ASSERT_TRUE(stencils.hasLinearFitGradient(i)) << "point " << i;
        worstLinear = std::max(worstLinear, (stencils.linearFitGradient(i, phi) - linear.c).norm() / linear.c.norm());
        const double r = cloud.h()[i];
        widened += stencils.status(i) == StencilStatus::widened;
        Eigen::Matrix<double, D, D> m = Eigen::Matrix<double, D, D>::Zero();
        Vec<D> b = Vec<D>::Zero();
        for (std::uint32_t j : stencils.columns(i)) {
            const Vec<D> d = x[j] - x[i];
            const double w = std::exp(-settings.weightCoeff * d.squaredNorm() / (r * r));
            m += w * d * d.transpose();
            b += w * (psi[j] - psi[i]) * d;
        }
        const Vec<D> direct = m.inverse() * b;
        worstFit = std::max(worstFit, (stencils.linearFitGradient(i, psi) - direct).norm() / direct.norm());
    }
    std::printf("[ measured ] %s: linear fields %.1e, against the direct fit %.1e (%zu points, %zu widened)\n", what,
                worstLinear, worstFit, cloud.size(), widened);
    EXPECT_GT(widened, cloud.size() / 10);
    EXPECT_LE(worstLinear, linearFitTolerance);
    EXPECT_LE(worstFit, linearFitTolerance);
}

TEST_F(StencilReproduction, LinearFitGradientsAreExactForLinearFieldsAndTheWeightedFitIn2D) {
    expectLinearFitGradients<2>(0.05, "2D, every 7th point widened");
}

TEST_F(StencilReproduction, LinearFitGradientsAreExactForLinearFieldsAndTheWeightedFitIn3D) {
    expectLinearFitGradients<3>(0.25, "3D, every 7th point widened");
}

TEST_F(StencilReproduction, SweepsDifferentiateQuadraticFieldsExactly) {
    const Cloud<3> cloud = unitBoxCloud<3>(0.3, false);
    NeighbourSearch<3> search(cloud.positions());
    Stencils<3> stencils;
    stencils.compute(cloud, search);
    const auto q = quadratics<3>(3, 11);
    const auto& x = cloud.positions();
    std::vector<Vec<3>> u(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
        u[i] = Vec<3>(q[10].value(x[i]), q[11].value(x[i]), q[12].value(x[i]));
    const std::vector<double> phi = q[10].sample(x);
    const auto gradPhi = stencils.gradient(phi);
    const auto dy = stencils.apply(Operator::dy, phi);
    const auto lapPhi = stencils.laplacian(phi);
    const auto gradU = stencils.gradient(u);
    const auto divU = stencils.divergence(u);
    const auto lapU = stencils.laplacian(u);
    std::array<double, 7> worst{};
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        Eigen::Matrix3d exact;
        for (int a = 0; a < 3; ++a)
            exact.row(a) = q[static_cast<std::size_t>(10 + a)].gradient(x[i]).transpose();
        worst[0] = std::max(worst[0], (gradPhi[i] - exact.row(0).transpose()).norm());
        worst[1] = std::max(worst[1], std::abs(dy[i] - gradPhi[i][1]));
        worst[2] = std::max(worst[2], std::abs(lapPhi[i] - q[10].laplacian()));
        worst[3] = std::max(worst[3], (gradU[i] - exact).norm());
        worst[4] = std::max(worst[4], std::abs(divU[i] - exact.trace()));
        worst[5] = std::max(worst[5], (lapU[i] - Vec<3>(q[10].laplacian(), q[11].laplacian(), q[12].laplacian())).norm());
    }
    std::vector<double> out(cloud.size());
    stencils.apply(Operator::dz, phi, out);
    for (std::size_t i = 0; i < cloud.size(); ++i)
        worst[6] = std::max(worst[6], std::abs(out[i] - gradPhi[i][2]));
    std::printf("[ measured ] sweeps: grad %.1e, dy %.1e, laplacian %.1e, grad u %.1e, div u %.1e, laplacian u %.1e, "
                "dz into a buffer %.1e\n",
                worst[0], worst[1], worst[2], worst[3], worst[4], worst[5], worst[6]);
    // Absolute errors (the quadratics' second derivatives are O(1-10)). Measured: grad 1.6e-13, laplacian 3.7e-12,
    // grad u 3.4e-13, div u 2.3e-13, laplacian u 6.6e-12 (the [ measured ] line); bounds within 10x. dy and dz are
    // the same coefficients applied by two routes, measured equal to the bit: 1e-13 allows another summation order.
    EXPECT_LE(worst[0], 1.5e-12);
    EXPECT_LE(worst[1], 1e-13);
    EXPECT_LE(worst[2], 3.5e-11);
    EXPECT_LE(worst[3], 3e-12);
    EXPECT_LE(worst[4], 2e-12);
    EXPECT_LE(worst[5], 6e-11);
    EXPECT_LE(worst[6], 1e-13);
}

TEST_F(StencilReproduction, RejectsASearchOverOtherPositionsOrAStaleOne) {
    Cloud<2> cloud = unitBoxCloud<2>(0.2, false);
    const std::vector<Vec<2>> copy = cloud.positions();
    NeighbourSearch<2> other(copy);
    Stencils<2> stencils;
    EXPECT_THROW(stencils.compute(cloud, other), std::invalid_argument);
    NeighbourSearch<2> search(cloud.positions());
    cloud.add(Vec<2>(0.5, 0.5), PointKind::interior, Vec<2>::Zero(), 0.2);
    EXPECT_THROW(stencils.compute(cloud, search), std::invalid_argument);
    search.rebuild();
    EXPECT_NO_THROW(stencils.compute(cloud, search));
    std::vector<double> wrongSize(3);
    EXPECT_THROW(stencils.apply(Operator::dx, wrongSize), std::invalid_argument);
    EXPECT_THROW(stencils.apply(Operator::dz, std::vector<double>(cloud.size())), std::invalid_argument);
}

TEST_F(StencilReproduction, PutsEachPointFirstInItsSupport) {
    const Cloud<2> cloud = unitBoxCloud<2>(0.1, true);
    NeighbourSearch<2> search(cloud.positions());
    Stencils<2> stencils;
    stencils.compute(cloud, search);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        ASSERT_EQ(stencils.columns(i)[0], i);
        ASSERT_EQ(stencils.coefficients(Operator::laplacian, i).size(), stencils.columns(i).size());
    }
}
