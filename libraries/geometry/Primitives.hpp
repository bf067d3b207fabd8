// SPDX-License-Identifier: GPL-3.0-or-later
// Primitives: the concrete shapes behind the `shape` selection table (Shape.hpp), for code and tests
// that build shapes without a dictionary.
//
// Usage:
//     auto tank = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 0.7));
//     auto hole = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.35), 0.1);
//     Difference<2> fluid({tank, hole});                      // the tank minus the hole
//     double d = fluid.signedDistance(Vec<2>(0.5, 0.5));      // < 0: in the fluid
//
// Notes: constructors check their arguments and throw std::invalid_argument whose message says what
// was expected ("a radius > 0"); the dictionary factories (ShapeSelector.cpp) report it as an
// InputError at the keyword's file:line. Operands of the CSG shapes are shared and immutable, so one
// shape may appear in several combinations. Box<D>, Sphere<D>, HalfSpace<D> and the CSG shapes are
// instantiated for D = 2 and 3; Polygon is 2D only, Cylinder 3D only.
#pragma once

#include "geometry/Shape.hpp"

namespace conflux {

/// An axis-aligned box (a rectangle in 2D), min < max in every component.
template <int D> class Box final : public Shape<D> {
public:
    Box(const Vec<D>& min, const Vec<D>& max);

    double signedDistance(const Vec<D>& x) const override;
    Vec<D> closestPoint(const Vec<D>& x) const override;
    /// The outward normal of the face with the largest signed distance (at edges and corners too).
    Vec<D> normal(const Vec<D>& x) const override;
    /// Zero: flat faces, sharp edges.
    Mat<D> curvature(const Vec<D>&) const override { return Mat<D>::Zero(); }
    AxisBox<D> bounds() const override { return {min_, max_}; }
    /// 2D: the 4 vertices and 4 edges (counter-clockwise); 3D: 8 vertices, 12 edges, 6 faces.
    void boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const override;

    const Vec<D>& min() const { return min_; }
    const Vec<D>& max() const { return max_; }

private:
    /// Per axis: the signed distance to the nearer of the two faces' planes (> 0 beyond the face).
    Vec<D> faceDistances(const Vec<D>& x) const;
    Vec<D> min_, max_;
};

/// A sphere (a circle in 2D), radius > 0.
template <int D> class Sphere final : public Shape<D> {
public:
    Sphere(const Vec<D>& centre, double radius);

    double signedDistance(const Vec<D>& x) const override;
    Vec<D> closestPoint(const Vec<D>& x) const override;
    Vec<D> normal(const Vec<D>& x) const override;
    /// (I - n n^T) / r.
    Mat<D> curvature(const Vec<D>& x) const override;
    AxisBox<D> bounds() const override;
    /// 2D: one closed curve c + r (cos 2 pi t, sin 2 pi t); 3D: one patch (the whole sphere).
    void boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const override;

    const Vec<D>& centre() const { return centre_; }
    double radius() const { return radius_; }

private:
    /// The unit direction from the centre to x (an arbitrary fixed one at the centre itself).
    Vec<D> direction(const Vec<D>& x) const;
    Vec<D> centre_;
    double radius_;
};

/// A finite, capped circular cylinder from point1 to point2 (any orientation), radius > 0.
class Cylinder final : public Shape<3> {
public:
    Cylinder(const Vec<3>& point1, const Vec<3>& point2, double radius);

    double signedDistance(const Vec<3>& x) const override;
    Vec<3> closestPoint(const Vec<3>& x) const override;
    /// The side's radial normal or a cap's axial one, whichever has the larger signed distance.
    Vec<3> normal(const Vec<3>& x) const override;
    /// On the side and its rims (I - a a^T - n n^T) / r (n radial, a the axis); zero on the caps.
    Mat<3> curvature(const Vec<3>& x) const override;
    AxisBox<3> bounds() const override;
    /// The two rim circles (curves) and three patches: the side and the two caps.
    void boundaryPieces(const AxisBox<3>& within, bool flipped, BoundaryPieces<3>& out) const override;

    const Vec<3>& point1() const { return point1_; }
    const Vec<3>& point2() const { return point2_; }
    double radius() const { return radius_; }

private:
    /// x in cylinder coordinates: axial distance from point1, the radial vector, its length.
    struct Local {
        double axial;
        Vec<3> radial;
        double rho;
    };
    Local local(const Vec<3>& x) const;
    /// A unit vector perpendicular to the axis along the radial vector (a fixed one on the axis).
    Vec<3> radialDirection(const Local& l) const;
    Vec<3> point1_, point2_;
    double radius_;
    Vec<3> axis_;   ///< unit vector from point1 to point2
    double length_; ///< |point2 - point1|
    Vec<3> u_, v_;  ///< orthonormal basis of the cross-section, u x v = axis
};

/// A half-space (a half-plane in 2D): inside where (x - point).normal < 0. The normal is normalised.
template <int D> class HalfSpace final : public Shape<D> {
public:
    HalfSpace(const Vec<D>& point, const Vec<D>& normal);

    double signedDistance(const Vec<D>& x) const override;
    Vec<D> closestPoint(const Vec<D>& x) const override;
    Vec<D> normal(const Vec<D>&) const override { return normal_; }
    Mat<D> curvature(const Vec<D>&) const override { return Mat<D>::Zero(); }
    /// Infinite, except that an axis-aligned normal bounds its own axis on the inside.
    AxisBox<D> bounds() const override;
    /// The boundary line (2D: one segment) or plane (3D: one patch) clipped to `within`; nothing
    /// when `within` is not finite or the boundary misses it.
    void boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const override;

    const Vec<D>& point() const { return point_; }

private:
    Vec<D> point_, normal_;
};

/// A simple polygon in 2D (at least 3 vertices, either orientation, stored counter-clockwise).
class Polygon final : public Shape<2> {
public:
    /// A repeated closing vertex (last == first) is dropped. Rejects fewer than 3 vertices,
    /// repeated consecutive vertices, zero area and self-intersections.
    explicit Polygon(std::vector<Vec<2>> points);

    double signedDistance(const Vec<2>& x) const override;
    Vec<2> closestPoint(const Vec<2>& x) const override;
    /// The outward normal of the nearest edge; at a vertex, of the edge whose line is farther out.
    Vec<2> normal(const Vec<2>& x) const override;
    /// Zero: straight edges, sharp vertices.
    Mat<2> curvature(const Vec<2>&) const override { return Mat<2>::Zero(); }
    AxisBox<2> bounds() const override { return bounds_; }
    /// The vertices (corners) and the edges (segments, counter-clockwise).
    void boundaryPieces(const AxisBox<2>& within, bool flipped, BoundaryPieces<2>& out) const override;

    /// The vertices, counter-clockwise.
    const std::vector<Vec<2>>& points() const { return points_; }
    /// The (positive) enclosed area.
    double area() const { return area_; }

private:
    /// The index of the edge (points_[i] -> points_[i + 1]) nearest x, by the rule of normal().
    std::size_t nearestEdge(const Vec<2>& x) const;
    Vec<2> edgeNormal(std::size_t i) const;
    std::vector<Vec<2>> points_;
    double area_;
    AxisBox<2> bounds_;
};

/// The common part of union, intersection and difference: a min or max over operands, some of them
/// complemented (the subtracted ones of a difference: max(a, -b, -c, ...)).
template <int D> class Csg : public Shape<D> {
public:
    using Operand = std::shared_ptr<const Shape<D>>;

    double signedDistance(const Vec<D>& x) const override;
    /// The same combination of the operands' bounds (a min or max of bounds with exact signs is one).
    double signedDistanceBound(const Vec<D>& x) const override;
    /// The nearest of the operands' closest points that lie on the composite boundary
    /// (|signedDistance| <= 1e-9 scale). When none does: the better of alternating projections onto
    /// the hiding operand (which converge to a crossing of operand boundaries) and a march from x
    /// along the normal; a point on the composite boundary, the nearest one near crossings.
    Vec<D> closestPoint(const Vec<D>& x) const override;
    /// The active operand's normal, negated for a subtracted operand.
    Vec<D> normal(const Vec<D>& x) const override;
    /// The active operand's curvature, negated for a subtracted operand.
    Mat<D> curvature(const Vec<D>& x) const override;
    /// The operands' pieces, flipped for subtracted operands; for intersection and difference
    /// `within` is first narrowed to bounds(), which clips unbounded operands to the finite ones.
    void boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const override;

    const std::vector<Operand>& operands() const { return operands_; }
    /// Whether operand i is subtracted (complemented).
    bool subtracted(std::size_t i) const { return subtractRest_ && i > 0; }

protected:
    enum class Combine { min, max };
    /// Throws std::invalid_argument for fewer than minOperands operands or a null one.
    Csg(std::vector<Operand> operands, Combine combine, bool subtractRest, std::size_t minOperands);

private:
    /// The operand whose (signed) value is the combined value at x.
    std::size_t active(const Vec<D>& x) const;
    /// Operand i's signed distance (or its bound), negated for a subtracted operand.
    double value(std::size_t i, const Vec<D>& x, bool bound = false) const;
    std::vector<Operand> operands_;
    Combine combine_;
    bool subtractRest_;
    double tolerance_; ///< "on the composite boundary": 1e-9 times the operands' finite size
};

/// The union of one or more shapes: min of the operands.
template <int D> class Union final : public Csg<D> {
public:
    explicit Union(std::vector<typename Csg<D>::Operand> operands);
    AxisBox<D> bounds() const override;
};

/// The intersection of one or more shapes: max of the operands.
template <int D> class Intersection final : public Csg<D> {
public:
    explicit Intersection(std::vector<typename Csg<D>::Operand> operands);
    AxisBox<D> bounds() const override;
};

/// The first shape minus all others (at least two): max(a, -b, -c, ...).
template <int D> class Difference final : public Csg<D> {
public:
    explicit Difference(std::vector<typename Csg<D>::Operand> operands);
    /// The first operand's bounds.
    AxisBox<D> bounds() const override;
};

extern template class Box<2>;
extern template class Box<3>;
extern template class Sphere<2>;
extern template class Sphere<3>;
extern template class HalfSpace<2>;
extern template class HalfSpace<3>;
extern template class Csg<2>;
extern template class Csg<3>;
extern template class Union<2>;
extern template class Union<3>;
extern template class Intersection<2>;
extern template class Intersection<3>;
extern template class Difference<2>;
extern template class Difference<3>;

} // namespace conflux
