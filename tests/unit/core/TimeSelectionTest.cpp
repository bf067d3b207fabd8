// SPDX-License-Identifier: GPL-3.0-or-later
// TimeSelection: -time lists and ranges, -latestTime, the default "all", and every bad-input path.
#include "core/TimeSelection.hpp"

#include "TestSupport.hpp"

#include <gtest/gtest.h>

using namespace conflux;
using conflux::test::contains;
using conflux::test::TempDir;

namespace {

// A case with times 0, 0.5, 1 and 1.5 holding cloud.vtp, and 2 without it.
struct TimeCase {
    TempDir dir;
    TimeCase() {
        for (const char* t : {"0", "0.5", "1", "1.5"})
            dir.write(std::string(t) + "/cloud.vtp", "x");
        std::filesystem::create_directories(dir.path() / "2");
        std::filesystem::create_directories(dir.path() / "system");
    }
    TimeSelection select(std::vector<std::string> options) const {
        Arguments args("test", "test");
        addTimeOptions(args);
        std::vector<const char*> argv = {"test"};
        for (const std::string& o : options)
            argv.push_back(o.c_str());
        args.parse(static_cast<int>(argv.size()), argv.data());
        return selectTimes(Case(dir.path()), args, "cloud.vtp");
    }
};

std::string names(const TimeSelection& s) {
    std::string out;
    for (const TimeDirectory& t : s.times)
        out += (out.empty() ? "" : " ") + t.name;
    return out;
}

/// The InputError's message; it must name the option -time and the command line as its place.
std::string errorOf(const TimeCase& c, std::vector<std::string> options) {
    try {
        c.select(std::move(options));
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "-time") << e.what();
        EXPECT_EQ(e.where().str(), "command line") << e.what();
        return e.what();
    }
    return "(no error)";
}

} // namespace

TEST(TimeSelection, DefaultIsEveryTimeHoldingTheFile) {
    const TimeCase c;
    const TimeSelection s = c.select({});
    EXPECT_EQ(names(s), "0 0.5 1 1.5");
    EXPECT_FALSE(s.explicitly);
    EXPECT_EQ(s.all.size(), 4u);
}

TEST(TimeSelection, LatestTimeIsTheLastHoldingTheFile) {
    const TimeCase c;
    const TimeSelection s = c.select({"-latestTime"});
    EXPECT_EQ(names(s), "1.5");
    EXPECT_TRUE(s.explicitly);
}

TEST(TimeSelection, TimesAndRangesCombine) {
    const TimeCase c;
    EXPECT_EQ(names(c.select({"-time", "0.5"})), "0.5");
    EXPECT_EQ(names(c.select({"-time", "1.50"})), "1.5"); // by value, not only by name
    EXPECT_EQ(names(c.select({"-time", "0,1:1.5"})), "0 1 1.5");
    EXPECT_EQ(names(c.select({"-time", ":0.5"})), "0 0.5");
    EXPECT_EQ(names(c.select({"-time", "1:"})), "1 1.5");
    EXPECT_EQ(names(c.select({"-time", "1,1,0.5"})), "0.5 1"); // sorted, no duplicates
}

TEST(TimeSelection, AMissingTimeListsTheCaseTimes) {
    const TimeCase c;
    const std::string m = errorOf(c, {"-time", "0.7"});
    EXPECT_NE(m.find("command line"), std::string::npos) << m;
    EXPECT_NE(m.find("-time"), std::string::npos) << m;
    EXPECT_NE(m.find("0 0.5 1 1.5"), std::string::npos) << m;
    EXPECT_NE(m.find("'0.7'"), std::string::npos) << m;
    // A directory without the file is not a time of the selection.
    EXPECT_NE(errorOf(c, {"-time", "2"}).find("'2'"), std::string::npos);
}

TEST(TimeSelection, BadListsAreInputErrors) {
    const TimeCase c;
    EXPECT_NE(errorOf(c, {"-time", "abc"}).find("'abc'"), std::string::npos);
    EXPECT_NE(errorOf(c, {"-time", "0,"}).find("-time"), std::string::npos);
    EXPECT_NE(errorOf(c, {"-time", "1:0"}).find("A <= B"), std::string::npos);
    EXPECT_NE(errorOf(c, {"-time", "0.6:0.9"}).find("none in it"), std::string::npos);
    EXPECT_NE(errorOf(c, {"-time", "1", "-latestTime"}).find("not both"), std::string::npos);
}

TEST(TimeSelection, ACaseWithoutTimesIsAnInputError) {
    TempDir empty;
    Arguments args("test", "test");
    addTimeOptions(args);
    const char* argv[] = {"test"};
    args.parse(1, argv);
    try {
        selectTimes(Case(empty.path()), args, "cloud.vtp");
        ADD_FAILURE() << "a case without times accepted";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.keyword(), "-case") << what;
        EXPECT_TRUE(contains(what, "cloud.vtp")) << what;
        EXPECT_TRUE(contains(what, "pointCloudGenerate")) << what;
        EXPECT_TRUE(contains(what, empty.path().string())) << what;
    }
}
