// SPDX-License-Identifier: GPL-3.0-or-later
// Keys and TypeTable: declared keys, checking, defaults and the annotated default dictionary.
#include "TestSupport.hpp"

#include "core/Keys.hpp"
#include "core/Log.hpp"

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;
using conflux::test::TempDir;

namespace {

// A tiny shape family for the `selected` keys.
const TypeTable& shapeTable() {
    static const TypeTable table = [] {
        TypeTable t("shape", "analytic shapes");
        Keys box("box", "an axis-aligned box");
        box.vector("min", "lower corner").required().dimensioned();
        box.vector("max", "upper corner").required().dimensioned();
        t.addType("box", box);
        Keys sphere("sphere", "a ball");
        sphere.vector("centre", "centre").defaultValue("(0 0 0)");
        sphere.scalar("radius", "radius").required().positive();
        t.addType("sphere", sphere);
        return t;
    }();
    return table;
}

Keys pointCloudKeys() {
    Keys output("output", "what is written");
    output.word("format", "file format").defaultValue("binary").oneOf({"ascii", "binary"});
    output.boolean("compress", "compress the data").defaultValue("no");

    Keys zone("zone", "a refinement zone");
    zone.scalar("h", "spacing in the zone").required().positive();
    zone.string("label", "a label").defaultValue("\"zone\"");

    Keys keys("pointCloudDict", "Point cloud generation for pointCloudGenerate");
    keys.integer("dimension", "space dimension").required().min(2).max(3);
    keys.scalar("spacingRatio", "point spacing / h").defaultValue("0.37").min(0, false).max(1);
    keys.word("movement", "point movement rule").defaultValue("secondOrder").oneOf({"firstOrder", "secondOrder"});
    keys.vector("origin", "a point").dimensioned();
    keys.vector("normal", "a direction").size(3).optional();
    keys.scalarList("weights", "weights").min(0).optional();
    keys.wordList("patches", "patch names").oneOf({"left", "right", "top"}).optional();
    keys.vectorList("probes", "probe points").dimensioned().optional();
    keys.integer("seed", "random seed").defaultValue("1");
    keys.dict("output", "output settings", output).defaultValue("{}");
    keys.dictList("zones", "refinement zones", zone).optional();
    keys.selected("fluid", "the fluid region", shapeTable()).required();
    keys.selectedList("obstacles", "bodies in the flow", shapeTable()).optional();
    return keys;
}

const std::string good = R"(dimension 2;
fluid { type box; min (0 0); max (1 2); }
)";

Dictionary checked(const std::string& text, int dimension = 2) {
    return pointCloudKeys().check(Dictionary::readString(text, "system/pointCloudDict"), {.dimension = dimension});
}

// Run f with the working directory changed to dir (and restored after).
template <class F> void inDirectory(const std::filesystem::path& dir, F&& f) {
    const auto previous = std::filesystem::current_path();
    std::filesystem::current_path(dir);
    try {
        f();
    } catch (...) {
        std::filesystem::current_path(previous);
        throw;
    }
    std::filesystem::current_path(previous);
}

struct QuietLog : ::testing::Test {
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};
using KeysCheck = QuietLog;

} // namespace

// The Usage block of Keys.hpp, statement for statement.
TEST_F(KeysCheck, ChecksTheUsageSnippetOfItsHeader) {
    TempDir dir;
    dir.write("system/pointCloudDict", "dimension 2;\norigin (0 1);\nfluid { type box; min (0 0); max (1 2); }\n");
    inDirectory(dir.path(), [] {
        Keys keys("pointCloudDict", "Point cloud generation for pointCloudGenerate");
        keys.integer("dimension", "space dimension").required().min(2).max(3);
        keys.scalar("spacingRatio", "point spacing / h").defaultValue("0.37").min(0, false).max(1);
        keys.word("movement", "point movement rule").defaultValue("secondOrder").oneOf({"firstOrder", "secondOrder"});
        keys.vector("origin", "a point").dimensioned();                      // 2 or 3 components, as the case
        keys.selected("fluid", "the fluid region", shapeTable()).required(); // { type box; ... }
        Dictionary d = keys.check(Dictionary::readFile("system/pointCloudDict"), {.dimension = 2});

        EXPECT_EQ(d.keys(), (std::vector<std::string>{"dimension", "origin", "fluid", "spacingRatio", "movement"}));
        EXPECT_DOUBLE_EQ(d.get<double>("spacingRatio"), 0.37);
        EXPECT_EQ(d.get<std::string>("movement"), "secondOrder");
        EXPECT_EQ(d.subDict("fluid").getVector("max", 2), Eigen::Vector2d(1, 2));
        EXPECT_EQ(d.subDict("fluid").name(), "system/pointCloudDict/fluid");
    });
}

TEST_F(KeysCheck, FillsInDocumentedDefaultsRecursively) {
    const Dictionary d = checked(good + "zones ({ h 0.1; } { h 0.2; label \"fine\"; });\n");
    EXPECT_DOUBLE_EQ(d.get<double>("spacingRatio"), 0.37);
    EXPECT_EQ(d.get<std::string>("movement"), "secondOrder");
    EXPECT_EQ(d.get<int>("seed"), 1);
    EXPECT_EQ(d.subDict("output").get<std::string>("format"), "binary");
    EXPECT_FALSE(d.subDict("output").get<bool>("compress"));
    EXPECT_EQ(d.dictList("zones")[0]->get<std::string>("label"), "zone");
    EXPECT_EQ(d.dictList("zones")[1]->get<std::string>("label"), "fine");
    EXPECT_FALSE(d.has("origin")); // optional keys without a default stay absent
}

TEST(KeysDefaults, LogsEveryDefaultWithTheScopedDictionaryName) {
    Log::setQuiet(false);
    testing::internal::CaptureStdout();
    checked(good);
    const std::string out = testing::internal::GetCapturedStdout();
    EXPECT_TRUE(contains(out, "system/pointCloudDict: spacingRatio not given, using the default 0.37\n")) << out;
    EXPECT_TRUE(contains(out, "system/pointCloudDict: movement not given, using the default secondOrder\n")) << out;
    EXPECT_TRUE(contains(out, "system/pointCloudDict/output: format not given, using the default binary\n")) << out;
    EXPECT_FALSE(contains(out, "dimension")) << out;
}

TEST(KeysDefaults, LogsNoDefaultsForARejectedDictionary) {
    Log::setQuiet(false);
    testing::internal::CaptureStdout();
    EXPECT_THROW(checked(good + "spacingRatio 2;\n"), InputError);
    EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
}

TEST_F(KeysCheck, AcceptsTheKeysOfTheSelectedType) {
    const Dictionary d =
        checked("dimension 2;\nfluid { type sphere; radius 0.5; }\nobstacles ({ type box; min (0 0); max (1 1); });\n");
    EXPECT_EQ(d.subDict("fluid").keys(), (std::vector<std::string>{"type", "radius", "centre"}));
    EXPECT_EQ(d.subDict("fluid").getVector("centre").size(), 3);
    EXPECT_EQ(d.dictList("obstacles")[0]->get<std::string>("type"), "box");
}

TEST_F(KeysCheck, RejectsAnUnknownKeySuggestingTheNearest) {
    const std::string msg = inputError([] { checked(good + "\nspacingRatoi 0.4;\n"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:4: keyword 'spacingRatoi'")) << msg;
    EXPECT_TRUE(contains(msg, "unknown keyword 'spacingRatoi'; did you mean 'spacingRatio'?")) << msg;
}

TEST_F(KeysCheck, RejectsAnUnknownKeyListingTheValidOnesWhenNoneIsClose) {
    const std::string msg = inputError([] { checked(good + "zzzzzz 1;\n"); });
    EXPECT_TRUE(contains(msg, "system/pointCloudDict:3: keyword 'zzzzzz'")) << msg;
    EXPECT_TRUE(contains(msg, "valid keywords are: dimension spacingRatio movement")) << msg;
}

TEST_F(KeysCheck, RejectsAnUnknownKeyInASubDictionary) {
    const std::string msg = inputError([] { checked(good + "output\n{\n    formt ascii;\n}\n"); });
    EXPECT_TRUE(
        contains(msg, "system/pointCloudDict:5: keyword 'formt': expected a keyword of system/pointCloudDict/output"))
        << msg;
    EXPECT_TRUE(contains(msg, "did you mean 'format'?")) << msg;
}

TEST_F(KeysCheck, RejectsAWrongType) {
    const std::string msg = inputError([] { checked(good + "spacingRatio abc;\n"); });
    EXPECT_TRUE(
        contains(msg, "system/pointCloudDict:3: keyword 'spacingRatio': expected a scalar in (0, 1], got 'abc'"))
        << msg;
    const std::string integer = inputError([] { checked("dimension 2.5;\nfluid { type sphere; radius 1; }\n"); });
    EXPECT_TRUE(
        contains(integer, "system/pointCloudDict:1: keyword 'dimension': expected an integer in [2, 3], got '2.5'"))
        << integer;
    const std::string word = inputError([] { checked(good + "movement (1 2);\n"); });
    EXPECT_TRUE(
        contains(word, "system/pointCloudDict:3: keyword 'movement': expected a word, one of: firstOrder secondOrder"))
        << word;
    const std::string sw = inputError([] { checked(good + "output { compress 3; }\n"); });
    EXPECT_TRUE(contains(sw, "system/pointCloudDict:3: keyword 'compress': expected a switch")) << sw;
    const std::string dict = inputError([] { checked("dimension 2;\nfluid box;\n"); });
    EXPECT_TRUE(contains(
        dict, "system/pointCloudDict:2: keyword 'fluid': expected a shape sub-dictionary { type ...; }, got 'box'"))
        << dict;
}

TEST_F(KeysCheck, RejectsAValueOutOfRange) {
    const std::string zero = inputError([] { checked(good + "spacingRatio 0;\n"); });
    EXPECT_TRUE(contains(zero, "system/pointCloudDict:3: keyword 'spacingRatio': expected a scalar in (0, 1], got '0'"))
        << zero;
    const std::string above = inputError([] { checked(good + "\nspacingRatio 1.01;\n"); });
    EXPECT_TRUE(
        contains(above, "system/pointCloudDict:4: keyword 'spacingRatio': expected a scalar in (0, 1], got '1.01'"))
        << above;
    EXPECT_DOUBLE_EQ(checked(good + "spacingRatio 1;\n").get<double>("spacingRatio"), 1); // max is inclusive
    const std::string integer = inputError([] { checked("dimension 4;\nfluid { type sphere; radius 1; }\n"); });
    EXPECT_TRUE(
        contains(integer, "system/pointCloudDict:1: keyword 'dimension': expected an integer in [2, 3], got '4'"))
        << integer;
    const std::string list = inputError([] { checked(good + "weights (1 -1);\n"); });
    EXPECT_TRUE(contains(list, "system/pointCloudDict:3: keyword 'weights': expected a list of scalars, each >= 0"))
        << list;
    const std::string positive =
        inputError([] { checked("dimension 2;\nfluid\n{\n    type sphere;\n    radius 0;\n}\n"); });
    EXPECT_TRUE(contains(positive, "system/pointCloudDict:5: keyword 'radius': expected a scalar > 0, got '0'"))
        << positive;
}

TEST_F(KeysCheck, RejectsAWordThatIsNotOneOfTheChoices) {
    const std::string msg = inputError([] { checked(good + "movement secondOrdr;\n"); });
    EXPECT_TRUE(contains(
        msg, "system/pointCloudDict:3: keyword 'movement': expected a word, one of: firstOrder secondOrder, got "
             "'secondOrdr'; did you mean 'secondOrder'?"))
        << msg;
    const std::string list = inputError([] { checked(good + "patches (left bottom);\n"); });
    EXPECT_TRUE(contains(list, "system/pointCloudDict:3: keyword 'patches'")) << list;
    EXPECT_TRUE(contains(list, "'bottom'")) << list;
}

TEST_F(KeysCheck, RejectsAVectorOfTheWrongSize) {
    const std::string dimensioned = inputError([] { checked(good + "origin (0 0 0);\n"); });
    EXPECT_TRUE(
        contains(dimensioned,
                 "system/pointCloudDict:3: keyword 'origin': expected a vector of 2 components (the space dimension), "
                 "got '(0 0 0)'"))
        << dimensioned;
    const std::string fixed = inputError([] { checked(good + "normal (0 1);\n"); });
    EXPECT_TRUE(
        contains(fixed, "system/pointCloudDict:3: keyword 'normal': expected a vector of 3 components, got '(0 1)'"))
        << fixed;
    const std::string list = inputError([] { checked(good + "probes ((0 0) (1 1 1));\n"); });
    EXPECT_TRUE(contains(list, "system/pointCloudDict:3: keyword 'probes': expected a list of vectors of 2 components"))
        << list;
    const std::string typed =
        inputError([] { checked("dimension 3;\nfluid { type box; min (0 0 0); max (1 1); }\n", 3); });
    EXPECT_TRUE(contains(typed, "system/pointCloudDict:2: keyword 'max': expected a vector of 3 components")) << typed;
    EXPECT_EQ(checked(good + "origin (0 0 0);\n", 0).getVector("origin").size(), 3); // dimension unknown: 2 or 3
}

TEST_F(KeysCheck, RejectsAMissingRequiredKey) {
    const std::string msg = inputError([] { checked("fluid { type sphere; radius 1; }\n"); });
    EXPECT_TRUE(contains(
        msg, "system/pointCloudDict: keyword 'dimension': expected an integer in [2, 3] (required; not found in "
             "system/pointCloudDict)"))
        << msg;
    const std::string sub = inputError([] { checked("dimension 2;\n\nfluid { type sphere; }\n"); });
    EXPECT_TRUE(contains(sub,
                         "system/pointCloudDict:3: keyword 'radius': expected a scalar > 0 (required; not found in "
                         "system/pointCloudDict/fluid)"))
        << sub;
}

TEST_F(KeysCheck, RejectsAnUnknownTypeListingTheValidNames) {
    const std::string msg = inputError([] { checked("dimension 2;\nfluid\n{\n    type cube;\n}\n"); });
    EXPECT_TRUE(contains(
        msg, "system/pointCloudDict:4: keyword 'type': expected a shape type, one of: box sphere, got unknown type "
             "'cube'"))
        << msg;
    const std::string missing = inputError([] { checked("dimension 2;\nfluid { radius 1; }\n"); });
    EXPECT_TRUE(contains(
        missing, "system/pointCloudDict:2: keyword 'type': expected a shape type, one of: box sphere (required"))
        << missing;
    const std::string inList = inputError([] { checked(good + "obstacles ({ type sphre; radius 1; });\n"); });
    EXPECT_TRUE(contains(inList, "system/pointCloudDict:3: keyword 'type'")) << inList;
    EXPECT_TRUE(contains(inList, "did you mean 'sphere'?")) << inList;
}

TEST_F(KeysCheck, RejectsTheKeysOfAnotherType) {
    const std::string msg = inputError([] { checked("dimension 2;\nfluid { type sphere; radius 1; min (0 0); }\n"); });
    EXPECT_TRUE(
        contains(msg, "system/pointCloudDict:2: keyword 'min': expected a keyword of system/pointCloudDict/fluid"))
        << msg;
}

TEST(KeysDeclaration, DescribesWhatIsExpected) {
    const Keys keys = pointCloudKeys();
    EXPECT_EQ(keys.find("spacingRatio")->expected(), "a scalar in (0, 1]");
    EXPECT_EQ(keys.find("dimension")->expected(), "an integer in [2, 3]");
    EXPECT_EQ(keys.find("movement")->expected(), "a word, one of: firstOrder secondOrder");
    EXPECT_EQ(keys.find("origin")->expected(), "a vector of 2 or 3 components (the space dimension)");
    EXPECT_TRUE(keys.find("dimension")->isRequired());
    EXPECT_EQ(*keys.find("seed")->defaultText(), "1");
    EXPECT_EQ(keys.find("nothing"), nullptr);
}

TEST(KeysAnnotated, WritesEachKeyWithItsTypeDefaultAndDoc) {
    const std::string text = pointCloudKeys().annotated();
    EXPECT_TRUE(contains(text, "// pointCloudDict: Point cloud generation for pointCloudGenerate\n")) << text;
    EXPECT_TRUE(contains(text, "\nspacingRatio    0.37;   // point spacing / h (default; scalar in (0, 1])\n")) << text;
    EXPECT_TRUE(contains(text, "\ndimension       <integer>;  // space dimension (required; integer in [2, 3])\n"))
        << text;
    EXPECT_TRUE(contains(text, "\nfluid           { type <one of: box sphere>; }  // the fluid region (required; shape "
                               "sub-dictionary { type ...; }, one of: box sphere; run -printDict shape or -printDict "
                               "TYPE for their keys)\n"))
        << text;
    EXPECT_TRUE(contains(
        text, "\norigin          (<x> <y> [<z>]);  // a point (optional; vector of 2 or 3 components (the space dimension))"))
        << text;
    EXPECT_TRUE(contains(pointCloudKeys().annotated(4),
                         "\n    spacingRatio    0.37;   // point spacing / h (default; scalar in (0, 1])\n"));
}

TEST_F(KeysCheck, AnnotatedTextReadsBackWithTheDefaults) {
    const Dictionary d = Dictionary::readString(pointCloudKeys().annotated(), "annotated");
    EXPECT_DOUBLE_EQ(d.get<double>("spacingRatio"), 0.37);
    EXPECT_EQ(d.get<std::string>("movement"), "secondOrder");
    EXPECT_EQ(d.get<int>("seed"), 1);
    EXPECT_EQ(d.subDict("output").get<std::string>("format"), "binary");
    EXPECT_FALSE(d.subDict("output").get<bool>("compress"));
    EXPECT_EQ(d.dictList("zones").size(), 1u);
    EXPECT_EQ(d.subDict("fluid").entry("type").tokens.front().text, "<one");

    // Filling the placeholders of the required keys gives a dictionary that passes the check.
    Dictionary filled = d;
    for (const char* key : {"origin", "normal", "weights", "patches", "probes", "zones", "obstacles"})
        filled.remove(key);
    filled.set("dimension", Dictionary::readString("x 2;").entry("x").tokens);
    filled.setDict("fluid", Dictionary::readString("type sphere; radius 1;"));
    EXPECT_DOUBLE_EQ(pointCloudKeys().check(filled, {.dimension = 2}).get<double>("spacingRatio"), 0.37);
}

TEST(TypeTableAnnotated, ListsEveryTypeWithItsKeys) {
    const std::string text = shapeTable().annotated();
    EXPECT_TRUE(contains(text, "// shape: analytic shapes\n")) << text;
    EXPECT_TRUE(contains(text, "one of: box sphere")) << text;
    EXPECT_TRUE(contains(text, "\nsphere\n{\n    // sphere: a ball\n    type            sphere;\n")) << text;
    const Dictionary d = Dictionary::readString(text, "shape");
    EXPECT_EQ(d.keys(), (std::vector<std::string>{"box", "sphere"}));
    EXPECT_EQ(d.subDict("sphere").getVector("centre", 3), Eigen::Vector3d::Zero());
}

TEST(TypeTable, KnowsItsTypes) {
    EXPECT_TRUE(shapeTable().hasType("box"));
    EXPECT_FALSE(shapeTable().hasType("cube"));
    EXPECT_EQ(shapeTable().typeNames(), (std::vector<std::string>{"box", "sphere"}));
    EXPECT_EQ(shapeTable().keysOf("sphere", {}).name(), "sphere");
    const std::string msg = inputError([] { shapeTable().keysOf("cube", {"system/geometry", 12}); });
    EXPECT_TRUE(contains(msg, "system/geometry:12: keyword 'type': expected a shape type, one of: box sphere")) << msg;
}

TEST(Suggestions, FindTheNearestNameWithinAFewEdits) {
    EXPECT_EQ(editDistance("spacingRatoi", "spacingRatio"), 1u); // a transposition is one edit
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
    EXPECT_EQ(editDistance("", "abc"), 3u);
    EXPECT_EQ(nearest("spacingRatoi", {"dimension", "spacingRatio"}), "spacingRatio");
    EXPECT_EQ(nearest("Dimension", {"dimension"}), "dimension");
    EXPECT_EQ(nearest("zzzzzz", {"dimension", "spacingRatio"}), "");
}
