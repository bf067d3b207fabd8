// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/PlacedShape.hpp"

namespace conflux {

namespace {

/// A surface patch moved rigidly.
class PlacedPatch final : public SurfacePatch {
public:
    PlacedPatch(std::shared_ptr<const SurfacePatch> patch, const Mat<3>& rotation, const Vec<3>& translation)
        : patch_(std::move(patch)), rotation_(rotation), translation_(translation) {}
    Vec<3> project(const Vec<3>& x) const override { return rotation_ * patch_->project(back(x)) + translation_; }
    Vec<3> normal(const Vec<3>& x) const override { return rotation_ * patch_->normal(back(x)); }
    Vec<3> seed() const override { return rotation_ * patch_->seed() + translation_; }
    double area() const override { return patch_->area(); }

private:
    Vec<3> back(const Vec<3>& x) const { return rotation_.transpose() * (x - translation_); }
    std::shared_ptr<const SurfacePatch> patch_;
    Mat<3> rotation_;
    Vec<3> translation_;
};

} // namespace

template <int D>
PlacedShape<D>::PlacedShape(std::shared_ptr<const Shape<D>> shape, const RigidState<D>& placement)
    : shape_(std::move(shape)), rotation_(placement.R), translation_(placement.c) {}

template <int D>
AxisBox<D> PlacedShape<D>::mapBox(const AxisBox<D>& box, const Mat<D>& rotation, const Vec<D>& translation) const {
    if (box.empty()) return box;
    if (!box.finite()) {
        // A translated unbounded box stays axis-aligned; a rotated one is bounded by nothing we can say cheaply.
        if (!rotation.isIdentity(0)) return AxisBox<D>::everything();
        return {box.min + translation, box.max + translation};
    }
    AxisBox<D> out;
    for (int corner = 0; corner < (1 << D); ++corner) {
        Vec<D> x;
        for (int k = 0; k < D; ++k)
            x[k] = (corner >> k) & 1 ? box.max[k] : box.min[k];
        const Vec<D> y = rotation * x + translation;
        out.min = out.min.cwiseMin(y);
        out.max = out.max.cwiseMax(y);
    }
    return out;
}

template <int D> AxisBox<D> PlacedShape<D>::bounds() const {
    return mapBox(shape_->bounds(), rotation_, translation_);
}

template <int D>
void PlacedShape<D>::boundaryPieces(const AxisBox<D>& within, bool flipped, BoundaryPieces<D>& out) const {
    BoundaryPieces<D> pieces;
    shape_->boundaryPieces(mapBox(within, rotation_.transpose(), -(rotation_.transpose() * translation_)), flipped,
                           pieces);
    const Mat<D> r = rotation_;
    const Vec<D> c = translation_;
    for (const Vec<D>& x : pieces.corners)
        out.corners.push_back(r * x + c);
    for (const BoundaryCurve<D>& curve : pieces.curves) {
        BoundaryCurve<D> moved;
        moved.point = [point = curve.point, r, c](double t) -> Vec<D> { return r * point(t) + c; };
        moved.normal = [normal = curve.normal, r](double t) -> Vec<D> { return r * normal(t); };
        moved.closed = curve.closed;
        out.curves.push_back(std::move(moved));
    }
    if constexpr (D == 3)
        for (const auto& patch : pieces.patches)
            out.patches.push_back(std::make_shared<PlacedPatch>(patch, r, c));
}

template class PlacedShape<2>;
template class PlacedShape<3>;

} // namespace conflux
