// SPDX-License-Identifier: GPL-3.0-or-later
// Prescribed rigid motions (RigidMotion.hpp), moving bodies (Bodies.hpp) and moved shapes (PlacedShape.hpp):
// every motion's velocity and acceleration are the time derivatives of its placement, composition follows
// the product rule, tables reproduce what they sample, and bad input names its file, line and keyword.
#include "GeometryTestSupport.hpp"

#include "core/Dictionary.hpp"
#include "core/Error.hpp"
#include "geometry/Bodies.hpp"
#include "geometry/PlacedShape.hpp"
#include "geometry/RigidMotion.hpp"

#include <string>

using namespace conflux;
using namespace conflux::test;

namespace {

template <int D> std::unique_ptr<RigidMotion<D>> motion(const std::string& text) {
    return motionSelector<D>().create(Dictionary::readString(text, "geometry"), CheckContext{D});
}

/// The InputError of creating a motion from `text` (a failure if there is none).
template <int D> InputError motionError(const std::string& text) {
    try {
        motion<D>(text);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for " << text;
    return InputError(SourceLocation{}, "", "");
}

/// Velocity and acceleration of the body point x0 against central differences of its placement.
template <int D>
void expectDerivativesOfPlacement(const RigidMotion<D>& m, double t, const Vec<D>& x0, double tolerance) {
    const double dt = 1e-4;
    const Vec<D> xm = m.state(t - dt).place(x0), x = m.state(t).place(x0), xp = m.state(t + dt).place(x0);
    const RigidState<D> s = m.state(t);
    const Vec<D> v = (xp - xm) / (2 * dt), a = (xp - 2 * x + xm) / (dt * dt);
    EXPECT_LT((s.velocity(x) - v).norm(), tolerance * (1 + v.norm())) << "t " << t;
    EXPECT_LT((s.acceleration(x) - a).norm(), 1e3 * tolerance * (1 + a.norm())) << "t " << t;
}

template <int D> void expectIdentityAtZero(const RigidMotion<D>& m) {
    const RigidState<D> s = m.state(0);
    EXPECT_TRUE(s.R.isIdentity(1e-14));
    EXPECT_LT(s.c.norm(), 1e-14);
}

const char* const motions2D[] = {
    "type linearMotion; velocity (1 -0.5); acceleration (0.3 0.2);",
    "type oscillatingLinearMotion; amplitude (0.02 0.01); omega 6.2832;",
    "type rotatingMotion; origin (0.1 0.2); omega 3;",
    "type oscillatingRotatingMotion; origin (0.1 0.2); amplitude 20; omega 2;",
    "type tabulatedLinearMotion; table ((-1 0.1 0) (0 0.2 0) (0.5 0.3 0.1) (1 0.1 0.2) (2 0 0));",
    "type tabulatedRotatingMotion; origin (0 1); table ((0 10) (0.4 30) (1 20) (2 0));",
};

const char* const motions3D[] = {
    "type linearMotion; velocity (1 -0.5 0.2);",
    "type oscillatingLinearMotion; amplitude (0.02 0 0.01); omega 6.2832;",
    "type rotatingMotion; origin (0.1 0.2 0); axis (0 0 2); omega 3;",
    "type rotatingMotion; origin (0.1 0.2 0.3); axis (1 1 0.5); omega -7;",
    "type oscillatingRotatingMotion; origin (0 0 1); axis (0 1 0); amplitude 15; omega 4;",
    "type tabulatedLinearMotion; table ((0 0 0 0) (0.5 0.1 0 0.2) (1 0.3 0.1 0) (2 0 0 0));",
    "type tabulatedRotatingMotion; origin (0 0 0); axis (1 0 0); table ((0 0) (1 90) (1.5 100) (3 0));",
};

} // namespace

TEST(RigidMotion, EveryMotionStartsAtThePlacementOfPointCloudDict) {
    for (const char* text : motions2D)
        expectIdentityAtZero(*motion<2>(text));
    for (const char* text : motions3D)
        expectIdentityAtZero(*motion<3>(text));
}

TEST(RigidMotion, VelocityAndAccelerationAreTheTimeDerivativesOfThePlacement) {
    for (const char* text : motions2D) {
        SCOPED_TRACE(text);
        const auto m = motion<2>(text);
        for (const double t : {0.13, 0.77, 1.31})
            for (const Vec<2>& x0 : randomPoints<2>({Vec<2>(-1, -1), Vec<2>(1, 1)}, 4))
                expectDerivativesOfPlacement(*m, t, x0, 1e-6);
    }
    for (const char* text : motions3D) {
        SCOPED_TRACE(text);
        const auto m = motion<3>(text);
        for (const double t : {0.13, 0.77, 1.31})
            for (const Vec<3>& x0 : randomPoints<3>({Vec<3>(-1, -1, -1), Vec<3>(1, 1, 1)}, 4))
                expectDerivativesOfPlacement(*m, t, x0, 1e-6);
    }
}

TEST(RigidMotion, RotationKeepsTheAxisAndTurnsPointsOnCirclesAtOmegaR) {
    const auto m = motion<3>("type rotatingMotion; origin (1 2 0); axis (0 0 1); omega 2;");
    const double t = 0.4;
    const RigidState<3> s = m->state(t);
    EXPECT_LT((s.place(Vec<3>(1, 2, 5)) - Vec<3>(1, 2, 5)).norm(), 1e-14); // on the axis: fixed
    const Vec<3> x0(1.5, 2, 0.3);                                          // r = 0.5 from the axis
    const Vec<3> x = s.place(x0);
    EXPECT_NEAR(std::atan2(x.y() - 2, x.x() - 1), 2 * t, 1e-14); // counter-clockwise about +z
    EXPECT_NEAR(s.velocity(x).norm(), 2 * 0.5, 1e-14);
    const Vec<3> inward = (Vec<3>(1, 2, x.z()) - x).normalized();
    EXPECT_LT((s.acceleration(x) - 4 * 0.5 * inward).norm(), 1e-13); // centripetal omega^2 r
    const auto m2 = motion<2>("type rotatingMotion; origin (1 2); omega 2;");
    EXPECT_NEAR(m2->state(t).place(Vec<2>(1.5, 2)).y(), 2 + 0.5 * std::sin(2 * t), 1e-14);
}

TEST(RigidMotion, TablesOfAConstantAccelerationGiveItBackExactly) {
    // x(t) = 0.2 t + 0.75 t^2 sampled at 5 uneven times: the not-a-knot spline is that parabola.
    const auto m = motion<2>("type tabulatedLinearMotion; table ((0 0 0) (0.3 0.1275 0) (0.5 0.2875 0) "
                             "(1.2 1.32 0) (2 3.4 0));");
    for (const double t : {0.05, 0.4, 0.9, 1.7, 2.0}) {
        const RigidState<2> s = m->state(t);
        EXPECT_NEAR(s.c.x(), 0.2 * t + 0.75 * t * t, 1e-13) << t;
        EXPECT_NEAR(s.dc.x(), 0.2 + 1.5 * t, 1e-12) << t;
        EXPECT_NEAR(s.ddc.x(), 1.5, 1e-11) << t;
    }
    // Beyond the last row it rests there (clamp, the default).
    const RigidState<2> after = m->state(3);
    EXPECT_NEAR(after.c.x(), 3.4, 1e-13);
    EXPECT_EQ(after.dc.norm(), 0);
    // Two rows: linear; values are displacements from the row at t = 0.
    const auto line = motion<2>("type tabulatedLinearMotion; table ((-1 0.5 1) (1 2.5 1));");
    EXPECT_NEAR(line->state(0.5).c.x(), 0.5, 1e-14);
    EXPECT_NEAR(line->state(0.5).dc.x(), 1.0, 1e-14);
    const auto angle = motion<2>("type tabulatedRotatingMotion; origin (0 0); table ((0 30) (1 120));");
    EXPECT_NEAR(angle->state(1).place(Vec<2>(1, 0)).y(), 1, 1e-14); // turned by 90 degrees
}

TEST(RigidMotion, OutOfBoundsErrorStopsWithTheTablesLine) {
    const auto m = motion<2>("type tabulatedLinearMotion;\n outOfBounds error;\n table ((0 0 0) (1 1 0));");
    EXPECT_NO_THROW(m->state(1));
    try {
        m->state(1.5);
        FAIL() << "no error beyond the table";
    } catch (const InputError& e) {
        EXPECT_EQ(e.where().line, 3);
        EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
    }
}

TEST(RigidMotion, ChildOnAMovingParentFollowsTheProductRule) {
    const auto car = motion<3>("type linearMotion; velocity (2 0 0); acceleration (0.5 0 0);");
    const auto wheel = motion<3>("type rotatingMotion; origin (1 0.3 0); axis (0 0 1); omega -20;");
    struct Composed final : RigidMotion<3> {
        const RigidMotion<3>& parent;
        const RigidMotion<3>& child;
        Composed(const RigidMotion<3>& p, const RigidMotion<3>& c) : parent(p), child(c) {}
        RigidState<3> state(double t) const override { return compose(parent.state(t), child.state(t)); }
    } both(*car, *wheel);
    for (const double t : {0.1, 0.5})
        for (const Vec<3>& x0 : randomPoints<3>({Vec<3>(0.7, 0, -0.1), Vec<3>(1.3, 0.6, 0.1)}, 5))
            expectDerivativesOfPlacement<3>(both, t, x0, 1e-6);
    // The hub rides with the car: it is where the car took the wheel's origin.
    EXPECT_LT((both.state(0.5).place(Vec<3>(1, 0.3, 0)) - Vec<3>(1 + 1 + 0.0625, 0.3, 0)).norm(), 1e-13);
}

TEST(RigidMotion, StepBetweenTwoTimesCarriesPointsAndNormals) {
    const auto m = motion<3>("type oscillatingRotatingMotion; origin (0 0 1); axis (0 1 0); amplitude 15; omega 4;");
    const RigidState<3> a = m->state(0.3), b = m->state(0.35);
    const RigidStep<3> step = stepBetween(a, b);
    const Vec<3> x0(0.4, -0.2, 0.7);
    EXPECT_LT((step.apply(a.place(x0)) - b.place(x0)).norm(), 1e-14);
    EXPECT_LT((step.turn(a.R * Vec<3>::UnitX()) - b.R * Vec<3>::UnitX()).norm(), 1e-14);
}

TEST(RigidMotion, UnknownTypeListsTheValidNames) {
    const InputError e = motionError<2>("type sliding; velocity (1 0);");
    const std::string what = e.what();
    for (const char* name : {"linearMotion", "oscillatingLinearMotion", "rotatingMotion", "oscillatingRotatingMotion",
                             "tabulatedLinearMotion", "tabulatedRotatingMotion"})
        EXPECT_NE(what.find(name), std::string::npos) << what;
}

TEST(RigidMotion, RotationAxisOfZeroLengthIsRejectedWithFileLine) {
    const InputError e = motionError<3>("type rotatingMotion;\n origin (0 0 0);\n axis (0 0 0);\n omega 1;");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.keyword(), "axis");
}

TEST(RigidMotion, TableWhoseTimesDoNotIncreaseIsRejectedWithFileLine) {
    const InputError e = motionError<2>("type tabulatedLinearMotion;\n table ((0 0 0) (1 1 0) (1 2 0));");
    EXPECT_EQ(e.where().line, 2);
    EXPECT_NE(std::string(e.what()).find("increase"), std::string::npos) << e.what();
    EXPECT_EQ(motionError<2>("type tabulatedLinearMotion; table ((0 0) (1 1));").keyword(),
              "table"); // 2D rows: 3 numbers
    EXPECT_EQ(motionError<2>("type tabulatedRotatingMotion; origin (0 0); table ();").keyword(), "table");
}

// ---- Bodies -------------------------------------------------------------------------------------

namespace {

const std::vector<std::string> carWalls = {"pool", "piston", "carBody", "frontWheel", "rearWheel"};

template <int D> Bodies<D> bodiesFrom(const std::string& text, const std::vector<std::string>& walls = carWalls) {
    return readBodies<D>(Dictionary::readString(text, "constant/geometry"), walls);
}

InputError bodiesError(const std::string& text) {
    try {
        bodiesFrom<3>(text);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for " << text;
    return InputError(SourceLocation{}, "", "");
}

} // namespace

TEST(Bodies, ParsesTheHeaderUsageSnippet) {
    const Bodies<3> b = bodiesFrom<3>(R"(
    bodies
    {
        piston { motion { type oscillatingLinearMotion; amplitude (0.02 0 0); omega 6.2832; } }  // wall 'piston'
        car    { motion { type linearMotion; velocity (2 0 0); } walls (carBody); }
        wheels { parent car; walls (frontWheel rearWheel);
                 motion { type rotatingMotion; origin (1 0.3 0); axis (0 0 1); omega -20; } }
    }
    )");
    ASSERT_EQ(b.size(), 3u);
    EXPECT_EQ(b.bodyOfWall(0), -1); // the pool is static
    EXPECT_EQ(b.body(static_cast<std::size_t>(b.bodyOfWall(1))).name, "piston");
    EXPECT_EQ(b.body(static_cast<std::size_t>(b.bodyOfWall(2))).name, "car");
    EXPECT_EQ(b.bodyOfWall(3), b.bodyOfWall(4));
    const Bodies<3>::Body& wheels = b.body(static_cast<std::size_t>(b.bodyOfWall(3)));
    ASSERT_GE(wheels.parent, 0);
    EXPECT_EQ(b.body(static_cast<std::size_t>(wheels.parent)).name, "car");
    // The wheels' hub drives with the car.
    const std::vector<RigidState<3>> now = b.states(0.5);
    EXPECT_LT((now[static_cast<std::size_t>(b.bodyOfWall(3))].place(Vec<3>(1, 0.3, 0)) - Vec<3>(2, 0.3, 0)).norm(),
              1e-14);
}

TEST(Bodies, NoBodiesMeansEveryWallIsStatic) {
    const Bodies<2> b = bodiesFrom<2>("");
    EXPECT_TRUE(b.empty());
    EXPECT_EQ(b.bodyOfWall(0), -1);
}

TEST(Bodies, UnknownParentIsRejectedWithFileLine) {
    const InputError e =
        bodiesError("bodies\n{\n piston { motion { type linearMotion; velocity (1 0 0); }\n parent carr; }\n}");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_EQ(e.keyword(), "parent");
}

TEST(Bodies, CycleOfParentsIsRejectedNamingIt) {
    const InputError e = bodiesError(R"(bodies
    {
        piston  { parent carBody; motion { type linearMotion; velocity (1 0 0); } }
        carBody { parent piston; motion { type linearMotion; velocity (1 0 0); } }
    })");
    EXPECT_EQ(e.keyword(), "parent");
    EXPECT_NE(std::string(e.what()).find("piston -> carBody -> piston"), std::string::npos) << e.what();
}

TEST(Bodies, WallThatIsNotInPointCloudDictIsRejectedListingTheWalls) {
    const InputError e =
        bodiesError("bodies\n{\n car { motion { type linearMotion; velocity (1 0 0); }\n walls (frontWhel); }\n}");
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(std::string(e.what()).find("frontWheel"), std::string::npos) << e.what();
}

TEST(Bodies, WallOnTwoBodiesIsRejected) {
    const InputError e = bodiesError(R"(bodies
    {
        piston { motion { type linearMotion; velocity (1 0 0); } }
        other  { motion { type linearMotion; velocity (1 0 0); } walls (piston); }
    })");
    EXPECT_NE(std::string(e.what()).find("piston"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, 4);
}

TEST(Bodies, BodyThatMovesNothingIsRejected) {
    const InputError e = bodiesError("bodies\n{\n pistn { motion { type linearMotion; velocity (1 0 0); } }\n}");
    EXPECT_EQ(e.where().line, 3);
    EXPECT_NE(std::string(e.what()).find("piston"), std::string::npos) << e.what(); // the walls are listed
}

TEST(Bodies, UnknownMotionTypeInABodyNamesItsLine) {
    const InputError e = bodiesError("bodies\n{\n piston\n {\n motion { type wobble; }\n }\n}");
    EXPECT_EQ(e.where().line, 5);
    EXPECT_NE(std::string(e.what()).find("rotatingMotion"), std::string::npos) << e.what();
}

// ---- PlacedShape --------------------------------------------------------------------------------

TEST(PlacedShape, IsTheShapeWhereTheMotionTookIt) {
    const auto box = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 0.5));
    const auto m = motion<2>("type linearMotion; velocity (2 1);");
    const PlacedShape<2> moved(box, m->state(0.5));
    const Box<2> there(Vec<2>(1, 0.5), Vec<2>(2, 1));
    for (const Vec<2>& x : randomPoints<2>({Vec<2>(0, 0), Vec<2>(3, 2)}, 200)) {
        EXPECT_NEAR(moved.signedDistance(x), there.signedDistance(x), 1e-14);
        EXPECT_LT((moved.closestPoint(x) - there.closestPoint(x)).norm(), 1e-14);
        EXPECT_LT((moved.normal(x) - there.normal(x)).norm(), 1e-14);
    }
    EXPECT_LT((moved.bounds().min - there.bounds().min).norm(), 1e-14);
    // A quarter turn about the origin: the box (0 0)-(1 0.5) becomes (-0.5 0)-(0 1).
    const auto turn = motion<2>("type rotatingMotion; origin (0 0); omega 1;");
    const PlacedShape<2> turned(box, turn->state(std::numbers::pi / 2));
    const Box<2> quarter(Vec<2>(-0.5, 0), Vec<2>(0, 1));
    for (const Vec<2>& x : randomPoints<2>({Vec<2>(-1, -1), Vec<2>(1, 1.5)}, 200))
        EXPECT_NEAR(turned.signedDistance(x), quarter.signedDistance(x), 1e-12);
    EXPECT_LT((turned.bounds().max - Vec<2>(0, 1)).norm(), 1e-12);
    BoundaryPieces<2> pieces;
    turned.boundaryPieces(turned.bounds(), false, pieces);
    ASSERT_EQ(pieces.corners.size(), 4u);
    for (const Vec<2>& c : pieces.corners)
        EXPECT_NEAR(quarter.signedDistance(c), 0, 1e-12);
}
