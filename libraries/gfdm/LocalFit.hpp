// SPDX-License-Identifier: GPL-3.0-or-later
// LocalFit: the constrained weighted least-squares problem of one point (METHOD.md §3.1-3.2), the
// building block behind Stencils and Interpolation (use those; this header is for their sources and
// for tests that probe the numerics).
//
// Usage:
//     LocalFit<2, 6> fit(settings.weightCoeff, settings.maxCondition);   // one per thread
//     if (fit.factor(positions, columns, centre, h) == FitStatus::ok)
//         fit.solve(B, {dx, dy, lap}, &gram);     // B: one right-hand side (D p_k)(0) per column
//
// For the neighbours x_j = positions[columns[j]] the offsets are scaled, d_j = (x_j - centre)/h, the
// weight is W_j = exp(-c_W |d_j|²), and P_kj = p_k(d_j) with the monomials (2D, M = 6)
// 1, d1, d2, d1², d1 d2, d2² and (3D, M = 10) 1, d1, d2, d3, d1², d2², d3², d1d2, d1d3, d2d3; M = D + 1
// keeps the linear ones. For a right-hand side b the coefficients minimise Σ c_j²/W_j subject to
// P c = b, i.e. c = W Pᵀ (P W Pᵀ)⁻¹ b (3.3). The results are in scaled units: divide first-derivative
// coefficients by h and second-derivative ones by h² (the caller knows which is which).
//
// Numerics: the monomials are equilibrated (S = diag(1/sqrt(M_kk)), which leaves c unchanged), then
// the normal matrix S P W Pᵀ S is factored by a fixed-size Cholesky (LLT, ~30 % cheaper than QR,
// performance-notes B3; written out here, see cholesky()). Its condition number is estimated from
// the Cholesky pivots and two steps of inverse iteration; above choleskyConditionLimit (stated for
// cond(W^½PᵀS) = sqrt(cond(SMS))) or when Cholesky fails, the point is redone with a column-pivoted
// Householder QR of W^½PᵀS (METHOD §3.2), whose exact condition number (singular values of R) is
// then checked against maxCondition. The entries of P W Pᵀ are moments of W, each computed once
// (MomentTable); the neighbours are stored as a structure of arrays so the loops over them vectorise.
// solve() also returns the Gram matrix G = Bᵀ(P W Pᵀ)⁻¹B: G_kl is the weighted inner product
// Σ_j c^k_j c^l_j / W_j of two stencils, which is what the embedded Neumann condition needs.
// Lifetimes: factor() reads positions and columns; nothing is kept but the scaled problem.
#pragma once

#include "geometry/Shape.hpp"

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace conflux {

enum class FitStatus { ok, tooFewPoints, illConditioned };

/// Number of monomials of the complete quadratic basis in D dimensions.
template <int D> inline constexpr int quadraticSize = D == 2 ? 6 : 10;
/// The fewest points (self included) a first-pass quadratic stencil is built from: the basis size plus D
/// (8 in 2D, 13 in 3D). Fewer go to the widened support (Stencils::compute).
template <int D> inline constexpr std::size_t minimumSupport = static_cast<std::size_t>(quadraticSize<D> + D);

/// The first M monomials of the basis at d (M = D + 1 or quadraticSize<D>).
template <int D, int M> inline Eigen::Matrix<double, M, 1> monomials(const Vec<D>& d) {
    Eigen::Matrix<double, M, 1> p;
    p[0] = 1;
    for (int a = 0; a < D; ++a)
        p[1 + a] = d[a];
    if constexpr (M == quadraticSize<D>) {
        if constexpr (D == 2) {
            p[3] = d[0] * d[0];
            p[4] = d[0] * d[1];
            p[5] = d[1] * d[1];
        } else {
            p[4] = d[0] * d[0];
            p[5] = d[1] * d[1];
            p[6] = d[2] * d[2];
            p[7] = d[0] * d[1];
            p[8] = d[0] * d[2];
            p[9] = d[1] * d[2];
        }
    }
    return p;
}

/// Exponents of the first M monomials, in the order of monomials().
template <int D, int M> constexpr std::array<std::array<int, D>, M> monomialExponents() {
    std::array<std::array<int, D>, M> e{};
    for (int a = 0; a < D; ++a)
        e[static_cast<std::size_t>(1 + a)][static_cast<std::size_t>(a)] = 1;
    if constexpr (M == quadraticSize<D>) {
        if constexpr (D == 2) {
            e[3] = {2, 0};
            e[4] = {1, 1};
            e[5] = {0, 2};
        } else {
            e[4] = {2, 0, 0};
            e[5] = {0, 2, 0};
            e[6] = {0, 0, 2};
            e[7] = {1, 1, 0};
            e[8] = {1, 0, 1};
            e[9] = {0, 1, 1};
        }
    }
    return e;
}

/// The entries (k <= l) of the normal matrix Σ_j W_j p_k p_l are moments Σ_j W_j d^(α_k + α_l), and
/// many pairs share one (15 distinct of 21 in 2D, 35 of 55 in 3D): each moment is computed once.
template <int D, int M> struct MomentTable {
    static constexpr int pairs = M * (M + 1) / 2;
    int count = 0;
    std::array<int, pairs> pairK{}, pairL{}, momentOfPair{};
    std::array<int, pairs> representativeK{}, representativeL{}; // per moment: one pair producing it
};

template <int D, int M> constexpr MomentTable<D, M> momentTable() {
    MomentTable<D, M> t;
    const auto e = monomialExponents<D, M>();
    std::array<std::array<int, D>, MomentTable<D, M>::pairs> seen{};
    int q = 0;
    for (int l = 0; l < M; ++l)
        for (int k = 0; k <= l; ++k, ++q) {
            std::array<int, D> sum{};
            for (int a = 0; a < D; ++a)
                sum[static_cast<std::size_t>(a)] = e[static_cast<std::size_t>(k)][static_cast<std::size_t>(a)] +
                                                   e[static_cast<std::size_t>(l)][static_cast<std::size_t>(a)];
            int m = 0;
            while (m < t.count && seen[static_cast<std::size_t>(m)] != sum)
                ++m;
            if (m == t.count) {
                seen[static_cast<std::size_t>(m)] = sum;
                t.representativeK[static_cast<std::size_t>(m)] = k;
                t.representativeL[static_cast<std::size_t>(m)] = l;
                ++t.count;
            }
            t.pairK[static_cast<std::size_t>(q)] = k;
            t.pairL[static_cast<std::size_t>(q)] = l;
            t.momentOfPair[static_cast<std::size_t>(q)] = m;
        }
    return t;
}

/// The right-hand side b_k = (Δ p_k)(0) of the Laplacian in scaled coordinates.
template <int D> inline Eigen::Matrix<double, quadraticSize<D>, 1> laplacianMoments() {
    Eigen::Matrix<double, quadraticSize<D>, 1> b = Eigen::Matrix<double, quadraticSize<D>, 1>::Zero();
    if constexpr (D == 2) {
        b[3] = 2;
        b[5] = 2;
    } else {
        b[4] = b[5] = b[6] = 2;
    }
    return b;
}

template <int D, int M> class LocalFit {
public:
    using Square = Eigen::Matrix<double, M, M>;
    /// Beyond this cond(W^½PᵀS) the Cholesky route could lose more than ~1e-10 of the moment
    /// conditions (its error grows like cond² ε, QR's like cond ε). Generated clouds stay far below:
    /// measured cond 3-5 at interior and 10-30 at boundary points (2D and 3D, c_W = 10).
    static constexpr double choleskyConditionLimit = 1e3;

    LocalFit(double weightCoeff, double maxCondition) : weightCoeff_(weightCoeff), maxCondition_(maxCondition) {}

    /// Set up and factor the problem of the neighbours positions[columns[j]] about `centre` with
    /// length h. tooFewPoints when columns.size() < M; illConditioned beyond maxCondition.
    FitStatus factor(const std::vector<Vec<D>>& positions, std::span<const std::uint32_t> columns, const Vec<D>& centre,
                     double h) {
        n_ = static_cast<int>(columns.size());
        usedQr_ = false;
        if (n_ < M) return FitStatus::tooFewPoints;
        reserve(static_cast<std::size_t>(n_));
        const std::size_t n = static_cast<std::size_t>(n_);

        // Structure of arrays over the neighbours, so that every loop below runs along j with unit
        // stride (and vectorises): p(k) = p_k(d_j), wp(k) = W_j p_k(d_j); p(1 + a) holds d_a itself.
        const double inverseH = 1 / h;
        double* w = weights();
        for (std::size_t j = 0; j < n; ++j) {
            const Vec<D> d = (positions[columns[j]] - centre) * inverseH;
            for (int a = 0; a < D; ++a)
                p(1 + a)[j] = d[a];
            w[j] = -weightCoeff_ * d.squaredNorm();
        }
        for (std::size_t j = 0; j < n; ++j)
            w[j] = std::exp(w[j]);
        std::fill_n(p(0), n, 1.0);
        if constexpr (M == quadraticSize<D>) {
            constexpr auto e = monomialExponents<D, M>();
            for (int k = D + 1; k < M; ++k) {
                int a = 0, b = 0; // the monomial d_a d_b
                for (int c = D - 1; c >= 0; --c) {
                    const int power = e[static_cast<std::size_t>(k)][static_cast<std::size_t>(c)];
                    if (power == 2) a = b = c;
                    if (power == 1) b = a, a = c;
                }
                const double *da = p(1 + a), *db = p(1 + b);
                double* out = p(k);
                for (std::size_t j = 0; j < n; ++j)
                    out[j] = da[j] * db[j];
            }
        }
        for (int k = 0; k < M; ++k) {
            const double* pk = p(k);
            double* out = wp(k);
            for (std::size_t j = 0; j < n; ++j)
                out[j] = w[j] * pk[j];
        }

        constexpr MomentTable<D, M> table = momentTable<D, M>();
        std::array<double, MomentTable<D, M>::pairs> moment{};
        for (int m = 0; m < table.count; ++m) {
            const Eigen::Map<const Eigen::VectorXd> a(wp(table.representativeK[static_cast<std::size_t>(m)]), n_);
            const Eigen::Map<const Eigen::VectorXd> b(p(table.representativeL[static_cast<std::size_t>(m)]), n_);
            moment[static_cast<std::size_t>(m)] = a.dot(b);
        }
        Square normal;
        for (int q = 0; q < MomentTable<D, M>::pairs; ++q) {
            const int k = table.pairK[static_cast<std::size_t>(q)], l = table.pairL[static_cast<std::size_t>(q)];
            normal(k, l) = normal(l, k) =
                moment[static_cast<std::size_t>(table.momentOfPair[static_cast<std::size_t>(q)])];
        }
        for (int k = 0; k < M; ++k) {
            if (!(normal(k, k) > 0)) return FitStatus::illConditioned; // a monomial vanishes on all neighbours
            scale_[k] = 1 / std::sqrt(normal(k, k));
        }
        for (int l = 0; l < M; ++l)
            for (int k = 0; k < M; ++k)
                normal(k, l) *= scale_[k] * scale_[l];

        if (cholesky(normal)) {
            condition_ = choleskyCondition();
            if (condition_ <= choleskyConditionLimit && condition_ <= maxCondition_) return FitStatus::ok;
        }
        return factorQr();
    }

    /// Scaled coefficients of the K right-hand sides (columns of B, scaled coordinates) into out[k][j],
    /// j < size(); the Gram matrix Bᵀ(PWPᵀ)⁻¹B into *gram when given.
    template <int K>
    void solve(const Eigen::Matrix<double, M, K>& B, const std::array<double*, static_cast<std::size_t>(K)>& out,
               Eigen::Matrix<double, K, K>* gram = nullptr) const {
        const Eigen::Matrix<double, M, K> sb = scale_.asDiagonal() * B;
        const std::size_t n = static_cast<std::size_t>(n_);
        if (!usedQr_) {
            // t = L⁻¹ S b, G = tᵀt, u = S L⁻ᵀ t = (PWPᵀ)⁻¹ b, c_j = W_j p(d_j)·u.
            Eigen::Matrix<double, M, K> t = sb;
            forward(t);
            if (gram)
                for (int a = 0; a < K; ++a)
                    for (int b = 0; b < K; ++b) {
                        double g = 0;
                        for (int l = 0; l < M; ++l)
                            g += t(l, a) * t(l, b);
                        (*gram)(a, b) = g;
                    }
            Eigen::Matrix<double, M, K> u = t;
            backward(u);
            for (int k = 0; k < K; ++k) {
                double* c = out[static_cast<std::size_t>(k)];
                const double u0 = u(0, k) * scale_[0];
                const double* wp0 = wp(0);
                for (std::size_t j = 0; j < n; ++j)
                    c[j] = u0 * wp0[j];
                for (int l = 1; l < M; ++l) {
                    const double ul = u(l, k) * scale_[l];
                    const double* wpl = wp(l);
                    for (std::size_t j = 0; j < n; ++j)
                        c[j] += ul * wpl[j];
                }
            }
            return;
        }
        // c = W^½ Q [t; 0] with Rᵀ t = Πᵀ S b (the minimum-norm solution of (W^½PᵀS)ᵀ u = S b).
        const Eigen::Matrix<double, M, K> pb = qr_.colsPermutation().transpose() * sb;
        const Eigen::Matrix<double, M, K> t =
            qr_.matrixQR().topLeftCorner(M, M).template triangularView<Eigen::Upper>().transpose().solve(pb);
        if (gram) *gram = t.transpose() * t;
        Eigen::MatrixXd v = Eigen::MatrixXd::Zero(n_, K);
        v.topRows(M) = t;
        v.applyOnTheLeft(qr_.householderQ());
        const double* w = weights();
        for (std::size_t j = 0; j < n; ++j)
            for (int k = 0; k < K; ++k)
                out[static_cast<std::size_t>(k)][j] = std::sqrt(w[j]) * v(static_cast<Eigen::Index>(j), k);
    }

    /// The gradient of the weighted linear least-squares fit through the centre's own value, from the weights
    /// and scaled offsets of the last factor(): grad φ ≈ Σ_j g_j (φ_j - φ_centre) with g_j = M⁻¹ W_j d_j and
    /// M = Σ_j W_j d_j d_jᵀ, written as out[a][j] in scaled units (divide by h, as solve()'s first
    /// derivatives; 0 at the centre itself). Exact for linear fields. False, out untouched, when M is
    /// singular (the neighbours span fewer than D directions). weightLength: the weight's length in units of
    /// the fit's h, W_j = exp(-c_W |d_j / weightLength|²) (1: the fit's own weights; a widened fit asks for its
    /// point's own h, 1 / widenFactor). Call after factor() returned ok.
    bool linearGradient(const std::array<double*, static_cast<std::size_t>(D)>& out, double weightLength = 1) const {
        const std::size_t n = static_cast<std::size_t>(n_);
        // W_j d_j, component a at wd[a][j]: the fit's own products, or recomputed with the other length
        std::array<const double*, static_cast<std::size_t>(D)> wd;
        for (int a = 0; a < D; ++a)
            wd[static_cast<std::size_t>(a)] = wp(1 + a);
        if (weightLength != 1) {
            scratch_.resize(static_cast<std::size_t>(D) * n);
            const double c = weightCoeff_ / (weightLength * weightLength);
            for (std::size_t j = 0; j < n; ++j) {
                double r2 = 0;
                for (int a = 0; a < D; ++a)
                    r2 += p(1 + a)[j] * p(1 + a)[j];
                const double w = std::exp(-c * r2);
                for (int a = 0; a < D; ++a)
                    scratch_[static_cast<std::size_t>(a) * n + j] = w * p(1 + a)[j];
            }
            for (int a = 0; a < D; ++a)
                wd[static_cast<std::size_t>(a)] = scratch_.data() + static_cast<std::size_t>(a) * n;
        }
        Eigen::Matrix<double, D, D> m;
        for (int a = 0; a < D; ++a)
            for (int b = a; b < D; ++b) {
                const Eigen::Map<const Eigen::VectorXd> wa(wd[static_cast<std::size_t>(a)], n_), pb(p(1 + b), n_);
                m(a, b) = m(b, a) = wa.dot(pb);
            }
        if (Eigen::FullPivLU<Eigen::Matrix<double, D, D>>(m).rank() < D) return false;
        const Eigen::Matrix<double, D, D> inverse = m.inverse(); // closed form for D <= 3; m has full rank
        for (int a = 0; a < D; ++a) {
            double* g = out[static_cast<std::size_t>(a)];
            for (std::size_t j = 0; j < n; ++j)
                g[j] = inverse(a, 0) * wd[0][j];
            for (int b = 1; b < D; ++b) {
                const double* wdb = wd[static_cast<std::size_t>(b)];
                for (std::size_t j = 0; j < n; ++j)
                    g[j] += inverse(a, b) * wdb[j];
            }
        }
        return true;
    }

    int size() const { return n_; }
    bool usedQr() const { return usedQr_; }
    /// cond(W^½PᵀS): estimated on the Cholesky route, exact on the QR route.
    double condition() const { return condition_; }

private:
    void reserve(std::size_t n) {
        if (n <= capacity_) return;
        capacity_ = std::max<std::size_t>(2 * n, 64);
        buffer_.assign((2 * M + 1) * capacity_, 0.0);
    }
    double* weights() { return buffer_.data(); }
    const double* weights() const { return buffer_.data(); }
    double* p(int k) { return buffer_.data() + (1 + static_cast<std::size_t>(k)) * capacity_; }
    const double* p(int k) const { return buffer_.data() + (1 + static_cast<std::size_t>(k)) * capacity_; }
    double* wp(int k) { return buffer_.data() + (1 + M + static_cast<std::size_t>(k)) * capacity_; }
    const double* wp(int k) const { return buffer_.data() + (1 + M + static_cast<std::size_t>(k)) * capacity_; }

    /// Cholesky factor L (lower) of the equilibrated normal matrix a, written out for fixed M: Eigen's
    /// LLT and triangular solves dispatch to size-generic kernels that cost more than the arithmetic
    /// at M <= 10. False unless a is numerically positive definite.
    bool cholesky(const Square& a) {
        for (int j = 0; j < M; ++j) {
            double d = a(j, j);
            for (int k = 0; k < j; ++k)
                d -= l_(j, k) * l_(j, k);
            if (!(d > 0)) return false;
            const double ljj = std::sqrt(d);
            l_(j, j) = ljj;
            inverseDiagonal_[j] = 1 / ljj;
            for (int i = j + 1; i < M; ++i) {
                double s = a(i, j);
                for (int k = 0; k < j; ++k)
                    s -= l_(i, k) * l_(j, k);
                l_(i, j) = s * inverseDiagonal_[j];
            }
        }
        return true;
    }

    /// x := L⁻¹ x.
    template <int K> void forward(Eigen::Matrix<double, M, K>& x) const {
        for (int i = 0; i < M; ++i) {
            for (int k = 0; k < i; ++k)
                for (int c = 0; c < K; ++c)
                    x(i, c) -= l_(i, k) * x(k, c);
            for (int c = 0; c < K; ++c)
                x(i, c) *= inverseDiagonal_[i];
        }
    }

    /// x := L⁻ᵀ x.
    template <int K> void backward(Eigen::Matrix<double, M, K>& x) const {
        for (int i = M - 1; i >= 0; --i) {
            for (int k = i + 1; k < M; ++k)
                for (int c = 0; c < K; ++c)
                    x(i, c) -= l_(k, i) * x(k, c);
            for (int c = 0; c < K; ++c)
                x(i, c) *= inverseDiagonal_[i];
        }
    }

    /// sqrt(λmax/λmin) of the equilibrated normal matrix: λmax <= trace = M; λmin is bounded above by
    /// every Cholesky pivot and estimated by two inverse iterations from a fixed start vector.
    double choleskyCondition() const {
        double lambdaMin = l_(0, 0) * l_(0, 0);
        for (int k = 1; k < M; ++k)
            lambdaMin = std::min(lambdaMin, l_(k, k) * l_(k, k));
        Eigen::Matrix<double, M, 1> v;
        for (int k = 0; k < M; ++k)
            v[k] = (k % 2 ? -1.0 : 1.0) * (1.0 + 0.37 * k);
        v.normalize();
        for (int it = 0; it < 2; ++it) {
            forward(v);
            backward(v);
            const double norm = v.norm();
            if (!(norm > 0) || !std::isfinite(norm)) return std::numeric_limits<double>::infinity();
            lambdaMin = std::min(lambdaMin, 1 / norm);
            v /= norm;
        }
        return std::sqrt(M / lambdaMin);
    }

    FitStatus factorQr() {
        usedQr_ = true;
        Eigen::MatrixXd a(n_, M);
        const double* w = weights();
        for (int k = 0; k < M; ++k)
            for (int j = 0; j < n_; ++j)
                a(j, k) = std::sqrt(w[j]) * p(k)[j] * scale_[k];
        qr_.compute(a);
        const Square r = qr_.matrixQR().topLeftCorner(M, M).template triangularView<Eigen::Upper>();
        // GCC 12 reports Eigen's fixed-size singular values as maybe uninitialised after inlining;
        // JacobiSVD writes all of them before returning.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
        const Eigen::JacobiSVD<Square> svd(r);
        const Eigen::Matrix<double, M, 1> s = svd.singularValues();
        condition_ = s[M - 1] > 0 ? s[0] / s[M - 1] : std::numeric_limits<double>::infinity();
#pragma GCC diagnostic pop
        return condition_ <= maxCondition_ ? FitStatus::ok : FitStatus::illConditioned;
    }

    double weightCoeff_;
    mutable std::vector<double> scratch_; // linearGradient's weighted offsets for another weight length
    double maxCondition_;
    int n_ = 0;
    bool usedQr_ = false;
    double condition_ = 0;
    // Workspace, grown on demand and kept: W_j, then p_k(d_j) for every k, then W_j p_k(d_j), each a
    // run of capacity_ doubles.
    std::vector<double> buffer_;
    std::size_t capacity_ = 0;
    Eigen::Matrix<double, M, 1> scale_; // S
    Square l_;                          // Cholesky factor (lower triangle used)
    Eigen::Matrix<double, M, 1> inverseDiagonal_;
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
};

} // namespace conflux
