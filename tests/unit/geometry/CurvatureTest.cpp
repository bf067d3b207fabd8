// SPDX-License-Identifier: GPL-3.0-or-later
// Shape::curvature: the derivative of the outward unit normal along the boundary, against finite differences of
// normal() along boundary tangents, for every shape with curved or flat pieces; CSG and placed shapes carry it.
#include "GeometryTestSupport.hpp"

#include "geometry/PlacedShape.hpp"
#include "geometry/RigidMotion.hpp"

#include <Eigen/Geometry>

using namespace conflux;
using namespace conflux::test;

namespace {

/// S t against (n(x + e t) - n(x - e t)) / 2e, for the tangents t of the boundary point x with normal n(x).
template <int D> void expectCurvatureIsTheNormalsDerivative(const Shape<D>& s, const Vec<D>& x, double tolerance) {
    const Vec<D> n = s.normal(x);
    const Mat<D> curvature = s.curvature(x);
    const double e = 1e-6;
    for (int k = 0; k < D; ++k) {
        Vec<D> t = Vec<D>::Unit(k);
        t -= t.dot(n) * n;
        if (t.norm() < 0.1) continue;
        t.normalize();
        const Vec<D> fd = (s.normal(x + e * t) - s.normal(x - e * t)) / (2 * e);
        EXPECT_LT((curvature * t - fd).norm(), tolerance)
            << "at (" << x.transpose() << "), t (" << t.transpose() << ")";
    }
    EXPECT_LT((curvature * n).norm(), 1e-12) << "the normal does not turn along itself";
}

} // namespace

TEST(Curvature, SphereIsOneOverItsRadiusAlongEveryTangent) {
    const Sphere<3> sphere(Vec<3>(0.1, -0.2, 0.3), 0.5);
    for (const Vec<3>& p : randomPoints<3>({Vec<3>(-1, -1, -1), Vec<3>(1, 1, 1)}, 20)) {
        const Vec<3> x = sphere.closestPoint(p);
        expectCurvatureIsTheNormalsDerivative(sphere, x, 1e-6);
        const Vec<3> n = sphere.normal(x);
        const Vec<3> t = n.unitOrthogonal();
        EXPECT_NEAR(t.dot(sphere.curvature(x) * t), 2.0, 1e-12); // 1 / r
    }
    const Sphere<2> circle(Vec<2>(0, 0), 0.25);
    expectCurvatureIsTheNormalsDerivative(circle, Vec<2>(0.25 * std::cos(1.0), 0.25 * std::sin(1.0)), 1e-6);
}

TEST(Curvature, CylinderSideTurnsAroundTheAxisOnlyAndItsCapsAreFlat) {
    const Cylinder c(Vec<3>(0, 0, 0), Vec<3>(0, 0, 2), 0.5);
    const Vec<3> side(0.5 * std::cos(0.3), 0.5 * std::sin(0.3), 1.2);
    expectCurvatureIsTheNormalsDerivative<3>(c, side, 1e-6);
    const Vec<3> around(-std::sin(0.3), std::cos(0.3), 0);
    EXPECT_NEAR(around.dot(c.curvature(side) * around), 2.0, 1e-12);
    EXPECT_NEAR(Vec<3>::UnitZ().dot(c.curvature(side) * Vec<3>::UnitZ()), 0.0, 1e-12);
    EXPECT_TRUE(c.curvature(Vec<3>(0.1, 0.2, 2)).isZero(1e-14)); // a cap
    // On a rim the side's curvature, whichever piece normal() takes there.
    EXPECT_NEAR(around.dot(c.curvature(Vec<3>(0.5 * std::cos(0.3), 0.5 * std::sin(0.3), 0)) * around), 2.0, 1e-12);
}

TEST(Curvature, FlatPiecesHaveNone) {
    const Box<3> box(Vec<3>(0, 0, 0), Vec<3>(1, 2, 3));
    EXPECT_TRUE(box.curvature(Vec<3>(0.5, 0, 1)).isZero(0));
    const HalfSpace<2> half(Vec<2>(0, 0), Vec<2>(1, 1));
    EXPECT_TRUE(half.curvature(Vec<2>(0, 0)).isZero(0));
    const Polygon triangle({Vec<2>(0, 0), Vec<2>(1, 0), Vec<2>(0, 1)});
    EXPECT_TRUE(triangle.curvature(Vec<2>(0.5, 0)).isZero(0));
}

TEST(Curvature, SubtractedOperandsTurnTheOtherWayAndPlacedShapesTurnWithTheirBody) {
    // A box with a spherical hole: on the hole's surface the outward normal of the fluid region points into the hole.
    const auto box = std::make_shared<Box<3>>(Vec<3>(-1, -1, -1), Vec<3>(1, 1, 1));
    const auto ball = std::make_shared<Sphere<3>>(Vec<3>(0, 0, 0), 0.5);
    const Difference<3> holed({box, ball});
    const Vec<3> x(0.5, 0, 0);
    expectCurvatureIsTheNormalsDerivative<3>(holed, x, 1e-6);
    EXPECT_NEAR(Vec<3>::UnitY().dot(holed.curvature(x) * Vec<3>::UnitY()), -2.0, 1e-12);
    const auto cylinder = std::make_shared<Cylinder>(Vec<3>(0, 0, 0), Vec<3>(0, 0, 2), 0.5);
    const auto turn = motionSelector<3>().create(
        Dictionary::readString("type rotatingMotion; origin (1 0 0); axis (1 1 0); omega 1;"), CheckContext{3});
    const RigidState<3> placement = turn->state(0.7);
    const PlacedShape<3> tilted(cylinder, placement);
    const Vec<3> y = placement.place(Vec<3>(0.5 * std::cos(2.0), 0.5 * std::sin(2.0), 0.8)); // on the side
    expectCurvatureIsTheNormalsDerivative<3>(tilted, y, 1e-6);
}
