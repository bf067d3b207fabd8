// SPDX-License-Identifier: GPL-3.0-or-later
// AtomicFile: nothing written is lost — write to a temporary file beside the target, then rename.
//
// Usage:
//     writeAtomically("0/cloud.vtp", [&](std::ostream& os) { os << text; });
//
// Notes: the temporary file is `<target>.tmp.<pid>` in the same directory (so the rename is atomic on
// one filesystem). If the writer throws or leaves the stream failed, the temporary file is removed,
// the previous target is left intact and RuntimeError is thrown naming the file. Parent directories
// are created.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>

namespace conflux {

void writeAtomically(const std::filesystem::path& target, const std::function<void(std::ostream&)>& writer);

} // namespace conflux
