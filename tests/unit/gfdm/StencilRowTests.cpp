// SPDX-License-Identifier: GPL-3.0-or-later
// Boundary rows (METHOD.md §3.4-3.5): the embedded-Neumann Laplacian is the minimum-norm stencil with
// a virtual neighbour, and every row kind (PDE, Dirichlet, Neumann, Robin; embedded and row
// replacement) is satisfied by quadratics with exact data (issue: GFDM operators, item 2).
#include "GfdmTestSupport.hpp"

#include "gfdm/LocalFit.hpp"
#include "gfdm/Stencils.hpp"

#include <Eigen/SVD>
#include <gtest/gtest.h>

using namespace conflux;
using namespace conflux::test;

namespace {

/// The minimum of Σ_j c_j²/W_j (+ c_N² for the virtual neighbour) subject to the moment conditions,
/// solved independently of LocalFit: SVD of the weighted, unscaled-by-S system (physical offsets
/// over h, as METHOD §3.2 prescribes). Returns the scaled coefficients, c_N last when `normal`.
Eigen::VectorXd minimumNormStencil(const Cloud<2>& cloud, std::span<const std::uint32_t> cols, std::size_t i,
                                   const Eigen::Matrix<double, 6, 1>& b, const Vec<2>* normal) {
    const double h = cloud.h()[i];
    const int n = static_cast<int>(cols.size()), extra = normal ? 1 : 0;
    Eigen::MatrixXd a(n + extra, 6); // rows: sqrt(W_j) p(d_j)
    Eigen::VectorXd sw(n + extra);
    for (int j = 0; j < n; ++j) {
        const Vec<2> d = (cloud.positions()[cols[static_cast<std::size_t>(j)]] - cloud.positions()[i]) / h;
        sw[j] = std::exp(-0.5 * 10 * d.squaredNorm());
        a.row(j) = sw[j] * monomials<2, 6>(d).transpose();
    }
    if (normal) {
        sw[n] = 1; // W_N = 1
        a.row(n).setZero();
        a(n, 1) = (*normal)[0];
        a(n, 2) = (*normal)[1];
    }
    // Aᵀ u = b with minimum |u|, then c = sqrt(W) u.
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a.transpose(), Eigen::ComputeThinU | Eigen::ComputeThinV);
    return sw.asDiagonal() * svd.solve(b);
}

class StencilRows : public ::testing::Test {
protected:
    void SetUp() override {
        Log::setQuiet(true);
        cloud = unitBoxCloud<2>(0.1, true, 2);
        search = std::make_unique<NeighbourSearch<2>>(cloud.positions());
    }
    void TearDown() override { Log::setQuiet(false); }

    /// Max over boundary points and quadratics of |row·φ - rhs| relative to Σ|row||φ|, for the
    /// condition made from exact data by `condition(q, i)`.
    template <class MakeCondition>
    double rowResidual(const Stencils<2>& stencils, double alpha, double beta, MakeCondition condition) const {
        double worst = 0;
        for (const Quadratic<2>& q : quadratics<2>()) {
            const std::vector<double> phi = q.sample(cloud.positions());
            for (std::size_t i = 0; i < cloud.size(); ++i) {
                if (!stencils.hasBoundaryStencils(i)) continue;
                const auto cols = stencils.columns(i);
                std::vector<double> values(cols.size());
                const double f = alpha * phi[i] + beta * q.laplacian();
                const double rhs =
                    stencils.laplacianRow(i, alpha, beta, f, condition(q, i, stencils.normal(i)), values);
                worst = std::max(worst, relativeError(values, cols, phi, rhs));
            }
        }
        return worst;
    }

    Cloud<2> cloud;
    std::unique_ptr<NeighbourSearch<2>> search;
};

} // namespace

TEST_F(StencilRows, EmbeddedNeumannLaplacianIsTheMinimumNormStencilWithAVirtualNeighbour) {
    Stencils<2> stencils;
    stencils.compute(cloud, *search);
    std::size_t checked = 0;
    double worst = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        // The reference is the stencil on the point's own support (not the widened one of a point with
        // fewer than minimumSupport neighbours).
        if (!stencils.hasBoundaryStencils(i) || stencils.status(i) != StencilStatus::quadratic) continue;
        const double h = cloud.h()[i];
        const Vec<2> n = stencils.normal(i);
        const auto cols = stencils.columns(i);
        const Eigen::VectorXd plain = minimumNormStencil(cloud, cols, i, laplacianMoments<2>(), nullptr);
        const Eigen::VectorXd embedded = minimumNormStencil(cloud, cols, i, laplacianMoments<2>(), &n);
        const auto lap = stencils.coefficients(Operator::laplacian, i);
        const auto lapN = stencils.coefficients(Operator::neumannLaplacian, i);
        const double scale = plain.cwiseAbs().maxCoeff();
        for (std::size_t k = 0; k < cols.size(); ++k) {
            worst = std::max(worst, std::abs(lap[k] * h * h - plain[static_cast<Eigen::Index>(k)]) / scale);
            worst = std::max(worst, std::abs(lapN[k] * h * h - embedded[static_cast<Eigen::Index>(k)]) / scale);
        }
        worst = std::max(worst, std::abs(stencils.neumannCoefficient(i) * h - embedded[embedded.size() - 1]) / scale);
        ++checked;
    }
    std::printf("[ measured ] embedded Neumann vs independent SVD solution: max difference %.2e (%zu points)\n", worst,
                checked);
    EXPECT_GT(checked, 50u);
    EXPECT_LE(worst, 2.5e-13); // measured 2.6e-14 (build/tests/gfdmTests --gtest_filter='StencilRows.*')
}

TEST_F(StencilRows, NeumannCoefficientIsNonTrivialAtWalls) {
    // The datum must matter: c_N is of the size of the stencil's own coefficients / h.
    Stencils<2> stencils;
    stencils.compute(cloud, *search);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!stencils.hasBoundaryStencils(i)) continue;
        EXPECT_GT(std::abs(stencils.neumannCoefficient(i)) * cloud.h()[i], 1.0) << i;
    }
}

TEST_F(StencilRows, RowsOfEveryKindHoldForQuadraticsWithExactData) {
    for (NeumannTreatment treatment : {NeumannTreatment::embedded, NeumannTreatment::rowReplacement}) {
        StencilSettings settings;
        settings.neumann = treatment;
        Stencils<2> stencils(settings);
        stencils.compute(cloud, *search);
        const auto pde = [](const Quadratic<2>&, std::size_t, const Vec<2>&) { return Condition::pde(); };
        const auto dirichlet = [&](const Quadratic<2>& q, std::size_t i, const Vec<2>&) {
            return Condition::dirichlet(q.value(cloud.positions()[i]));
        };
        const auto neumann = [&](const Quadratic<2>& q, std::size_t i, const Vec<2>& n) {
            return Condition::neumann(n.dot(q.gradient(cloud.positions()[i])));
        };
        const auto robin = [&](const Quadratic<2>& q, std::size_t i, const Vec<2>& n) {
            const Vec<2>& x = cloud.positions()[i];
            return Condition::robin(2.0, 0.5, 2.0 * q.value(x) + 0.5 * n.dot(q.gradient(x)));
        };
        const auto robinWithoutDerivative = [&](const Quadratic<2>& q, std::size_t i, const Vec<2>&) {
            return Condition::robin(4.0, 0.0, 4.0 * q.value(cloud.positions()[i]));
        };
        const char* name = toString(treatment);
        EXPECT_LE(rowResidual(stencils, 0, 1, pde), 1e-12) << name;
        EXPECT_LE(rowResidual(stencils, 1, -0.01, pde), 1e-12) << name;
        EXPECT_LE(rowResidual(stencils, 0, 1, dirichlet), 1e-15) << name;
        EXPECT_LE(rowResidual(stencils, 0, 1, neumann), 1e-12) << name;
        EXPECT_LE(rowResidual(stencils, 1, -0.01, neumann), 1e-12) << name;
        EXPECT_LE(rowResidual(stencils, 0, 1, robin), 1e-12) << name;
        EXPECT_LE(rowResidual(stencils, 0.5, 2, robin), 1e-12) << name;
        EXPECT_LE(rowResidual(stencils, 0, 1, robinWithoutDerivative), 1e-15) << name;
    }
}

TEST_F(StencilRows, EmbeddedRowKeepsThePdeAndRowReplacementDoesNot) {
    StencilSettings replaced;
    replaced.neumann = NeumannTreatment::rowReplacement;
    Stencils<2> embedded, replacement(replaced);
    embedded.compute(cloud, *search);
    replacement.compute(cloud, *search);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!embedded.hasBoundaryStencils(i)) continue;
        const std::size_t n = embedded.columns(i).size();
        std::vector<double> a(n), b(n);
        const double ra = embedded.laplacianRow(i, 0, 1, 3.0, Condition::neumann(2.0), a);
        const double rb = replacement.laplacianRow(i, 0, 1, 3.0, Condition::neumann(2.0), b);
        EXPECT_DOUBLE_EQ(ra, 3.0 - embedded.neumannCoefficient(i) * 2.0);
        EXPECT_EQ(rb, 2.0);
        for (std::size_t k = 0; k < n; ++k) {
            EXPECT_DOUBLE_EQ(a[k], embedded.coefficients(Operator::neumannLaplacian, i)[k]);
            EXPECT_DOUBLE_EQ(b[k], embedded.coefficients(Operator::normalDerivative, i)[k]);
        }
    }
}

TEST_F(StencilRows, InteriorPointsHaveNoBoundaryStencils) {
    Stencils<2> stencils;
    stencils.compute(cloud, *search);
    std::size_t interior = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::interior) continue;
        ++interior;
        EXPECT_FALSE(stencils.hasBoundaryStencils(i));
        EXPECT_TRUE(stencils.coefficients(Operator::normalDerivative, i).empty());
        std::vector<double> values(stencils.columns(i).size());
        EXPECT_THROW(stencils.laplacianRow(i, 0, 1, 0, Condition::neumann(0), values), RuntimeError);
    }
    EXPECT_GT(interior, 0u);
}
