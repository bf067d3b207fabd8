// SPDX-License-Identifier: GPL-3.0-or-later
// SpacingField built from its `spacing` dictionary.
#include "GeometryTestSupport.hpp"

#include "core/Dictionary.hpp"
#include "core/Error.hpp"
#include "geometry/SpacingField.hpp"

using namespace conflux;
using namespace conflux::test;

namespace {

template <int D> SpacingField<D> spacingFrom(const std::string& text) {
    return SpacingField<D>::fromDict(Dictionary::readString(text, "pointCloudDict").subDict("spacing"));
}

/// The keyword of the InputError thrown while reading (empty, and a failure, if none is thrown).
template <int D> std::string badKey(const std::string& text) {
    try {
        spacingFrom<D>(text);
    } catch (const InputError& e) {
        return e.keyword();
    }
    ADD_FAILURE() << "no InputError for " << text;
    return "";
}

} // namespace

TEST(SpacingFieldDictionary, ParsesTheHeaderUsageSnippet) {
    const SpacingField<2> h = spacingFrom<2>(R"(
    spacing
    {
        h       0.01;                 // h outside every zone [m]
        refinementZones
        (
            { shape { type sphere; centre (0.5 0.5); radius 0.1; } h 0.005; transition 0.05; }
        );
    }
    )");
    EXPECT_DOUBLE_EQ(h.base(), 0.01);
    ASSERT_EQ(h.zones().size(), 1u);
    EXPECT_DOUBLE_EQ(h.zones()[0].h, 0.005);
    EXPECT_DOUBLE_EQ(h.zones()[0].transition, 0.05);
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.5, 0.5)), 0.005);
    EXPECT_DOUBLE_EQ(h(Vec<2>(0.9, 0.5)), 0.01);
    EXPECT_DOUBLE_EQ(h.minimum(), 0.005);
}

TEST(SpacingFieldDictionary, ZonesAreOptionalAndTransitionDefaultsToSharp) {
    const SpacingField<3> uniform = spacingFrom<3>("spacing { h 0.02; }");
    EXPECT_TRUE(uniform.zones().empty());
    EXPECT_DOUBLE_EQ(uniform(Vec<3>(1, 2, 3)), 0.02);
    testing::internal::CaptureStderr();
    const SpacingField<3> sharp = spacingFrom<3>(
        "spacing { h 0.02; refinementZones ( { shape { type box; min (0 0 0); max (1 1 1); } h 0.01; } ); }");
    testing::internal::GetCapturedStderr();
    ASSERT_EQ(sharp.zones().size(), 1u);
    EXPECT_DOUBLE_EQ(sharp.zones()[0].transition, 0.0);
}

TEST(SpacingFieldDictionary, WarnsAboutASteepTransition) {
    testing::internal::CaptureStderr();
    spacingFrom<2>("spacing { h 0.01; refinementZones ( { shape { type circle; centre (0 0); radius 1; } h 0.005; "
                   "transition 0.01; } ); }");
    const std::string steep = testing::internal::GetCapturedStderr();
    EXPECT_NE(steep.find("transition"), std::string::npos) << steep;
    // 1.5 (0.01 - 0.005) / 0.05 = 0.15 <= 0.3: quiet.
    testing::internal::CaptureStderr();
    spacingFrom<2>("spacing { h 0.01; refinementZones ( { shape { type circle; centre (0 0); radius 1; } h 0.005; "
                   "transition 0.05; } ); }");
    const std::string gentle = testing::internal::GetCapturedStderr();
    EXPECT_EQ(gentle.find("transition"), std::string::npos) << gentle;
}

TEST(SpacingFieldDictionary, RejectsBadInput) {
    EXPECT_EQ(badKey<2>("spacing { }"), "h");
    EXPECT_EQ(badKey<2>("spacing { h -0.01; }"), "h");
    EXPECT_EQ(badKey<2>("spacing { h 0.01; refinementZones ( { h 0.005; } ); }"), "shape");
    EXPECT_EQ(
        badKey<2>("spacing { h 0.01; refinementZones ( { shape { type circle; centre (0 0); radius 1; } h 0; } ); }"),
        "h");
    EXPECT_EQ(badKey<2>("spacing { h 0.01; refinementZones ( { shape { type circle; centre (0 0); radius 1; } h 0.005; "
                        "transition -1; } ); }"),
              "transition");
    EXPECT_EQ(
        badKey<2>(
            "spacing { h 0.01; refinementZones ( { shape { type circle; centre (0 0); radius -1; } h 0.005; } ); }"),
        "radius");
    EXPECT_EQ(
        badKey<3>(
            "spacing { h 0.01; refinementZones ( { shape { type circle; centre (0 0); radius 1; } h 0.005; } ); }"),
        "type");
}

TEST(SpacingFieldDictionary, EveryKeyIsDocumented) {
    for (const KeySpec& key : SpacingField<2>::keys().specs())
        EXPECT_FALSE(key.doc().empty()) << key.name();
    EXPECT_NE(SpacingField<3>::keys().find("refinementZones"), nullptr);
}
