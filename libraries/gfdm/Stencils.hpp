// SPDX-License-Identifier: GPL-3.0-or-later
// Stencils: the GFDM operators of every point of a cloud (METHOD.md §3): weighted least-squares
// stencils for ∂x, ∂y, ∂z and the Laplacian, and at boundary points the normal derivative and the
// Laplacian with embedded Neumann data, stored so that a matrix row reads like the PDE at a point.
//
// Usage (system/gfdmSchemes; see StencilSettings.hpp, -printDict gfdmSchemes):
//     stencil { basis quadratic; weightCoeff 10; widenFactor 1.25; maxCondition 1e10; neumann embedded; }
//
//     Stencils<2> stencils(readStencilSettings(gfdmSchemesDict));
//     NeighbourSearch<2> search(cloud.positions());
//     stencils.compute(cloud, search);                    // after every move: search.rebuild() first
//     for (std::size_t k = 0; k < stencils.columns(i).size(); ++k)
//         A(i, stencils.columns(i)[k]) = stencils.coefficients(Operator::laplacian, i)[k];
//     double rhs = stencils.laplacianRow(i, 0, 1, f[i], Condition::neumann(g[i]), rowValues);  // BCs folded in
//     std::vector<Vec<2>> gradP = stencils.gradient(p);   // explicit sweeps
//
// Storage: one column list per point (its support S_i, the point itself first), shared by all
// operators, and one coefficient array per operator aligned with it (CSR-like). The identity at a
// point is the trivial stencil (1 at the point itself); interpolation elsewhere is Interpolation.hpp.
// Boundary points (any kind but interior, with a non-zero normal; the cloud's outward unit normal,
// at corners already the normalised sum of the walls' normals) also carry ∂n = n·∇ and the embedded-
// Neumann Laplacian L^N with its data coefficient c_N (METHOD §3.5 (b)): Δφ_i ≈ Σ_j L^N_ij φ_j + c_N ∂nφ_i.
// It is the minimiser of Σ c_j²/W_j + c_N² (virtual neighbour with W_N = 1) under the quadratic
// moment conditions, obtained from the point's one factorisation by a rank-one update; it equals
// L − c_N ∂n.
//
// Fallbacks (METHOD §3.2), per point, reported by status() and report(): the quadratic stencil on
// S_i (radius h_i); if it has fewer than 6 (2D) / 10 (3D) points or is ill-conditioned, the quadratic
// stencil on the points within widenFactor·h_i, with weight and scaling of length widenFactor·h_i
// (keeping h_i would give the added points weights below e^-c_W and leave the problem as it was);
// then, for derivatives only, the linear basis on that support (no Laplacian: hasLaplacian() is
// false and its coefficients are zero); otherwise the point is isolated: its only column is itself
// with zero coefficients. compute() logs a warning with the number of linear and isolated points.
//
// Units: positions and h in metres; ∂ coefficients in 1/m, Laplacian in 1/m², c_N in 1/m.
// Lifetimes: compute() copies everything it needs; the cloud and the search may change afterwards
// (the stencils then describe the old positions until the next compute()). The search must index
// cloud.positions() and be up to date. compute() and the sweeps run in parallel with OpenMP.
#pragma once

#include "cloud/Cloud.hpp"
#include "gfdm/NeighbourSearch.hpp"
#include "gfdm/StencilSettings.hpp"

#include <array>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

namespace conflux {

/// The operators with stored stencils. normalDerivative and neumannLaplacian exist at boundary points
/// only (hasBoundaryStencils()).
enum class Operator { dx, dy, dz, laplacian, normalDerivative, neumannLaplacian };

const char* toString(Operator op);
/// Operator::dx, dy or dz for axis 0, 1, 2.
Operator derivative(int axis);

/// How a point's stencil was obtained (METHOD §3.2 fallback chain).
enum class StencilStatus : std::uint8_t { quadratic, widened, linear, isolated };

const char* toString(StencilStatus status);

struct StencilReport {
    std::size_t points = 0;
    std::size_t widened = 0;  ///< quadratic on the widened support
    std::size_t linear = 0;   ///< linear basis on the widened support (gradients only)
    std::size_t isolated = 0; ///< no stencil at all
    std::size_t qr = 0;       ///< points whose normal equations were too badly conditioned for Cholesky
};

/// The condition a point's row enforces: the PDE itself, φ = g, ∂φ/∂n = g, or a φ + b ∂φ/∂n = g
/// (n the outward unit normal of the point).
struct Condition {
    enum class Type { pde, dirichlet, neumann, robin };
    Type type = Type::pde;
    double value = 0; ///< g
    double a = 0;     ///< Robin coefficient of φ
    double b = 1;     ///< Robin coefficient of ∂φ/∂n

    static Condition pde() { return {}; }
    static Condition dirichlet(double g) { return {Type::dirichlet, g, 1, 0}; }
    static Condition neumann(double g) { return {Type::neumann, g, 0, 1}; }
    static Condition robin(double a, double b, double g) { return {Type::robin, g, a, b}; }
};

template <int D> class Stencils {
public:
    explicit Stencils(StencilSettings settings = {});

    /// Compute every point's stencils from the supports S_i (search.supports(cloud.h()), i included);
    /// `search` (over cloud.positions(), rebuilt since the last move) serves the widened fallback.
    /// std::invalid_argument when the search indexes another positions vector or sizes disagree.
    void compute(const Cloud<D>& cloud, const NeighbourSearch<D>& search, const NeighbourLists& supports);
    /// The same, finding the supports itself.
    void compute(const Cloud<D>& cloud, const NeighbourSearch<D>& search);

    std::size_t size() const { return status_.size(); }
    const StencilSettings& settings() const { return settings_; }
    /// Whether compute() logs a warning when points fall back to linear or isolated stencils (default yes;
    /// a time loop that reports report() itself turns it off).
    void setFallbackWarnings(bool on) { fallbackWarnings_ = on; }
    /// Also compute, at the points of these kinds, the gradient of the weighted linear least-squares fit on
    /// the point's support (linearFitGradient; LocalFit::linearGradient), from the fit's own weights (none by
    /// default). Exact for linear fields whatever the layout, where the quadratic stencil's gradient is not.
    void setLinearFitKinds(std::initializer_list<PointKind> kinds);
    /// Whether compute() throws when no point at all gets a quadratic stencil (default yes: on a cloud as
    /// generated that means h is too small for the spacing). A time loop turns it off after its first step:
    /// there a fluid that dwindled to a few points is not an input error, its points are isolated.
    void setSpacingCheck(bool on) { spacingCheck_ = on; }
    const StencilReport& report() const { return report_; }

    /// The support of point i: i itself first, then its neighbours (unsorted).
    std::span<const std::uint32_t> columns(std::size_t i) const {
        return {rows_.columns.data() + rows_.begin[i], rows_.end[i] - rows_.begin[i]};
    }
    /// The coefficients of `op` at point i, aligned with columns(i). Boundary operators at points
    /// without boundary stencils give an empty span.
    std::span<const double> coefficients(Operator op, std::size_t i) const;
    /// c_N of the embedded-Neumann Laplacian (0 where hasBoundaryStencils(i) or hasLaplacian(i) is false).
    double neumannCoefficient(std::size_t i) const {
        return slot_[i] < 0 ? 0.0 : neumannCoefficient_[static_cast<std::size_t>(slot_[i])];
    }

    StencilStatus status(std::size_t i) const { return status_[i]; }
    bool hasLaplacian(std::size_t i) const {
        return status_[i] == StencilStatus::quadratic || status_[i] == StencilStatus::widened;
    }
    bool hasBoundaryStencils(std::size_t i) const { return slot_[i] >= 0; }
    /// Whether point i has the linear fit's gradient (setLinearFitKinds; not where its support spans fewer
    /// than D directions or the point is isolated).
    bool hasLinearFitGradient(std::size_t i) const { return linearFit_[i] != 0; }
    /// The linear fit's gradient of `field` at point i: Σ_k g_k (field[columns(i)[k]] - field[i]).
    Vec<D> linearFitGradient(std::size_t i, std::span<const double> field) const {
        Vec<D> g = Vec<D>::Zero();
        const double own = field[i];
        for (std::size_t k = rows_.begin[i]; k < rows_.end[i]; ++k) {
            const double difference = field[rows_.columns[k]] - own;
            for (int a = 0; a < D; ++a)
                g[a] += rows_.coefficients[static_cast<std::size_t>(nDerivedOperators + a)][k] * difference;
        }
        return g;
    }
    /// The unit normal the boundary stencils of point i were built with (zero without them).
    Vec<D> normal(std::size_t i) const {
        return slot_[i] < 0 ? Vec<D>::Zero() : boundaryNormals_[static_cast<std::size_t>(slot_[i])];
    }

    /// (op φ)_i = Σ_k coefficients(op, i)[k] φ[columns(i)[k]] for every point; out.size() == size().
    /// Boundary operators give 0 at points without boundary stencils.
    void apply(Operator op, std::span<const double> field, std::span<double> out) const;
    std::vector<double> apply(Operator op, std::span<const double> field) const;
    std::vector<Vec<D>> gradient(std::span<const double> field) const;
    /// The linear fit's gradient at the points that have one (setLinearFitKinds), the quadratic stencil's
    /// elsewhere: one sweep.
    std::vector<Vec<D>> gradientPreferringLinearFit(std::span<const double> field) const;
    /// The velocity-gradient tensor: G(a, b) = ∂u_a/∂x_b.
    std::vector<Eigen::Matrix<double, D, D>> gradient(const std::vector<Vec<D>>& field) const;
    std::vector<double> divergence(const std::vector<Vec<D>>& field) const;
    std::vector<double> laplacian(std::span<const double> field) const;
    std::vector<Vec<D>> laplacian(const std::vector<Vec<D>>& field) const;

    /// The matrix row of "alpha φ + beta Δφ = f" at point i with `condition` folded in: writes the
    /// coefficients of columns(i) into `values` (values.size() == columns(i).size()) and returns the
    /// right-hand side. pde: alpha I + beta L, rhs f. dirichlet: the identity row, rhs g. neumann and
    /// robin, embedded (the default): alpha I + beta L^N - beta c_N (a/b) I, rhs f - beta c_N g/b (a Robin
    /// condition with b = 0 is the Dirichlet row φ = g/a); rowReplacement: a I + b ∂n, rhs g.
    /// RuntimeError when the row needs a Laplacian the point lacks (status linear or isolated: give
    /// such points a Dirichlet condition) or a boundary stencil it lacks (no normal).
    double laplacianRow(std::size_t i, double alpha, double beta, double f, const Condition& condition,
                        std::span<double> values) const;

private:
    static constexpr int nDerivedOperators = D + 1; // ∂x .. ∂z, Laplacian

    void copySupports(const NeighbourLists& supports);
    /// The quadratic stencil's gradient of `field` at point i.
    Vec<D> quadraticGradient(std::size_t i, std::span<const double> field) const {
        Vec<D> g = Vec<D>::Zero();
        for (std::size_t k = rows_.begin[i]; k < rows_.end[i]; ++k) {
            const double f = field[rows_.columns[k]];
            for (int a = 0; a < D; ++a)
                g[a] += rows_.coefficients[static_cast<std::size_t>(a)][k] * f;
        }
        return g;
    }
    void fillBoundaryStencils();

    /// Rows: the supports and the coefficients of ∂x, ∂y(, ∂z), the Laplacian and the linear fit's gradient
    /// (where asked for; D arrays after the Laplacian's) aligned with them. Point i's row is
    /// [begin[i], end[i]): the supports' CSR layout, except that fallback rows are appended at the end.
    struct Rows {
        std::vector<std::size_t> begin, end;
        std::vector<std::uint32_t> columns;
        std::array<std::vector<double>, nDerivedOperators + D> coefficients;
    };

    StencilSettings settings_;
    StencilReport report_;
    bool fallbackWarnings_ = true;
    bool spacingCheck_ = true;
    Rows rows_;
    NeighbourLists supports_; // scratch of compute(cloud, search)
    std::vector<StencilStatus> status_;
    std::array<bool, 5> linearFitKinds_{};     // per PointKind: compute the linear fit's gradient
    std::vector<char> linearFit_;              // per point: it has the linear fit's gradient
    std::vector<std::int32_t> slot_;           // index of a boundary point's stencils, -1 for none
    std::vector<Vec<D>> boundaryNormals_;      // per slot
    std::vector<std::size_t> boundaryOffsets_; // per slot, into normalDerivative_ and neumannLaplacian_
    std::vector<double> normalDerivative_;
    std::vector<double> neumannLaplacian_;
    std::vector<double> neumannCoefficient_; // c_N per slot
};

extern template class Stencils<2>;
extern template class Stencils<3>;

} // namespace conflux
