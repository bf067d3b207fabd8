// SPDX-License-Identifier: GPL-3.0-or-later
// Gradients of smooth non-polynomial functions converge at second order on generated clouds, and the
// Laplacian is (almost) an M-matrix row by row (METHOD.md §3.3, validation-data.md §H.1).
#include "GfdmTestSupport.hpp"

#include "gfdm/Stencils.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

using namespace conflux;
using namespace conflux::test;

namespace {

double f2(const Vec<2>& x) {
    return std::sin(2 * x[0] + 1) * std::cos(3 * x[1]);
}
Vec<2> gradF2(const Vec<2>& x) {
    return {2 * std::cos(2 * x[0] + 1) * std::cos(3 * x[1]), -3 * std::sin(2 * x[0] + 1) * std::sin(3 * x[1])};
}
double lapF2(const Vec<2>& x) {
    return -13 * f2(x);
}

double f3(const Vec<3>& x) {
    return std::sin(2 * x[0] + 1) * std::cos(3 * x[1]) * std::cos(2 * x[2] - 0.5);
}
Vec<3> gradF3(const Vec<3>& x) {
    const double sx = std::sin(2 * x[0] + 1), cx = std::cos(2 * x[0] + 1);
    const double sy = std::sin(3 * x[1]), cy = std::cos(3 * x[1]);
    const double sz = std::sin(2 * x[2] - 0.5), cz = std::cos(2 * x[2] - 0.5);
    return {2 * cx * cy * cz, -3 * sx * sy * cz, -2 * sx * cy * sz};
}
double lapF3(const Vec<3>& x) {
    return -17 * f3(x);
}

struct Errors {
    double gradientInterior = 0, gradientAll = 0, laplacianInterior = 0;
    double positiveOffDiagonal = 0; // fraction over interior points
    std::size_t points = 0;
};

template <int D, class F, class G, class L> Errors errorsOn(double h, F f, G grad, L lap) {
    const Cloud<D> cloud = unitBoxCloud<D>(h, true);
    NeighbourSearch<D> search(cloud.positions());
    Stencils<D> stencils;
    stencils.compute(cloud, search);
    std::vector<double> phi;
    for (const auto& x : cloud.positions())
        phi.push_back(f(x));
    const std::vector<Vec<D>> g = stencils.gradient(phi);
    const std::vector<double> l = stencils.laplacian(phi);
    Errors e;
    e.points = cloud.size();
    std::size_t positive = 0, offDiagonal = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const double eg = (g[i] - grad(cloud.positions()[i])).template lpNorm<Eigen::Infinity>();
        e.gradientAll = std::max(e.gradientAll, eg);
        if (cloud.kinds()[i] != PointKind::interior) continue;
        e.gradientInterior = std::max(e.gradientInterior, eg);
        e.laplacianInterior = std::max(e.laplacianInterior, std::abs(l[i] - lap(cloud.positions()[i])));
        const auto c = stencils.coefficients(Operator::laplacian, i);
        for (std::size_t k = 1; k < c.size(); ++k)
            positive += c[k] > 0;
        offDiagonal += c.size() - 1;
    }
    e.positiveOffDiagonal = static_cast<double>(positive) / static_cast<double>(offDiagonal);
    return e;
}

template <int D, class F, class G, class L>
void expectSecondOrderGradients(const std::vector<double>& hs, F f, G grad, L lap, double minPositive,
                                double minLaplacianOrder) {
    std::vector<double> interior, all, laplacian;
    for (double h : hs) {
        const auto t0 = std::chrono::steady_clock::now();
        const Errors e = errorsOn<D>(h, f, grad, lap);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("[ measured ] %dD h = %.4g: %zu points, max |grad error| interior %.3e, all %.3e; "
                    "max |Laplacian error| interior %.3e; Laplacian off-diagonals > 0: %.2f %% (%.2f s)\n",
                    D, h, e.points, e.gradientInterior, e.gradientAll, e.laplacianInterior, 100 * e.positiveOffDiagonal,
                    seconds);
        interior.push_back(e.gradientInterior);
        all.push_back(e.gradientAll);
        laplacian.push_back(e.laplacianInterior);
        EXPECT_GE(e.positiveOffDiagonal, minPositive);
    }
    const double orderInterior = observedOrder(hs, interior), orderAll = observedOrder(hs, all);
    const double orderLaplacian = observedOrder(hs, laplacian);
    std::printf("[ measured ] %dD gradient order: interior %.2f, all points %.2f; Laplacian (interior) %.2f\n", D,
                orderInterior, orderAll, orderLaplacian);
    EXPECT_GE(orderInterior, 1.8);
    EXPECT_GE(orderAll, 1.8);
    EXPECT_GE(orderLaplacian, minLaplacianOrder);
    for (std::size_t k = 1; k < laplacian.size(); ++k) EXPECT_LT(laplacian[k], laplacian[k - 1]) << "h = " << hs[k];
}

class Convergence : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

} // namespace

// Measured: interior Laplacian off-diagonals 100 % positive in 2D (as METHOD §3.3 reports for c_W = 10,
// Δx = 0.37 h), 99.1-99.2 % in 3D. The Laplacian's largest interior error converges at about first order, as a
// quadratic basis on an irregular cloud gives second derivatives (measured 0.86 in 2D, 1.58 in 3D, over these h:
// build/tests/gfdmTests --gtest_filter='Convergence.*'); the bounds 0.7 and 1.3 keep a margin.
TEST_F(Convergence, GradientConvergesAtSecondOrderIn2D) {
    expectSecondOrderGradients<2>({0.1, 0.05, 0.025}, f2, gradF2, lapF2, 0.995, 0.7);
}

TEST_F(Convergence, GradientConvergesAtSecondOrderIn3D) {
    expectSecondOrderGradients<3>({0.2, 0.14, 0.1}, f3, gradF3, lapF3, 0.98, 1.3);
}
