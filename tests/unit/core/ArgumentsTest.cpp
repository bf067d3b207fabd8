// SPDX-License-Identifier: GPL-3.0-or-later
// Arguments and runMain: OpenFOAM-style command lines.
#include "TestSupport.hpp"

#include "core/Arguments.hpp"
#include "core/Log.hpp"

using namespace conflux;
using conflux::test::contains;
using conflux::test::inputError;

namespace {

const TypeTable& shapes() {
    static const TypeTable table = [] {
        TypeTable t("shape", "analytic shapes");
        Keys box("box", "an axis-aligned box");
        box.vector("min", "lower corner").required();
        t.addType("box", box);
        Keys sphere("sphere", "a ball");
        sphere.scalar("radius", "radius").defaultValue("1");
        t.addType("sphere", sphere);
        return t;
    }();
    return table;
}

Keys dictKeys() {
    Keys keys("pointCloudDict", "Point cloud generation");
    keys.scalar("spacingRatio", "point spacing / h").defaultValue("0.37");
    return keys;
}

// pointCloudGenerate with one option and one switch, and what -printDict can show.
Arguments application() {
    Arguments args("pointCloudGenerate", "Generate the initial point cloud");
    args.option("seed", "N", "random seed").option("time", "T", "a time").flag("parallel", "run in parallel");
    args.printable(dictKeys()); // a temporary: Arguments keeps its own copy
    args.printable(shapes());
    return args;
}

// Parse argv, capturing what was printed on stdout.
struct Parsed {
    bool proceed;
    std::string out;
};
Parsed parse(Arguments& args, std::vector<const char*> argv) {
    argv.insert(argv.begin(), "pointCloudGenerate");
    testing::internal::CaptureStdout();
    bool proceed = false;
    try {
        proceed = args.parse(static_cast<int>(argv.size()), argv.data());
    } catch (...) {
        testing::internal::GetCapturedStdout();
        throw;
    }
    return {proceed, testing::internal::GetCapturedStdout()};
}

} // namespace

TEST(Arguments, DefaultsTheCaseToTheCurrentDirectory) {
    Arguments args = application();
    EXPECT_TRUE(parse(args, {}).proceed);
    EXPECT_EQ(args.casePath(), std::filesystem::path("."));
    EXPECT_FALSE(args.has("case"));
    EXPECT_FALSE(args.has("seed"));
}

TEST(Arguments, ParsesTheCaseWithOneOrTwoDashes) {
    Arguments one = application();
    EXPECT_TRUE(parse(one, {"-case", "damBreak"}).proceed);
    EXPECT_EQ(one.casePath(), std::filesystem::path("damBreak"));
    Arguments two = application();
    EXPECT_TRUE(parse(two, {"--case", "tutorials/damBreak"}).proceed);
    EXPECT_EQ(two.casePath(), std::filesystem::path("tutorials/damBreak"));
    Arguments adjacent = application();
    EXPECT_TRUE(parse(adjacent, {"-case=cavity"}).proceed);
    EXPECT_EQ(adjacent.casePath(), std::filesystem::path("cavity"));
}

TEST(Arguments, ParsesOptionsAndSwitches) {
    Arguments args = application();
    EXPECT_TRUE(parse(args, {"-seed", "42", "-parallel", "-time", "0.05"}).proceed);
    EXPECT_TRUE(args.has("parallel"));
    EXPECT_EQ(args.value("seed"), "42");
    EXPECT_EQ(args.integer("seed"), 42);
    EXPECT_DOUBLE_EQ(args.scalar("time"), 0.05);
}

TEST(Arguments, RejectsOptionValuesOfTheWrongKind) {
    Arguments args = application();
    parse(args, {"-seed", "4.5", "-time", "late"});
    const std::string integer = inputError([&] { args.integer("seed"); });
    EXPECT_TRUE(contains(integer, "command line: keyword '-seed': expected an integer, got '4.5'")) << integer;
    const std::string scalar = inputError([&] { args.scalar("time"); });
    EXPECT_TRUE(contains(scalar, "command line: keyword '-time': expected a number, got 'late'")) << scalar;
    const std::string absent = inputError([&] { args.value("parallel"); });
    EXPECT_TRUE(contains(absent, "command line: keyword '-parallel'")) << absent;
}

TEST(Arguments, ServesHelp) {
    Arguments args = application();
    const Parsed p = parse(args, {"-help"});
    EXPECT_FALSE(p.proceed);
    EXPECT_TRUE(contains(p.out, "Usage: pointCloudGenerate [OPTIONS]")) << p.out;
    EXPECT_TRUE(contains(p.out, "Generate the initial point cloud")) << p.out;
    EXPECT_TRUE(contains(p.out, "-case DIR")) << p.out;
    EXPECT_TRUE(contains(p.out, "-seed N")) << p.out;
    EXPECT_TRUE(contains(p.out, "-parallel")) << p.out;
    EXPECT_TRUE(contains(p.out, "NAME: pointCloudDict shape")) << p.out;
    EXPECT_EQ(p.out, args.help());
}

TEST(Arguments, ServesVersion) {
    Arguments args = application();
    const Parsed p = parse(args, {"-version"});
    EXPECT_FALSE(p.proceed);
    EXPECT_TRUE(contains(p.out, CONFLUX_VERSION)) << p.out;
}

TEST(Arguments, PrintsADictionaryAFamilyOrATypeByName) {
    Arguments keys = application();
    const Parsed dict = parse(keys, {"-printDict", "pointCloudDict"});
    EXPECT_FALSE(dict.proceed);
    EXPECT_EQ(dict.out, dictKeys().annotated());

    Arguments family = application();
    EXPECT_EQ(parse(family, {"-printDict", "shape"}).out, shapes().annotated());

    Arguments type = application();
    const std::string box = parse(type, {"-printDict", "box"}).out;
    EXPECT_TRUE(contains(box, "// box: an axis-aligned box\ntype            box;\nmin ")) << box;
    Arguments qualified = application();
    EXPECT_EQ(parse(qualified, {"--printDict", "shape::box"}).out, box);
    // What -printDict TYPE shows is itself a dictionary of that type.
    EXPECT_EQ(Dictionary::readString(parse(qualified, {"-printDict", "sphere"}).out).get<double>("radius"), 1);
}

TEST(Arguments, PrintsEveryFamilyOfOneNameForExampleIn2DAnd3D) {
    static const TypeTable shapes3D = [] {
        TypeTable t("shape", "3D shapes");
        Keys cylinder("cylinder", "a capped cylinder");
        cylinder.scalar("radius", "radius").required();
        t.addType("cylinder", cylinder);
        return t;
    }();
    Arguments args = application();
    args.printable(shapes3D);
    const std::string out = parse(args, {"-printDict", "shape"}).out;
    EXPECT_EQ(out, shapes().annotated() + "\n" + shapes3D.annotated());
    EXPECT_TRUE(contains(args.help(), "pointCloudDict shape,")) << args.help(); // listed once
}

TEST(Arguments, RejectsAnUnknownPrintDictName) {
    Arguments args = application();
    const std::string msg = inputError([&] { parse(args, {"-printDict", "pointCloudDic"}); });
    EXPECT_TRUE(contains(
        msg, "command line: keyword '-printDict': expected a printable name, one of: pointCloudDict shape shape::box "
             "shape::sphere, got 'pointCloudDic'; did you mean 'pointCloudDict'?"))
        << msg;
}

TEST(Arguments, RejectsAnUnknownOptionPointingToHelp) {
    Arguments args = application();
    const std::string msg = inputError([&] { parse(args, {"-case", "x", "-cse", "y"}); });
    EXPECT_TRUE(contains(msg, "command line: keyword '-cse'")) << msg;
    EXPECT_TRUE(contains(msg, "unknown option '-cse'; did you mean '-case'?")) << msg;
    EXPECT_TRUE(contains(msg, "pointCloudGenerate -help")) << msg;
    Arguments dashes = application();
    const std::string two = inputError([&] { parse(dashes, {"--frobnicate"}); });
    EXPECT_TRUE(contains(two, "unknown option '-frobnicate'")) << two;
    Arguments stray = application();
    const std::string arg = inputError([&] { parse(stray, {"damBreak"}); });
    EXPECT_TRUE(contains(arg, "command line: keyword 'damBreak'")) << arg;
}

TEST(Arguments, RejectsAnOptionWithoutItsValue) {
    Arguments args = application();
    const std::string msg = inputError([&] { parse(args, {"-case"}); });
    EXPECT_TRUE(contains(msg, "command line: keyword '-case': expected a value after -case")) << msg;
}

TEST(RunMain, ReturnsTheResultOfTheBody) {
    Arguments args = application();
    const char* argv[] = {"pointCloudGenerate", "-case", "damBreak"};
    EXPECT_EQ(runMain(args, 3, argv, [](const Arguments& a) { return a.casePath() == "damBreak" ? 7 : 2; }), 7);
}

TEST(RunMain, ReturnsZeroWithoutRunningTheBodyAfterHelp) {
    Arguments args = application();
    const char* argv[] = {"pointCloudGenerate", "-help"};
    bool ran = false;
    testing::internal::CaptureStdout();
    const int code = runMain(args, 2, argv, [&](const Arguments&) {
        ran = true;
        return 5;
    });
    testing::internal::GetCapturedStdout();
    EXPECT_EQ(code, 0);
    EXPECT_FALSE(ran);
}

TEST(RunMain, PrintsOneFatalLineAndReturnsOneOnAnException) {
    Arguments args = application();
    const char* argv[] = {"pointCloudGenerate"};
    testing::internal::CaptureStderr();
    const int code = runMain(args, 1, argv, [](const Arguments&) -> int {
        throw InputError({"system/pointCloudDict", 7}, "spacingRatio", "a scalar in (0, 1]", "'abc'");
    });
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_EQ(code, 1);
    EXPECT_EQ(
        err,
        "--> FATAL ERROR: system/pointCloudDict:7: keyword 'spacingRatio': expected a scalar in (0, 1], got 'abc'\n");

    testing::internal::CaptureStderr();
    EXPECT_EQ(runMain(args, 1, argv, [](const Arguments&) -> int { throw RuntimeError("solver diverged"); }), 1);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "--> FATAL ERROR: solver diverged\n");

    const char* bad[] = {"pointCloudGenerate", "-bogus"};
    testing::internal::CaptureStderr();
    EXPECT_EQ(runMain(args, 2, bad, [](const Arguments&) { return 0; }), 1);
    EXPECT_TRUE(contains(testing::internal::GetCapturedStderr(), "--> FATAL ERROR: command line: keyword '-bogus'"));
}
