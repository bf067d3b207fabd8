// SPDX-License-Identifier: GPL-3.0-or-later
// writeAtomically: the target is replaced whole or not at all.
#include "TestSupport.hpp"

#include "core/AtomicFile.hpp"

#include <stdexcept>

#include <unistd.h>

using namespace conflux;
using conflux::test::contains;
using conflux::test::readText;
using conflux::test::TempDir;

namespace {
// Nothing but the target itself may remain in its directory (no `<target>.tmp.<pid>`).
std::vector<std::string> filesIn(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    return names;
}
} // namespace

TEST(AtomicFile, WritesTheTargetCreatingParentDirectories) {
    TempDir dir;
    const auto target = dir.path() / "0.05" / "deep" / "cloud.vtp";
    writeAtomically(target, [](std::ostream& os) { os << "first"; });
    EXPECT_EQ(readText(target), "first");
    writeAtomically(target, [](std::ostream& os) { os << "second"; });
    EXPECT_EQ(readText(target), "second");
    EXPECT_EQ(filesIn(target.parent_path()), (std::vector<std::string>{"cloud.vtp"}));
}

TEST(AtomicFile, KeepsThePreviousFileWhenTheStreamFails) {
    TempDir dir;
    const auto target = dir.path() / "cloud.vtp";
    writeAtomically(target, [](std::ostream& os) { os << "good data"; });
    try {
        writeAtomically(target, [](std::ostream& os) {
            os << "half written";
            os.setstate(std::ios::badbit);
        });
        ADD_FAILURE() << "expected a RuntimeError";
    } catch (const RuntimeError& e) {
        EXPECT_TRUE(contains(e.what(), target.string())) << e.what();
    }
    EXPECT_EQ(readText(target), "good data");
    EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"cloud.vtp"}));
}

TEST(AtomicFile, KeepsThePreviousFileWhenTheWriterThrows) {
    TempDir dir;
    const auto target = dir.path() / "cloud.vtp";
    writeAtomically(target, [](std::ostream& os) { os << "good data"; });
    try {
        writeAtomically(target, [](std::ostream& os) {
            os << "half written";
            throw std::runtime_error("disk on fire");
        });
        ADD_FAILURE() << "expected a RuntimeError";
    } catch (const RuntimeError& e) {
        EXPECT_TRUE(contains(e.what(), target.string())) << e.what();
        EXPECT_TRUE(contains(e.what(), "disk on fire")) << e.what();
    }
    EXPECT_EQ(readText(target), "good data");
    EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"cloud.vtp"}));
}

TEST(AtomicFile, FailsWhenTheDirectoryCannotBeCreated) {
    TempDir dir;
    const auto blocker = dir.write("file", "not a directory");
    EXPECT_THROW(writeAtomically(blocker / "cloud.vtp", [](std::ostream& os) { os << "x"; }), RuntimeError);
    EXPECT_EQ(readText(blocker), "not a directory");
}

// A new directory appears whole: while it is filled only `<dir>.tmp.<pid>` exists; a filler that throws leaves
// nothing; an existing directory is filled in place.
TEST(AtomicFile, ANewDirectoryAppearsWholeOrNotAtAll) {
    TempDir dir;
    const auto target = dir.path() / "0.1";
    writeDirectoryAtomically(target, [&](const std::filesystem::path& d) {
        EXPECT_FALSE(std::filesystem::exists(target)) << "visible before it is complete";
        EXPECT_NE(d, target);
        writeAtomically(d / "cloud.vtp", [](std::ostream& os) { os << "cloud"; });
        writeAtomically(d / "uniform" / "time", [](std::ostream& os) { os << "time"; });
    });
    EXPECT_EQ(readText(target / "cloud.vtp"), "cloud");
    EXPECT_EQ(readText(target / "uniform" / "time"), "time");
    EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"0.1"}));

    const auto failing = dir.path() / "0.2";
    EXPECT_THROW(writeDirectoryAtomically(failing,
                                          [](const std::filesystem::path& d) {
                                              writeAtomically(d / "cloud.vtp", [](std::ostream& os) { os << "half"; });
                                              throw RuntimeError("killed between the cloud and its time");
                                          }),
                 RuntimeError);
    EXPECT_EQ(filesIn(dir.path()), (std::vector<std::string>{"0.1"}));

    writeDirectoryAtomically(target, [&](const std::filesystem::path& d) {
        EXPECT_EQ(d, target);
        writeAtomically(d / "cloud.vtp", [](std::ostream& os) { os << "again"; });
    });
    EXPECT_EQ(readText(target / "cloud.vtp"), "again");
    EXPECT_EQ(readText(target / "uniform" / "time"), "time");
}

// What a killed process left (its pid is gone) is removed, at the top and one level down; what a live process
// (this one) is writing, and names that only look alike, stay.
TEST(AtomicFile, StaleTemporariesOfAGoneProcessAreRemoved) {
    TempDir dir;
    const long gone = 1L << 29; // above any pid this machine hands out (pid_max is at most 2^22)
    const std::string tag = ".tmp." + std::to_string(gone);
    dir.write("0/cloud.vtp", "generated");
    dir.write("0/cloud.vtp" + tag, "half");
    dir.write("0.1" + tag + "/cloud.vtp", "half a time folder");
    dir.write("0.2/cloud.vtp.tmp." + std::to_string(::getpid()), "being written");
    dir.write("notes.tmp.txt", "a user's file");
    const std::vector<std::filesystem::path> removed = removeStaleTemporaries(dir.path());
    ASSERT_EQ(removed.size(), 2u);
    EXPECT_EQ(removed[0], dir.path() / "0" / ("cloud.vtp" + tag));
    EXPECT_EQ(removed[1], dir.path() / ("0.1" + tag));
    EXPECT_EQ(filesIn(dir.path() / "0"), (std::vector<std::string>{"cloud.vtp"}));
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "0.2" / ("cloud.vtp.tmp." + std::to_string(::getpid()))));
    EXPECT_TRUE(std::filesystem::exists(dir.path() / "notes.tmp.txt"));
    EXPECT_TRUE(removeStaleTemporaries(dir.path()).empty());
}
