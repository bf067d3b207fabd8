// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Patches.hpp"
#include "geometry/Primitives.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace conflux {

Cylinder::Cylinder(const Vec<3>& point1, const Vec<3>& point2, double radius)
    : point1_(point1), point2_(point2), radius_(radius) {
    if (!point1.allFinite() || !point2.allFinite()) throw std::invalid_argument("finite point1 and point2");
    if (!(radius > 0) || !std::isfinite(radius)) throw std::invalid_argument("a finite radius > 0");
    length_ = (point2 - point1).norm();
    if (!(length_ > 0)) throw std::invalid_argument("point2 different from point1");
    axis_ = (point2 - point1) / length_;
    // Cross with the coordinate axis least aligned with the cylinder's, for a well-conditioned u.
    Eigen::Index least = 0;
    axis_.cwiseAbs().minCoeff(&least);
    u_ = axis_.cross(Vec<3>::Unit(least)).normalized();
    v_ = axis_.cross(u_);
}

Cylinder::Local Cylinder::local(const Vec<3>& x) const {
    const Vec<3> d = x - point1_;
    const double axial = d.dot(axis_);
    const Vec<3> radial = d - axial * axis_;
    return {axial, radial, radial.norm()};
}

Vec<3> Cylinder::radialDirection(const Local& l) const {
    return l.rho > 0 ? Vec<3>(l.radial / l.rho) : u_;
}

double Cylinder::signedDistance(const Vec<3>& x) const {
    // The exact SDF of the rectangle [0, r] x [0, L] in the (radial, axial) half-plane.
    const Local l = local(x);
    const double dr = l.rho - radius_;
    const double da = std::max(-l.axial, l.axial - length_);
    return std::hypot(std::max(dr, 0.0), std::max(da, 0.0)) + std::min(std::max(dr, da), 0.0);
}

Vec<3> Cylinder::closestPoint(const Vec<3>& x) const {
    const Local l = local(x);
    const double dr = l.rho - radius_;
    const double da = std::max(-l.axial, l.axial - length_);
    const Vec<3> dir = radialDirection(l);
    if (std::max(dr, da) >= 0) // outside or on the boundary: clamp in both cylinder coordinates
        return point1_ + std::clamp(l.axial, 0.0, length_) * axis_ + std::min(l.rho, radius_) * dir;
    if (dr >= da) return point1_ + l.axial * axis_ + radius_ * dir;
    const double cap = (-l.axial >= l.axial - length_) ? 0.0 : length_;
    return point1_ + cap * axis_ + l.radial;
}

Vec<3> Cylinder::normal(const Vec<3>& x) const {
    const Local l = local(x);
    const double dr = l.rho - radius_;
    const double da = std::max(-l.axial, l.axial - length_);
    if (dr >= da) return radialDirection(l);
    return (-l.axial >= l.axial - length_) ? Vec<3>(-axis_) : axis_;
}

Mat<3> Cylinder::curvature(const Vec<3>& x) const {
    const Local l = local(x);
    const double dr = l.rho - radius_;
    const double da = std::max(-l.axial, l.axial - length_);
    // On a rim the side's curvature, whichever piece normal() takes there (the rim is both).
    const double onRim = 1e-9 * std::max(radius_, length_);
    if (dr < da - onRim) return Mat<3>::Zero(); // a cap
    const Vec<3> n = radialDirection(l);
    return (Mat<3>::Identity() - axis_ * axis_.transpose() - n * n.transpose()) / radius_;
}

AxisBox<3> Cylinder::bounds() const {
    // A cap of radius r normal to unit a extends r sqrt(1 - a_i^2) along axis i.
    const Vec<3> extent = radius_ * (1.0 - axis_.array().square()).max(0.0).sqrt().matrix();
    return {point1_.cwiseMin(point2_) - extent, point1_.cwiseMax(point2_) + extent};
}

void Cylinder::boundaryPieces(const AxisBox<3>&, bool flipped, BoundaryPieces<3>& out) const {
    const double sign = flipped ? -1.0 : 1.0;
    out.curves.push_back(circle<3>(point1_, radius_, u_, v_, 0.0));
    out.curves.push_back(circle<3>(point2_, radius_, u_, v_, 0.0));
    out.patches.push_back(std::make_shared<CylinderSidePatch>(point1_, axis_, length_, radius_, u_, sign));
    out.patches.push_back(std::make_shared<DiskPatch>(point1_, Vec<3>(-sign * axis_), radius_));
    out.patches.push_back(std::make_shared<DiskPatch>(point2_, Vec<3>(sign * axis_), radius_));
}

} // namespace conflux
