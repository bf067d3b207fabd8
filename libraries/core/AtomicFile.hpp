// SPDX-License-Identifier: GPL-3.0-or-later
// AtomicFile: nothing written is lost — write to a temporary file beside the target, then rename.
//
// Usage:
//     writeAtomically("0/cloud.vtp", [&](std::ostream& os) { os << text; });
//
//     writeDirectoryAtomically("0.1", [&](const std::filesystem::path& dir) { ... write the files into dir ... });
//     for (const auto& p : removeStaleTemporaries(caseRoot)) Log::info("removed " + p.string());
//
// Notes: the temporary file is `<target>.tmp.<pid>` in the same directory (so the rename is atomic on
// one filesystem). If the writer throws or leaves the stream failed, the temporary file is removed,
// the previous target is left intact and RuntimeError is thrown naming the file. Parent directories
// are created.
// writeDirectoryAtomically: a directory that does not exist yet is filled as `<dir>.tmp.<pid>` and renamed
// last, so that it is complete or absent (a time folder killed between its cloud and its uniform/time was a
// restart that lost its time-step history); one that exists is filled in place (each file atomic by itself).
// If the filler throws, the temporary directory is removed and the exception passes on.
// removeStaleTemporaries: the `*.tmp.<pid>` files and directories in `root` and in its subdirectories one level
// down whose process is gone (a run that was killed while writing); returns what it removed.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <vector>

namespace conflux {

void writeAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& writer);
void writeDirectoryAtomically(const std::filesystem::path& dir,
                              const std::function<void(const std::filesystem::path&)>& filler);
std::vector<std::filesystem::path> removeStaleTemporaries(const std::filesystem::path& root);

} // namespace conflux
