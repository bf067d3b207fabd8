// SPDX-License-Identifier: GPL-3.0-or-later
// Case: paths, time names and time directories.
#include "TestSupport.hpp"

#include "core/Case.hpp"

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;
using conflux::test::TempDir;

TEST(Case, NamesTimesInOpenFoamGeneralFormat) {
    EXPECT_EQ(Case::timeName(0), "0");
    EXPECT_EQ(Case::timeName(-0.0), "0");
    EXPECT_EQ(Case::timeName(0.05), "0.05");
    EXPECT_EQ(Case::timeName(1.25), "1.25");
    EXPECT_EQ(Case::timeName(1e-5), "1e-05");
    EXPECT_EQ(Case::timeName(100), "100");
    EXPECT_EQ(Case::timeName(0.1 + 0.2), "0.3"); // 8 significant digits hide round-off
    EXPECT_EQ(Case::timeName(12.3456789), "12.345679");
}

TEST(Case, BuildsPathsInsideTheCase) {
    const Case c("damBreak");
    EXPECT_EQ(c.system("controlDict"), std::filesystem::path("damBreak/system/controlDict"));
    EXPECT_EQ(c.constant("g"), std::filesystem::path("damBreak/constant/g"));
    EXPECT_EQ(c.timeDir(0.05) / "cloud.vtp", std::filesystem::path("damBreak/0.05/cloud.vtp"));
}

TEST(Case, ListsNumericTimeDirectoriesInTimeOrder) {
    TempDir dir;
    for (const char* name : {"0", "0.5", "10", "2", "1e-05", "constant", "system", "processor0"})
        std::filesystem::create_directories(dir.path() / name);
    dir.write("3", "a file, not a time directory");
    std::vector<std::string> names;
    for (const TimeDirectory& t : Case(dir.path()).times())
        names.push_back(t.name);
    EXPECT_EQ(names, (std::vector<std::string>{"0", "1e-05", "0.5", "2", "10"}));
    EXPECT_DOUBLE_EQ(Case(dir.path()).times().back().time, 10);
    EXPECT_TRUE(Case(dir.path() / "missing").times().empty());
}

TEST(Case, ReadsSystemAndConstantDictionaries) {
    TempDir dir;
    dir.write("system/controlDict", "endTime 1;\n");
    dir.write("constant/g", "value (0 -9.81);\n");
    const Case c(dir.path());
    EXPECT_EQ(c.readSystem("controlDict").get<int>("endTime"), 1);
    EXPECT_EQ(c.readConstant("g").getVector("value", 2), Eigen::Vector2d(0, -9.81));
}

TEST(Case, RejectsAMissingDictionaryNamingThePath) {
    TempDir dir;
    const std::string msg = inputError([&] { Case(dir.path()).readSystem("pointCloudDict"); });
    EXPECT_TRUE(contains(msg, (dir.path() / "system" / "pointCloudDict").string())) << msg;
}
