// SPDX-License-Identifier: GPL-3.0-or-later
// Dictionary: typed look-ups, their errors, editing and writing back.
#include "TestSupport.hpp"

#include "core/Dictionary.hpp"

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;
using conflux::test::TempDir;

namespace {
const std::string text = R"(FoamFile { version 2.0; format ascii; class dictionary; object pointCloudDict; }
dimension   2;
h           0.01;
big         1e3;
half        1.5;
huge        3e10;
word        abc;
origin      (0 0 0);
names       (left right top);
on          on;
maybe       maybe;
title       "a title";
several     1 2;
fluid       { type box; }
points      ((0 0) (1 1));
)";
Dictionary sample() {
    return Dictionary::readString(text, "system/pointCloudDict");
}
} // namespace

TEST(Dictionary, ReadsIntegersAndScalars) {
    const Dictionary d = sample();
    EXPECT_EQ(d.get<int>("dimension"), 2);
    EXPECT_EQ(d.get<long>("huge"), 30000000000L);
    EXPECT_EQ(d.get<int>("big"), 1000); // an integral value written as a scalar is an integer
    EXPECT_DOUBLE_EQ(d.get<double>("dimension"), 2.0);
    EXPECT_DOUBLE_EQ(d.get<double>("h"), 0.01);
}

TEST(Dictionary, RejectsAScalarWhereAnIntegerIsExpected) {
    const std::string msg = inputError([] { sample().get<int>("half"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:5: keyword 'half': expected an integer, got '1.5'")) << msg;
}

TEST(Dictionary, RejectsAnIntegerOutOfRange) {
    const std::string msg = inputError([] { sample().get<int>("huge"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:6: keyword 'huge': expected an integer that fits in 32 bits"))
        << msg;
}

TEST(Dictionary, RejectsAWordWhereAScalarIsExpected) {
    const std::string msg = inputError([] { sample().get<double>("word"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:7: keyword 'word': expected a scalar, got 'abc'")) << msg;
}

TEST(Dictionary, RejectsSeveralTokensWhereOneIsExpected) {
    const std::string msg = inputError([] { sample().get<double>("several"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:13: keyword 'several': expected a scalar, got '1 2'")) << msg;
}

TEST(Dictionary, ReadsEverySwitchSpelling) {
    const Dictionary d = Dictionary::readString("a yes; b no; c on; d off; e true; f false;");
    EXPECT_TRUE(d.get<bool>("a"));
    EXPECT_FALSE(d.get<bool>("b"));
    EXPECT_TRUE(d.get<bool>("c"));
    EXPECT_FALSE(d.get<bool>("d"));
    EXPECT_TRUE(d.get<bool>("e"));
    EXPECT_FALSE(d.get<bool>("f"));
    const std::string msg = inputError([] { sample().get<bool>("maybe"); });
    EXPECT_TRUE(contains(
        msg, "system/pointCloudDict:11: keyword 'maybe': expected a switch (yes/no/on/off/true/false), got 'maybe'"))
        << msg;
}

TEST(Dictionary, ReadsWordsAndQuotedStrings) {
    const Dictionary d = sample();
    EXPECT_EQ(d.get<std::string>("word"), "abc");
    EXPECT_EQ(d.get<std::string>("title"), "a title");
    const std::string msg = inputError([&] { d.get<std::string>("origin"); });
    EXPECT_TRUE(
        contains(msg, "system/pointCloudDict:8: keyword 'origin': expected a word or a quoted string, got '(0 0 0)'"))
        << msg;
}

TEST(Dictionary, ReadsVectorsOfTheRightSize) {
    const Dictionary d = sample();
    EXPECT_EQ(d.getVector("origin", 3), Eigen::Vector3d::Zero());
    EXPECT_EQ(d.getVector("origin").size(), 3);
    const auto points = d.getVectorList("points", 2);
    ASSERT_EQ(points.size(), 2u);
    EXPECT_EQ(points[1], Eigen::Vector2d(1, 1));
}

TEST(Dictionary, RejectsAVectorOfTheWrongSize) {
    const std::string msg = inputError([] { sample().getVector("origin", 2); });
    EXPECT_TRUE(
        contains(msg, "system/pointCloudDict:8: keyword 'origin': expected a vector of 2 components, got '(0 0 0)'"))
        << msg;
    const std::string list = inputError([] { sample().getVectorList("points", 3); });
    EXPECT_TRUE(contains(list, "system/pointCloudDict:15: keyword 'points': expected a vector of 3 components"))
        << list;
}

TEST(Dictionary, RejectsAListOfWordsAsAVector) {
    const std::string msg = inputError([] { sample().getVector("names"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:9: keyword 'names': expected a vector")) << msg;
}

TEST(Dictionary, ReadsListsOfWords) {
    EXPECT_EQ(sample().get<std::vector<std::string>>("names"), (std::vector<std::string>{"left", "right", "top"}));
    const std::string msg = inputError([] { sample().get<std::vector<std::string>>("points"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:15: keyword 'points': expected a list of words")) << msg;
}

TEST(Dictionary, ReportsAMissingKeyAtTheDictionaryWithTheNearestKey) {
    const std::string msg = inputError([] { sample().entry("dimensoin"); });
    EXPECT_TRUE(contains(
        msg, "system/pointCloudDict: keyword 'dimensoin': expected an entry in system/pointCloudDict (key not found; "
             "did you mean 'dimension'?)"))
        << msg;
    const std::string sub = inputError([] { sample().subDict("fluid").get<double>("radius"); });
    EXPECT_TRUE(contains(
        sub,
        "system/pointCloudDict:14: keyword 'radius': expected an entry in system/pointCloudDict/fluid (key not found)"))
        << sub;
}

TEST(Dictionary, RejectsAValueWhereASubDictionaryIsExpected) {
    const std::string msg = inputError([] { sample().subDict("h"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:3: keyword 'h': expected a sub-dictionary { ... }, got '0.01'"))
        << msg;
    const std::string list = inputError([] { sample().dictList("names"); });
    EXPECT_TRUE(contains(list, "system/pointCloudDict:9: keyword 'names': expected a list of sub-dictionaries"))
        << list;
}

TEST(Dictionary, SetsReplacesAndRemovesEntries) {
    Dictionary d = Dictionary::readString("a 1; b 2;", "dict");
    d.set("a", {Dictionary::readString("x 5;").entry("x").tokens});
    d.set("c", Dictionary::readString("x (1 2);").entry("x").tokens);
    d.remove("b");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"a", "c"}));
    EXPECT_EQ(d.get<int>("a"), 5);
    EXPECT_FALSE(d.has("b"));
    EXPECT_EQ(d.getVector("c", 2), Eigen::Vector2d(1, 2));
}

TEST(Dictionary, SetDictRescopesTheSubDictionary) {
    Dictionary d("system/pointCloudDict");
    const Dictionary source = Dictionary::readString("type box; inner { a 1; }", "elsewhere");
    d.setDict("fluid", source);
    EXPECT_EQ(d.subDict("fluid").name(), "system/pointCloudDict/fluid");
    EXPECT_EQ(d.subDict("fluid").subDict("inner").name(), "system/pointCloudDict/fluid/inner");
    EXPECT_EQ(source.subDict("inner").name(), "elsewhere/inner");
}

TEST(Dictionary, WritesBackTextThatReadsTheSame) {
    const Dictionary d = sample();
    const std::string written = d.str();
    EXPECT_TRUE(contains(written, "dimension       2;\n")) << written;
    EXPECT_TRUE(contains(written, "fluid\n{\n    type            box;\n}\n")) << written;
    const Dictionary again = Dictionary::readString(written, "again");
    EXPECT_EQ(again.keys(), d.keys());
    EXPECT_EQ(again.get<std::string>("title"), "a title");
    EXPECT_EQ(again.getVectorList("points", 2)[1], Eigen::Vector2d(1, 1));
    EXPECT_EQ(again.subDict("fluid").get<std::string>("type"), "box");
}

// The Usage block of Dictionary.hpp, line for line (the prose line about comments left out).
TEST(Dictionary, ReadsTheUsageSnippetOfItsHeader) {
    TempDir dir;
    dir.write("system/geometryDict", "radius 0.25;\n");
    const auto file = dir.write("system/pointCloudDict", R"(
    FoamFile { version 2.0; format ascii; class dictionary; object pointCloudDict; }   // optional header
    dimension   2;                        // key value;
    h           0.01;
    origin      (0 0 0);                  // a vector is a list of numbers
    names       (left right top);         // a list of words
    fluid       { type box; min (0 0); max (1 2); }     // sub-dictionary
    zones       ( { type sphere; radius 1; } { type box; min (0 0); max (1 1); } );  // list of dictionaries
    hFine       $h;                       // substitution of an earlier key (this scope or enclosing ones)
    width       $fluid/max;               // scoped substitution ($fluid.max also works)
    #include    "geometryDict"            // relative to the including file
    /* block comments */
)");
    const Dictionary d = Dictionary::readFile(file);
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"dimension", "h", "origin", "names", "fluid", "zones", "hFine",
                                                  "width", "radius"}));
    EXPECT_DOUBLE_EQ(d.get<double>("h"), 0.01);
    EXPECT_EQ(d.getVector("origin", 3), Eigen::Vector3d::Zero());
    EXPECT_EQ(d.subDict("fluid").getVector("max", 2), Eigen::Vector2d(1, 2));
    EXPECT_EQ(d.dictList("zones").size(), 2u);
    EXPECT_DOUBLE_EQ(d.get<double>("hFine"), 0.01);
    EXPECT_EQ(d.getVector("width", 2), Eigen::Vector2d(1, 2));
    EXPECT_DOUBLE_EQ(d.get<double>("radius"), 0.25);
}
