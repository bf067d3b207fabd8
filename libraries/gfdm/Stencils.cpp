// SPDX-License-Identifier: GPL-3.0-or-later
// Stencils: construction (the per-point fits, the fallback chain, the CSR storage), explicit sweeps and
// the matrix rows with boundary conditions folded in.
#include "gfdm/Stencils.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "gfdm/LocalFit.hpp"
#include "gfdm/Parallel.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace conflux {

const char* toString(Operator op) {
    switch (op) {
    case Operator::dx:
        return "dx";
    case Operator::dy:
        return "dy";
    case Operator::dz:
        return "dz";
    case Operator::laplacian:
        return "laplacian";
    case Operator::normalDerivative:
        return "normalDerivative";
    case Operator::neumannLaplacian:
        return "neumannLaplacian";
    }
    return "?";
}

Operator derivative(int axis) {
    switch (axis) {
    case 0:
        return Operator::dx;
    case 1:
        return Operator::dy;
    case 2:
        return Operator::dz;
    }
    throw std::invalid_argument("derivative: axis " + std::to_string(axis) + " is not 0, 1 or 2");
}

const char* toString(StencilStatus status) {
    switch (status) {
    case StencilStatus::quadratic:
        return "quadratic";
    case StencilStatus::widened:
        return "widened";
    case StencilStatus::linear:
        return "linear";
    case StencilStatus::isolated:
        return "isolated";
    }
    return "?";
}

namespace {

/// The stencils of one point from its fitted problem: ∂x..∂z and the Laplacian into out[a][j]
/// (physical units), and c_N when `normal` is given (boundary points). Returns false when the fit
/// fails. M: quadratic (all operators) or linear (derivatives only; the Laplacian is zero).
template <int D, int M>
bool pointStencils(LocalFit<D, M>& fit, const std::vector<Vec<D>>& positions, std::span<const std::uint32_t> row,
                   const Vec<D>& centre, double h, const Vec<D>* normal, const std::array<double*, D + 1>& out,
                   double* neumannCoefficient, bool* usedQr, const std::array<double*, D>* linearOut,
                   char* linearOk, double weightLength = 1) {
    if (fit.factor(positions, row, centre, h) != FitStatus::ok) return false;
    *usedQr = fit.usedQr();
    if (linearOut) {
        *linearOk = fit.linearGradient(*linearOut, weightLength);
        if (*linearOk)
            for (double* g : *linearOut)
                for (std::size_t j = 0; j < row.size(); ++j)
                    g[j] /= h;
    }
    const std::size_t n = row.size();
    constexpr bool quadratic = M == quadraticSize<D>;
    constexpr int K = quadratic ? D + 1 : D;
    Eigen::Matrix<double, M, K> b = Eigen::Matrix<double, M, K>::Zero();
    for (int a = 0; a < D; ++a)
        b(1 + a, a) = 1;
    if constexpr (quadratic) b.col(D) = laplacianMoments<D>();
    std::array<double*, K> outK;
    for (int k = 0; k < K; ++k)
        outK[static_cast<std::size_t>(k)] = out[static_cast<std::size_t>(k)];
    Eigen::Matrix<double, K, K> gram;
    fit.solve(b, outK, normal ? &gram : nullptr);

    const double inverseH = 1 / h;
    for (int a = 0; a < D; ++a)
        for (std::size_t j = 0; j < n; ++j)
            out[static_cast<std::size_t>(a)][j] *= inverseH;
    if constexpr (quadratic) {
        const double inverseH2 = inverseH * inverseH;
        for (std::size_t j = 0; j < n; ++j)
            out[D][j] *= inverseH2;
        if (normal) {
            // Sherman-Morrison on the point's own factorisation: with e = b_∂n (scaled), the virtual
            // neighbour of weight 1 gives ĉ_N = eᵀM⁻¹b_Δ / (1 + eᵀM⁻¹e), and eᵀM⁻¹b are Gram entries.
            double eLap = 0, eE = 0;
            for (int a = 0; a < D; ++a) {
                eLap += (*normal)[a] * gram(a, D);
                for (int c = 0; c < D; ++c)
                    eE += (*normal)[a] * (*normal)[c] * gram(a, c);
            }
            *neumannCoefficient = eLap / (1 + eE) * inverseH;
        }
    } else {
        for (std::size_t j = 0; j < n; ++j)
            out[D][j] = 0;
        if (neumannCoefficient) *neumannCoefficient = 0;
    }
    return true;
}

/// Move i to the front of its list (it is there: |x_i - x_i| = 0 <= h_i). Returns false if absent.
bool selfFirst(std::uint32_t* begin, std::uint32_t* end, std::uint32_t i) {
    std::uint32_t* self = std::find(begin, end, i);
    if (self == end) return false;
    std::swap(*begin, *self);
    return true;
}

} // namespace

template <int D> Stencils<D>::Stencils(StencilSettings settings) : settings_(settings) {}

template <int D> void Stencils<D>::setLinearFitKinds(std::initializer_list<PointKind> kinds) {
    linearFitKinds_.fill(false);
    for (PointKind kind : kinds)
        linearFitKinds_.at(static_cast<std::size_t>(kind)) = true;
}

template <int D> void Stencils<D>::compute(const Cloud<D>& cloud, const NeighbourSearch<D>& search) {
    search.supports(cloud.h(), supports_);
    compute(cloud, search, supports_);
}

template <int D> void Stencils<D>::copySupports(const NeighbourLists& supports) {
    rows_.begin.assign(supports.offsets.begin(), supports.offsets.end() - 1);
    rows_.end.assign(supports.offsets.begin() + 1, supports.offsets.end());
    rows_.columns = supports.indices;
    bool allHaveSelf = true;
    forBlocks(supports.size(), [&](std::size_t begin, std::size_t end) {
        bool ok = true;
        for (std::size_t i = begin; i < end; ++i)
            ok &= selfFirst(rows_.columns.data() + rows_.begin[i], rows_.columns.data() + rows_.end[i],
                            static_cast<std::uint32_t>(i));
        if (!ok) {
#ifdef _OPENMP
#pragma omp atomic write
#endif
            allHaveSelf = false;
        }
    });
    if (!allHaveSelf) throw std::invalid_argument("Stencils::compute: a support list does not contain its own point");
}

template <int D>
void Stencils<D>::compute(const Cloud<D>& cloud, const NeighbourSearch<D>& search, const NeighbourLists& supports) {
    const std::size_t n = cloud.size();
    if (&search.positions() != &cloud.positions())
        throw std::invalid_argument(
            "Stencils::compute: the neighbour search indexes another positions vector than the cloud's");
    if (search.size() != n || supports.size() != n)
        throw std::invalid_argument("Stencils::compute: " + std::to_string(n) + " points, but the search holds " +
                                    std::to_string(search.size()) + " and the supports " +
                                    std::to_string(supports.size()) + " (rebuild the search after points change)");
    const auto& x = cloud.positions();
    const auto& h = cloud.h();
    for (std::size_t i = 0; i < n; ++i)
        if (!(h[i] > 0))
            throw std::invalid_argument("Stencils::compute: h of point " + std::to_string(i) + " is not positive");

    status_.assign(n, StencilStatus::quadratic);
    linearFit_.assign(n, 0);
    slot_.assign(n, -1);
    boundaryNormals_.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (isBoundary(cloud.kinds()[i]) && cloud.normals()[i].squaredNorm() > 0) {
            slot_[i] = static_cast<std::int32_t>(boundaryNormals_.size());
            boundaryNormals_.push_back(cloud.normals()[i].normalized());
        }
    neumannCoefficient_.assign(boundaryNormals_.size(), 0.0);

    copySupports(supports);
    for (auto& c : rows_.coefficients)
        c.resize(rows_.columns.size());

    // Pass 1, in parallel: the quadratic stencil on S_i; failures are collected per thread.
    constexpr int Q = quadraticSize<D>;
    std::vector<std::uint32_t> failed;
    std::size_t qr = 0;
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        LocalFit<D, Q> fit(settings_.weightCoeff, settings_.maxCondition);
        std::vector<std::uint32_t> localFailed;
        std::size_t localQr = 0;
        for (std::size_t i = begin; i < end; ++i) {
            std::array<double*, D + 1> out;
            for (int k = 0; k <= D; ++k)
                out[static_cast<std::size_t>(k)] =
                    rows_.coefficients[static_cast<std::size_t>(k)].data() + rows_.begin[i];
            std::array<double*, D> linearOut;
            for (int a = 0; a < D; ++a)
                linearOut[static_cast<std::size_t>(a)] =
                    rows_.coefficients[static_cast<std::size_t>(D + 1 + a)].data() + rows_.begin[i];
            const bool wantsLinear = linearFitKinds_[static_cast<std::size_t>(cloud.kinds()[i])];
            // A support of barely the basis size makes the fit an interpolation whose Laplacian row can be
            // nearly singular (an interior point with 6 neighbours in 2D made a dam-break projection matrix
            // singular to 1e-14): such points take the widened support of pass 2. There a support of exactly
            // the basis size takes the linear fallback (a drop of four points stuck at a wall, each with 6
            // widened neighbours, made another one exactly singular); asking minimumSupport there too
            // turned 20 points of the dam break's thin front linear and spoiled the column height.
            if (columns(i).size() < minimumSupport<D>) {
                localFailed.push_back(static_cast<std::uint32_t>(i));
                continue;
            }
            const std::int32_t s = slot_[i];
            bool usedQr = false;
            if (pointStencils<D, Q>(fit, x, columns(i), x[i], h[i],
                                    s < 0 ? nullptr : &boundaryNormals_[static_cast<std::size_t>(s)], out,
                                    s < 0 ? nullptr : &neumannCoefficient_[static_cast<std::size_t>(s)], &usedQr,
                                    wantsLinear ? &linearOut : nullptr, &linearFit_[i]))
                localQr += usedQr;
            else
                localFailed.push_back(static_cast<std::uint32_t>(i));
        }
#ifdef _OPENMP
#pragma omp critical(gfdmStencilsMerge)
#endif
        {
            failed.insert(failed.end(), localFailed.begin(), localFailed.end());
            qr += localQr;
        }
    });
    std::sort(failed.begin(), failed.end());

    // Pass 2, serial (few points): the fallback chain on the widened support.
    NeighbourLists extra; // the new rows of the failed points, in the order of `failed`
    std::array<std::vector<double>, nDerivedOperators + D> extraCoefficients;
    {
        LocalFit<D, Q> quadraticFit(settings_.weightCoeff, settings_.maxCondition);
        LocalFit<D, D + 1> linearFit(settings_.weightCoeff, settings_.maxCondition);
        // The linear fit's gradient keeps the point's own h in its weight on the widened support too: it needs
        // only D directions, which the neighbours within h give where a quadratic needs more.
        const double linearWeightLength = 1 / settings_.widenFactor;
        std::vector<std::uint32_t> row;
        for (std::uint32_t i : failed) {
            const double hw = settings_.widenFactor * h[i];
            search.within(x[i], hw, row);
            selfFirst(row.data(), row.data() + row.size(), i);
            const std::size_t start = extra.indices.size();
            for (auto& c : extraCoefficients)
                c.resize(start + row.size());
            std::array<double*, D + 1> out;
            for (int k = 0; k <= D; ++k)
                out[static_cast<std::size_t>(k)] = extraCoefficients[static_cast<std::size_t>(k)].data() + start;
            std::array<double*, D> linearOut;
            for (int a = 0; a < D; ++a)
                linearOut[static_cast<std::size_t>(a)] =
                    extraCoefficients[static_cast<std::size_t>(D + 1 + a)].data() + start;
            const auto* linear = linearFitKinds_[static_cast<std::size_t>(cloud.kinds()[i])] ? &linearOut : nullptr;
            linearFit_[i] = 0;
            const std::int32_t s = slot_[i];
            const Vec<D>* normal = s < 0 ? nullptr : &boundaryNormals_[static_cast<std::size_t>(s)];
            double* cN = s < 0 ? nullptr : &neumannCoefficient_[static_cast<std::size_t>(s)];
            bool usedQr = false;
            if (row.size() > static_cast<std::size_t>(Q) &&
                pointStencils<D, Q>(quadraticFit, x, row, x[i], hw, normal, out, cN, &usedQr, linear, &linearFit_[i],
                                    linearWeightLength)) {
                status_[i] = StencilStatus::widened;
            } else if (pointStencils<D, D + 1>(linearFit, x, row, x[i], hw, normal, out, cN, &usedQr, linear,
                                               &linearFit_[i], linearWeightLength)) {
                status_[i] = StencilStatus::linear;
            } else {
                linearFit_[i] = 0;
                status_[i] = StencilStatus::isolated;
                usedQr = false;
                row.assign(1, i);
                for (auto& c : extraCoefficients)
                    c.resize(start + 1);
                for (auto& c : extraCoefficients)
                    c[start] = 0;
                if (cN) *cN = 0;
            }
            qr += usedQr;
            extra.indices.insert(extra.indices.end(), row.begin(), row.end());
            extra.offsets.push_back(extra.indices.size());
        }
    }

    // Pass 3: the new rows go after the others and the failed points' rows point there (their first-pass
    // rows stay behind, unused). Rebuilding the whole CSR instead copied every coefficient array each step,
    // 1.8 % of a 3D dam break.
    if (!failed.empty()) {
        const std::size_t tail = rows_.columns.size();
        rows_.columns.insert(rows_.columns.end(), extra.indices.begin(), extra.indices.end());
        for (std::size_t k = 0; k < rows_.coefficients.size(); ++k)
            rows_.coefficients[k].insert(rows_.coefficients[k].end(), extraCoefficients[k].begin(),
                                         extraCoefficients[k].end());
        for (std::size_t f = 0; f < failed.size(); ++f) {
            rows_.begin[failed[f]] = tail + extra.offsets[f];
            rows_.end[failed[f]] = tail + extra.offsets[f + 1];
        }
    }

    fillBoundaryStencils();

    report_ = StencilReport{};
    report_.points = n;
    report_.qr = qr;
    for (StencilStatus s : status_) {
        report_.widened += s == StencilStatus::widened;
        report_.linear += s == StencilStatus::linear;
        report_.isolated += s == StencilStatus::isolated;
    }
    // Too few neighbours everywhere is a cloud/h mismatch (h too small for the spacing), not a local
    // defect: no operator could be built, so stop with what to change.
    if (spacingCheck_ && n > 0 && report_.linear + report_.isolated == n)
        throw RuntimeError("gfdm: none of the " + std::to_string(n) + " points has the " +
                           std::to_string(D == 2 ? 6 : 10) + " neighbours a quadratic stencil needs within " +
                           std::to_string(settings_.widenFactor) +
                           " h: h is too small for the point spacing (pointCloudDict spacingRatio is spacing / h, "
                           "about 0.37)");
    if (fallbackWarnings_ && report_.linear + report_.isolated > 0) {
        std::ostringstream message;
        message << "gfdm: of " << n << " points, " << report_.linear << " have linear (gradient-only) stencils and "
                << report_.isolated << " are isolated (no stencil): no quadratic stencil within "
                << settings_.widenFactor << " h";
        Log::warning(message.str());
    }
}

template <int D> void Stencils<D>::fillBoundaryStencils() {
    const std::size_t n = size();
    boundaryOffsets_.assign(1, 0);
    for (std::size_t i = 0; i < n; ++i)
        if (slot_[i] >= 0)
            boundaryOffsets_.push_back(boundaryOffsets_.back() + (rows_.end[i] - rows_.begin[i]));
    normalDerivative_.resize(boundaryOffsets_.back());
    neumannLaplacian_.resize(boundaryOffsets_.back());
    for (std::size_t i = 0; i < n; ++i) {
        if (slot_[i] < 0) continue;
        const auto s = static_cast<std::size_t>(slot_[i]);
        const Vec<D>& nrm = boundaryNormals_[s];
        const double cN = neumannCoefficient_[s];
        const std::size_t row = rows_.begin[i], count = rows_.end[i] - rows_.begin[i],
                          out = boundaryOffsets_[s];
        for (std::size_t k = 0; k < count; ++k) {
            double dn = 0;
            for (int a = 0; a < D; ++a)
                dn += nrm[a] * rows_.coefficients[static_cast<std::size_t>(a)][row + k];
            normalDerivative_[out + k] = dn;
            // L^N = L - c_N ∂n (zero with the Laplacian when the point has none: then c_N = 0 too).
            neumannLaplacian_[out + k] = rows_.coefficients[D][row + k] - cN * dn;
        }
    }
}

template <int D> std::span<const double> Stencils<D>::coefficients(Operator op, std::size_t i) const {
    const std::size_t count = rows_.end[i] - rows_.begin[i];
    switch (op) {
    case Operator::dx:
    case Operator::dy:
    case Operator::dz: {
        const int axis = op == Operator::dx ? 0 : op == Operator::dy ? 1 : 2;
        if (axis >= D) throw std::invalid_argument("Stencils: dz in a 2D case");
        return {rows_.coefficients[static_cast<std::size_t>(axis)].data() + rows_.begin[i], count};
    }
    case Operator::laplacian:
        return {rows_.coefficients[D].data() + rows_.begin[i], count};
    case Operator::normalDerivative:
    case Operator::neumannLaplacian: {
        if (slot_[i] < 0) return {};
        const auto& source = op == Operator::normalDerivative ? normalDerivative_ : neumannLaplacian_;
        return {source.data() + boundaryOffsets_[static_cast<std::size_t>(slot_[i])], count};
    }
    }
    return {};
}

// ---------------------------------------------------------------------------------------------
// Explicit sweeps and matrix rows

template <int D> void Stencils<D>::apply(Operator op, std::span<const double> field, std::span<double> out) const {
    const std::size_t n = size();
    if (field.size() != n || out.size() != n)
        throw std::invalid_argument("Stencils::apply: fields of " + std::to_string(field.size()) + " and " +
                                    std::to_string(out.size()) + " values for " + std::to_string(n) + " points");
    if (op == Operator::dz && D < 3) throw std::invalid_argument("Stencils: dz in a 2D case");
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            const std::span<const double> c = coefficients(op, i);
            const std::span<const std::uint32_t> cols = columns(i);
            double sum = 0;
            for (std::size_t k = 0; k < c.size(); ++k)
                sum += c[k] * field[cols[k]];
            out[i] = sum;
        }
    });
}

template <int D> std::vector<double> Stencils<D>::apply(Operator op, std::span<const double> field) const {
    std::vector<double> out(size());
    apply(op, field, out);
    return out;
}

template <int D> std::vector<Vec<D>> Stencils<D>::gradient(std::span<const double> field) const {
    const std::size_t n = size();
    if (field.size() != n) throw std::invalid_argument("Stencils::gradient: field size differs from the cloud's");
    std::vector<Vec<D>> out(n);
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i)
            out[i] = quadraticGradient(i, field);
    });
    return out;
}

template <int D> std::vector<Vec<D>> Stencils<D>::gradientPreferringLinearFit(std::span<const double> field) const {
    const std::size_t n = size();
    if (field.size() != n)
        throw std::invalid_argument("Stencils::gradientPreferringLinearFit: field size differs from the cloud's");
    std::vector<Vec<D>> out(n);
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            out[i] = linearFit_[i] ? linearFitGradient(i, field) : quadraticGradient(i, field);
        }
    });
    return out;
}

template <int D>
std::vector<Eigen::Matrix<double, D, D>> Stencils<D>::gradient(const std::vector<Vec<D>>& field) const {
    const std::size_t n = size();
    if (field.size() != n) throw std::invalid_argument("Stencils::gradient: field size differs from the cloud's");
    std::vector<Eigen::Matrix<double, D, D>> out(n);
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            Eigen::Matrix<double, D, D> g = Eigen::Matrix<double, D, D>::Zero();
            for (std::size_t k = rows_.begin[i]; k < rows_.end[i]; ++k) {
                const Vec<D>& u = field[rows_.columns[k]];
                for (int b = 0; b < D; ++b)
                    g.col(b) += rows_.coefficients[static_cast<std::size_t>(b)][k] * u;
            }
            out[i] = g;
        }
    });
    return out;
}

template <int D> std::vector<double> Stencils<D>::divergence(const std::vector<Vec<D>>& field) const {
    const std::size_t n = size();
    if (field.size() != n) throw std::invalid_argument("Stencils::divergence: field size differs from the cloud's");
    std::vector<double> out(n);
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            double div = 0;
            for (std::size_t k = rows_.begin[i]; k < rows_.end[i]; ++k) {
                const Vec<D>& u = field[rows_.columns[k]];
                for (int a = 0; a < D; ++a)
                    div += rows_.coefficients[static_cast<std::size_t>(a)][k] * u[a];
            }
            out[i] = div;
        }
    });
    return out;
}

template <int D> std::vector<double> Stencils<D>::laplacian(std::span<const double> field) const {
    return apply(Operator::laplacian, field);
}

template <int D> std::vector<Vec<D>> Stencils<D>::laplacian(const std::vector<Vec<D>>& field) const {
    const std::size_t n = size();
    if (field.size() != n) throw std::invalid_argument("Stencils::laplacian: field size differs from the cloud's");
    std::vector<Vec<D>> out(n);
    forBlocks(n, [&](std::size_t begin, std::size_t end) {
        for (std::size_t i = begin; i < end; ++i) {
            Vec<D> l = Vec<D>::Zero();
            for (std::size_t k = rows_.begin[i]; k < rows_.end[i]; ++k)
                l += rows_.coefficients[D][k] * field[rows_.columns[k]];
            out[i] = l;
        }
    });
    return out;
}

template <int D>
double Stencils<D>::laplacianRow(std::size_t i, double alpha, double beta, double f, const Condition& condition,
                                 std::span<double> values) const {
    const std::size_t count = rows_.end[i] - rows_.begin[i];
    if (values.size() != count)
        throw std::invalid_argument("Stencils::laplacianRow: " + std::to_string(values.size()) +
                                    " values for a row of " + std::to_string(count) + " columns");
    auto need = [&](bool ok, const char* what) {
        if (!ok)
            throw RuntimeError("gfdm: point " + std::to_string(i) + " (stencil " + toString(status_[i]) + ") has no " +
                               what + " for its " + (condition.type == Condition::Type::pde ? "PDE" : "boundary") +
                               " row; give it a Dirichlet condition");
    };
    auto set = [&](std::span<const double> c, double scale) {
        for (std::size_t k = 0; k < count; ++k)
            values[k] = scale * c[k];
    };

    Condition::Type type = condition.type;
    double a = condition.a, b = condition.b, g = condition.value;
    if (type == Condition::Type::robin && b == 0) { // a φ = g
        type = Condition::Type::dirichlet;
        g /= a;
    }
    switch (type) {
    case Condition::Type::pde:
        need(hasLaplacian(i), "Laplacian");
        set(coefficients(Operator::laplacian, i), beta);
        values[0] += alpha; // columns(i)[0] == i
        return f;
    case Condition::Type::dirichlet:
        std::fill(values.begin(), values.end(), 0.0);
        values[0] = 1;
        return g;
    case Condition::Type::neumann:
    case Condition::Type::robin:
        need(hasBoundaryStencils(i), "normal (boundary stencil)");
        if (type == Condition::Type::neumann) a = 0, b = 1;
        if (settings_.neumann == NeumannTreatment::rowReplacement) {
            set(coefficients(Operator::normalDerivative, i), b);
            values[0] += a;
            return g;
        }
        need(hasLaplacian(i), "Laplacian");
        {
            // Δφ_i ≈ Σ L^N φ + c_N ∂nφ_i with ∂nφ_i = (g - a φ_i)/b.
            const double cN = neumannCoefficient(i);
            set(coefficients(Operator::neumannLaplacian, i), beta);
            values[0] += alpha - beta * cN * a / b;
            return f - beta * cN * g / b;
        }
    }
    return f;
}

template class Stencils<2>;
template class Stencils<3>;

} // namespace conflux
