// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Patches.hpp"
#include "geometry/Primitives.hpp"

#include <cmath>
#include <stdexcept>

namespace conflux {

template <int D> Sphere<D>::Sphere(const Vec<D>& centre, double radius) : centre_(centre), radius_(radius) {
    if (!centre.allFinite()) throw std::invalid_argument("a finite centre");
    if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("a finite radius > 0");
}

template <int D> Vec<D> Sphere<D>::direction(const Vec<D>& x) const {
    const Vec<D> d = x - centre_;
    const double r = d.norm();
    // Every boundary point is nearest from the centre; take a fixed one so results are reproducible.
    return r > 0 ? Vec<D>(d / r) : Vec<D>::Unit(0);
}

template <int D> double Sphere<D>::signedDistance(const Vec<D>& x) const {
    return (x - centre_).norm() - radius_;
}

template <int D> Vec<D> Sphere<D>::closestPoint(const Vec<D>& x) const {
    return centre_ + radius_ * direction(x);
}

template <int D> Vec<D> Sphere<D>::normal(const Vec<D>& x) const {
    return direction(x);
}

template <int D> Mat<D> Sphere<D>::curvature(const Vec<D>& x) const {
    const Vec<D> n = direction(x);
    return (Mat<D>::Identity() - n * n.transpose()) / radius_;
}

template <int D> AxisBox<D> Sphere<D>::bounds() const {
    return {centre_.array() - radius_, centre_.array() + radius_};
}

template <int D> void Sphere<D>::boundaryPieces(const AxisBox<D>&, bool flipped, BoundaryPieces<D>& out) const {
    const double sign = flipped ? -1.0 : 1.0;
    if constexpr (D == 2)
        out.curves.push_back(circle<2>(centre_, radius_, Vec<2>::UnitX(), Vec<2>::UnitY(), sign));
    else
        out.patches.push_back(std::make_shared<SpherePatch>(centre_, radius_, sign));
}

template class Sphere<2>;
template class Sphere<3>;

} // namespace conflux
