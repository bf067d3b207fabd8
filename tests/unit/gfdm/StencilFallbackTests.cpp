// SPDX-License-Identifier: GPL-3.0-or-later
// The fallback chain of METHOD.md §3.2: widened support, linear basis for gradients, isolated points
// (reported), and the QR route for badly conditioned neighbourhoods (issue: GFDM operators, item 2).
#include "GfdmTestSupport.hpp"

#include "core/Error.hpp"
#include "gfdm/LocalFit.hpp"
#include "gfdm/Stencils.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace conflux;
using namespace conflux::test;

namespace {

/// A 11 x 11 grid of spacing 0.1 on the unit square (h = 0.27, about 21 neighbours), and three extra
/// groups far away: a cluster of 4 points (enough for a plane, not for a quadratic), a lone point and
/// a pair. Returns the index of the grid's centre point, whose h is reduced so that S_i holds only
/// the point and its 4 grid neighbours (5 < 6 points) while 1.25 h_i reaches the 4 diagonal ones.
Cloud<2> gridWithStrays(std::size_t& centre, std::vector<std::size_t>& cluster, std::vector<std::size_t>& strays) {
    Cloud<2> c;
    for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j) {
            const std::size_t k = c.add(Vec<2>(0.1 * i, 0.1 * j), PointKind::interior, Vec<2>::Zero(), 0.27);
            if (i == 5 && j == 5) centre = k;
        }
    c.h()[centre] = 0.12;
    for (const Vec<2>& x : {Vec<2>(3, 3), Vec<2>(3.05, 3), Vec<2>(3, 3.05), Vec<2>(3.04, 3.03)})
        cluster.push_back(c.add(x, PointKind::freeSurface, Vec<2>(0, 1), 0.1));
    strays.push_back(c.add(Vec<2>(-5, -5), PointKind::freeSurface, Vec<2>(1, 0), 0.1));
    strays.push_back(c.add(Vec<2>(5, -5), PointKind::interior, Vec<2>::Zero(), 0.1));
    strays.push_back(c.add(Vec<2>(5.05, -5), PointKind::interior, Vec<2>::Zero(), 0.1));
    return c;
}

class StencilFallbacks : public ::testing::Test {
protected:
    void SetUp() override {
        Log::setQuiet(true);
        cloud = gridWithStrays(centre, cluster, strays);
        search = std::make_unique<NeighbourSearch<2>>(cloud.positions());
        ::testing::internal::CaptureStderr();
        stencils.compute(cloud, *search);
        warnings = ::testing::internal::GetCapturedStderr();
    }
    void TearDown() override { Log::setQuiet(false); }

    Cloud<2> cloud;
    std::size_t centre = 0;
    std::vector<std::size_t> cluster, strays;
    std::unique_ptr<NeighbourSearch<2>> search;
    Stencils<2> stencils;
    std::string warnings;
};

} // namespace

TEST_F(StencilFallbacks, WidensThePointWithTooFewNeighbours) {
    ASSERT_EQ(search->supports(cloud.h())[centre].size(), 5u);
    EXPECT_EQ(stencils.status(centre), StencilStatus::widened);
    EXPECT_EQ(stencils.columns(centre).size(), 9u);
    EXPECT_TRUE(stencils.hasLaplacian(centre));
    for (const Quadratic<2>& q : quadratics<2>()) {
        const std::vector<double> phi = q.sample(cloud.positions());
        const auto cols = stencils.columns(centre);
        EXPECT_LE(relativeError(stencils.coefficients(Operator::laplacian, centre), cols, phi, q.laplacian()), 1e-10);
        EXPECT_LE(relativeError(stencils.coefficients(Operator::dx, centre), cols, phi,
                                q.gradient(cloud.positions()[centre])[0]),
                  1e-10);
    }
    EXPECT_EQ(stencils.report().widened, 1u);
}

TEST_F(StencilFallbacks, GivesGradientsOnlyWhereAQuadraticIsOutOfReach) {
    for (std::size_t i : cluster) {
        ASSERT_EQ(stencils.status(i), StencilStatus::linear) << i;
        EXPECT_FALSE(stencils.hasLaplacian(i));
        EXPECT_EQ(stencils.columns(i).size(), 4u);
        for (double c : stencils.coefficients(Operator::laplacian, i))
            EXPECT_EQ(c, 0.0);
        EXPECT_EQ(stencils.neumannCoefficient(i), 0.0);
    }
    // Exact for linear fields, gradient and normal derivative alike.
    std::vector<double> phi;
    for (const auto& x : cloud.positions())
        phi.push_back(0.3 + 2 * x[0] - 5 * x[1]);
    const std::vector<Vec<2>> g = stencils.gradient(phi);
    const std::vector<double> dn = stencils.apply(Operator::normalDerivative, phi);
    for (std::size_t i : cluster) {
        EXPECT_NEAR(g[i][0], 2, 1e-10);
        EXPECT_NEAR(g[i][1], -5, 1e-10);
        EXPECT_NEAR(dn[i], -5, 1e-10); // normal (0, 1)
    }
    std::vector<double> values(stencils.columns(cluster[0]).size());
    EXPECT_THROW(stencils.laplacianRow(cluster[0], 0, 1, 0, Condition::pde(), values), RuntimeError);
    EXPECT_THROW(stencils.laplacianRow(cluster[0], 0, 1, 0, Condition::neumann(1), values), RuntimeError);
    EXPECT_EQ(stencils.laplacianRow(cluster[0], 0, 1, 0, Condition::dirichlet(2.5), values), 2.5);
    EXPECT_EQ(stencils.report().linear, cluster.size());
}

TEST_F(StencilFallbacks, MarksAndReportsIsolatedPoints) {
    for (std::size_t i : strays) {
        ASSERT_EQ(stencils.status(i), StencilStatus::isolated) << i;
        ASSERT_EQ(stencils.columns(i).size(), 1u);
        EXPECT_EQ(stencils.columns(i)[0], i);
        for (Operator op : {Operator::dx, Operator::dy, Operator::laplacian})
            EXPECT_EQ(stencils.coefficients(op, i)[0], 0.0);
    }
    EXPECT_EQ(stencils.report().isolated, strays.size());
    EXPECT_EQ(stencils.report().points, cloud.size());
    EXPECT_NE(warnings.find("3 are isolated"), std::string::npos) << warnings;
    EXPECT_NE(warnings.find("4 have linear"), std::string::npos) << warnings;
    // The lone free-surface point still gets its Dirichlet row.
    std::vector<double> values(1);
    EXPECT_EQ(stencils.laplacianRow(strays[0], 0, 1, 0, Condition::dirichlet(0.5), values), 0.5);
    EXPECT_EQ(values[0], 1.0);
}

TEST_F(StencilFallbacks, LeavesEveryOtherPointQuadratic) {
    std::size_t quadratic = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        quadratic += stencils.status(i) == StencilStatus::quadratic;
    EXPECT_EQ(quadratic, 121u - 1u);
}

TEST(StencilFallback, ReportsCollinearPointsAsIsolated) {
    Log::setQuiet(true);
    Cloud<2> c;
    for (int k = 0; k < 8; ++k)
        c.add(Vec<2>(0.1 * k, 0.2 * k), PointKind::interior, Vec<2>::Zero(), 2.0);
    // A healthy patch far away, so that not every point is isolated (that would be an error).
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) c.add(Vec<2>(100 + 0.3 * i, 0.3 * j), PointKind::interior, Vec<2>::Zero(), 1.0);
    NeighbourSearch<2> search(c.positions());
    Stencils<2> stencils;
    ::testing::internal::CaptureStderr();
    stencils.compute(c, search);
    ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(stencils.report().isolated, 8u);
    for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(stencils.status(k), StencilStatus::isolated);
    Log::setQuiet(false);
}

TEST(LocalFitNumerics, TakesTheQrRouteForNearlyDegenerateNeighbourhoods) {
    // 12 points on a circle about the centre (without it), radii perturbed by 1e-6: 1, x² and y² are
    // nearly dependent, cond ~ 1e6, beyond the Cholesky limit and within maxCondition.
    std::vector<Vec<2>> x;
    std::vector<std::uint32_t> columns;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1e-6, 1e-6);
    for (int k = 0; k < 12; ++k) {
        const double t = 2 * 3.141592653589793 * k / 12 + 0.1 * k * k / 12;
        x.push_back((0.5 + u(rng)) * Vec<2>(std::cos(t), std::sin(t)));
        columns.push_back(static_cast<std::uint32_t>(k));
    }
    LocalFit<2, 6> fit(10, 1e10);
    ASSERT_EQ(fit.factor(x, columns, Vec<2>::Zero(), 1.0), FitStatus::ok);
    EXPECT_TRUE(fit.usedQr());
    EXPECT_GT(fit.condition(), (LocalFit<2, 6>::choleskyConditionLimit));
    std::printf("[ measured ] QR route: cond %.3g\n", fit.condition());

    Eigen::Matrix<double, 6, 3> b = Eigen::Matrix<double, 6, 3>::Zero();
    b(1, 0) = 1;
    b(2, 1) = 1;
    b.col(2) = laplacianMoments<2>();
    std::vector<double> dx(12), dy(12), lap(12);
    fit.solve<3>(b, {dx.data(), dy.data(), lap.data()});
    double worst = 0;
    for (const Quadratic<2>& q : quadratics<2>()) {
        const std::vector<double> phi = q.sample(x);
        const Vec<2> g = q.gradient(Vec<2>::Zero());
        worst = std::max({worst, relativeError(dx, columns, phi, g[0]), relativeError(dy, columns, phi, g[1]),
                          relativeError(lap, columns, phi, q.laplacian())});
    }
    std::printf("[ measured ] QR route: max relative error %.2e\n", worst);
    EXPECT_LE(worst, 1e-15); // measured 1.0e-16 (build/tests/gfdmTests --gtest_filter='LocalFitNumerics.*')

    // Exactly on the circle the problem is singular: rejected.
    for (auto& p : x)
        p = 0.5 * p.normalized();
    EXPECT_EQ(fit.factor(x, columns, Vec<2>::Zero(), 1.0), FitStatus::illConditioned);
    // And with fewer points than monomials there is nothing to factor.
    EXPECT_EQ(fit.factor(x, std::span(columns).first(5), Vec<2>::Zero(), 1.0), FitStatus::tooFewPoints);
}

TEST(StencilFallback, TooFewNeighboursEverywhereIsAClearError) {
    // A grid of spacing 1 with h = 0.5: no point sees any other, so no operator can be built at all.
    Cloud<2> cloud;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) cloud.add(Vec<2>(i, j), PointKind::interior, Vec<2>::Zero(), 0.5);
    NeighbourSearch<2> search(cloud.positions());
    Stencils<2> stencils;
    try {
        stencils.compute(cloud, search);
        FAIL() << "expected a RuntimeError";
    } catch (const RuntimeError& e) {
        EXPECT_NE(std::string(e.what()).find("h is too small for the point spacing"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("none of the 25 points"), std::string::npos) << e.what();
    }
    // Without the spacing check (a time loop after its first step) the same cloud is all isolated points.
    stencils.setSpacingCheck(false);
    stencils.compute(cloud, search);
    EXPECT_EQ(stencils.report().isolated, 25u);
    for (std::size_t i = 0; i < cloud.size(); ++i) EXPECT_FALSE(stencils.hasLaplacian(i));
}
