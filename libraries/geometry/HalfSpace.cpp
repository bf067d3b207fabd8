// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Patches.hpp"
#include "geometry/Primitives.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace conflux {

template <int D> HalfSpace<D>::HalfSpace(const Vec<D>& point, const Vec<D>& normal) : point_(point) {
    if (!point.allFinite()) throw std::invalid_argument("a finite point");
    const double length = normal.norm();
    if (!(length > 0) || !std::isfinite(length)) throw std::invalid_argument("a non-zero finite normal");
    normal_ = normal / length;
}

template <int D> double HalfSpace<D>::signedDistance(const Vec<D>& x) const {
    return (x - point_).dot(normal_);
}

template <int D> Vec<D> HalfSpace<D>::closestPoint(const Vec<D>& x) const {
    return x - signedDistance(x) * normal_;
}

template <int D> AxisBox<D> HalfSpace<D>::bounds() const {
    // With a normal along axis k the inside ends at the plane in that component; any other
    // orientation is unbounded in every component.
    AxisBox<D> b = AxisBox<D>::everything();
    if ((normal_.array() != 0).count() != 1) return b;
    Eigen::Index k = 0;
    normal_.cwiseAbs().maxCoeff(&k);
    if (normal_[k] > 0)
        b.max[k] = point_[k];
    else
        b.min[k] = point_[k];
    return b;
}

namespace {

/// The part of the line p + s t inside the box, as [lo, hi] in s; lo >= hi when it misses.
std::pair<double, double> clipLine(const Vec<2>& p, const Vec<2>& t, const AxisBox<2>& box) {
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 2; ++i) {
        if (t[i] == 0) {
            if (p[i] < box.min[i] || p[i] > box.max[i]) return {0, 0};
            continue;
        }
        double s0 = (box.min[i] - p[i]) / t[i], s1 = (box.max[i] - p[i]) / t[i];
        if (s0 > s1) std::swap(s0, s1);
        lo = std::max(lo, s0);
        hi = std::min(hi, s1);
    }
    return {lo, hi};
}

/// The convex polygon where the plane (x - p).n = 0 cuts the box, counter-clockwise about n;
/// fewer than 3 vertices when it misses the box or only touches it.
std::vector<Vec<3>> clipPlane(const Vec<3>& p, const Vec<3>& n, const AxisBox<3>& box) {
    auto vertex = [&box](int bits) {
        Vec<3> v;
        for (int i = 0; i < 3; ++i)
            v[i] = (bits >> i & 1) ? box.max[i] : box.min[i];
        return v;
    };
    const double tolerance = 1e-12 * (box.max - box.min).norm();
    std::vector<Vec<3>> cut;
    auto add = [&cut, tolerance](const Vec<3>& x) {
        // A plane through a box vertex meets three edges there: keep the vertex once.
        for (const Vec<3>& y : cut)
            if ((x - y).norm() <= tolerance) return;
        cut.push_back(x);
    };
    for (int k = 0; k < 3; ++k)
        for (int bits = 0; bits < 8; ++bits) {
            if (bits >> k & 1) continue;
            const Vec<3> a = vertex(bits), b = vertex(bits | 1 << k);
            const double da = (a - p).dot(n), db = (b - p).dot(n);
            if (da == 0) add(a);
            if (db == 0) add(b);
            if ((da < 0 && db > 0) || (da > 0 && db < 0)) add(a + da / (da - db) * (b - a));
        }
    if (cut.size() < 3) return cut;
    Vec<3> centre = Vec<3>::Zero();
    for (const Vec<3>& x : cut)
        centre += x;
    centre /= static_cast<double>(cut.size());
    Eigen::Index least = 0;
    n.cwiseAbs().minCoeff(&least);
    const Vec<3> u = n.cross(Vec<3>::Unit(least)).normalized();
    const Vec<3> v = n.cross(u);
    auto angle = [&](const Vec<3>& x) { return std::atan2((x - centre).dot(v), (x - centre).dot(u)); };
    std::sort(cut.begin(), cut.end(), [&](const Vec<3>& a, const Vec<3>& b) { return angle(a) < angle(b); });
    return cut;
}

} // namespace

template <int D>
void HalfSpace<D>::boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const {
    // An unbounded plane cannot be discretised; the generator clips it to the region it fills.
    if (!within.finite() || within.empty()) return;
    const Vec<D> n = (flipped ? -1.0 : 1.0) * normal_;
    if constexpr (D == 2) {
        const Vec<2> t(-normal_.y(), normal_.x()); // counter-clockwise along the boundary
        const auto [lo, hi] = clipLine(point_, t, within);
        if (!(lo < hi)) return;
        out.curves.push_back(segment<2>(point_ + lo * t, point_ + hi * t, n));
    } else {
        std::vector<Vec<3>> cut = clipPlane(point_, n, within);
        if (cut.size() < 3) return;
        const Vec<3> centre = 0.5 * (within.min + within.max);
        auto patch = std::make_shared<ConvexPolygonPatch>(std::move(cut), n, centre);
        if (patch->area() > 0) out.patches.push_back(std::move(patch));
    }
}

template class HalfSpace<2>;
template class HalfSpace<3>;

} // namespace conflux
