// SPDX-License-Identifier: GPL-3.0-or-later
// SpacingField in time: refinement zones whose h follows a table (adaptive refinement, paper §7.1).
#include "GeometryTestSupport.hpp"

#include "core/Dictionary.hpp"
#include "core/Error.hpp"
#include "geometry/SpacingField.hpp"

#include <stdexcept>

using namespace conflux;
using namespace conflux::test;

namespace {

/// The tutorial's zone: a box, h 0.04 -> 0.02 -> 0.04 over (0, 0.5, 1, 1.5) s, blending over 0.1.
const char* const tutorialSpacing = R"(
    spacing
    {
        h       0.04;
        refinementZones
        (
            { shape { type box; min (0.25 0.15); max (0.75 0.5); } hTable ((0 0.04) (0.5 0.02) (1 0.02) (1.5 0.04)); transition 0.1; }
        );
    }
)";

template <int D> SpacingField<D> spacingFrom(const std::string& text) {
    return SpacingField<D>::fromDict(Dictionary::readString(text, "pointCloudDict").subDict("spacing"));
}

/// The InputError thrown while reading (a failure if none is).
InputError errorOf(const std::string& text) {
    try {
        spacingFrom<2>(text);
    } catch (const InputError& e) {
        return e;
    }
    ADD_FAILURE() << "no InputError for " << text;
    return InputError(SourceLocation{}, "", "");
}

std::string zoneWith(const std::string& entries) {
    return "spacing\n{\n    h 0.04;\n    refinementZones\n    (\n        { shape { type box; min (0 0); max (1 1); } " +
           entries + " }\n    );\n}\n";
}

} // namespace

TEST(SpacingFieldTime, ParsesTheHeaderUsageSnippet) {
    testing::internal::CaptureStderr();
    const SpacingField<2> h = spacingFrom<2>(R"(
    spacing
    {
        h       0.01;                 // h outside every zone [m]
        refinementZones
        (
            { shape { type sphere; centre (0.5 0.5); radius 0.1; } h 0.005; transition 0.05; }
            // h in time: (time h) pairs, linear between them, held at the end values beyond
            { shape { type box; min (0.2 0.2); max (0.4 0.4); } hTable ((0 0.01) (1 0.005) (2 0.01)); transition 0.05; }
        );
    }
    )");
    testing::internal::GetCapturedStderr();
    ASSERT_EQ(h.zones().size(), 2u);
    EXPECT_TRUE(h.zones()[0].hTable.empty());
    ASSERT_EQ(h.zones()[1].hTable.size(), 3u);
    EXPECT_TRUE(h.timeVarying());
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.3, 0.3)), 0.01); // t = 0: the table's first value
    EXPECT_DOUBLE_EQ(h.at(1)(Vec<2>(0.3, 0.3)), 0.005);
    EXPECT_DOUBLE_EQ(h.at(1)(Vec<2>(0.5, 0.5)), 0.005); // the constant zone is unchanged
}

TEST(SpacingFieldTime, InterpolatesLinearlyAndHoldsTheEndValues) {
    const std::vector<std::pair<double, double>> table{{0, 0.04}, {0.5, 0.02}, {1, 0.02}, {1.5, 0.04}};
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, -1), 0.04);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 0), 0.04);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 0.25), 0.03);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 0.5), 0.02);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 0.75), 0.02);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 1.125), 0.025);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 1.5), 0.04);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate(table, 7), 0.04);
    EXPECT_DOUBLE_EQ(SpacingField<2>::interpolate({{3, 0.1}}, 0), 0.1);
    EXPECT_THROW(SpacingField<2>::interpolate({}, 0), std::invalid_argument);
}

TEST(SpacingFieldTime, TheFieldReadIsAtTimeZeroAndAtMovesItInTime) {
    const SpacingField<2> h = spacingFrom<2>(tutorialSpacing);
    const Vec<2> centre(0.5, 0.3);
    // t = 0 is uniform: pointCloudGenerate gives the cloud of a case without the zone.
    EXPECT_DOUBLE_EQ(h(centre), 0.04);
    EXPECT_DOUBLE_EQ(h.minimum(), 0.04);
    EXPECT_DOUBLE_EQ(h.at(0.25)(centre), 0.03);
    EXPECT_DOUBLE_EQ(h.at(0.25).minimum(), 0.03);
    EXPECT_DOUBLE_EQ(h.at(0.75)(centre), 0.02);
    // at() keeps the tables: a field at one time goes to any other, and back.
    EXPECT_DOUBLE_EQ(h.at(0.75).at(1.25)(centre), 0.03);
    EXPECT_DOUBLE_EQ(h.at(0.75).at(0)(centre), 0.04);
    EXPECT_DOUBLE_EQ(h.at(2)(centre), 0.04);
    EXPECT_DOUBLE_EQ(h.at(0.75).maximum(), 0.04);
}

TEST(SpacingFieldTime, BlendsAcrossTheTransitionAtEveryTime) {
    const SpacingField<2> h = spacingFrom<2>(tutorialSpacing).at(0.75); // zone h 0.02
    // Along y = 0.3 from the box's right side (x = 0.75): smoothstep of d / 0.1.
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.75, 0.3)), 0.02);
    EXPECT_NEAR(h(Vec<2>(0.80, 0.3)), 0.02 + 0.02 * 0.5, 1e-15);
    EXPECT_NEAR(h(Vec<2>(0.775, 0.3)), 0.02 + 0.02 * (0.0625 * (3 - 0.5)), 1e-15);
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.85, 0.3)), 0.04);
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.95, 0.3)), 0.04);
    // Continuous and gentle: no jump of h between points 1 mm apart anywhere on the ray.
    double previous = h(Vec<2>(0.5, 0.3));
    for (double x = 0.501; x <= 1.0; x += 0.001) {
        const double hx = h(Vec<2>(x, 0.3));
        EXPECT_LE(std::abs(hx - previous), 0.3 * 0.001 + 1e-12) << "x = " << x;
        previous = hx;
    }
}

TEST(SpacingFieldTime, ATableValueAboveTheBaseLeavesTheBase) {
    const SpacingField<2> h = spacingFrom<2>(zoneWith("hTable ((0 0.02) (1 0.08));"));
    EXPECT_DOUBLE_EQ(h.at(0)(Vec<2>(0.5, 0.5)), 0.02);
    EXPECT_DOUBLE_EQ(h.at(1)(Vec<2>(0.5, 0.5)), 0.04);
}

TEST(SpacingFieldTime, AStaticFieldIsNotTimeVarying) {
    EXPECT_FALSE(spacingFrom<2>("spacing { h 0.02; }").timeVarying());
    testing::internal::CaptureStderr();
    EXPECT_FALSE(spacingFrom<2>(zoneWith("h 0.01; transition 0.1;")).timeVarying());
    EXPECT_FALSE(spacingFrom<2>(zoneWith("hTable ((0 0.01)); transition 0.1;")).timeVarying());
    testing::internal::GetCapturedStderr();
}

TEST(SpacingFieldTime, WarnsAboutTheSteepestTransitionTheTableAsksFor) {
    // 0.04 at t = 0 is gentle, but 1.5 (0.04 - 0.01) / 0.1 = 0.45 > 0.3 at t = 1.
    testing::internal::CaptureStderr();
    spacingFrom<2>(zoneWith("hTable ((0 0.04) (1 0.01)); transition 0.1;"));
    const std::string steep = testing::internal::GetCapturedStderr();
    EXPECT_NE(steep.find("smallest h 0.01"), std::string::npos) << steep;
    testing::internal::CaptureStderr();
    spacingFrom<2>(zoneWith("hTable ((0 0.04) (1 0.03)); transition 0.1;"));
    const std::string gentle = testing::internal::GetCapturedStderr();
    EXPECT_EQ(gentle.find("transition"), std::string::npos) << gentle;
}

TEST(SpacingFieldTime, RejectsBadTablesWithTheFileAndLine) {
    // The zone sits on line 6 of zoneWith's text.
    const auto check = [](const std::string& entries, const std::string& keyword, const std::string& words) {
        const InputError e = errorOf(zoneWith(entries));
        EXPECT_EQ(e.keyword(), keyword) << entries;
        EXPECT_EQ(e.where().line, 6) << entries;
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    };
    check("h 0.02; hTable ((0 0.02) (1 0.01));", "hTable", "not both");
    check("transition 0.1;", "h", "hTable");
    check("hTable ((0 0.02) (0 0.01));", "hTable", "strictly increasing");
    check("hTable ((1 0.02) (0.5 0.01));", "hTable", "strictly increasing");
    check("hTable ((0 0.02) (1 0));", "hTable", "h > 0");
    check("hTable ((0 0.02) (1 -0.01));", "hTable", "h > 0");
    check("hTable ();", "hTable", "at least one");
    check("hTable ((0 0.02 3));", "hTable", "");
    check("hTable (0.02);", "hTable", "");
    check("htable ((0 0.02));", "htable", "hTable"); // misspelt: the nearest declared key
}

TEST(SpacingFieldTime, TheConstructorRejectsABadTable) {
    const auto box = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    using Zone = SpacingField<2>::Zone;
    EXPECT_THROW(SpacingField<2>(0.04, {Zone{box, 0.02, 0.1, {{0, 0.02}, {0, 0.01}}}}), std::invalid_argument);
    EXPECT_THROW(SpacingField<2>(0.04, {Zone{box, 0.02, 0.1, {{0, 0.02}, {1, -1}}}}), std::invalid_argument);
    EXPECT_NO_THROW(SpacingField<2>(0.04, {Zone{box, 0.02, 0.1, {{0, 0.02}, {1, 0.01}}}}));
}

// A zone with `frame BODY;` rides with the body: placed() puts it where the body is (a car's refinement zone).
TEST(SpacingFieldMoving, AZoneWithAFrameGoesWhereItsBodyIs) {
    const SpacingField<2> h = spacingFrom<2>(zoneWith("h 0.02; transition 0.1; frame car;"));
    EXPECT_TRUE(h.moving());
    EXPECT_FALSE(h.timeVarying());
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.5, 0.5)), 0.02); // as written (the body at t = 0)
    RigidState<2> moved;
    moved.c = Vec<2>(2, 0); // 2 m to the right
    moved.R << 0, -1, 1, 0;  // and turned a quarter about the origin: the box (0 0)-(1 1) is now (1 0)-(2 1)
    const auto placementOf = [&](const std::string& body) { return body == "car" ? &moved : nullptr; };
    const SpacingField<2> now = h.placed(placementOf, {"car"});
    EXPECT_DOUBLE_EQ(now(Vec<2>(1.5, 0.5)), 0.02);
    EXPECT_DOUBLE_EQ(now(Vec<2>(0.5, 0.5)), 0.04); // where the zone was
    EXPECT_NEAR(now(Vec<2>(2.05, 0.5)), 0.02 + 0.02 * 0.5, 1e-15); // mid-transition beside the moved box
    EXPECT_DOUBLE_EQ(now.at(3)(Vec<2>(1.5, 0.5)), 0.02);           // at() keeps the placement
    // placed() from the field as written, not on top of an earlier placement.
    EXPECT_DOUBLE_EQ(now.placed(placementOf, {"car"})(Vec<2>(1.5, 0.5)), 0.02);
    // A fixed zone beside it is not moved.
    const SpacingField<2> both = spacingFrom<2>(
        "spacing { h 0.04; refinementZones ( { shape { type box; min (0 0); max (1 1); } h 0.02; frame car; }\n"
        "                                    { shape { type box; min (5 5); max (6 6); } h 0.03; } ); }");
    EXPECT_DOUBLE_EQ(both.placed(placementOf, {"car"})(Vec<2>(5.5, 5.5)), 0.03);
}

TEST(SpacingFieldMoving, AnUnknownBodyIsAnInputErrorAtItsFrameEntry) {
    const SpacingField<2> h = spacingFrom<2>("spacing\n{\n    h 0.04;\n    refinementZones\n    (\n"
                                             "        { shape { type box; min (0 0); max (1 1); } h 0.02;\n"
                                             "          frame lorry; }\n    );\n}\n");
    try {
        h.placed([](const std::string&) { return static_cast<const RigidState<2>*>(nullptr); }, {"car", "wheel"});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_EQ(e.where().line, 7);
        EXPECT_EQ(e.keyword(), "frame");
        EXPECT_NE(std::string(e.what()).find("car wheel"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("lorry"), std::string::npos) << e.what();
    }
}
