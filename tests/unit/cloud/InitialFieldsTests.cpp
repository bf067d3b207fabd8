// SPDX-License-Identifier: GPL-3.0-or-later
// InitialFields (setCloudFields' system/setFieldsDict): defaults, regions in order, expressions, and the
// errors of unknown fields, mismatched types, empty regions and non-finite values.
#include "cloud/InitialFields.hpp"

#include "../core/TestSupport.hpp"

#include <gtest/gtest.h>

namespace conflux::test {
namespace {

// A 11 x 11 grid on the unit square: the outer ring wall points, the rest interior.
Cloud<2> gridCloud() {
    Cloud<2> c;
    c.wallPatches() = {"tank"};
    for (int i = 0; i <= 10; ++i) {
        for (int j = 0; j <= 10; ++j) {
            const bool wall = i == 0 || j == 0 || i == 10 || j == 10;
            const std::size_t k = c.add(Vec<2>(0.1 * i, 0.1 * j), wall ? PointKind::wall : PointKind::interior,
                                        wall ? Vec<2>(0, -1) : Vec<2>::Zero(), 0.25);
            c.patch()[k] = wall ? 0 : -1;
        }
    }
    c.scalarField("temperature");
    return c;
}

InitialFields<2> read(const std::string& text, const Cloud<2>& cloud) {
    return readInitialFields<2>(Dictionary::readString(text, "system/setFieldsDict"), cloud);
}

TEST(InitialFields, DefaultsThenRegionsInOrderOnTheFluidPointsOnly) {
    Cloud<2> cloud = gridCloud();
    const InitialFields<2> f = read("defaultFieldValues { velocity (1 0); dye 0; }\n"
                                    "regions (\n"
                                    "  { shape { type box; min (0 0); max (0.55 1); } fieldValues { velocity (\"2*y\" -1); dye 1; } }\n"
                                    "  { shape { type box; min (0 0); max (0.25 1); } fieldValues { dye \"x + 10\"; temperature 300; } }\n"
                                    ");\n",
                                    cloud);
    const std::vector<std::size_t> counts = f.apply(cloud);
    ASSERT_EQ(counts.size(), 2u);
    EXPECT_EQ(counts[0], 5u * 9u); // x = 0.1 ... 0.5, y = 0.1 ... 0.9
    EXPECT_EQ(counts[1], 2u * 9u);
    const auto& v = cloud.vectorField("velocity");
    const auto& dye = cloud.scalarField("dye");
    const auto& T = cloud.scalarField("temperature");
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<2> x = cloud.positions()[i];
        if (cloud.kinds()[i] == PointKind::wall) {
            EXPECT_EQ(v[i], Vec<2>::Zero()) << "wall points take their wall's velocity in the solver";
            EXPECT_EQ(dye[i], 0.0);
            continue;
        }
        if (x.x() < 0.25) {
            EXPECT_EQ(dye[i], x.x() + 10);
            EXPECT_EQ(T[i], 300);
        } else if (x.x() < 0.55) {
            EXPECT_EQ(dye[i], 1);
            EXPECT_EQ(T[i], 0);
        } else {
            EXPECT_EQ(dye[i], 0);
        }
        if (x.x() < 0.55) {
            EXPECT_EQ(v[i], Vec<2>(2 * x.y(), -1));
        } else {
            EXPECT_EQ(v[i], Vec<2>(1, 0));
        }
    }
}

TEST(InitialFields, VectorComponentsMayBeWordsAndShapesAnyOfPointCloudDict) {
    Cloud<2> cloud = gridCloud();
    const InitialFields<2> f = read("regions ( { shape { type difference; shapes ( { type box; min (0 0); max (1 1); } "
                                    "{ type sphere; centre (0.5 0.5); radius 0.25; } ); } fieldValues { velocity (y -x); } } );",
                                    cloud);
    f.apply(cloud);
    const auto& v = cloud.vectorField("velocity");
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] == PointKind::wall) continue;
        const Vec<2> x = cloud.positions()[i];
        const bool in = (x - Vec<2>(0.5, 0.5)).norm() >= 0.25;
        EXPECT_EQ(v[i], in ? Vec<2>(x.y(), -x.x()) : Vec<2>::Zero()) << x.transpose();
    }
}

TEST(InitialFields, BadInputNamesTheFileLineAndWhatWasExpected) {
    const Cloud<2> cloud = gridCloud();
    const std::string box = "shape { type box; min (0 0); max (0.5 0.5); }";
    std::string m = inputError([&] { read("regions ( { " + box + " fieldValues { velocty (1 0); } } );", cloud); });
    EXPECT_TRUE(contains(m, "system/setFieldsDict:1: keyword 'velocty'")) << m;
    EXPECT_TRUE(contains(m, "a field of the cloud (velocity, pressure, temperature) or one given a value in defaultFieldValues")) << m;
    m = inputError([&] { read("defaultFieldValues {\n velocity 1;\n}", cloud); });
    EXPECT_TRUE(contains(m, "system/setFieldsDict:2: keyword 'velocity': expected a vector (2 components)")) << m;
    m = inputError([&] { read("defaultFieldValues { pressure (1 0); }", cloud); });
    EXPECT_TRUE(contains(m, "expected a scalar: 'pressure' is a scalar field")) << m;
    m = inputError([&] { read("defaultFieldValues { temperature (1 0); }", cloud); });
    EXPECT_TRUE(contains(m, "'temperature' is a scalar field")) << m;
    m = inputError([&] { read("defaultFieldValues { dye (0 0); }\nregions ( { " + box + " fieldValues {\n dye 1; } } );", cloud); });
    EXPECT_TRUE(contains(m, "system/setFieldsDict:3: keyword 'dye': expected a vector")) << m;
    m = inputError([&] { read("defaultFieldValues { velocity (1 0 0); }", cloud); });
    EXPECT_TRUE(contains(m, "a vector of 2 components (the cloud is 2D)")) << m;
    m = inputError([&] { read("defaultFieldValues { h 0.1; }", cloud); });
    EXPECT_TRUE(contains(m, "'h' is a core array of the cloud")) << m;
    m = inputError([&] { read("defaultFieldValues { mass 0.1; }", cloud); });
    EXPECT_TRUE(contains(m, "'mass' is computed by meshfreeFoam at the start")) << m;
    m = inputError([&] { read("defaultFieldValues { velocity (\"2*z\" 0); }", cloud); });
    EXPECT_TRUE(contains(m, "a variable (x, y, or the constants pi, e)")) << m;
    m = inputError([&] { read("defaultFieldValues { velocity { x 1; } }", cloud); });
    EXPECT_TRUE(contains(m, "not a sub-dictionary")) << m;
    m = inputError([&] { read("regions ( { shape { type box; min (0 0); } fieldValues { dye 1; } } );", cloud); });
    EXPECT_TRUE(contains(m, "'max'")) << m;
    m = inputError([&] { read("regions ( { fieldValues { velocity (0 0); } } );", cloud); });
    EXPECT_TRUE(contains(m, "'shape'")) << m;
    m = inputError([&] { read("fieldValues { velocity (0 0); }", cloud); });
    EXPECT_TRUE(contains(m, "'fieldValues'")) << m;
    m = inputError([&] { read("", cloud); });
    EXPECT_TRUE(contains(m, "the dictionary sets nothing")) << m;

    Cloud<2> copy = cloud;
    const InitialFields<2> empty = read("regions ( {\n shape { type box; min (2 2); max (3 3); } fieldValues { velocity (1 0); } } );", cloud);
    m = inputError([&] { empty.apply(copy); });
    EXPECT_TRUE(contains(m, "system/setFieldsDict:2: keyword 'shape': expected a region that holds fluid points, got none of the cloud's 81 fluid points")) << m;
    const InitialFields<2> nan = read("defaultFieldValues { velocity (\"sqrt(0.5 - x)\" 0); }", cloud);
    m = inputError([&] { nan.apply(copy); });
    EXPECT_TRUE(contains(m, "expected an expression with a finite value at every point it sets, got ")) << m;
    EXPECT_TRUE(contains(m, "nan at the point (0.6")) << m;
}

} // namespace
} // namespace conflux::test
