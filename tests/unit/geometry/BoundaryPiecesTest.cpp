// SPDX-License-Identifier: GPL-3.0-or-later
#include "GeometryTestSupport.hpp"

using namespace conflux;
using namespace conflux::test;

namespace {

const std::vector<double> parameters = {0.0, 0.01, 0.1, 0.25, 0.4, 0.5, 0.6, 0.77, 0.9, 0.99, 1.0};

/// Every curve point is on the boundary of `shape` (|sdf| < 1e-12).
template <int D> void expectCurvesOnBoundary(const Shape<D>& shape, const BoundaryPieces<D>& pieces) {
    for (const BoundaryCurve<D>& c : pieces.curves)
        for (double t : parameters)
            EXPECT_LT(std::abs(shape.signedDistance(c.point(t))), 1e-12) << "t " << t << ": " << c.point(t).transpose();
}

/// The normal at a boundary point points out of `shape`: a small step along it leaves, against it enters.
template <int D> void expectOutward(const Shape<D>& shape, const Vec<D>& p, const Vec<D>& n, double step = 1e-6) {
    EXPECT_NEAR(n.norm(), 1.0, 1e-12) << "at " << p.transpose();
    EXPECT_GT(shape.signedDistance(p + step * n), 0) << "at " << p.transpose() << ", normal " << n.transpose();
    EXPECT_LT(shape.signedDistance(p - step * n), 0) << "at " << p.transpose() << ", normal " << n.transpose();
}

/// 2D curves: normals are unit and outward of `shape` at interior parameters (away from corners).
void expectCurveNormalsOutward(const Shape<2>& shape, const BoundaryPieces<2>& pieces) {
    for (const BoundaryCurve<2>& c : pieces.curves)
        for (double t : {0.1, 0.25, 0.5, 0.6, 0.9})
            expectOutward<2>(shape, c.point(t), c.normal(t));
}

/// 3D patches: projections of random points and the seed are on the boundary, the normal there is
/// outward; projecting is idempotent.
void expectPatchesOnBoundaryAndOutward(const Shape<3>& shape, const BoundaryPieces<3>& pieces,
                                       double tolerance = 1e-12) {
    const std::vector<Vec<3>> points = randomPoints<3>(grown(shape.bounds(), 0.5), 60);
    for (const auto& patch : pieces.patches) {
        EXPECT_GT(patch->area(), 0);
        EXPECT_LT(std::abs(shape.signedDistance(patch->seed())), tolerance);
        for (const Vec<3>& x : points) {
            const Vec<3> p = patch->project(x);
            EXPECT_LT(std::abs(shape.signedDistance(p)), tolerance) << p.transpose();
            EXPECT_LT((patch->project(p) - p).norm(), 1e-12);
        }
        // Normals at points well inside the patch (projections of the patch's own interior).
        const Vec<3> s = patch->seed();
        expectOutward<3>(shape, s, patch->normal(s));
    }
}

double totalArea(const BoundaryPieces<3>& pieces) {
    double a = 0;
    for (const auto& p : pieces.patches)
        a += p->area();
    return a;
}

} // namespace

TEST(BoundaryPieces, RectangleGivesCornersAndOutwardEdges) {
    const Box<2> r(Vec<2>(0, 0), Vec<2>(2, 1));
    BoundaryPieces<2> pieces;
    r.boundaryPieces(AxisBox<2>::everything(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 4u);
    ASSERT_EQ(pieces.curves.size(), 4u);
    EXPECT_TRUE(pieces.patches.empty());
    for (const Vec<2>& c : pieces.corners)
        EXPECT_LT(std::abs(r.signedDistance(c)), 1e-15);
    expectCurvesOnBoundary<2>(r, pieces);
    expectCurveNormalsOutward(r, pieces);
    double length = 0;
    for (const auto& c : pieces.curves)
        length += (c.point(1) - c.point(0)).norm();
    EXPECT_DOUBLE_EQ(length, 6.0);
}

TEST(BoundaryPieces, CornersAreOnlyThoseWithinTheRegion) {
    const Box<2> r(Vec<2>(0, 0), Vec<2>(2, 1));
    BoundaryPieces<2> pieces;
    r.boundaryPieces({Vec<2>(-1, -1), Vec<2>(1, 3)}, false, pieces);
    ASSERT_EQ(pieces.corners.size(), 2u);
    for (const Vec<2>& c : pieces.corners)
        EXPECT_EQ(c.x(), 0.0);
    BoundaryPieces<3> pieces3;
    Box<3>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)).boundaryPieces({Vec<3>(-1, -1, -1), Vec<3>(0.5, 2, 2)}, false, pieces3);
    EXPECT_EQ(pieces3.corners.size(), 4u);
}

TEST(BoundaryPieces, CircleIsOneClosedCurve) {
    const Sphere<2> c(Vec<2>(1, -1), 0.3);
    BoundaryPieces<2> pieces;
    c.boundaryPieces(AxisBox<2>::everything(), false, pieces);
    EXPECT_TRUE(pieces.corners.empty());
    ASSERT_EQ(pieces.curves.size(), 1u);
    EXPECT_TRUE(pieces.curves[0].closed);
    EXPECT_TRUE(pieces.curves[0].point(0).isApprox(pieces.curves[0].point(1)));
    EXPECT_TRUE(pieces.curves[0].point(0.25).isApprox(Vec<2>(1, -0.7)));
    expectCurvesOnBoundary<2>(c, pieces);
    expectCurveNormalsOutward(c, pieces);
}

TEST(BoundaryPieces, PolygonGivesVerticesAndOutwardEdges) {
    // Clockwise input, concave.
    const Polygon p({{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}});
    BoundaryPieces<2> pieces;
    p.boundaryPieces(AxisBox<2>::everything(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 6u);
    ASSERT_EQ(pieces.curves.size(), 6u);
    expectCurvesOnBoundary<2>(p, pieces);
    expectCurveNormalsOutward(p, pieces);
    // Consecutive edges share their vertices.
    for (std::size_t i = 0; i < 6; ++i)
        EXPECT_EQ(pieces.curves[i].point(1), pieces.curves[(i + 1) % 6].point(0));
}

TEST(BoundaryPieces, BoxGivesVerticesEdgesAndFaces) {
    const Box<3> b(Vec<3>(0, 0, 0), Vec<3>(1, 2, 3));
    BoundaryPieces<3> pieces;
    b.boundaryPieces(AxisBox<3>::everything(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 8u);
    ASSERT_EQ(pieces.curves.size(), 12u);
    ASSERT_EQ(pieces.patches.size(), 6u);
    expectCurvesOnBoundary<3>(b, pieces);
    for (const auto& c : pieces.curves)
        EXPECT_EQ(c.normal(0.5), Vec<3>::Zero());
    double edgeLength = 0;
    for (const auto& c : pieces.curves)
        edgeLength += (c.point(1) - c.point(0)).norm();
    EXPECT_DOUBLE_EQ(edgeLength, 4.0 * (1 + 2 + 3));
    EXPECT_DOUBLE_EQ(totalArea(pieces), 2.0 * (1 * 2 + 2 * 3 + 1 * 3));
    expectPatchesOnBoundaryAndOutward(b, pieces);
}

TEST(BoundaryPieces, BoxFaceProjectionIsTheNearestFacePoint) {
    const Box<3> b(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    BoundaryPieces<3> pieces;
    b.boundaryPieces(AxisBox<3>::everything(), false, pieces);
    for (const auto& patch : pieces.patches) {
        const Vec<3> n = patch->normal(patch->seed());
        // A point out beyond the face's middle and one beyond its rim.
        EXPECT_TRUE(patch->project(patch->seed() + 2 * n).isApprox(patch->seed()));
        const Vec<3> beyond = patch->project(Vec<3>(5, 5, 5) + n);
        EXPECT_LT(std::abs(b.signedDistance(beyond)), 1e-15);
        EXPECT_TRUE((beyond.array() == 0 || beyond.array() == 1).count() >= 2)
            << beyond.transpose(); // on the face's rim
    }
}

TEST(BoundaryPieces, SphereIsOnePatch) {
    const Sphere<3> s(Vec<3>(1, 2, 3), 0.5);
    BoundaryPieces<3> pieces;
    s.boundaryPieces(AxisBox<3>::everything(), false, pieces);
    EXPECT_TRUE(pieces.corners.empty());
    EXPECT_TRUE(pieces.curves.empty());
    ASSERT_EQ(pieces.patches.size(), 1u);
    EXPECT_NEAR(pieces.patches[0]->area(), std::numbers::pi, 1e-14);
    expectPatchesOnBoundaryAndOutward(s, pieces);
    for (const Vec<3>& x : randomPoints<3>(grown(s.bounds(), 1.0), 50)) {
        const Vec<3> p = pieces.patches[0]->project(x);
        EXPECT_TRUE(pieces.patches[0]->normal(p).isApprox(s.normal(x), 1e-14));
        EXPECT_TRUE(p.isApprox(s.closestPoint(x), 1e-14));
    }
}

TEST(BoundaryPieces, CylinderGivesRimsSideAndCaps) {
    const Cylinder c(Vec<3>(0.1, -0.2, 0.3), Vec<3>(0.8, 0.5, 1.2), 0.3);
    BoundaryPieces<3> pieces;
    c.boundaryPieces(AxisBox<3>::everything(), false, pieces);
    EXPECT_TRUE(pieces.corners.empty());
    ASSERT_EQ(pieces.curves.size(), 2u);
    for (const auto& rim : pieces.curves) {
        EXPECT_TRUE(rim.closed);
        EXPECT_TRUE(rim.point(0).isApprox(rim.point(1)));
        EXPECT_EQ(rim.normal(0.3), Vec<3>::Zero());
    }
    expectCurvesOnBoundary<3>(c, pieces);
    ASSERT_EQ(pieces.patches.size(), 3u);
    const double length = (c.point2() - c.point1()).norm();
    EXPECT_NEAR(pieces.patches[0]->area(), 2 * std::numbers::pi * 0.3 * length, 1e-12);
    EXPECT_NEAR(pieces.patches[1]->area(), std::numbers::pi * 0.09, 1e-14);
    EXPECT_NEAR(pieces.patches[2]->area(), std::numbers::pi * 0.09, 1e-14);
    expectPatchesOnBoundaryAndOutward(c, pieces);
    // Projection onto the side clamps the axial coordinate: from beyond a cap, onto the rim.
    const Vec<3> axis = (c.point2() - c.point1()).normalized();
    const Vec<3> rim = pieces.patches[0]->project(c.point2() + axis + Vec<3>(0.1, 0, -0.1));
    EXPECT_NEAR((rim - c.point2()).dot(axis), 0.0, 1e-14);
    EXPECT_NEAR((rim - c.point2()).norm(), 0.3, 1e-14);
}

TEST(BoundaryPieces, SubtractedOperandsHaveFlippedNormals) {
    const Difference<2> fluid(
        {std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1)), std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.2)});
    BoundaryPieces<2> pieces;
    fluid.boundaryPieces(AxisBox<2>::everything(), false, pieces);
    ASSERT_EQ(pieces.curves.size(), 5u);
    EXPECT_EQ(pieces.corners.size(), 4u);
    const BoundaryCurve<2>& hole = pieces.curves.back();
    EXPECT_TRUE(hole.closed);
    for (double t : parameters) {
        const Vec<2> towardsCentre = (Vec<2>(0.5, 0.5) - hole.point(t)).normalized();
        EXPECT_TRUE(hole.normal(t).isApprox(towardsCentre, 1e-12));
    }
    expectCurvesOnBoundary<2>(fluid, pieces);
    expectCurveNormalsOutward(fluid, pieces);
}

TEST(BoundaryPieces, SubtractedPatchesHaveFlippedNormals) {
    const Difference<3> fluid({std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)),
                               std::make_shared<Sphere<3>>(Vec<3>(0.5, 0.5, 0.5), 0.2),
                               std::make_shared<Cylinder>(Vec<3>(0.1, 0.1, 0.2), Vec<3>(0.1, 0.1, 0.8), 0.05)});
    BoundaryPieces<3> pieces;
    fluid.boundaryPieces(AxisBox<3>::everything(), false, pieces);
    ASSERT_EQ(pieces.patches.size(), 6u + 1u + 3u);
    // Every patch lies entirely on the composite boundary here (the cut-outs are inside the box).
    expectPatchesOnBoundaryAndOutward(fluid, pieces);
    const auto& sphere = *pieces.patches[6];
    const Vec<3> p = sphere.project(Vec<3>(2, 0.5, 0.5));
    EXPECT_TRUE(sphere.normal(p).isApprox(Vec<3>(-1, 0, 0)));
}

TEST(BoundaryPieces, IntersectionClipsAHalfPlaneToTheFiniteOperand) {
    const Intersection<2> water({std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 2)),
                                 std::make_shared<HalfSpace<2>>(Vec<2>(0, 0.7), Vec<2>(0, 1))});
    BoundaryPieces<2> pieces;
    water.boundaryPieces(AxisBox<2>::everything(), false, pieces);
    ASSERT_EQ(pieces.curves.size(), 5u);
    const BoundaryCurve<2>& surface = pieces.curves.back();
    EXPECT_TRUE(surface.point(0).isApprox(Vec<2>(1, 0.7)) || surface.point(0).isApprox(Vec<2>(0, 0.7)));
    EXPECT_NEAR((surface.point(1) - surface.point(0)).norm(), 1.0, 1e-15);
    EXPECT_TRUE(surface.normal(0.5).isApprox(Vec<2>(0, 1)));
    // The tank's top corners are above the water: outside the intersection's bounds.
    EXPECT_EQ(pieces.corners.size(), 2u);

    const Intersection<3> water3({std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 2)),
                                  std::make_shared<HalfSpace<3>>(Vec<3>(0, 0, 0.7), Vec<3>(0.1, 0, 1))});
    BoundaryPieces<3> pieces3;
    water3.boundaryPieces(AxisBox<3>::everything(), false, pieces3);
    ASSERT_EQ(pieces3.patches.size(), 7u);
    const SurfacePatch& plane = *pieces3.patches.back();
    EXPECT_NEAR(plane.area(), std::sqrt(1 + 0.01), 1e-12); // the unit square tilted by the normal
    for (const Vec<3>& x : randomPoints<3>({Vec<3>(-1, -1, -1), Vec<3>(2, 2, 3)}, 50)) {
        const Vec<3> p = plane.project(x);
        EXPECT_LT(std::abs(water3.signedDistance(p)), 1e-12) << p.transpose();
    }
}
