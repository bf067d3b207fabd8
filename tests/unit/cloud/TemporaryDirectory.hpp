// SPDX-License-Identifier: GPL-3.0-or-later
// TemporaryDirectory: a fresh, empty directory per test, removed with everything in it afterwards.
//
// Usage:
//     TemporaryDirectory dir;                  // <tmp>/conflux-<Suite>.<Test>-<pid>-<n>
//     writeCloud(c, dir.path() / "0" / "cloud.vtp", 0.0);
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace conflux::test {

class TemporaryDirectory {
public:
    TemporaryDirectory() {
        static std::atomic<int> counter{0};
        const testing::TestInfo* info = testing::UnitTest::GetInstance()->current_test_info();
        std::string name = "conflux-";
        if (info) name += std::string(info->test_suite_name()) + "." + info->name() + "-";
        name += std::to_string(::getpid()) + "-" + std::to_string(counter++);
        path_ = std::filesystem::temp_directory_path() / name;
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TemporaryDirectory() {
        std::error_code ignored;
        std::filesystem::remove_all(path_, ignored);
    }
    TemporaryDirectory(const TemporaryDirectory&) = delete;
    TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

} // namespace conflux::test
