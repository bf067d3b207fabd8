// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Primitives.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace conflux {

template <int D>
Csg<D>::Csg(std::vector<Operand> operands, Combine combine, bool subtractRest, std::size_t minOperands)
    : operands_(std::move(operands)), combine_(combine), subtractRest_(subtractRest) {
    if (operands_.size() < minOperands)
        throw std::invalid_argument("at least " + std::to_string(minOperands) +
                                    (minOperands == 1 ? " shape" : " shapes") +
                                    (subtractRest ? " (the first minus the others)" : ""));
    double scale = 0;
    for (const Operand& s : operands_) {
        if (!s) throw std::invalid_argument("non-null shapes");
        // An open surface has no inside, so min/max over signed distances means nothing for it.
        if (s->open()) throw std::invalid_argument("closed shapes (" + s->openReason() + ": an open surface can only be a two-sided wall)");
        const AxisBox<D> b = s->bounds();
        if (b.finite() && !b.empty()) scale = std::max(scale, (b.max - b.min).norm());
    }
    // Unbounded operands alone (half-spaces) have no size of their own: use the unit of length.
    tolerance_ = 1e-9 * (scale > 0 ? scale : 1.0);
}

template <int D> double Csg<D>::value(std::size_t i, const Vec<D>& x, bool bound) const {
    const double d = bound ? operands_[i]->signedDistanceBound(x) : operands_[i]->signedDistance(x);
    return subtracted(i) ? -d : d;
}

template <int D> std::size_t Csg<D>::active(const Vec<D>& x) const {
    std::size_t best = 0;
    double bestValue = value(0, x);
    for (std::size_t i = 1; i < operands_.size(); ++i) {
        const double v = value(i, x);
        if (combine_ == Combine::min ? v < bestValue : v > bestValue) {
            best = i;
            bestValue = v;
        }
    }
    return best;
}

template <int D> double Csg<D>::signedDistance(const Vec<D>& x) const {
    return value(active(x), x);
}

template <int D> double Csg<D>::signedDistanceBound(const Vec<D>& x) const {
    double best = value(0, x, true);
    for (std::size_t i = 1; i < operands_.size(); ++i) {
        const double v = value(i, x, true);
        if (combine_ == Combine::min ? v < best : v > best) best = v;
    }
    return best;
}

template <int D> Vec<D> Csg<D>::closestPoint(const Vec<D>& x) const {
    struct Candidate {
        Vec<D> point;
        double residual; ///< |signedDistance|: 0 on the composite boundary
        double distance; ///< from x
    };
    auto candidate = [&](const Vec<D>& y) { return Candidate{y, std::abs(signedDistance(y)), (y - x).norm()}; };
    // On the boundary beats off it; then the nearer, or the one closer to the boundary.
    auto better = [this](const Candidate& a, const Candidate& b) {
        const bool aOn = a.residual <= tolerance_, bOn = b.residual <= tolerance_;
        if (aOn != bOn) return aOn;
        return aOn ? a.distance < b.distance : a.residual < b.residual;
    };

    // The composite boundary is made of pieces of the operands' boundaries, so the nearest operand
    // boundary point that survives on the composite boundary is the answer in all usual cases.
    Candidate best = candidate(operands_[0]->closestPoint(x));
    for (std::size_t i = 1; i < operands_.size(); ++i)
        if (const Candidate c = candidate(operands_[i]->closestPoint(x)); better(c, best)) best = c;
    if (best.residual <= tolerance_) return best.point;

    // Every operand's nearest point is hidden by another operand (x near a crossing of two operand
    // boundaries, or deep in an overlap). Near a crossing, projecting alternately onto whichever
    // operand hides the current point converges to the crossing, the nearest point there.
    // The iterations go on below the tolerance, to rounding level, while they make progress.
    const double polished = 1e-6 * tolerance_;
    Vec<D> y = best.point;
    Candidate projected = best;
    for (int iteration = 0; iteration < 100 && projected.residual > polished; ++iteration) {
        y = operands_[active(y)]->closestPoint(y);
        const Candidate c = candidate(y);
        if (!(c.residual < projected.residual)) break; // cycling (a symmetric configuration) or converged
        projected = c;
    }
    if (better(projected, best)) best = projected;

    // Symmetric configurations can make the projections cycle: also march from x along the normal
    // by steps of |signedDistance|, which is a lower bound on the distance to the boundary, so the
    // march reaches the boundary without crossing it.
    const Vec<D> direction = (signedDistance(x) < 0 ? 1.0 : -1.0) * normal(x);
    y = x;
    for (int step = 0; step < 200; ++step) {
        const double d = std::abs(signedDistance(y));
        if (d <= polished) break;
        y += d * direction;
    }
    if (const Candidate c = candidate(y); better(c, best)) best = c;
    return best.point;
}

template <int D> Vec<D> Csg<D>::normal(const Vec<D>& x) const {
    const std::size_t i = active(x);
    const Vec<D> n = operands_[i]->normal(x);
    return subtracted(i) ? Vec<D>(-n) : n;
}

template <int D> Mat<D> Csg<D>::curvature(const Vec<D>& x) const {
    const std::size_t i = active(x);
    const Mat<D> s = operands_[i]->curvature(x);
    return subtracted(i) ? Mat<D>(-s) : s;
}

template <int D> void Csg<D>::boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const {
    // The composite boundary of a max-combination lies within its bounds, so unbounded operands
    // need only be clipped to them.
    const AxisBox<D> region = combine_ == Combine::max ? within.intersect(this->bounds()) : within;
    for (std::size_t i = 0; i < operands_.size(); ++i)
        operands_[i]->boundaryPieces(region, flipped != subtracted(i), out);
}

template <int D>
Union<D>::Union(std::vector<typename Csg<D>::Operand> operands)
    : Csg<D>(std::move(operands), Csg<D>::Combine::min, false, 1) {}

template <int D> AxisBox<D> Union<D>::bounds() const {
    AxisBox<D> b;
    for (const auto& s : this->operands())
        b = b.unite(s->bounds());
    return b;
}

template <int D>
Intersection<D>::Intersection(std::vector<typename Csg<D>::Operand> operands)
    : Csg<D>(std::move(operands), Csg<D>::Combine::max, false, 1) {}

template <int D> AxisBox<D> Intersection<D>::bounds() const {
    AxisBox<D> b = AxisBox<D>::everything();
    for (const auto& s : this->operands())
        b = b.intersect(s->bounds());
    return b;
}

template <int D>
Difference<D>::Difference(std::vector<typename Csg<D>::Operand> operands)
    : Csg<D>(std::move(operands), Csg<D>::Combine::max, true, 2) {}

template <int D> AxisBox<D> Difference<D>::bounds() const {
    return this->operands().front()->bounds();
}

template class Csg<2>;
template class Csg<3>;
template class Union<2>;
template class Union<3>;
template class Intersection<2>;
template class Intersection<3>;
template class Difference<2>;
template class Difference<3>;

} // namespace conflux
