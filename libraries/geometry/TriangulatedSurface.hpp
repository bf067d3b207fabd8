// SPDX-License-Identifier: GPL-3.0-or-later
// TriangulatedSurface: an STL surface as a shape. In 3D the surface itself (TriangulatedSurface); in 2D its
// section by the plane z = sliceAt (SurfaceSection), as OpenFOAM's 2D cases are slabs of a 3D geometry.
//
// Usage (a shape dictionary; -printDict stl):
//     { type stl; file "paddle.stl"; scale 0.001; rotate { axis (0 0 1); angle 90; } translate (0 0 0.02); }
//     { type stl; file "tank.stl"; regions (inlet); }     // only the solids named 'inlet' (an inlet face)
//
//     SurfaceOptions o; o.file = "tank.stl";
//     TriangulatedSurface tank(o);                          // InputError on a bad file
//     double d = tank.signedDistance(x);                     // < 0 inside a closed surface
//
// Notes:
// - The file: an absolute path, or one relative to the case's constant/triSurface (the case being the folder
//   above the dictionary's system/ or constant/ folder), as snappyHexMesh finds its surfaces.
// - Vertices are scaled, then rotated about the origin (angle in degrees, right-handed about the axis), then
//   translated, in the units of the case (metres).
// - Checks (CGAL's Polygon Mesh Processing where it has them): vertices are shared where their coordinates are
//   equal; degenerate triangles (collinear corners) and duplicate triangles are dropped with a warning that
//   counts them; an edge of more than two triangles (non-manifold) or one that two triangles run the same way
//   (inconsistent orientation) is an error naming the file and a triangle's line; a closed surface that
//   intersects itself is an error (it has no inside); a closed surface oriented inwards is turned outwards
//   (said in the log). Once per file and process the log reports the triangles, regions, closedness, volume,
//   area, bounds and the feature edges found.
// - Closed surfaces have an inside (CGAL's Side_of_triangle_mesh on the whole surface, whatever `regions`
//   selects): signedDistance is negative there. An open surface (a plate) has none: open() is true,
//   signedDistance is the (positive) distance, and it may only be a two-sided wall.
// - Distances and closest points are those of the selected triangles (CGAL's AABB tree). The normal is the
//   outward one interpolated from the triangle's corners (angle-weighted over the smooth patch the corner
//   belongs to), so a tessellated sphere has nearly radial normals; the curvature is the derivative of that
//   interpolated normal (about (I - n n^T)/r on a tessellated sphere), zero on flat patches.
// - Boundary pieces: edges where the normals of the two triangles differ by more than featureAngle, between
//   regions, or on the rim of the selection are feature edges; chained into curves between corners (where
//   feature edges end, meet, or turn by more than featureAngle); the triangles between them form smooth
//   patches, each a SurfacePatch with its own AABB tree. Points on the pieces lie on the triangles: within
//   the tessellation error of the surface the file approximates.
// - SurfaceSection cuts every triangle with the plane (a vertex on the plane counts as above it), chains the
//   segments, and is a shape like Polygon: closed loops have an inside (even-odd), open chains (the section
//   of an open surface) none; corners where the section turns by more than featureAngle. InputError when the
//   plane misses the selected triangles.
// - Thread safety: every query is const and may run in parallel (the trees are built in the constructor).
#pragma once

#include "geometry/Shape.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

struct SurfaceOptions {
    std::filesystem::path file; ///< resolved path
    SourceLocation where;       ///< the dictionary entry, for messages
    double scale = 1;
    Vec<3> rotationAxis = Vec<3>::UnitZ();
    double rotationAngle = 0; ///< degrees
    Vec<3> translation = Vec<3>::Zero();
    std::vector<std::string> regions; ///< solids to use; empty: all
    double featureAngle = 15;         ///< degrees
    double sliceAt = 0;               ///< 2D: the section plane z = sliceAt
};

namespace detail {
struct SurfaceData;
}

/// Counts of one checked surface, for reports and tests.
struct SurfaceSummary {
    std::size_t triangles = 0;         ///< used (selected, after dropping degenerate and duplicate ones)
    std::size_t degenerate = 0, duplicate = 0;
    std::size_t boundaryEdges = 0;     ///< of the whole surface (0: closed)
    std::size_t featureEdges = 0, corners = 0, smoothPatches = 0;
    bool closed = false, flipped = false, selfIntersecting = false;
    double volume = 0, area = 0;       ///< volume of the whole closed surface; area of the selection
};

class TriangulatedSurface final : public Shape<3> {
public:
    explicit TriangulatedSurface(const SurfaceOptions& options);
    ~TriangulatedSurface() override;

    double signedDistance(const Vec<3>& x) const override;
    /// Exact near the surface; farther away the bound from the nearest node of a coarse grid of exact signed
    /// distances (|d_node| - |x - node|), or from the surface's box: the AABB query's cost grows with the
    /// distance (every triangle is about as far from a point at a sphere's centre), the grid's does not.
    double signedDistanceBound(const Vec<3>& x) const override;
    Vec<3> closestPoint(const Vec<3>& x) const override;
    Vec<3> normal(const Vec<3>& x) const override;
    Mat<3> curvature(const Vec<3>& x) const override;
    AxisBox<3> bounds() const override;
    void boundaryPieces(const AxisBox<3>& within, bool flipped, BoundaryPieces<3>& out) const override;
    bool open() const override;
    std::string openReason() const override;
    /// Whether the segment meets a selected triangle (an end on the surface counts).
    bool separates(const Vec<3>& a, const Vec<3>& b) const override;

    const SurfaceSummary& summary() const;

private:
    std::shared_ptr<const detail::SurfaceData> data_;
};

class SurfaceSection final : public Shape<2> {
public:
    explicit SurfaceSection(const SurfaceOptions& options);
    ~SurfaceSection() override;

    double signedDistance(const Vec<2>& x) const override;
    Vec<2> closestPoint(const Vec<2>& x) const override;
    Vec<2> normal(const Vec<2>& x) const override;
    Mat<2> curvature(const Vec<2>&) const override { return Mat<2>::Zero(); }
    AxisBox<2> bounds() const override { return bounds_; }
    void boundaryPieces(const AxisBox<2>& within, bool flipped, BoundaryPieces<2>& out) const override;
    bool open() const override { return !closed_; }
    std::string openReason() const override;
    /// Whether the segment meets a segment of the section (an end on it counts).
    bool separates(const Vec<2>& a, const Vec<2>& b) const override;

    const SurfaceSummary& summary() const;
    /// Number of segments of the section of the selected triangles.
    std::size_t segments() const { return segments_.size(); }

private:
    struct Segment {
        Vec<2> a, b, normal; ///< outward normal (right of a -> b)
        int region;
        int next = -1, previous = -1; ///< neighbouring segments of the chain (-1: an end)
    };
    std::size_t nearest(const Vec<2>& x) const;
    std::shared_ptr<const detail::SurfaceData> data_;
    std::vector<Segment> segments_;      ///< of the selected triangles
    std::vector<Segment> wholeSegments_; ///< of the whole surface (the inside test)
    AxisBox<2> bounds_;
    bool closed_ = false;
    double featureAngle_ = 15;
};

/// The declared keys of `type stl` (the same in 2D and 3D).
const Keys& stlKeys();
/// Options from a checked `type stl` dictionary (the file resolved as described above).
SurfaceOptions surfaceOptions(const Dictionary& d);

} // namespace conflux
