// SPDX-License-Identifier: GPL-3.0-or-later
// CloudIO: cloud.vtp (VTK XML PolyData, binary, float64 positions) and cloud.pvd (the time series).
//
// Usage:
//     writeCloud(cloud, caseDir / "0" / "cloud.vtp", 0.0);     // atomic: temporary file, then rename
//     writePvd(caseDir);                                        // lists every <time>/cloud.vtp
//     int d = readCloudDimension(file);                         // 2 or 3, to dispatch
//     Cloud<2> c = readCloud<2>(file);
//
// File contract: point-data arrays `kind` (Int32: 0 interior, 1 freeSurface, 2 wall, 3 inflow,
// 4 outflow), `normal` (Float64, 3 components), `h` (Float64), `id` (Int64), `patch` (Int32), then
// every named field by its own name (Float64; vector fields with 3 components). Field data:
// `dimension` (Int32, 2 or 3), `time` (Float64), `wallPatches` (string array). 2D clouds are stored
// with z = 0. One vertex cell per point, so ParaView shows the points with any representation.
// A write-then-read round trip is bit-exact.
//
// Notes: readCloud throws InputError naming the file for a missing file, a file that is not a cloud
// (missing arrays, wrong types or sizes, kinds outside 0..4, patch indices outside wallPatches,
// duplicate ids, z != 0 in 2D), a truncated one (no closing </VTKFile>, appended blocks whose counts do
// not fit the file or the header), values out of their domain (coordinates that are not finite, h <= 0
// or not finite, normals that are not finite, a `mass` or `volume` field with negative or NaN values),
// a kind that contradicts the point's role (a wall point with patch -1 or a normal whose length is not
// 1 within 1e-6; any other point with a patch index other than -1), or a dimension mismatch; the array,
// the first bad point and what was expected are named. VTK's own messages never reach the console:
// they become the InputError, or Log warnings. writeCloud throws std::invalid_argument for a cloud
// that would not read back (columns of different lengths, a field named like a core array, or a
// scalar and a vector field of one name).
#pragma once

#include "cloud/Cloud.hpp"

#include <filesystem>
#include <iosfwd>

namespace conflux {

template <int D>
void writeCloud(const Cloud<D>& cloud, const std::filesystem::path& file, double time);

/// Serialise to a stream (what writeCloud writes atomically; tests use failing streams).
template <int D>
void writeCloud(const Cloud<D>& cloud, std::ostream& os, double time);

template <int D>
Cloud<D> readCloud(const std::filesystem::path& file);

/// The `dimension` field data of a cloud file.
int readCloudDimension(const std::filesystem::path& file);
/// The `time` field data of a cloud file.
double readCloudTime(const std::filesystem::path& file);

/// Rewrite <caseDir>/cloud.pvd listing every <time>/cloud.vtp present, in increasing time (atomic).
void writePvd(const std::filesystem::path& caseDir);

extern template void writeCloud<2>(const Cloud<2>&, const std::filesystem::path&, double);
extern template void writeCloud<3>(const Cloud<3>&, const std::filesystem::path&, double);
extern template void writeCloud<2>(const Cloud<2>&, std::ostream&, double);
extern template void writeCloud<3>(const Cloud<3>&, std::ostream&, double);
extern template Cloud<2> readCloud<2>(const std::filesystem::path&);
extern template Cloud<3> readCloud<3>(const std::filesystem::path&);

} // namespace conflux
