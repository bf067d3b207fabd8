// SPDX-License-Identifier: GPL-3.0-or-later
// CloudFileChecks: the structure of a cloud.vtp checked before VTK's reader sees it (internal to the cloud
// library). VTK 9.1's reader trusts what a header says (types, sizes, block counts, cell offsets) and crashed,
// leaked or allocated gigabytes on damaged or hand-edited files; these checks turn such files into InputErrors
// naming the file and the array.
#pragma once

#include "cloud/VtkMessages.hpp"
#include "core/Error.hpp"

#include <filesystem>

namespace conflux {

/// Throws an InputError when `file` is not a VTK XML PolyData file whose header, appended blocks, inline data and
/// cell arrays are consistent with each other and with the file's size.
void checkCloudFile(const std::filesystem::path& file, const SourceLocation& where, VtkMessageCapture& messages);

} // namespace conflux
