// SPDX-License-Identifier: GPL-3.0-or-later
// FluidComplex: one CGAL Delaunay triangulation of the fluid points and the wall points near them,
// reduced to the admissible complex (METHOD.md §6.2, §7.6), its open faces, fans and point flags.
//
// Implementation: the triangulation is copied once into a flat table (corners and neighbours of
// every finite cell, neighbour k opposite corner k); everything after that is dimension-generic and
// works on flat arrays reused from build to build, so a step allocates only the few big arrays (and
// CGAL its block-allocated cells), never per point.
#include "cloud/FluidComplex.hpp"

#include "core/Error.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Delaunay_triangulation_cell_base_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>

namespace conflux {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

// Vertices carry the cloud index, cells their index in the flat table (-1: infinite).
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using Fb2 = CGAL::Triangulation_face_base_with_info_2<std::int32_t, Kernel>;
using Triangulation2 = CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<Vb2, Fb2>>;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel>;
using Cb3 =
    CGAL::Triangulation_cell_base_with_info_3<std::int32_t, Kernel, CGAL::Delaunay_triangulation_cell_base_3<Kernel>>;
using Triangulation3 = CGAL::Delaunay_triangulation_3<Kernel, CGAL::Triangulation_data_structure_3<Vb3, Cb3>>;

/// The finite cells of a triangulation: corners (cloud indices) and neighbours (cell indices, -1 for
/// the infinite cells outside the convex hull); neighbour k is opposite corner k.
template <int D> struct CellTable {
    std::vector<std::array<std::uint32_t, D + 1>> corners;
    std::vector<std::array<std::int32_t, D + 1>> neighbours;
};

/// Insert the points (vertex info: members[k]) along a Hilbert curve (with CGAL's biased randomised
/// rounds), each located from the last vertex, as CGAL's range insertion does, but with the curve split at
/// the middle of each box rather than at the median point: that spares the partial sorts (benchmarkFluidComplex,
/// 3D: 1.60 -> 1.30-1.35 times the bare CGAL triangulation at 1.25e5 points). The 3D Delaunay triangulation
/// is unique even for cospherical points (CGAL's symbolic perturbation), so the order changes nothing but the
/// cells' numbering: the 3D dam-break tutorial's figures are the same to 9 digits.
void insertAlongHilbertCurve(Triangulation3& tri, const std::vector<Kernel::Point_3>& points,
                             const std::vector<std::uint32_t>& members) {
    using SortTraits = CGAL::Spatial_sort_traits_adapter_3<Kernel, CGAL::Pointer_property_map<Kernel::Point_3>::const_type>;
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    CGAL::spatial_sort(order.begin(), order.end(), SortTraits(CGAL::make_property_map(points)),
                       CGAL::Hilbert_sort_middle_policy());
    Triangulation3::Vertex_handle v;
    for (std::size_t k : order) {
        v = tri.insert(points[k], v == Triangulation3::Vertex_handle() ? Triangulation3::Cell_handle() : v->cell());
        if (v != Triangulation3::Vertex_handle()) v->info() = members[k];
    }
}

void triangulate(const std::vector<Vec<2>>& x, const std::vector<std::uint32_t>& members, Triangulation2& tri) {
    // CGAL's own order (a Hilbert curve split at medians). The 2D triangulation of cocircular points (wall
    // points at equal spacing along a line, and fluid points next to them) depends on the insertion order:
    // the 3D order below changed the 2D dam break's trajectories (damBreakStudy: one standard run then gained
    // 117 % volume in its splash, one corrected run kept 2.0 % of its energy).
    std::vector<std::pair<Kernel::Point_2, std::uint32_t>> points;
    points.reserve(members.size());
    for (std::uint32_t i : members)
        points.emplace_back(Kernel::Point_2(x[i].x(), x[i].y()), i);
    tri.insert(points.begin(), points.end());
}

void triangulate(const std::vector<Vec<3>>& x, const std::vector<std::uint32_t>& members, Triangulation3& tri) {
    std::vector<Kernel::Point_3> points;
    points.reserve(members.size());
    for (std::uint32_t i : members)
        points.emplace_back(x[i].x(), x[i].y(), x[i].z());
    insertAlongHilbertCurve(tri, points, members);
}

Kernel::Point_2 pointOf(const Vec<2>& x) { return {x.x(), x.y()}; }
Kernel::Point_3 pointOf(const Vec<3>& x) { return {x.x(), x.y(), x.z()}; }

void tabulate(Triangulation2& tri, CellTable<2>& table) {
    table.corners.clear();
    table.neighbours.clear();
    if (tri.dimension() < 2) return;
    std::int32_t count = 0;
    for (auto f = tri.all_faces_begin(); f != tri.all_faces_end(); ++f)
        f->info() = tri.is_infinite(f) ? -1 : count++;
    table.corners.resize(static_cast<std::size_t>(count));
    table.neighbours.resize(static_cast<std::size_t>(count));
    for (auto f = tri.finite_faces_begin(); f != tri.finite_faces_end(); ++f) {
        const auto c = static_cast<std::size_t>(f->info());
        for (int k = 0; k < 3; ++k) {
            table.corners[c][k] = f->vertex(k)->info();
            table.neighbours[c][k] = f->neighbor(k)->info();
        }
    }
}

void tabulate(Triangulation3& tri, CellTable<3>& table) {
    table.corners.clear();
    table.neighbours.clear();
    if (tri.dimension() < 3) return;
    std::int32_t count = 0;
    for (auto c = tri.all_cells_begin(); c != tri.all_cells_end(); ++c)
        c->info() = tri.is_infinite(c) ? -1 : count++;
    table.corners.resize(static_cast<std::size_t>(count));
    table.neighbours.resize(static_cast<std::size_t>(count));
    for (auto c = tri.finite_cells_begin(); c != tri.finite_cells_end(); ++c) {
        const auto i = static_cast<std::size_t>(c->info());
        for (int k = 0; k < 4; ++k) {
            table.corners[i][k] = c->vertex(k)->info();
            table.neighbours[i][k] = c->neighbor(k)->info();
        }
    }
}

/// Insert p, walking from the cell of `near` (the last inserted vertex) when there is one.
Triangulation2::Vertex_handle insertNear(Triangulation2& tri, const Kernel::Point_2& p,
                                         Triangulation2::Vertex_handle near) {
    return near == Triangulation2::Vertex_handle() ? tri.insert(p) : tri.insert(p, near->face());
}
Triangulation3::Vertex_handle insertNear(Triangulation3& tri, const Kernel::Point_3& p,
                                         Triangulation3::Vertex_handle near) {
    return near == Triangulation3::Vertex_handle() ? tri.insert(p) : tri.insert(p, near->cell());
}

/// Bring the triangulation of the old cloud to the new one (FluidComplex::update): vertices whose point
/// was removed, moved or left the members go, members without a vertex come in. False when more than
/// maxChanges vertices would go or come, or when the triangulation is not full-dimensional before or
/// after the removals: the caller then triangulates anew (the vertices may carry new indices by then).
template <class Tri, int D>
bool updateTriangulation(Tri& tri, const std::vector<Vec<D>>& x, const std::vector<std::uint32_t>& members,
                         const std::vector<std::int64_t>& newIndex, std::size_t maxChanges) {
    if (tri.dimension() < D) return false;
    std::vector<char> member(x.size(), 0), present(x.size(), 0);
    for (std::uint32_t i : members)
        member[i] = 1;
    std::vector<typename Tri::Vertex_handle> leaving;
    for (auto v = tri.finite_vertices_begin(); v != tri.finite_vertices_end(); ++v) {
        const std::int64_t j = newIndex[v->info()];
        if (j < 0 || !member[static_cast<std::size_t>(j)] || v->point() != pointOf(x[static_cast<std::size_t>(j)])) {
            leaving.push_back(v);
        } else {
            v->info() = static_cast<std::uint32_t>(j);
            present[static_cast<std::size_t>(j)] = 1;
        }
    }
    std::vector<std::uint32_t> coming;
    for (std::uint32_t i : members)
        if (!present[i]) coming.push_back(i);
    if (leaving.size() + coming.size() > maxChanges) return false;
    for (auto v : leaving)
        tri.remove(v);
    if (tri.dimension() < D) return false;
    typename Tri::Vertex_handle last;
    for (std::uint32_t i : coming) {
        const std::size_t before = tri.number_of_vertices();
        const auto v = insertNear(tri, pointOf(x[i]), last);
        // A point on an existing vertex is not inserted (CGAL returns that vertex): it stays out, isolated.
        if (tri.number_of_vertices() > before) v->info() = i;
        last = v;
    }
    return true;
}

/// Size and circumsphere of the simplex with corners p (relative coordinates for accuracy).
void simplexGeometry(const std::array<Vec<2>, 3>& p, double& size, Vec<2>& centre, double& radius) {
    const Vec<2> u = p[1] - p[0], v = p[2] - p[0];
    const double d = 2 * (u.x() * v.y() - u.y() * v.x());
    size = std::abs(d) / 4;
    if (d == 0) {
        centre = p[0];
        radius = std::numeric_limits<double>::infinity();
        return;
    }
    const double uu = u.squaredNorm(), vv = v.squaredNorm();
    const Vec<2> r((v.y() * uu - u.y() * vv) / d, (u.x() * vv - v.x() * uu) / d);
    centre = p[0] + r;
    radius = r.norm();
}

void simplexGeometry(const std::array<Vec<3>, 4>& p, double& size, Vec<3>& centre, double& radius) {
    const Vec<3> u = p[1] - p[0], v = p[2] - p[0], w = p[3] - p[0];
    const Vec<3> vw = v.cross(w), wu = w.cross(u), uv = u.cross(v);
    const double det = u.dot(vw);
    size = std::abs(det) / 6;
    if (det == 0) {
        centre = p[0];
        radius = std::numeric_limits<double>::infinity();
        return;
    }
    const Vec<3> r = (u.squaredNorm() * vw + v.squaredNorm() * wu + w.squaredNorm() * uv) / (2 * det);
    centre = p[0] + r;
    radius = r.norm();
}

/// Unnormalised normal of the face (its length is the face size times 1 in 2D, 2 in 3D), centre and
/// circumradius of the face.
void faceGeometry(const std::array<Vec<2>, 2>& p, Vec<2>& normal, double& size, Vec<2>& centre, double& radius) {
    const Vec<2> t = p[1] - p[0];
    normal = Vec<2>(t.y(), -t.x());
    size = t.norm();
    centre = 0.5 * (p[0] + p[1]);
    radius = 0.5 * size;
}

void faceGeometry(const std::array<Vec<3>, 3>& p, Vec<3>& normal, double& size, Vec<3>& centre, double& radius) {
    const Vec<3> u = p[1] - p[0], v = p[2] - p[0];
    const Vec<3> w = u.cross(v);
    const double ww = w.squaredNorm();
    normal = w;
    size = 0.5 * std::sqrt(ww);
    if (ww == 0) {
        centre = p[0];
        radius = 0;
        return;
    }
    const Vec<3> r = (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2 * ww);
    centre = p[0] + r;
    radius = r.norm();
}

/// The positions of the listed points (a view for nanoflann).
template <int D> struct SubsetAdaptor {
    const std::vector<Vec<D>>& points;
    const std::vector<std::uint32_t>& members;
    std::size_t kdtree_get_point_count() const { return members.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return points[members[i]][k]; }
    template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};

/// Append to `members` every wall point within 2 alphaFS h of a fluid point (`members` holds the fluid
/// points on input). h is the larger of the wall point's and its nearest fluid point's: with smoothly
/// varying h this admits every wall point an admissible simplex with a fluid corner can reach (its
/// corners are at most 2 R <= 2 alphaFS h_T apart).
template <int D>
void addWallCandidates(const Cloud<D>& cloud, const std::vector<char>& fluid, const std::vector<char>& hidden,
                       double alphaFS, std::vector<std::uint32_t>& members) {
    const std::size_t fluidCount = members.size();
    if (fluidCount == 0) return;
    SubsetAdaptor<D> adaptor{cloud.positions(), members};
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SubsetAdaptor<D>>,
                                                     SubsetAdaptor<D>, D, std::uint32_t>;
    Tree tree(D, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    const auto& x = cloud.positions();
    const auto& h = cloud.h();
    std::vector<std::uint32_t> walls;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (fluid[i] || (!hidden.empty() && hidden[i])) continue;
        std::uint32_t nearest = 0;
        double d2 = 0;
        tree.knnSearch(x[i].data(), 1, &nearest, &d2);
        const double reach = 2 * alphaFS * std::max(h[i], h[members[nearest]]);
        if (d2 <= reach * reach) walls.push_back(static_cast<std::uint32_t>(i));
    }
    members.insert(members.end(), walls.begin(), walls.end());
}

} // namespace

// Simplices with a wall corner are admissible only up to this circumradius / h: a looser bound lets the
// complex seal the dry wall a few spacings beyond the fluid (up from the water line, ahead of a front),
// where fluid points then look enclosed and lose their free-surface condition. A healthy cloud's
// simplices stay below 0.39 h, and holes are filled from rMax = 0.45 h on.
constexpr double wallAlphaFS = 0.5;

template <int D> void FluidComplex<D>::build(const Cloud<D>& cloud, double alphaFS) { build(cloud, alphaFS, alphaFS); }

template <int D> struct FluidComplex<D>::Triangulation {
    std::conditional_t<D == 2, Triangulation2, Triangulation3> tri;
};
template <int D> FluidComplex<D>::KeptTriangulation::KeptTriangulation() = default;
template <int D> FluidComplex<D>::KeptTriangulation::KeptTriangulation(const KeptTriangulation&) {}
template <int D> FluidComplex<D>::KeptTriangulation::KeptTriangulation(KeptTriangulation&&) noexcept = default;
template <int D>
typename FluidComplex<D>::KeptTriangulation& FluidComplex<D>::KeptTriangulation::operator=(const KeptTriangulation&) {
    tri.reset();
    return *this;
}
template <int D>
typename FluidComplex<D>::KeptTriangulation&
FluidComplex<D>::KeptTriangulation::operator=(KeptTriangulation&&) noexcept = default;
template <int D> FluidComplex<D>::KeptTriangulation::~KeptTriangulation() = default;

namespace {
void checkArguments(std::size_t n, double alphaFS, double closingAlphaFS) {
    if (!(alphaFS > 0)) throw RuntimeError("FluidComplex: alphaFS must be positive, got " + std::to_string(alphaFS));
    if (!(closingAlphaFS > 0))
        throw RuntimeError("FluidComplex: closingAlphaFS must be positive, got " + std::to_string(closingAlphaFS));
    if (n >= std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw RuntimeError("FluidComplex: too many points for 32-bit indices");
}
} // namespace

// §6.2 step 1: the fluid points and the candidate wall points (§7.6).
template <int D> std::vector<std::uint32_t> FluidComplex<D>::selectMembers(const Cloud<D>& cloud, double alphaFS) {
    const std::size_t n = cloud.size();
    fluid_.assign(n, 0);
    std::vector<std::uint32_t> members;
    members.reserve(n);
    for (std::size_t i = 0; i < n; ++i)
        if (cloud.kinds()[i] != PointKind::wall) {
            fluid_[i] = 1;
            members.push_back(static_cast<std::uint32_t>(i));
        }
    if (!hidden_.empty() && hidden_.size() != n)
        throw RuntimeError("FluidComplex: " + std::to_string(hidden_.size()) + " hidden-wall flags for " +
                           std::to_string(n) + " points");
    addWallCandidates(cloud, fluid_, hidden_, alphaFS, members);
    pairTwins(cloud, members);
    return members;
}

// A thin wall's points come in twins, 1e-3 dx off either side (PointGenerator). Both in one Delaunay
// triangulation, the fluid's triangles next to the wall are not Delaunay (the other side's twins lie in their
// circumcircles) and the fluid would be triangulated to points it cannot see: one twin of each pair stands for
// both, and classify() gives each simplex the twin on its side.
template <int D> void FluidComplex<D>::pairTwins(const Cloud<D>& cloud, std::vector<std::uint32_t>& members) {
    twin_.clear();
    if (crossing_.empty()) return;
    const std::size_t n = cloud.size();
    const auto& x = cloud.positions();
    const auto& h = cloud.h();
    std::vector<std::uint32_t> plate;
    for (std::size_t i = 0; i < n; ++i)
        if (cloud.kinds()[i] == PointKind::wall && crossing_.distance(x[i]) < 1e-2 * h[i]) plate.push_back(static_cast<std::uint32_t>(i));
    if (plate.size() < 2) return;
    twin_.assign(n, -1);
    SubsetAdaptor<D> adaptor{x, plate};
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SubsetAdaptor<D>>,
                                                     SubsetAdaptor<D>, D, std::uint32_t>;
    Tree tree(D, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    tree.buildIndex();
    for (const std::uint32_t i : plate) {
        std::uint32_t found[2];
        double d2[2];
        if (tree.knnSearch(x[i].data(), 2, found, d2) < 2) continue;
        const std::uint32_t j = plate[found[0]] == i ? plate[found[1]] : plate[found[0]];
        const double d = std::sqrt(plate[found[0]] == i ? d2[1] : d2[0]);
        if (d < 1e-2 * h[i]) twin_[i] = static_cast<std::int32_t>(j);
    }
    // The lower index of a pair stands for both, when either is a candidate.
    std::vector<char> member(n, 0);
    for (const std::uint32_t i : members) member[i] = 1;
    for (std::size_t i = 0; i < n; ++i) {
        const std::int32_t j = twin_[i];
        if (j < 0 || static_cast<std::size_t>(j) < i || twin_[static_cast<std::size_t>(j)] != static_cast<std::int32_t>(i)) continue;
        if (member[i] || member[static_cast<std::size_t>(j)]) {
            member[i] = 1;
            member[static_cast<std::size_t>(j)] = 0;
        }
    }
    members.clear();
    for (std::size_t i = 0; i < n; ++i)
        if (member[i]) members.push_back(static_cast<std::uint32_t>(i));
}

template <int D> void FluidComplex<D>::build(const Cloud<D>& cloud, double alphaFS, double closingAlphaFS) {
    checkArguments(cloud.size(), alphaFS, closingAlphaFS);
    const std::vector<std::uint32_t> members = selectMembers(cloud, alphaFS);
    kept_.tri = std::make_unique<Triangulation>();
    if (members.size() > std::size_t(D)) triangulate(cloud.positions(), members, kept_.tri->tri);
    classify(cloud, alphaFS, closingAlphaFS);
}

// Point management changes a few points per step (the 2D dam break at 2e4 points adds and removes about 10),
// so updating the triangulation costs next to nothing against a new one (CGAL's triangulation alone takes
// about 1 µs per point in 2D and 4.3 in 3D: benchmarkFluidComplex). The tutorials' 3D dam break then costs
// 20.5-20.7 µs per point-step instead of 23.5-23.9, with the same figures to the printed digits. In 2D the
// update may keep another triangulation of cocircular points than a new one would (see triangulate): over
// the 30 runs of tests/benchmark/damBreakStudy the runs with the volume correction part from the old ones at
// the level of rounding (their point volumes sum the simplices in another order) and end with the same
// statistics; the standard runs are the same to the printed digits.
template <int D>
void FluidComplex<D>::update(const Cloud<D>& cloud, const std::vector<std::int64_t>& newIndex, double alphaFS,
                             double closingAlphaFS) {
    checkArguments(cloud.size(), alphaFS, closingAlphaFS);
    if (newIndex.size() != size())
        throw RuntimeError("FluidComplex::update: " + std::to_string(newIndex.size()) + " new indices for " +
                           std::to_string(size()) + " points");
    for (const std::int64_t j : newIndex)
        if (j >= static_cast<std::int64_t>(cloud.size()))
            throw RuntimeError("FluidComplex::update: new index " + std::to_string(j) + " beyond the cloud's " +
                               std::to_string(cloud.size()) + " points");
    if (!hidden_.empty()) { // the flags follow their points; new points are fluid
        std::vector<char> hidden(cloud.size(), 0);
        for (std::size_t i = 0; i < newIndex.size(); ++i)
            if (newIndex[i] >= 0 && i < hidden_.size()) hidden[static_cast<std::size_t>(newIndex[i])] = hidden_[i];
        hidden_ = std::move(hidden);
    }
    const std::vector<std::uint32_t> members = selectMembers(cloud, alphaFS);
    if (!kept_.tri || !updateTriangulation(kept_.tri->tri, cloud.positions(), members, newIndex, members.size() / 8)) {
        kept_.tri = std::make_unique<Triangulation>();
        if (members.size() > std::size_t(D)) triangulate(cloud.positions(), members, kept_.tri->tri);
    }
    classify(cloud, alphaFS, closingAlphaFS);
}

// A corner that stands for a twin pair is the twin on the side of the simplex's other corners (their centroid is
// nearer to it than to its twin, 2e-3 dx away across the wall).
template <int D>
void FluidComplex<D>::chooseTwins(std::array<std::uint32_t, D + 1>& corners, const std::vector<Vec<D>>& x) const {
    Vec<D> centroid = Vec<D>::Zero();
    int others = 0;
    for (const std::uint32_t v : corners)
        if (twin_[v] < 0) {
            centroid += x[v];
            ++others;
        }
    if (others == 0) return; // a simplex of the wall's own points
    centroid /= others;
    for (std::uint32_t& v : corners) {
        if (twin_[v] < 0) continue;
        const auto t = static_cast<std::uint32_t>(twin_[v]);
        if ((x[t] - centroid).squaredNorm() < (x[v] - centroid).squaredNorm()) v = t;
    }
}

template <int D> void FluidComplex<D>::classify(const Cloud<D>& cloud, double alphaFS, double closingAlphaFS) {
    alphaFS_ = alphaFS;
    const std::size_t n = cloud.size();
    const auto& x = cloud.positions();
    const auto& h = cloud.h();

    activeWall_.assign(n, 0);
    isolated_.assign(n, 0);
    freeSurface_.assign(n, 0);
    contactLine_.assign(n, 0);
    surfaceNormals_.assign(n, Vec<D>::Zero());
    simplices_.clear();
    openFaces_.clear();

    CellTable<D> table;
    tabulate(kept_.tri->tri, table);
    const std::size_t cells = table.corners.size();
    if (!twin_.empty())
        for (auto& corners : table.corners) chooseTwins(corners, x);

    // §6.2 step 2: admissible simplices. Those with a fluid corner enter simplices() at once and
    // activate their wall corners; all-wall ones wait until every wall point's activation is known.
    std::vector<std::int32_t> cellSimplex(cells, -1);
    std::vector<std::uint32_t> simplexCell, pendingWall;
    simplexCell.reserve(cells);
    simplices_.reserve(cells);
    std::array<Vec<D>, D + 1> p;
    // A simplex bridges a gap of the last step if every corner was a free-surface point and the simplex lies
    // on the outer side of each (its centroid beyond the corner along the corner's last normal): the gap
    // between two facing surfaces, or inside an air pocket. Testing the kinds alone would also restrict the
    // simplices of a surface layer, which then erodes layer by layer (all water lost in the 2D dam break).
    const auto& kind = cloud.kinds();
    const auto& normal = cloud.normals();
    const auto bridgesAGap = [&](const Simplex<D>& s) {
        Vec<D> centroid = Vec<D>::Zero();
        for (int k = 0; k <= D; ++k)
            centroid += p[k];
        centroid /= D + 1;
        for (int k = 0; k <= D; ++k)
            if (kind[s.vertices[k]] != PointKind::freeSurface || (centroid - p[k]).dot(normal[s.vertices[k]]) <= 0)
                return false;
        return true;
    };
    const bool closingApplies = closingAlphaFS < alphaFS;
    // Thin walls: an admissible simplex's edges are at most 2 alpha h_T long, so only corners that near a wall can
    // have one through it.
    std::vector<char> nearWall;
    if (!crossing_.empty()) {
        double hMax = 0;
        for (double hi : h) hMax = std::max(hMax, hi);
        nearWall = crossing_.near(x, std::vector<double>(n, 2 * alphaFS * hMax));
    }
    std::vector<char> crossed(nearWall.empty() ? 0 : cells, 0);
    // Two cells meet across a face only if they share its points: cells on the two sides of a thin wall that
    // meet at the wall's points (one triangulation vertex standing for a twin pair) each have their own twins.
    const auto sameSide = [&](std::size_t a, std::int32_t b) {
        if (twin_.empty()) return true;
        int shared = 0;
        for (const std::uint32_t u : table.corners[a])
            for (const std::uint32_t v : table.corners[static_cast<std::size_t>(b)]) shared += u == v;
        return shared == D;
    };
    // 0: no edge through a thin wall; 1: one, from the fluid to the other side's wall points (no fluid there);
    // 2: one between fluid points on either side.
    const auto crossesAWall = [&](const Simplex<D>& s) {
        int worst = 0;
        for (int a = 0; a <= D; ++a)
            for (int b = a + 1; b <= D; ++b)
                if (nearWall[s.vertices[a]] && nearWall[s.vertices[b]] && crossing_.crosses(p[a], p[b]))
                    worst = std::max(worst, fluid_[s.vertices[a]] && fluid_[s.vertices[b]] ? 2 : 1);
        return worst;
    };
    const auto simplexOf = [&](std::size_t c, Simplex<D>& s) {
        s.h = 0;
        bool touchesWall = false;
        for (int k = 0; k <= D; ++k) {
            s.vertices[k] = table.corners[c][k];
            p[k] = x[s.vertices[k]];
            s.h += h[s.vertices[k]];
            touchesWall = touchesWall || !fluid_[s.vertices[k]];
        }
        s.h /= D + 1;
        simplexGeometry(p, s.size, s.circumcentre, s.circumradius);
        // The gap test only matters between the two bounds: most simplices skip it.
        const bool closing = closingApplies && s.circumradius > closingAlphaFS * s.h && bridgesAGap(s);
        const double alpha = touchesWall ? std::min(alphaFS, wallAlphaFS) : closing ? closingAlphaFS : alphaFS;
        if (!(s.circumradius <= alpha * s.h && s.size > 1e-12 * std::pow(s.h, D))) return false;
        if (nearWall.empty()) return true;
        const int crossing = crossesAWall(s);
        if (crossing == 0) return true;
        // A simplex the fluid on both sides would fill but for the thin wall through it: its faces are where the
        // fluid meets the wall (the open faces next to it are wall faces, not free surface). One that reaches
        // from the fluid only to the dry side's wall points is void, as beyond any wall's water line.
        if (crossing == 2) crossed[c] = 1;
        return false;
    };
    Simplex<D> s;
    for (std::size_t c = 0; c < cells; ++c) {
        if (!simplexOf(c, s)) continue;
        bool anyFluid = false;
        for (int k = 0; k <= D; ++k)
            anyFluid = anyFluid || fluid_[s.vertices[k]];
        if (!anyFluid) {
            pendingWall.push_back(static_cast<std::uint32_t>(c));
            continue;
        }
        for (int k = 0; k <= D; ++k)
            if (!fluid_[s.vertices[k]]) activeWall_[s.vertices[k]] = 1;
        cellSimplex[c] = static_cast<std::int32_t>(simplices_.size());
        simplexCell.push_back(static_cast<std::uint32_t>(c));
        simplices_.push_back(s);
    }
    // The all-wall simplices face-connected (through admissible all-wall simplices) to a simplex with
    // a fluid corner wet their corners too: the corner point of a tank is often a corner of all-wall
    // simplices only (a co-circular quadruple's diagonal, a sparse corner in 3D), and without this rule
    // the wetted corner would be a hole in the fluid. The reach is bounded by the candidate wall points.
    {
        std::vector<char> pending(cells, 0);
        for (std::uint32_t c : pendingWall)
            pending[c] = 1;
        std::vector<std::uint32_t> stack;
        for (std::uint32_t c : pendingWall) {
            for (std::int32_t across : table.neighbours[c])
                if (across >= 0 && cellSimplex[static_cast<std::size_t>(across)] >= 0 && sameSide(c, across)) {
                    pending[c] = 2;
                    stack.push_back(c);
                    break;
                }
        }
        while (!stack.empty()) {
            const std::uint32_t c = stack.back();
            stack.pop_back();
            for (std::uint32_t v : table.corners[c])
                activeWall_[v] = 1;
            for (std::int32_t across : table.neighbours[c])
                if (across >= 0 && pending[static_cast<std::size_t>(across)] == 1 && sameSide(c, across)) {
                    pending[static_cast<std::size_t>(across)] = 2;
                    stack.push_back(static_cast<std::uint32_t>(across));
                }
        }
    }
    for (std::uint32_t c : pendingWall) {
        bool allActive = true;
        for (int k = 0; k <= D; ++k)
            allActive = allActive && activeWall_[table.corners[c][k]];
        if (!allActive) continue;
        simplexOf(c, s);
        cellSimplex[c] = static_cast<std::int32_t>(simplices_.size());
        simplexCell.push_back(c);
        simplices_.push_back(s);
    }

    // Open faces: a facet whose neighbour across is infinite or not in simplices(). The triangulation
    // is a simplicial complex, so each such facet is found once, from its only simplex.
    std::array<Vec<D>, D> q;
    for (std::size_t t = 0; t < simplices_.size(); ++t) {
        const std::uint32_t c = simplexCell[t];
        for (int k = 0; k <= D; ++k) {
            const std::int32_t across = table.neighbours[c][k];
            if (across >= 0 && cellSimplex[static_cast<std::size_t>(across)] >= 0 && sameSide(c, across)) continue;
            OpenFace<D> f;
            f.simplex = static_cast<std::uint32_t>(t);
            f.onWall = true;
            const bool atThinWall = across >= 0 && !crossed.empty() && crossed[static_cast<std::size_t>(across)];
            for (int j = 0, m = 0; j <= D; ++j) {
                if (j == k) continue;
                f.vertices[m] = table.corners[c][j];
                q[m] = x[f.vertices[m]];
                f.onWall = f.onWall && !fluid_[f.vertices[m]];
                ++m;
            }
            f.onWall = f.onWall || atThinWall;
            Vec<D> normal;
            faceGeometry(q, normal, f.size, f.centre, f.circumradius);
            const double length = normal.norm();
            if (length > 0) normal /= length;
            // Away from the simplex: away from the corner opposite the face.
            if (normal.dot(x[table.corners[c][k]] - q[0]) > 0) normal = -normal;
            f.normal = normal;
            openFaces_.push_back(f);
        }
    }

    // Fans (CSR), in increasing simplex order.
    fanOffsets_.assign(n + 1, 0);
    for (const Simplex<D>& t : simplices_)
        for (std::uint32_t v : t.vertices)
            ++fanOffsets_[v + 1];
    for (std::size_t i = 0; i < n; ++i)
        fanOffsets_[i + 1] += fanOffsets_[i];
    fans_.resize(fanOffsets_[n]);
    {
        std::vector<std::size_t> next(fanOffsets_.begin(), fanOffsets_.end() - 1);
        for (std::size_t t = 0; t < simplices_.size(); ++t)
            for (std::uint32_t v : simplices_[t].vertices)
                fans_[next[v]++] = static_cast<std::uint32_t>(t);
    }

    // §6.2 steps 3-4, §6.5: free surface, contact line, isolated points; normals (§6.1, §6.3) are the
    // size-weighted sums of the outward normals of the free-surface faces.
    for (const OpenFace<D>& f : openFaces_) {
        if (f.onWall) continue;
        for (std::uint32_t v : f.vertices) {
            if (fluid_[v]) {
                freeSurface_[v] = 1;
                surfaceNormals_[v] += f.size * f.normal;
            } else {
                contactLine_[v] = 1;
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!fluid_[i]) continue;
        if (fanOffsets_[i + 1] == fanOffsets_[i]) {
            isolated_[i] = 1;
            freeSurface_[i] = 1;
            surfaceNormals_[i].setZero();
        } else if (freeSurface_[i]) {
            const double length = surfaceNormals_[i].norm();
            // Opposite faces of equal size cancel (a one-simplex-thick sheet): no direction.
            if (length > 1e-12 * std::pow(h[i], D - 1))
                surfaceNormals_[i] /= length;
            else
                surfaceNormals_[i].setZero();
        }
    }
}

template <int D> double FluidComplex<D>::volume() const {
    double v = 0;
    for (const Simplex<D>& t : simplices_)
        v += t.size;
    return v;
}

template <int D> void classifyFreeSurface(Cloud<D>& cloud, const FluidComplex<D>& complex) {
    if (cloud.size() != complex.size())
        throw RuntimeError("classifyFreeSurface: the complex was built on " + std::to_string(complex.size()) +
                           " points, the cloud has " + std::to_string(cloud.size()));
    auto& kinds = cloud.kinds();
    auto& normals = cloud.normals();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const PointKind k = kinds[i];
        if (k != PointKind::interior && k != PointKind::freeSurface) continue; // wall, inflow, outflow
        if (complex.isFreeSurface(i)) {
            kinds[i] = PointKind::freeSurface;
            const Vec<D>& n = complex.surfaceNormal(i);
            if (n.squaredNorm() > 0) normals[i] = n; // isolated (or degenerate) points keep theirs
        } else {
            kinds[i] = PointKind::interior;
            normals[i].setZero();
        }
    }
}

template class FluidComplex<2>;
template class FluidComplex<3>;
template void classifyFreeSurface<2>(Cloud<2>&, const FluidComplex<2>&);
template void classifyFreeSurface<3>(Cloud<3>&, const FluidComplex<3>&);

} // namespace conflux
