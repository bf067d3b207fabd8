// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceData: the checked triangle mesh behind TriangulatedSurface and SurfaceSection (internal to the geometry
// library): reading, transforming and checking an STL file, its topology, feature edges, smooth patches, corner
// normals, and the CGAL search structures (AABB tree, Side_of_triangle_mesh, a coarse distance grid).
//
// Usage (in the geometry library only):
//     std::shared_ptr<const detail::SurfaceData> s = detail::loadSurface(options);   // InputError on a bad file
//     auto [q, f] = s->closest(x);  Vec<3> n = s->normalOn(f, q);
#pragma once

#include "geometry/TriangulatedSurface.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace conflux::detail {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using FaceIndex = Mesh::Face_index;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using SideOf = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;

inline Point toPoint(const Vec<3>& x) { return {x[0], x[1], x[2]}; }
inline Vec<3> toVec(const Point& p) { return {p.x(), p.y(), p.z()}; }

/// The checked surface: its triangles, topology, features and search structures, shared by the shape, its
/// pieces, and the copies PlacedShape and Csg hold.
struct SurfaceData {
    std::string name; ///< the file, for messages
    std::vector<Vec<3>> points;
    std::vector<std::array<int, 3>> faces; ///< outward oriented (after a flip of an inward closed surface)
    std::vector<int> faceRegion;
    std::vector<std::string> regionNames;
    std::vector<int> faceLine; ///< the facet's line in the file (0: binary)
    std::vector<Vec<3>> faceNormal;
    std::vector<char> selected;
    std::vector<int> facePatch;                     ///< smooth patch of a selected face, -1 otherwise
    std::vector<std::array<Vec<3>, 3>> cornerNormal; ///< per face corner, over the face's smooth patch
    std::vector<Mat<3>> faceCurvature;
    std::vector<std::vector<int>> patchFaces;
    std::vector<Vec<3>> corners;
    std::vector<std::vector<Vec<3>>> lines;
    std::vector<char> lineClosed;
    SurfaceSummary summary;
    AxisBox<3> box;

    /// A coarse grid of exact signed distances at cell centres over the box (grown), for signedDistanceBound.
    struct Grid {
        Vec<3> origin = Vec<3>::Zero(), cell = Vec<3>::Ones();
        Eigen::Array3i n = Eigen::Array3i::Zero();
        std::vector<double> d;
    } grid;

    Mesh mesh; ///< face i is faces[i]
    std::unique_ptr<Tree> tree; ///< over the selected faces
    std::unique_ptr<SideOf> side; ///< closed surfaces only

    /// The closest point and face of the selected triangles.
    std::pair<Vec<3>, int> closest(const Vec<3>& x) const {
        const auto hit = tree->closest_point_and_primitive(toPoint(x));
        return {toVec(hit.first), static_cast<int>(hit.second.idx())};
    }
    /// The interpolated outward normal on face f at q.
    Vec<3> normalOn(int f, const Vec<3>& q) const;
    /// "stl 'file' is open: N boundary edges", empty for a closed surface.
    std::string openReason() const;
};

/// Read, transform, clean and check the file; build the topology, features, normals, trees and grid.
std::shared_ptr<const SurfaceData> loadSurface(const SurfaceOptions& options);

} // namespace conflux::detail
