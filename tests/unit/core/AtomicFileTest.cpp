// SPDX-License-Identifier: GPL-3.0-or-later
// writeAtomically: the target is replaced whole or not at all.
#include "TestSupport.hpp"

#include "core/AtomicFile.hpp"

#include <stdexcept>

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
