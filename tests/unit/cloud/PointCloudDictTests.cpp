// SPDX-License-Identifier: GPL-3.0-or-later
// system/pointCloudDict: the tutorial-style dictionary is read, and bad input names the file, line and key.
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"

#include <gtest/gtest.h>

using namespace conflux;

namespace {

const char* damBreak = R"(
FoamFile { version 2.0; format ascii; class dictionary; object pointCloudDict; }
dimension       2;
spacing         { h 0.01; }
fluid           { type box; min (0 0); max (0.05715 0.1143); }
walls
(
    {
        name        tank;
        shape       { type box; min (0 0); max (0.28575 0.2286); }
        fluidSide   inside;
    }
);
)";

std::string errorOf(const std::string& text) {
    try {
        readPointCloudSpec<2>(Dictionary::readString(text, "system/pointCloudDict"));
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

class PointCloudDict : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

} // namespace

TEST_F(PointCloudDict, ReadsTheDamBreakDictionaryWithDefaults) {
    const auto spec = readPointCloudSpec<2>(Dictionary::readString(damBreak, "system/pointCloudDict"));
    EXPECT_DOUBLE_EQ(spec.spacingRatio, 0.37);
    EXPECT_EQ(spec.candidates, 15);
    EXPECT_EQ(spec.seed, 1u);
    ASSERT_EQ(spec.walls.size(), 1u);
    EXPECT_EQ(spec.walls[0].name, "tank");
    EXPECT_TRUE(spec.walls[0].fluidInside);
    EXPECT_EQ(spec.walls[0].points, WallPoints::whole); // the default: the dry tank gets wall points too
    EXPECT_TRUE(spec.fluid->inside(Vec<2>(0.02, 0.05)));
    EXPECT_DOUBLE_EQ(spec.spacing(Vec<2>(0, 0)), 0.01);
    const Cloud<2> c = generatePointCloud(spec);
    EXPECT_GT(c.count(PointKind::wall), 0u);
    EXPECT_GT(c.count(PointKind::freeSurface), 0u);
    EXPECT_GT(c.count(PointKind::interior), 0u);
}

TEST_F(PointCloudDict, NonPositiveSpacingIsRejectedWithFileLineAndKey) {
    const std::string e = errorOf("dimension 2;\nspacing\n{\n    h -0.01;\n}\nfluid { type box; min (0 0); max (1 1); }\n");
    EXPECT_NE(e.find("pointCloudDict:4"), std::string::npos) << e;
    EXPECT_NE(e.find("'h'"), std::string::npos) << e;
}

TEST_F(PointCloudDict, ZeroSpacingIsRejected) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0; }\nfluid { type box; min (0 0); max (1 1); }\n");
    EXPECT_NE(e.find("pointCloudDict:2"), std::string::npos) << e;
    EXPECT_NE(e.find("'h'"), std::string::npos) << e;
}

TEST_F(PointCloudDict, MisspeltKeySuggestsTheNearestOne) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0.1; }\nspacingRatoi 0.3;\nfluid { type box; min (0 0); max (1 1); }\n");
    EXPECT_NE(e.find("pointCloudDict:3"), std::string::npos) << e;
    EXPECT_NE(e.find("spacingRatio"), std::string::npos) << e;
}

TEST_F(PointCloudDict, UnknownShapeTypeListsTheValidOnes) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0.1; }\nfluid { type cube; min (0 0); max (1 1); }\n");
    EXPECT_NE(e.find("pointCloudDict:3"), std::string::npos) << e;
    EXPECT_NE(e.find("box"), std::string::npos) << e;
    EXPECT_NE(e.find("polygon"), std::string::npos) << e;
}

TEST_F(PointCloudDict, MissingFluidIsRejected) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0.1; }\n");
    EXPECT_NE(e.find("fluid"), std::string::npos) << e;
}

TEST_F(PointCloudDict, DuplicateWallNamesAreRejected) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0.1; }\nfluid { type box; min (0 0); max (1 1); }\n"
                                  "walls (\n{ name a; shape { type box; min (0 0); max (1 1); } }\n"
                                  "{ name a; shape { type box; min (0 0); max (2 2); } }\n);\n");
    EXPECT_NE(e.find("pointCloudDict:6"), std::string::npos) << e;
    EXPECT_NE(e.find("'a'"), std::string::npos) << e;
}

TEST_F(PointCloudDict, WrongSideKeywordIsRejected) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0.1; }\nfluid { type box; min (0 0); max (1 1); }\n"
                                  "walls ( { name a; shape { type box; min (0 0); max (1 1); } fluidSide in; } );\n");
    EXPECT_NE(e.find("pointCloudDict:4"), std::string::npos) << e;
    EXPECT_NE(e.find("fluidSide"), std::string::npos) << e;
}

TEST_F(PointCloudDict, WallPointsSelectsWholeOrWettedWalls) {
    const char* text = "dimension 2;\nspacing { h 0.1; }\nfluid { type box; min (0 0); max (1 1); }\n"
                       "walls (\n{ name a; shape { type box; min (0 0); max (2 2); } wallPoints wetted; }\n"
                       "{ name b; shape { type box; min (-1 -1); max (3 3); } wallPoints whole; }\n);\n";
    const auto spec = readPointCloudSpec<2>(Dictionary::readString(text, "system/pointCloudDict"));
    ASSERT_EQ(spec.walls.size(), 2u);
    EXPECT_EQ(spec.walls[0].points, WallPoints::wetted);
    EXPECT_EQ(spec.walls[1].points, WallPoints::whole);
}

TEST_F(PointCloudDict, UnknownWallPointsValueNamesTheValidOnes) {
    const std::string e = errorOf("dimension 2;\nspacing { h 0.1; }\nfluid { type box; min (0 0); max (1 1); }\n"
                                  "walls\n(\n"
                                  "    { name a; shape { type box; min (0 0); max (1 1); } wallPoints dry; }\n);\n");
    EXPECT_NE(e.find("pointCloudDict:6"), std::string::npos) << e;
    EXPECT_NE(e.find("wallPoints"), std::string::npos) << e;
    EXPECT_NE(e.find("whole"), std::string::npos) << e;
    EXPECT_NE(e.find("wetted"), std::string::npos) << e;
    EXPECT_NE(e.find("dry"), std::string::npos) << e;
}

// Issue 28's probe: h 1e-5 in the dam break (about 5e8 points) ran for ever, memory growing by 15 MB/s; now the
// estimate stops it before generating, at the spacing's line. The estimate is within 25 % of the fluid points the
// generator makes (measured: 477 against 407 at h 0.01, 1.17: the estimate counts the surface's points as
// interior ones, and the surface layer is sparser).
TEST_F(PointCloudDict, ASpacingThatAsksForMoreThanMaxPointsIsAnError) {
    std::string text = damBreak;
    const auto spec = readPointCloudSpec<2>(Dictionary::readString(text, "system/pointCloudDict"));
    EXPECT_EQ(spec.maxPoints, 2e7);
    const Cloud<2> c = generatePointCloud(spec);
    const double fluid = static_cast<double>(c.size() - c.count(PointKind::wall));
    const double estimate = estimatedFluidPoints(spec);
    EXPECT_NEAR(estimate / fluid, 1.0, 0.25);

    text.replace(text.find("h 0.01;"), 7, "h 1e-5;");
    const auto fine = readPointCloudSpec<2>(Dictionary::readString(text, "system/pointCloudDict"));
    std::string m;
    try {
        generatePointCloud(fine);
    } catch (const InputError& e) {
        m = e.what();
    }
    EXPECT_NE(m.find("system/pointCloudDict:4: keyword 'spacing': expected a spacing that asks for at most maxPoints = "
                     "20000000 points, got about 4.8e+08 fluid points"),
              std::string::npos)
        << m;
    text.replace(text.find("h 1e-5;"), 7, "h 0.001;");
    EXPECT_NO_THROW(readPointCloudSpec<2>(Dictionary::readString(text + "maxPoints 1e6;", "system/pointCloudDict")));
    const auto capped = readPointCloudSpec<2>(Dictionary::readString(text + "maxPoints 1e4;", "system/pointCloudDict"));
    try {
        generatePointCloud(capped);
        ADD_FAILURE() << "maxPoints 1e4 did not stop the generation";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "spacing") << e.what();
        EXPECT_EQ(e.where().str(), "system/pointCloudDict:4") << e.what();
        EXPECT_NE(std::string(e.what()).find("maxPoints = 10000"), std::string::npos) << e.what();
    }
}
