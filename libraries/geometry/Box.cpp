// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Patches.hpp"
#include "geometry/Primitives.hpp"

#include <stdexcept>

namespace conflux {

template <int D> Box<D>::Box(const Vec<D>& min, const Vec<D>& max) : min_(min), max_(max) {
    if (!min.allFinite() || !max.allFinite()) throw std::invalid_argument("finite min and max");
    if (!(max.array() > min.array()).all()) throw std::invalid_argument("max greater than min in every component");
}

template <int D> Vec<D> Box<D>::faceDistances(const Vec<D>& x) const {
    return (min_ - x).cwiseMax(x - max_);
}

template <int D> double Box<D>::signedDistance(const Vec<D>& x) const {
    // Outside, the distance to the clamped point (exact at edges and corners too); inside, the
    // distance to the nearest face.
    const Vec<D> q = faceDistances(x);
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

template <int D> Vec<D> Box<D>::closestPoint(const Vec<D>& x) const {
    Eigen::Index k = 0;
    if (faceDistances(x).maxCoeff(&k) >= 0) return x.cwiseMax(min_).cwiseMin(max_);
    Vec<D> y = x;
    y[k] = (max_[k] - x[k] <= x[k] - min_[k]) ? max_[k] : min_[k];
    return y;
}

template <int D> Vec<D> Box<D>::normal(const Vec<D>& x) const {
    Eigen::Index k = 0;
    faceDistances(x).maxCoeff(&k);
    Vec<D> n = Vec<D>::Zero();
    n[k] = (x[k] - max_[k] >= min_[k] - x[k]) ? 1.0 : -1.0;
    return n;
}

template <int D> void Box<D>::boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const {
    const double sign = flipped ? -1.0 : 1.0;
    // Vertex with bit i of `bits` choosing max (1) or min (0) in component i.
    auto vertex = [this](int bits) {
        Vec<D> v;
        for (int i = 0; i < D; ++i)
            v[i] = (bits >> i & 1) ? max_[i] : min_[i];
        return v;
    };
    for (int bits = 0; bits < (1 << D); ++bits)
        if (within.contains(vertex(bits))) out.corners.push_back(vertex(bits));

    if constexpr (D == 2) {
        // Counter-clockwise, so each edge's outward normal is its direction turned clockwise.
        const Vec<2> v[4] = {vertex(0), vertex(1), vertex(3), vertex(2)};
        for (int i = 0; i < 4; ++i) {
            const Vec<2> e = v[(i + 1) % 4] - v[i];
            out.curves.push_back(segment<2>(v[i], v[(i + 1) % 4], sign * Vec<2>(e.y(), -e.x()).normalized()));
        }
    } else {
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            // The 4 edges along axis k, one per min/max choice of the two other axes.
            for (int choice = 0; choice < 4; ++choice) {
                const int bits = ((choice & 1) << i) | ((choice >> 1 & 1) << j);
                out.curves.push_back(segment<3>(vertex(bits), vertex(bits | 1 << k), Vec<3>::Zero()));
            }
            // The 2 faces normal to axis k.
            Vec<3> u = Vec<3>::Zero(), v = Vec<3>::Zero();
            u[i] = max_[i] - min_[i];
            v[j] = max_[j] - min_[j];
            for (int side = 0; side < 2; ++side) {
                Vec<3> origin = min_;
                origin[k] = side ? max_[k] : min_[k];
                const Vec<3> n = sign * (side ? 1.0 : -1.0) * Vec<3>::Unit(k);
                out.patches.push_back(std::make_shared<RectanglePatch>(origin, u, v, n));
            }
        }
    }
}

template class Box<2>;
template class Box<3>;

} // namespace conflux
