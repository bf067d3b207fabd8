// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Patches.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace conflux {

template <int D> BoundaryCurve<D> segment(const Vec<D>& a, const Vec<D>& b, const Vec<D>& normal) {
    BoundaryCurve<D> c;
    c.point = [a, b](double t) -> Vec<D> { return a + t * (b - a); };
    c.normal = [normal](double) -> Vec<D> { return normal; };
    c.closed = false;
    return c;
}

template <int D>
BoundaryCurve<D> circle(const Vec<D>& centre, double radius, const Vec<D>& u, const Vec<D>& v, double normalSign) {
    BoundaryCurve<D> c;
    c.point = [=](double t) -> Vec<D> {
        const double angle = 2 * std::numbers::pi * t;
        return centre + radius * (std::cos(angle) * u + std::sin(angle) * v);
    };
    c.normal = [=](double t) -> Vec<D> {
        const double angle = 2 * std::numbers::pi * t;
        return normalSign * (std::cos(angle) * u + std::sin(angle) * v);
    };
    c.closed = true;
    return c;
}

template BoundaryCurve<2> segment<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&);
template BoundaryCurve<3> segment<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&);
template BoundaryCurve<2> circle<2>(const Vec<2>&, double, const Vec<2>&, const Vec<2>&, double);
template BoundaryCurve<3> circle<3>(const Vec<3>&, double, const Vec<3>&, const Vec<3>&, double);

// ---- RectanglePatch --------------------------------------------------------------------------

RectanglePatch::RectanglePatch(const Vec<3>& origin, const Vec<3>& u, const Vec<3>& v, const Vec<3>& normal)
    : origin_(origin), u_(u), v_(v), normal_(normal) {}

Vec<3> RectanglePatch::project(const Vec<3>& x) const {
    // u and v are orthogonal and span the plane, so clamping the two coordinates separately is the
    // exact nearest point; the normal component drops out of both dot products.
    const Vec<3> d = x - origin_;
    const double a = std::clamp(d.dot(u_) / u_.squaredNorm(), 0.0, 1.0);
    const double b = std::clamp(d.dot(v_) / v_.squaredNorm(), 0.0, 1.0);
    return origin_ + a * u_ + b * v_;
}

// ---- DiskPatch -------------------------------------------------------------------------------

DiskPatch::DiskPatch(const Vec<3>& centre, const Vec<3>& normal, double radius)
    : centre_(centre), normal_(normal), radius_(radius) {}

Vec<3> DiskPatch::project(const Vec<3>& x) const {
    Vec<3> q = x - centre_;
    q -= q.dot(normal_) * normal_;
    const double r = q.norm();
    if (r > radius_) q *= radius_ / r;
    return centre_ + q;
}

double DiskPatch::area() const {
    return std::numbers::pi * radius_ * radius_;
}

// ---- ConvexPolygonPatch ----------------------------------------------------------------------

ConvexPolygonPatch::ConvexPolygonPatch(std::vector<Vec<3>> vertices, const Vec<3>& normal, const Vec<3>& seedNear)
    : vertices_(std::move(vertices)), normal_(normal), area_(0) {
    CONFLUX_ASSERT(vertices_.size() >= 3);
    for (std::size_t i = 1; i + 1 < vertices_.size(); ++i)
        area_ += 0.5 * (vertices_[i] - vertices_[0]).cross(vertices_[i + 1] - vertices_[0]).dot(normal_);
    seed_ = project(seedNear);
}

Vec<3> ConvexPolygonPatch::project(const Vec<3>& x) const {
    // Nearest point of a convex planar polygon: the projection onto the plane when it falls inside
    // (left of every edge, seen along the normal), otherwise the nearest point of the rim.
    const Vec<3> p = x - (x - vertices_[0]).dot(normal_) * normal_;
    const std::size_t n = vertices_.size();
    bool inside = true;
    for (std::size_t i = 0; i < n && inside; ++i) {
        const Vec<3>& a = vertices_[i];
        const Vec<3>& b = vertices_[(i + 1) % n];
        inside = (b - a).cross(p - a).dot(normal_) >= 0;
    }
    if (inside) return p;
    Vec<3> best = vertices_[0];
    double bestDistance = (p - best).squaredNorm();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec<3>& a = vertices_[i];
        const Vec<3> e = vertices_[(i + 1) % n] - a;
        const double t = std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
        const Vec<3> q = a + t * e;
        const double d = (p - q).squaredNorm();
        if (d < bestDistance) {
            bestDistance = d;
            best = q;
        }
    }
    return best;
}

// ---- SpherePatch -----------------------------------------------------------------------------

SpherePatch::SpherePatch(const Vec<3>& centre, double radius, double normalSign)
    : centre_(centre), radius_(radius), normalSign_(normalSign) {}

Vec<3> SpherePatch::direction(const Vec<3>& x) const {
    const Vec<3> d = x - centre_;
    const double r = d.norm();
    // Every direction is nearest from the centre; take a fixed one so results are reproducible.
    return r > 0 ? Vec<3>(d / r) : Vec<3>::UnitX();
}

Vec<3> SpherePatch::project(const Vec<3>& x) const {
    return centre_ + radius_ * direction(x);
}

Vec<3> SpherePatch::normal(const Vec<3>& x) const {
    return normalSign_ * direction(x);
}

Vec<3> SpherePatch::seed() const {
    return centre_ + radius_ * Vec<3>::UnitX();
}

double SpherePatch::area() const {
    return 4 * std::numbers::pi * radius_ * radius_;
}

// ---- CylinderSidePatch -----------------------------------------------------------------------

CylinderSidePatch::CylinderSidePatch(const Vec<3>& point1, const Vec<3>& axis, double length, double radius,
                                     const Vec<3>& u, double normalSign)
    : point1_(point1), axis_(axis), length_(length), radius_(radius), u_(u), normalSign_(normalSign) {}

Vec<3> CylinderSidePatch::radialDirection(const Vec<3>& x) const {
    Vec<3> d = x - point1_;
    d -= d.dot(axis_) * axis_;
    const double r = d.norm();
    return r > 0 ? Vec<3>(d / r) : u_;
}

Vec<3> CylinderSidePatch::project(const Vec<3>& x) const {
    const double h = std::clamp((x - point1_).dot(axis_), 0.0, length_);
    return point1_ + h * axis_ + radius_ * radialDirection(x);
}

Vec<3> CylinderSidePatch::normal(const Vec<3>& x) const {
    return normalSign_ * radialDirection(x);
}

double CylinderSidePatch::area() const {
    return 2 * std::numbers::pi * radius_ * length_;
}

} // namespace conflux
