// SPDX-License-Identifier: GPL-3.0-or-later
// FuzzSupport: what the libFuzzer targets share: a scratch directory of this process for the files an input
// becomes, and silenced warnings.
//
// Usage:
//     const std::filesystem::path& dir = fuzz::scratch();         // created once, removed at exit
//     fuzz::write(dir / "cloud.vtp", data, size);
//
// Notes: the readers take files, so each input is written to a file first. The scratch directory is in
// /dev/shm when it exists (no disk traffic at thousands of executions a second), else the temporary
// directory; its name holds the process id, so parallel fuzzers (-jobs, -fork) do not share it. Warnings
// (Log::warning, through std::cerr) are dropped: sanitizer and libFuzzer reports use stderr directly.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <system_error>

namespace conflux::fuzz {

inline void removeScratch();

inline const std::filesystem::path& scratch() {
    static const std::filesystem::path dir = [] {
        std::error_code ec;
        std::filesystem::path base = "/dev/shm";
        if (!std::filesystem::is_directory(base, ec)) base = std::filesystem::temp_directory_path();
        const std::filesystem::path d = base / ("conflux-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::cerr.rdbuf(nullptr); // warnings about the input are expected and would flood the output
        std::atexit(removeScratch);
        return d;
    }();
    return dir;
}

inline void removeScratch() {
    std::error_code ec;
    std::filesystem::remove_all(scratch(), ec);
}

inline void write(const std::filesystem::path& file, const std::uint8_t* data, std::size_t size) {
    std::ofstream os(file, std::ios::binary | std::ios::trunc);
    os.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

inline void write(const std::filesystem::path& file, const std::string& text) {
    write(file, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

} // namespace conflux::fuzz
