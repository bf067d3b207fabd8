// SPDX-License-Identifier: GPL-3.0-or-later
// Shapes built from dictionaries: every type, the aliases, and every bad-input path.
#include "GeometryTestSupport.hpp"

#include "core/Dictionary.hpp"
#include "core/Error.hpp"

#include <string>

using namespace conflux;
using namespace conflux::test;

namespace {

template <int D> std::unique_ptr<Shape<D>> shapeFrom(const std::string& text) {
    return makeShape<D>(Dictionary::readString("shape " + text, "geometryDict").subDict("shape"));
}

/// The InputError thrown while building the shape (fails the test if none is thrown).
template <int D> InputError errorFrom(const std::string& text) {
    try {
        shapeFrom<D>(text);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for " << text;
    return InputError({}, "", "");
}

bool mentions(const InputError& e, const std::string& word) {
    return std::string(e.what()).find(word) != std::string::npos;
}

} // namespace

TEST(ShapeDictionary, ParsesTheHeaderUsageSnippets) {
    const Dictionary d = Dictionary::readString(R"(
        tank      { type box;       min (0 0);   max (1 0.7); }
        ball      { type sphere;    centre (0 0 0); radius 0.075; }
        pipe      { type cylinder;  point1 (0 0 0); point2 (0 0 1); radius 0.2; }
        surface   { type halfSpace; point (0 0.7); normal (0 1); }
        wedge     { type polygon;   points ((0 0) (1 0) (1 1) (0 1)); }
    )");
    EXPECT_TRUE(makeShape<2>(d.subDict("tank"))->inside(Vec<2>(0.5, 0.5)));
    EXPECT_NEAR(makeShape<3>(d.subDict("ball"))->signedDistance(Vec<3>(0, 0, 1)), 0.925, 1e-15);
    EXPECT_NEAR(makeShape<3>(d.subDict("pipe"))->signedDistance(Vec<3>(0, 1, 0.5)), 0.8, 1e-15);
    EXPECT_TRUE(makeShape<2>(d.subDict("surface"))->inside(Vec<2>(3, 0.6)));
    EXPECT_NEAR(makeShape<2>(d.subDict("wedge"))->signedDistance(Vec<2>(0.5, 0.5)), -0.5, 1e-15);
}

TEST(ShapeDictionary, BuildsEveryTypeIn2D) {
    EXPECT_NEAR(shapeFrom<2>("{ type box; min (0 0); max (1 2); }")->signedDistance(Vec<2>(2, 1)), 1.0, 1e-15);
    EXPECT_NEAR(shapeFrom<2>("{ type rectangle; min (0 0); max (1 2); }")->signedDistance(Vec<2>(2, 1)), 1.0, 1e-15);
    EXPECT_NEAR(shapeFrom<2>("{ type sphere; centre (1 1); radius 0.5; }")->signedDistance(Vec<2>(1, 1)), -0.5, 1e-15);
    EXPECT_NEAR(shapeFrom<2>("{ type circle; centre (1 1); radius 0.5; }")->signedDistance(Vec<2>(1, 3)), 1.5, 1e-15);
    EXPECT_NEAR(shapeFrom<2>("{ type halfSpace; point (0 1); normal (0 2); }")->signedDistance(Vec<2>(7, 3)), 2.0,
                1e-15);
    EXPECT_NEAR(shapeFrom<2>("{ type halfPlane; point (0 1); normal (0 -1); }")->signedDistance(Vec<2>(7, 3)), -2.0,
                1e-15);
    EXPECT_NEAR(shapeFrom<2>("{ type polygon; points ((0 0) (0 1) (1 0)); }")->signedDistance(Vec<2>(-1, 0.5)), 1.0,
                1e-15);

    auto fluid = shapeFrom<2>(R"({
        type difference;
        shapes
        (
            { type rectangle; min (0 0); max (1 1); }
            { type circle; centre (0.5 0.5); radius 0.2; }
        );
    })");
    EXPECT_NEAR(fluid->signedDistance(Vec<2>(0.5, 0.5)), 0.2, 1e-15);
    EXPECT_TRUE(fluid->normal(Vec<2>(0.5, 0.75)).isApprox(Vec<2>(0, -1)));
    auto both = shapeFrom<2>(
        "{ type union; shapes ({ type circle; centre (0 0); radius 1; } { type circle; centre (3 0); radius 1; }); }");
    EXPECT_TRUE(both->inside(Vec<2>(3, 0.5)));
    EXPECT_FALSE(both->inside(Vec<2>(1.5, 0)));
    auto lens = shapeFrom<2>("{ type intersection; shapes ({ type circle; centre (0 0); radius 1; } { type circle; "
                             "centre (1 0); radius 1; }); }");
    EXPECT_TRUE(lens->inside(Vec<2>(0.5, 0)));
    EXPECT_FALSE(lens->inside(Vec<2>(-0.5, 0)));
    auto single = shapeFrom<2>("{ type union; shapes ({ type circle; centre (0 0); radius 1; }); }");
    EXPECT_NEAR(single->signedDistance(Vec<2>(2, 0)), 1.0, 1e-15);
}

TEST(ShapeDictionary, BuildsEveryTypeIn3D) {
    EXPECT_NEAR(shapeFrom<3>("{ type box; min (0 0 0); max (1 1 1); }")->signedDistance(Vec<3>(2, 2, 2)),
                std::sqrt(3.0), 1e-15);
    EXPECT_NEAR(shapeFrom<3>("{ type sphere; centre (0 0 0); radius 1; }")->signedDistance(Vec<3>(0, 0, 3)), 2.0,
                1e-15);
    EXPECT_NEAR(
        shapeFrom<3>("{ type cylinder; point1 (0 0 0); point2 (2 0 0); radius 1; }")->signedDistance(Vec<3>(3, 0, 0)),
        1.0, 1e-15);
    EXPECT_NEAR(shapeFrom<3>("{ type halfSpace; point (0 0 1); normal (0 0 1); }")->signedDistance(Vec<3>(5, 5, 0)),
                -1.0, 1e-15);
    // Nested arbitrarily: a box minus (the union of a sphere and a cylinder).
    auto s = shapeFrom<3>(R"({
        type difference;
        shapes
        (
            { type box; min (0 0 0); max (1 1 1); }
            {
                type union;
                shapes
                (
                    { type sphere; centre (0.5 0.5 0.5); radius 0.2; }
                    { type cylinder; point1 (0.1 0.1 0.1); point2 (0.1 0.1 0.9); radius 0.05; }
                );
            }
        );
    })");
    EXPECT_FALSE(s->inside(Vec<3>(0.5, 0.5, 0.5)));
    EXPECT_FALSE(s->inside(Vec<3>(0.1, 0.1, 0.5)));
    EXPECT_TRUE(s->inside(Vec<3>(0.8, 0.8, 0.8)));
}

TEST(ShapeDictionary, UnknownTypeListsTheValidNames) {
    const InputError e = errorFrom<2>("{ type sphear; centre (0 0); radius 1; }");
    EXPECT_TRUE(mentions(e, "sphear")) << e.what();
    for (const char* name : {"box", "rectangle", "sphere", "circle", "halfSpace", "halfPlane", "polygon", "union",
                             "intersection", "difference"})
        EXPECT_TRUE(mentions(e, name)) << name << " missing from: " << e.what();
    EXPECT_FALSE(mentions(e, "cylinder")) << e.what();
}

TEST(ShapeDictionary, CylinderIsNotA2DType) {
    const InputError e = errorFrom<2>("{ type cylinder; point1 (0 0); point2 (0 1); radius 1; }");
    EXPECT_TRUE(mentions(e, "cylinder")) << e.what();
    EXPECT_TRUE(mentions(e, "polygon")) << e.what();
}

TEST(ShapeDictionary, TwoDimensionalNamesAreNot3DTypes) {
    for (const char* text :
         {"{ type polygon; points ((0 0) (1 0) (0 1)); }", "{ type rectangle; min (0 0 0); max (1 1 1); }",
          "{ type circle; centre (0 0 0); radius 1; }", "{ type halfPlane; point (0 0 0); normal (0 0 1); }"}) {
        const InputError e = errorFrom<3>(text);
        EXPECT_TRUE(mentions(e, "cylinder")) << e.what();
    }
}

TEST(ShapeDictionary, MissingRadiusIsReported) {
    const InputError e = errorFrom<2>("{ type circle; centre (0 0); }");
    EXPECT_EQ(e.keyword(), "radius") << e.what();
    EXPECT_EQ(e.where().file, "geometryDict") << e.what();
}

TEST(ShapeDictionary, NonPositiveRadiusIsReportedWithItsLine) {
    const InputError e = errorFrom<3>("{\n    type sphere;\n    centre (0 0 0);\n    radius -0.1;\n}");
    EXPECT_EQ(e.keyword(), "radius") << e.what();
    EXPECT_EQ(e.where().line, 4) << e.what();
    EXPECT_EQ(errorFrom<3>("{ type cylinder; point1 (0 0 0); point2 (0 0 1); radius 0; }").keyword(), "radius");
}

TEST(ShapeDictionary, BoxWithMaxNotAboveMinIsReportedAtMax) {
    const InputError e = errorFrom<2>("{\n    type box;\n    min (0 0);\n    max (1 -1);\n}");
    EXPECT_EQ(e.keyword(), "max") << e.what();
    EXPECT_EQ(e.where().line, 4) << e.what();
    EXPECT_TRUE(mentions(e, "(1 -1)")) << e.what();
    EXPECT_EQ(errorFrom<3>("{ type box; min (0 0 0); max (1 1 0); }").keyword(), "max");
}

TEST(ShapeDictionary, VectorOfTheWrongSizeIsReported) {
    EXPECT_EQ(errorFrom<2>("{ type circle; centre (0 0 0); radius 1; }").keyword(), "centre");
    EXPECT_EQ(errorFrom<2>("{ type box; min (0 0 0); max (1 1 1); }").keyword(), "min");
    EXPECT_EQ(errorFrom<3>("{ type sphere; centre (0 0); radius 1; }").keyword(), "centre");
    EXPECT_EQ(errorFrom<2>("{ type polygon; points ((0 0) (1 0 0) (0 1)); }").keyword(), "points");
}

TEST(ShapeDictionary, PolygonWithTwoPointsIsReported) {
    const InputError e = errorFrom<2>("{ type polygon; points ((0 0) (1 0)); }");
    EXPECT_EQ(e.keyword(), "points") << e.what();
    EXPECT_TRUE(mentions(e, "at least 3")) << e.what();
}

TEST(ShapeDictionary, DegenerateOrSelfIntersectingPolygonIsReported) {
    EXPECT_EQ(errorFrom<2>("{ type polygon; points ((0 0) (1 1) (2 2)); }").keyword(), "points");
    const InputError e = errorFrom<2>("{ type polygon; points ((0 0) (2 2) (2 0) (0 1)); }");
    EXPECT_EQ(e.keyword(), "points");
    EXPECT_TRUE(mentions(e, "simple")) << e.what();
}

TEST(ShapeDictionary, ZeroNormalAndCoincidentCylinderEndsAreReported) {
    EXPECT_EQ(errorFrom<2>("{ type halfPlane; point (0 0); normal (0 0); }").keyword(), "normal");
    EXPECT_EQ(errorFrom<3>("{ type cylinder; point1 (1 1 1); point2 (1 1 1); radius 1; }").keyword(), "point2");
}

TEST(ShapeDictionary, CombinationsNeedEnoughShapes) {
    const InputError e = errorFrom<2>("{ type difference; shapes ({ type circle; centre (0 0); radius 1; }); }");
    EXPECT_EQ(e.keyword(), "shapes") << e.what();
    EXPECT_TRUE(mentions(e, "at least 2")) << e.what();
    EXPECT_EQ(errorFrom<2>("{ type union; shapes (); }").keyword(), "shapes");
    EXPECT_EQ(errorFrom<3>("{ type intersection; }").keyword(), "shapes");
}

TEST(ShapeDictionary, NestedShapesAreCheckedToo) {
    const InputError e = errorFrom<2>("{\n type union;\n shapes\n (\n  { type circle; centre (0 0); radius 1; }\n  { "
                                      "type circle; centre (0 0); radius -1; }\n );\n}");
    EXPECT_EQ(e.keyword(), "radius") << e.what();
    EXPECT_EQ(e.where().line, 6) << e.what();
    EXPECT_TRUE(mentions(errorFrom<2>("{ type union; shapes ({ type ellipse; }); }"), "circle"));
}

TEST(ShapeDictionary, UnknownKeyIsReported) {
    const InputError e = errorFrom<2>("{ type circle; centre (0 0); radius 1; raduis 2; }");
    EXPECT_EQ(e.keyword(), "raduis") << e.what();
}

TEST(ShapeDictionary, EveryKeyIsDocumented) {
    for (const TypeTable* table :
         {static_cast<const TypeTable*>(&shapeSelector<2>()), static_cast<const TypeTable*>(&shapeSelector<3>())})
        for (const std::string& type : table->typeNames())
            for (const KeySpec& key : table->keysOf(type, {}).specs())
                EXPECT_FALSE(key.doc().empty()) << type << "." << key.name();
}
