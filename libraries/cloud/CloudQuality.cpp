// SPDX-License-Identifier: GPL-3.0-or-later
#include "cloud/CloudQuality.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace conflux {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

template <int D>
struct CloudAdaptor {
    const std::vector<Vec<D>>& points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return points[i][k]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};

struct Simplices {
    double maxEmptyBall = 0; ///< largest circumradius / mean h of the corners, over centres in the fluid
    double volume = 0;
};

// Vertices carry the point index, so a simplex knows the h of its corners.
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<std::size_t, Kernel>;
using Triangulation2 = CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<Vb2>>;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<std::size_t, Kernel>;
using Triangulation3 = CGAL::Delaunay_triangulation_3<Kernel, CGAL::Triangulation_data_structure_3<Vb3>>;

Simplices delaunayMeasures(const Cloud<2>& cloud, const Shape<2>& fluid) {
    std::vector<std::pair<Kernel::Point_2, std::size_t>> points;
    points.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
        points.emplace_back(Kernel::Point_2(cloud.positions()[i].x(), cloud.positions()[i].y()), i);
    Triangulation2 tri(points.begin(), points.end());
    Simplices s;
    for (auto f = tri.finite_faces_begin(); f != tri.finite_faces_end(); ++f) {
        const auto& a = f->vertex(0)->point();
        const auto& b = f->vertex(1)->point();
        const auto& c = f->vertex(2)->point();
        const Vec<2> centroid((a.x() + b.x() + c.x()) / 3, (a.y() + b.y() + c.y()) / 3);
        if (fluid.inside(centroid)) s.volume += std::abs(CGAL::area(a, b, c));
        const auto cc = CGAL::circumcenter(a, b, c);
        if (!fluid.inside(Vec<2>(cc.x(), cc.y()))) continue;
        double h = 0;
        for (int k = 0; k < 3; ++k) h += cloud.h()[f->vertex(k)->info()] / 3;
        s.maxEmptyBall = std::max(s.maxEmptyBall, std::sqrt(CGAL::squared_distance(cc, a)) / h);
    }
    return s;
}

Simplices delaunayMeasures(const Cloud<3>& cloud, const Shape<3>& fluid) {
    std::vector<std::pair<Kernel::Point_3, std::size_t>> points;
    points.reserve(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<3>& x = cloud.positions()[i];
        points.emplace_back(Kernel::Point_3(x.x(), x.y(), x.z()), i);
    }
    Triangulation3 tri(points.begin(), points.end());
    Simplices s;
    for (auto c = tri.finite_cells_begin(); c != tri.finite_cells_end(); ++c) {
        const auto& p0 = c->vertex(0)->point();
        const auto& p1 = c->vertex(1)->point();
        const auto& p2 = c->vertex(2)->point();
        const auto& p3 = c->vertex(3)->point();
        const Vec<3> centroid((p0.x() + p1.x() + p2.x() + p3.x()) / 4, (p0.y() + p1.y() + p2.y() + p3.y()) / 4,
                              (p0.z() + p1.z() + p2.z() + p3.z()) / 4);
        if (fluid.inside(centroid)) s.volume += std::abs(CGAL::volume(p0, p1, p2, p3));
        const auto cc = CGAL::circumcenter(p0, p1, p2, p3);
        if (!fluid.inside(Vec<3>(cc.x(), cc.y(), cc.z()))) continue;
        double h = 0;
        for (int k = 0; k < 4; ++k) h += cloud.h()[c->vertex(k)->info()] / 4;
        s.maxEmptyBall = std::max(s.maxEmptyBall, std::sqrt(CGAL::squared_distance(cc, p0)) / h);
    }
    return s;
}

} // namespace

template <int D>
CloudQuality assessCloud(const Cloud<D>& cloud, const Shape<D>& fluid, double spacingRatio) {
    CloudQuality q;
    q.points = cloud.size();
    for (PointKind k : cloud.kinds()) ++q.counts[static_cast<std::size_t>(k)];
    if (cloud.size() < 2) return q;

    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor<D>>,
                                                     CloudAdaptor<D>, D, std::uint32_t>;
    CloudAdaptor<D> adaptor{cloud.positions()};
    Tree tree(D, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();

    const auto& h = cloud.h();
    q.minSpacingRatio = std::numeric_limits<double>::infinity();
    q.minNeighbours = std::numeric_limits<double>::infinity();
    double sumRatio = 0, sumNeighbours = 0, sumCellVolume = 0;
    std::vector<std::pair<std::uint32_t, double>> found;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        const Vec<D>& x = cloud.positions()[i];
        std::uint32_t nearest[2];
        double d2[2];
        tree.knnSearch(x.data(), 2, nearest, d2);
        // The query point itself is normally the first hit; a duplicate point may come first instead.
        const int other = nearest[0] == i ? 1 : 0;
        const std::uint32_t j = nearest[other];
        const double ratio = std::sqrt(d2[other]) / (spacingRatio * std::min(h[i], h[j]));
        q.minSpacingRatio = std::min(q.minSpacingRatio, ratio);
        sumRatio += ratio;
        // Neighbours and packing describe the fluid: dry wall points (on a wall, outside the fluid) only
        // keep their distance to the rest.
        if (fluid.signedDistance(x) > 1e-9 * h[i]) {
            ++q.dry;
            continue;
        }
        found.clear();
        const double n = static_cast<double>(tree.radiusSearch(x.data(), h[i] * h[i], found, nanoflann::SearchParams(32, 0, false)));
        q.minNeighbours = std::min(q.minNeighbours, n);
        q.maxNeighbours = std::max(q.maxNeighbours, n);
        sumNeighbours += n;
        sumCellVolume += std::pow(spacingRatio * h[i], D);
    }
    q.meanSpacingRatio = sumRatio / static_cast<double>(cloud.size());
    const std::size_t wet = cloud.size() - q.dry;
    q.meanNeighbours = wet > 0 ? sumNeighbours / static_cast<double>(wet) : 0;
    if (wet == 0) q.minNeighbours = 0;

    const Simplices s = delaunayMeasures(cloud, fluid);
    q.volume = s.volume;
    q.packing = s.volume > 0 ? sumCellVolume / s.volume : 0;
    q.maxEmptyBall = s.maxEmptyBall;
    return q;
}

std::string CloudQuality::table() const {
    char line[160];
    std::string out = "Point cloud quality\n";
    static const char* names[] = {"interior", "freeSurface", "wall", "inflow", "outflow"};
    std::snprintf(line, sizeof line, "    points                          %zu\n", points);
    out += line;
    for (int k = 0; k < 5; ++k) {
        if (counts[k] == 0) continue;
        std::snprintf(line, sizeof line, "      %-30s%zu\n", names[k], counts[k]);
        out += line;
    }
    if (dry > 0) {
        std::snprintf(line, sizeof line, "      %-30s%zu\n", "(of which dry wall)", dry);
        out += line;
    }
    std::snprintf(line, sizeof line, "    nearest neighbour / spacing     min %.4f  mean %.4f\n", minSpacingRatio, meanSpacingRatio);
    out += line;
    std::snprintf(line, sizeof line, "    largest empty ball / h          %.4f\n", maxEmptyBall);
    out += line;
    std::snprintf(line, sizeof line, "    neighbours within h (with self) min %.0f  mean %.2f  max %.0f (fluid and wetted points)\n", minNeighbours,
                  meanNeighbours, maxNeighbours);
    out += line;
    std::snprintf(line, sizeof line, "    Delaunay volume                 %.8g\n", volume);
    out += line;
    std::snprintf(line, sizeof line, "    packing (sum spacing^d/volume)  %.4f (fluid and wetted points)\n", packing);
    out += line;
    return out;
}

template CloudQuality assessCloud<2>(const Cloud<2>&, const Shape<2>&, double);
template CloudQuality assessCloud<3>(const Cloud<3>&, const Shape<3>&, double);

} // namespace conflux
