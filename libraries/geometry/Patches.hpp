// SPDX-License-Identifier: GPL-3.0-or-later
// Patches: the boundary pieces the primitives hand to point generation: straight and circular
// curves, and the 3D surface patches (rectangle, disk, convex polygon, sphere, cylinder side).
//
// Usage:
//     BoundaryPieces<3> pieces;
//     pieces.patches.push_back(std::make_shared<DiskPatch>(centre, axis, radius));
//     pieces.curves.push_back(segment<2>(a, b, outwardNormal));
//
// Notes: every patch's project() returns the patch point (rim included) nearest x exactly; normal()
// returns the outward normal the patch was built with (the owner negates it for flipped operands).
#pragma once

#include "geometry/Shape.hpp"

namespace conflux {

/// A straight curve from a to b; normal(t) is the given (constant) normal.
template <int D> BoundaryCurve<D> segment(const Vec<D>& a, const Vec<D>& b, const Vec<D>& normal);

/// A closed circle about `centre` in the plane spanned by orthonormal u, v: point(t) =
/// centre + radius (cos 2 pi t u + sin 2 pi t v). normal(t) is the radial direction times
/// normalSign (2D: +1 outward, -1 flipped; 0 for a 3D rim, which has no normal of its own).
template <int D>
BoundaryCurve<D> circle(const Vec<D>& centre, double radius, const Vec<D>& u, const Vec<D>& v, double normalSign);

/// A planar rectangle origin + a u + b v, a and b in [0, 1]; u, v orthogonal.
class RectanglePatch final : public SurfacePatch {
public:
    RectanglePatch(const Vec<3>& origin, const Vec<3>& u, const Vec<3>& v, const Vec<3>& normal);
    Vec<3> project(const Vec<3>& x) const override;
    Vec<3> normal(const Vec<3>&) const override { return normal_; }
    Vec<3> seed() const override { return origin_ + 0.5 * (u_ + v_); }
    double area() const override { return u_.norm() * v_.norm(); }

private:
    Vec<3> origin_, u_, v_, normal_;
};

/// A planar disk (a cylinder cap) of the given radius about centre, perpendicular to the unit normal.
class DiskPatch final : public SurfacePatch {
public:
    DiskPatch(const Vec<3>& centre, const Vec<3>& normal, double radius);
    Vec<3> project(const Vec<3>& x) const override;
    Vec<3> normal(const Vec<3>&) const override { return normal_; }
    Vec<3> seed() const override { return centre_; }
    double area() const override;

private:
    Vec<3> centre_, normal_;
    double radius_;
};

/// A planar convex polygon (a plane clipped to a box); vertices counter-clockwise about the normal.
class ConvexPolygonPatch final : public SurfacePatch {
public:
    /// `vertices`: at least 3, convex, in the plane through them with the given unit normal;
    /// the seed is the patch point nearest `seedNear`.
    ConvexPolygonPatch(std::vector<Vec<3>> vertices, const Vec<3>& normal, const Vec<3>& seedNear);
    Vec<3> project(const Vec<3>& x) const override;
    Vec<3> normal(const Vec<3>&) const override { return normal_; }
    Vec<3> seed() const override { return seed_; }
    double area() const override { return area_; }
    const std::vector<Vec<3>>& vertices() const { return vertices_; }

private:
    std::vector<Vec<3>> vertices_;
    Vec<3> normal_;
    double area_;
    Vec<3> seed_;
};

/// A whole sphere; normalSign +1 outward, -1 flipped.
class SpherePatch final : public SurfacePatch {
public:
    SpherePatch(const Vec<3>& centre, double radius, double normalSign);
    Vec<3> project(const Vec<3>& x) const override;
    Vec<3> normal(const Vec<3>& x) const override;
    Vec<3> seed() const override;
    double area() const override;

private:
    /// The unit direction from the centre to x (a fixed one at the centre itself).
    Vec<3> direction(const Vec<3>& x) const;
    Vec<3> centre_;
    double radius_;
    double normalSign_;
};

/// The side of a finite cylinder: radius about the axis from point1 (unit axis, length), with
/// u a unit vector perpendicular to the axis (the radial direction used on the axis itself).
class CylinderSidePatch final : public SurfacePatch {
public:
    CylinderSidePatch(const Vec<3>& point1, const Vec<3>& axis, double length, double radius, const Vec<3>& u,
                      double normalSign);
    Vec<3> project(const Vec<3>& x) const override;
    Vec<3> normal(const Vec<3>& x) const override;
    Vec<3> seed() const override { return point1_ + 0.5 * length_ * axis_ + radius_ * u_; }
    double area() const override;

private:
    /// The unit radial direction of x (u on the axis).
    Vec<3> radialDirection(const Vec<3>& x) const;
    Vec<3> point1_, axis_;
    double length_, radius_;
    Vec<3> u_;
    double normalSign_;
};

extern template BoundaryCurve<2> segment<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&);
extern template BoundaryCurve<3> segment<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&);
extern template BoundaryCurve<2> circle<2>(const Vec<2>&, double, const Vec<2>&, const Vec<2>&, double);
extern template BoundaryCurve<3> circle<3>(const Vec<3>&, double, const Vec<3>&, const Vec<3>&, double);

} // namespace conflux
