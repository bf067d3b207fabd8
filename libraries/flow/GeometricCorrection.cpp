// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/GeometricCorrection.hpp"

#include "core/Error.hpp"
#include "linearSolvers/CsrMatrix.hpp"
#include "parallel/DistributedRows.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

namespace conflux {

namespace {

// Added to the scaled system's unit diagonal. B Bᵀ is singular where a few fluid points have fewer simplices than
// points (spray, a film one simplex thick: a lone tetrahedron's four rows are the same), and the asks there are not
// in its range: PCG then stalled at maxIter (dropsFalling: 43 of 290 steps to t = 0.8 s skipped). With it the solve is
// the regularised least-squares one, which delivers such a cluster's total ask and leaves its differences; a mode of
// the scaled B Bᵀ with eigenvalue μ gets μ / (μ + 1e-6) of its ask (dropsFalling to 0.5 s: 28 PCG iterations a step
// on average and no step skipped; with 1e-8 30, with 1e-4 23).
constexpr double regularisation = 1e-6;
constexpr double immovable = 1e-6;

LinearSolverSettings symmetricSettings(LinearSolverSettings s) {
    s.solver = SolverType::pcg;
    s.preconditioner = PreconditionerType::boomerAMG;
    s.absTolerance = 0;
    // B Bᵀ reaches a point's neighbours' neighbours (59 entries a row in waterCrossing, 3D): its AMG set-up costs
    // more than the pressure's. One level coarsened aggressively (waterCrossing from 0.5 s, 10 steps): 11.7 PCG
    // iterations and 0.083 s a solve against 14.1 and 0.137 s without (the pressure's reuseSetup 2 in both); the
    // volume correction 5.0 against 6.8 µs per point-step (method displacement 1.8).
    s.aggressiveLevels = 1;
    // PCG needs a symmetric preconditioner. hybridGaussSeidel (forward sweeps down the V-cycle, backward up) is one on
    // a single rank but not across ranks: decomposed, PCG stopped after 7 iterations at a relative residual of 0.13 in
    // every step of dropsFalling once two ranks shared a drop, and every correction was skipped. The symmetric sweeps
    // converge there in 11 iterations.
    if (s.relaxation == AmgRelaxation::hybridGaussSeidel) s.relaxation = AmgRelaxation::hybridSymmetricGaussSeidel;
    return s;
}

// ∂|T|/∂x_c of each corner c of simplex T (its size |T| > 0 kept positive under the move).
template <int D> std::array<Vec<D>, D + 1> sizeGradients(const std::array<Vec<D>, D + 1>& x) {
    std::array<Vec<D>, D> e;
    for (int c = 0; c < D; ++c) e[c] = x[c + 1] - x[0];
    std::array<Vec<D>, D + 1> g;
    // ∂ det[e_1 .. e_D] / ∂e_c: the columns of the cofactor matrix.
    if constexpr (D == 2) {
        const double det = e[0][0] * e[1][1] - e[0][1] * e[1][0];
        const double f = (det > 0 ? 1.0 : -1.0) / 2.0;
        g[1] = f * Vec<D>(e[1][1], -e[1][0]);
        g[2] = f * Vec<D>(-e[0][1], e[0][0]);
    } else {
        const double det = e[0].dot(e[1].cross(e[2]));
        const double f = (det > 0 ? 1.0 : -1.0) / 6.0;
        g[1] = f * e[1].cross(e[2]);
        g[2] = f * e[2].cross(e[0]);
        g[3] = f * e[0].cross(e[1]);
    }
    g[0] = Vec<D>::Zero();
    for (int c = 1; c <= D; ++c) g[0] -= g[c];
    return g;
}

} // namespace

template <int D>
GeometricCorrection<D>::GeometricCorrection(const LinearSolverSettings& pressure) : solver_(symmetricSettings(pressure)) {}

template <int D> void GeometricCorrection<D>::buildDerivative(const Cloud<D>& cloud, const FluidComplex<D>& complex) {
    const std::size_t n = cloud.size();
    const auto& fanOffsets = complex.fanOffsets();
    const auto& fans = complex.fans();
    const auto& simplices = complex.simplices();
    const auto& x = cloud.positions();
    rowOf_.assign(n, -1);
    pointOfRow_.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (complex.isFluid(i) && fanOffsets[i + 1] > fanOffsets[i]) {
            rowOf_[i] = static_cast<std::int64_t>(pointOfRow_.size());
            pointOfRow_.push_back(i);
        }
    const std::size_t rows = pointOfRow_.size();
    // Each simplex's size gradients once, divided by its fluid corners (zero at wall corners, which stay put).
    gradients_.resize(simplices.size());
    for (std::size_t t = 0; t < simplices.size(); ++t) {
        std::array<Vec<D>, D + 1> corners;
        int fluidCorners = 0;
        for (int c = 0; c <= D; ++c) {
            corners[c] = x[simplices[t].vertices[c]];
            fluidCorners += rowOf_[simplices[t].vertices[c]] >= 0;
        }
        gradients_[t] = sizeGradients<D>(corners);
        for (Vec<D>& g : gradients_[t]) g /= std::max(fluidCorners, 1);
    }
    offsets_.assign(1, 0);
    columns_.clear();
    blocks_.clear();
    uncancelled_.assign(rows, 0.0);
    std::vector<std::int64_t> slot(rows, -1); // the entry of row r's current row, or -1
    for (std::size_t r = 0; r < rows; ++r) {
        const std::size_t i = pointOfRow_[r];
        const std::size_t begin = columns_.size();
        for (std::size_t f = fanOffsets[i]; f < fanOffsets[i + 1]; ++f) {
            const Simplex<D>& t = simplices[fans[f]];
            const std::array<Vec<D>, D + 1>& g = gradients_[fans[f]];
            for (int c = 0; c <= D; ++c) {
                const std::int64_t v = rowOf_[t.vertices[c]];
                if (v < 0) continue;
                if (slot[static_cast<std::size_t>(v)] < 0) {
                    slot[static_cast<std::size_t>(v)] = static_cast<std::int64_t>(columns_.size());
                    columns_.push_back(static_cast<std::uint32_t>(v));
                    blocks_.push_back(Vec<D>::Zero());
                }
                blocks_[static_cast<std::size_t>(slot[static_cast<std::size_t>(v)])] += g[c];
                uncancelled_[r] += g[c].squaredNorm();
            }
        }
        for (std::size_t k = begin; k < columns_.size(); ++k) slot[columns_[k]] = -1;
        offsets_.push_back(columns_.size());
    }
    // Bᵀ: for each column v, the rows j with ∂S_j/∂x_v.
    tOffsets_.assign(rows + 1, 0);
    for (std::uint32_t v : columns_) ++tOffsets_[v + 1];
    for (std::size_t r = 0; r < rows; ++r) tOffsets_[r + 1] += tOffsets_[r];
    tRows_.resize(columns_.size());
    tBlocks_.resize(columns_.size());
    std::vector<std::size_t> next(tOffsets_.begin(), tOffsets_.end() - 1);
    for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t k = offsets_[r]; k < offsets_[r + 1]; ++k) {
            const std::size_t at = next[columns_[k]]++;
            tRows_[at] = static_cast<std::uint32_t>(r);
            tBlocks_[at] = blocks_[k];
        }
}

template <int D>
SolveResult GeometricCorrection<D>::displacement(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                                 const std::vector<double>& asked, double tolerance, double maxMove,
                                                 bool handWallAsks, std::vector<Vec<D>>& dx, const Halo<D>* halo,
                                                 const Communicator& comm) {
    if (complex.size() != cloud.size() || asked.size() != cloud.size())
        throw RuntimeError("GeometricCorrection: the complex, the asks and the cloud have " + std::to_string(complex.size()) +
                           ", " + std::to_string(asked.size()) + " and " + std::to_string(cloud.size()) + " points");
    dx.assign(cloud.size(), Vec<D>::Zero());
    buildDerivative(cloud, complex);
    const std::size_t rows = pointOfRow_.size();
    const std::size_t owned = halo ? halo->owned() : cloud.size();
    owned_ = owned;
    std::vector<double> a(rows, 0.0);
    for (std::size_t r = 0; r < rows; ++r) a[r] = asked[pointOfRow_[r]];
    if (handWallAsks) {
        const auto& fanOffsets = complex.fanOffsets();
        const auto& fans = complex.fans();
        const auto& simplices = complex.simplices();
        for (std::size_t w = 0; w < cloud.size(); ++w) {
            if (rowOf_[w] >= 0 || complex.isFluid(w) || asked[w] == 0) continue;
            double total = 0;
            for (std::size_t f = fanOffsets[w]; f < fanOffsets[w + 1]; ++f) total += simplices[fans[f]].size;
            if (!(total > 0)) continue;
            for (std::size_t f = fanOffsets[w]; f < fanOffsets[w + 1]; ++f) {
                const Simplex<D>& t = simplices[fans[f]];
                int fluidCorners = 0;
                for (std::uint32_t c : t.vertices) fluidCorners += rowOf_[c] >= 0;
                if (fluidCorners == 0) continue; // an all-wall simplex (a wetted corner of the tank): nobody to move
                const double share = asked[w] * t.size / (total * fluidCorners);
                for (std::uint32_t c : t.vertices)
                    if (rowOf_[c] >= 0) a[static_cast<std::size_t>(rowOf_[c])] += share;
            }
        }
    }
    // The symmetric scaling d_r = A_rr^{-1/2}, A_rr = Σ_v |∂S_r/∂x_v|². A share that no move changes (a fluid point
    // whose neighbours are all wall points: its share is the volume of its star, which it moves inside) has
    // A_rr = 0 up to round-off: its ask cannot be delivered, and in the system its λ grew without bound (waterCrossing
    // at 1.23 s, a point between the car and the floor: A_rr 1e-32 of its blocks' Σ |g|², then a displacement beyond
    // maxDisplacement in every step, so that no correction acted to the end). Such a row is left out (λ_r = 0) when
    // A_rr is below `immovable` times Σ |g|² of its blocks before they cancel; every other row had more than 0.1 of it
    // (waterCrossing from 1.2 s, the 2D dam break and dropsFalling to 0.5 s: none between 1e-7 and 0.1).
    std::vector<double> diagonal(rows, 0.0), d(rows, 0.0);
    std::vector<char> constrained(rows, 0);
    for (std::size_t r = 0; r < rows; ++r) {
        for (std::size_t k = offsets_[r]; k < offsets_[r + 1]; ++k) diagonal[r] += blocks_[k].squaredNorm();
        constrained[r] = diagonal[r] > immovable * uncancelled_[r];
    }
    SolveResult result;
    const bool ownRows = std::any_of(pointOfRow_.begin(), pointOfRow_.end(), [&](std::size_t i) { return i < owned; });
    if (!(halo ? comm.max(ownRows ? 1 : 0) > 0 : ownRows)) {
        result.converged = true;
        return result;
    }
    std::vector<RowKey> keys;
    for (std::size_t r = 0; r < rows; ++r)
        if (pointOfRow_[r] < owned) keys.push_back(static_cast<RowKey>(cloud.ids()[pointOfRow_[r]]));
    const std::optional<DistributedRows> distributed =
        halo ? std::optional<DistributedRows>(numberRows(*halo, pointOfRow_, comm)) : std::nullopt;
    std::vector<double> y(rows, 0.0);
    // A few fluid points caged by walls (water between the car's roof and the pool's lid, three points whose rows
    // have three entries each) make B Bᵀ nearly singular without any row being immovable by itself: their λ grew
    // to a hundred times the others' and moved them by 0.5-1.2 h, every step from then on skipped by
    // maxDisplacement (waterCrossing, seed 2, from 1.3 s). So the rows of the points around each point that would
    // move further than maxMove h are left out too, and the system is solved again without them (twice at most;
    // what is still too far is FlowSolver's to skip).
    for (int round = 0;; ++round) {
        for (std::size_t r = 0; r < rows; ++r) d[r] = constrained[r] ? 1 / std::sqrt(diagonal[r]) : 0.0;
        assemble(constrained, d);
        std::vector<double> b(rows);
        for (std::size_t r = 0; r < rows; ++r) b[r] = d[r] * a[r];
        std::fill(y.begin(), y.end(), 0.0);
        result = distributed ? solveDistributed(*distributed, *halo, keys, b, y, tolerance) : solve(local_, keys, b, y, tolerance);
        // Δx_v = Σ_r ∂S_r/∂x_v λ_r, λ = d y.
        std::size_t leftOut = 0;
        for (std::size_t v = 0; v < rows; ++v) {
            Vec<D> move = Vec<D>::Zero();
            for (std::size_t m = tOffsets_[v]; m < tOffsets_[v + 1]; ++m) move += (d[tRows_[m]] * y[tRows_[m]]) * tBlocks_[m];
            dx[pointOfRow_[v]] = move;
            if (round < 2 && move.norm() > maxMove * cloud.h()[pointOfRow_[v]])
                for (std::size_t m = tOffsets_[v]; m < tOffsets_[v + 1]; ++m)
                    if (constrained[tRows_[m]] && pointOfRow_[tRows_[m]] < owned) {
                        constrained[tRows_[m]] = 0;
                        ++leftOut;
                    }
        }
        if (!(halo ? comm.max(leftOut > 0 ? 1 : 0) > 0 : leftOut > 0)) break;
    }
    return result;
}

// The rows of own points: (d B Bᵀ d)_rs = d_r d_s Σ_v ∂S_r/∂x_v · ∂S_s/∂x_v, over the constrained rows (a row left out
// holds λ_r = 0); halo rows empty (their owners have them).
template <int D> void GeometricCorrection<D>::assemble(const std::vector<char>& constrained, const std::vector<double>& d) {
    const std::size_t rows = pointOfRow_.size();
    local_.reset(static_cast<GlobalIndex>(rows));
    local_.clear();
    local_.reserve(rows * (D == 2 ? 19 : 60));
    std::vector<double> sum(rows, 0.0);
    std::vector<char> seen(rows, 0);
    std::vector<std::uint32_t> touched;
    std::vector<GlobalIndex> columns;
    std::vector<double> values;
    for (std::size_t r = 0; r < rows; ++r) {
        if (pointOfRow_[r] >= owned_) {
            local_.appendRow(0);
            continue;
        }
        if (!constrained[r]) {
            const GlobalIndex column = static_cast<GlobalIndex>(r);
            const double one = 1;
            local_.appendRow({&column, 1}, {&one, 1});
            continue;
        }
        touched.clear();
        for (std::size_t k = offsets_[r]; k < offsets_[r + 1]; ++k) {
            const std::uint32_t v = columns_[k];
            for (std::size_t m = tOffsets_[v]; m < tOffsets_[v + 1]; ++m) {
                const std::uint32_t s = tRows_[m];
                if (!seen[s]) {
                    seen[s] = 1;
                    touched.push_back(s);
                }
                sum[s] += blocks_[k].dot(tBlocks_[m]);
            }
        }
        columns.clear();
        values.clear();
        for (std::uint32_t s : touched) {
            if (constrained[s]) {
                columns.push_back(static_cast<GlobalIndex>(s));
                values.push_back(d[r] * d[s] * sum[s] + (s == r ? regularisation : 0.0));
            }
            sum[s] = 0;
            seen[s] = 0;
        }
        local_.appendRow(columns, values);
    }
}

// A hierarchy re-used from earlier steps that fails gets one more try with a fresh one (as the pressure's,
// ActiveSystem); the decision is the same on every rank.
template <int D>
SolveResult GeometricCorrection<D>::solve(const CsrMatrix& A, const std::vector<RowKey>& keys, const std::vector<double>& b,
                                          std::vector<double>& x, double tolerance) {
    solver_.setMatrix(A, keys);
    SolveResult r = solver_.trySolve(b, x, tolerance);
    if (!r.converged && solver_.usesReusedHierarchy()) {
        std::fill(x.begin(), x.end(), 0.0);
        solver_.requestSetup();
        solver_.setMatrix(A, keys);
        r = solver_.trySolve(b, x, tolerance);
    }
    return r;
}

// The own rows solved, then λ of the halo rows from their owners: the displacement of an own point sums over its
// neighbours' rows.
template <int D>
SolveResult GeometricCorrection<D>::solveDistributed(const DistributedRows& distributed, const Halo<D>& halo,
                                                     const std::vector<RowKey>& keys, const std::vector<double>& b,
                                                     std::vector<double>& y, double tolerance) {
    const CsrMatrix own = distributed.ownedRows(local_);
    const std::vector<double> ownB = distributed.ownedEntries(b);
    std::vector<double> ownY(ownB.size(), 0.0);
    const SolveResult result = solve(own, keys, ownB, ownY, tolerance);
    distributed.scatter(ownY, y);
    std::vector<double> atPoints(std::max(rowOf_.size(), halo.owned() + halo.size()), 0.0);
    for (std::size_t r = 0; r < pointOfRow_.size(); ++r) atPoints[pointOfRow_[r]] = y[r];
    halo.update(atPoints);
    for (std::size_t r = 0; r < pointOfRow_.size(); ++r)
        if (pointOfRow_[r] >= owned_) y[r] = atPoints[pointOfRow_[r]];
    return result;
}

template class GeometricCorrection<2>;
template class GeometricCorrection<3>;

} // namespace conflux
