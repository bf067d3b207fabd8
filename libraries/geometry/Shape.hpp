// SPDX-License-Identifier: GPL-3.0-or-later
// Shape: analytic shapes in 2D and 3D with signed distance, inside test, closest point, outward
// normal, and the boundary pieces that point generation discretises.
//
// Usage (dictionary forms; vectors have as many components as the case has dimensions):
//     { type box;       min (0 0);   max (1 0.7); }                 // 2D rectangle or 3D box ("rectangle" is an alias)
//     { type sphere;    centre (0 0 0); radius 0.075; }             // 3D sphere or 2D circle ("circle" is an alias)
//     { type cylinder;  point1 (0 0 0); point2 (0 0 1); radius 0.2; }   // 3D, finite, capped, any axis
//     { type halfSpace; point (0 0.7); normal (0 1); }              // inside: (x - point).normal < 0 ("halfPlane")
//     { type polygon;   points ((0 0) (1 0) (1 1) (0 1)); }         // 2D, simple polygon, either orientation
//     { type union;        shapes ( {...} {...} ); }
//     { type intersection; shapes ( {...} {...} ); }
//     { type difference;   shapes ( {...} {...} ); }                // the first minus all others
//
//     std::unique_ptr<Shape<2>> s = makeShape<2>(dict.subDict("fluid"));
//     if (s->inside(x)) ...; double d = s->signedDistance(x); Vec<2> n = s->normal(x);
//
// Notes: signedDistance is negative inside. It is exact for primitives; for CSG it is the usual
// min/max combination: exact in sign, zero exactly on the boundary, a lower bound on the distance
// elsewhere. normal(x) is the outward unit normal of the boundary nearest x (for CSG: of the active
// operand, flipped for subtracted operands). Units are those of the case (metres).
#pragma once

#include "core/Keys.hpp"
#include "core/Selector.hpp"

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;
template <int D>
using Mat = Eigen::Matrix<double, D, D>;

/// An axis-aligned box; components may be infinite (half-spaces).
template <int D>
struct AxisBox {
    Vec<D> min = Vec<D>::Constant(std::numeric_limits<double>::infinity());
    Vec<D> max = Vec<D>::Constant(-std::numeric_limits<double>::infinity());

    bool empty() const { return (max.array() < min.array()).any(); }
    bool finite() const { return min.allFinite() && max.allFinite(); }
    bool contains(const Vec<D>& x) const { return (x.array() >= min.array()).all() && (x.array() <= max.array()).all(); }
    AxisBox unite(const AxisBox& o) const { return {min.cwiseMin(o.min), max.cwiseMax(o.max)}; }
    AxisBox intersect(const AxisBox& o) const { return {min.cwiseMax(o.min), max.cwiseMin(o.max)}; }
    static AxisBox everything() {
        return {Vec<D>::Constant(-std::numeric_limits<double>::infinity()), Vec<D>::Constant(std::numeric_limits<double>::infinity())};
    }
};

/// A smooth parametric curve x(t), t in [0, 1]: a 2D boundary curve, or a 3D feature edge.
/// normal(t) is the outward unit normal of the owning shape (2D only; zero for 3D edges).
template <int D>
struct BoundaryCurve {
    std::function<Vec<D>(double)> point;
    std::function<Vec<D>(double)> normal;
    bool closed = false; ///< point(0) == point(1); no end points to keep
};

/// A smooth piece of a 3D boundary (a box face, a sphere, a cylinder side or cap, a clipped plane).
class SurfacePatch {
public:
    virtual ~SurfacePatch() = default;
    /// The point of the patch (including its rim) nearest x.
    virtual Vec<3> project(const Vec<3>& x) const = 0;
    /// Outward unit normal at a patch point (already flipped for subtracted operands).
    virtual Vec<3> normal(const Vec<3>& x) const = 0;
    /// A point on the patch (to start a front on patches without feature edges, e.g. a sphere).
    virtual Vec<3> seed() const = 0;
    /// Area of the patch (for point-count estimates and reports).
    virtual double area() const = 0;
};

/// What a shape hands to point generation: points that must get a node (corners), curves (2D
/// boundaries, 3D feature edges) and, in 3D, smooth surface patches. Pieces of CSG operands are
/// included whole; the generator keeps only the parts on the composite boundary (signedDistance ≈ 0).
template <int D>
struct BoundaryPieces {
    std::vector<Vec<D>> corners;
    std::vector<BoundaryCurve<D>> curves;
    std::vector<std::shared_ptr<const SurfacePatch>> patches; ///< 3D only
};

template <int D>
class Shape {
public:
    virtual ~Shape() = default;

    virtual double signedDistance(const Vec<D>& x) const = 0;
    /// signedDistance where it is cheap, else a bound: the sign is exact and |bound| <= |signedDistance|, so a
    /// test "closer than d?" that finds the bound >= d is decided, and one that does not measures closestPoint
    /// (as for CSG). Surfaces whose exact distance is dear far away (STL files) answer from a coarse grid there.
    virtual double signedDistanceBound(const Vec<D>& x) const { return signedDistance(x); }
    bool inside(const Vec<D>& x) const { return signedDistanceBound(x) < 0; }
    /// The boundary point nearest x (for CSG: nearest among operand boundary points on the composite boundary).
    virtual Vec<D> closestPoint(const Vec<D>& x) const = 0;
    /// Outward unit normal of the boundary nearest x.
    virtual Vec<D> normal(const Vec<D>& x) const = 0;
    /// The shape operator there: the derivative of the outward unit normal along the boundary, S t = dn/dt for
    /// a unit tangent t (so t.S.t is the curvature along t; (I - n n^T)/r on a sphere of radius r). Zero on flat
    /// pieces, and at sharp edges and corners, where the normal jumps.
    virtual Mat<D> curvature(const Vec<D>& x) const = 0;
    /// A box containing the shape (infinite components for unbounded shapes such as half-spaces).
    virtual AxisBox<D> bounds() const = 0;
    /// Append the boundary pieces, clipped to `within` where the shape is unbounded. `flipped`: the
    /// shape is a subtracted operand, so its normals point the other way.
    virtual void boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const = 0;
    /// An open surface (a plate given as an open STL) has no inside: signedDistance is never negative, and it
    /// can only be a two-sided wall, never a fluid region, a container, a solid or a CSG operand.
    virtual bool open() const { return false; }
    /// Why the shape is open, for messages ("'plate.stl' is open: 40 boundary edges"); empty when closed.
    virtual std::string openReason() const { return {}; }
    /// Whether the segment a-b passes through the surface of an open shape (a thin wall between a and b: they
    /// do not see each other, METHOD.md §2.2). Closed shapes: false (their inside keeps the fluid out).
    virtual bool separates(const Vec<D>& a, const Vec<D>& b) const {
        (void)a;
        (void)b;
        return false;
    }
};

/// The run-time selection table of shapes in D dimensions (types listed above).
template <int D>
const Selector<Shape<D>>& shapeSelector();

/// Build a shape from its dictionary ({ type ...; ... }); InputError on bad input.
template <int D>
std::unique_ptr<Shape<D>> makeShape(const Dictionary& dict);

extern template const Selector<Shape<2>>& shapeSelector<2>();
extern template const Selector<Shape<3>>& shapeSelector<3>();
extern template std::unique_ptr<Shape<2>> makeShape<2>(const Dictionary&);
extern template std::unique_ptr<Shape<3>> makeShape<3>(const Dictionary&);

} // namespace conflux
