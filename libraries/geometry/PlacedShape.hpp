// SPDX-License-Identifier: GPL-3.0-or-later
// PlacedShape: a shape moved rigidly from its placement at t = 0 (a moving body's wall at the current time).
//
// Usage:
//     std::shared_ptr<const Shape<2>> tank = makeShape<2>(dict);            // as written in pointCloudDict
//     PlacedShape<2> now(tank, motion->state(t));                            // where the body is at time t
//     double d = now.signedDistance(x);  Vec<2> n = now.normal(x);
//
// Notes: the placement is x = R x0 + c (RigidState's R and c; its derivatives are not used here). Distances,
// closest points and normals are the shape's own, carried over exactly; bounds() is the box of the moved
// corners of the shape's box (unbounded when a rotated shape is unbounded); boundaryPieces() hands out the
// moved pieces.
#pragma once

#include "geometry/RigidMotion.hpp"
#include "geometry/Shape.hpp"

#include <memory>

namespace conflux {

template <int D> class PlacedShape final : public Shape<D> {
public:
    PlacedShape(std::shared_ptr<const Shape<D>> shape, const RigidState<D>& placement);

    double signedDistance(const Vec<D>& x) const override { return shape_->signedDistance(back(x)); }
    double signedDistanceBound(const Vec<D>& x) const override { return shape_->signedDistanceBound(back(x)); }
    Vec<D> closestPoint(const Vec<D>& x) const override {
        return rotation_ * shape_->closestPoint(back(x)) + translation_;
    }
    Vec<D> normal(const Vec<D>& x) const override { return rotation_ * shape_->normal(back(x)); }
    Mat<D> curvature(const Vec<D>& x) const override {
        return rotation_ * shape_->curvature(back(x)) * rotation_.transpose();
    }
    AxisBox<D> bounds() const override;
    void boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const override;

    bool open() const override { return shape_->open(); }
    std::string openReason() const override { return shape_->openReason(); }
    bool separates(const Vec<D>& a, const Vec<D>& b) const override { return shape_->separates(back(a), back(b)); }

    const Shape<D>& shape() const { return *shape_; }

private:
    /// Where the point at x now was at t = 0.
    Vec<D> back(const Vec<D>& x) const { return rotation_.transpose() * (x - translation_); }
    /// The box of the corners of `box` mapped by x -> rotation x + translation (everything if unbounded and rotated).
    AxisBox<D> mapBox(const AxisBox<D>& box, const Mat<D>& rotation, const Vec<D>& translation) const;

    std::shared_ptr<const Shape<D>> shape_;
    Mat<D> rotation_;
    Vec<D> translation_;
};

extern template class PlacedShape<2>;
extern template class PlacedShape<3>;

} // namespace conflux
