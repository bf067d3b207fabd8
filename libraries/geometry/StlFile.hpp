// SPDX-License-Identifier: GPL-3.0-or-later
// StlFile: the triangles of an STL file, ASCII or binary, with the names of its solids (regions).
//
// Usage:
//     StlFile stl = readStl("constant/triSurface/paddle.stl");
//     writeStl(stl, "copy.stl", /*binary*/ true);
//     for (std::size_t t = 0; t < stl.triangles.size(); ++t)
//         use(stl.triangles[t], stl.regions[stl.region[t]]);
//
// Notes: an ASCII file may hold several solids (`solid NAME ... endsolid NAME`), each a region; a binary
// file is one region named after the file's stem. The format is told by the size: a file of exactly
// 84 + 50 n bytes whose header counts n triangles is binary (some binary writers start the header with
// "solid" too); any other file must be ASCII and start with `solid`. The facet normals of the file are
// not used (the vertex order defines the orientation, as every STL reader does). Errors are InputErrors
// naming the file and, for ASCII files, the line: a missing or empty file, a binary file whose size does
// not match its triangle count, a truncated facet, a token other than the one the grammar expects, a
// number that does not parse or is not finite.
#pragma once

#include "core/Error.hpp"

#include <Eigen/Core>

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace conflux {

struct StlFile {
    std::filesystem::path path;
    bool binary = false;
    std::vector<std::string> regions;                    ///< solid names, in file order
    std::vector<std::array<Eigen::Vector3d, 3>> triangles; ///< vertices in file order
    std::vector<int> region;                             ///< per triangle: index into regions
    std::vector<int> line;                               ///< per triangle: line of its `facet` (ASCII), 0 (binary)

    /// "file" or "file:line" of triangle t, for messages.
    SourceLocation where(std::size_t t) const { return {path.string(), line.empty() ? 0 : line[t]}; }
};

/// Read an STL file (see the notes above). InputError on any defect of the file.
StlFile readStl(const std::filesystem::path& path);

/// Write stl.triangles to `path` atomically: ASCII (one solid per region, 17 significant digits, so that a
/// read gives the same doubles) or binary (one solid, single precision, a header naming the first region).
void writeStl(const StlFile& stl, const std::filesystem::path& path, bool binary = false);

} // namespace conflux
