// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/GlobalVoronoiVolume.hpp"

#include "core/Error.hpp"
#include "volumes/ConvexCell.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace conflux {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using Triangulation2 = CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<Vb2>>;

/// Σ_T |cell ∩ T| over the simplices of the two-ring of point i; the cell and the result are in the
/// scaled coordinates (relative to x_i, times `scale`).
template <int D> class ComplexClip {
public:
    ComplexClip(const Cloud<D>& cloud, const FluidComplex<D>& complex, double scale)
        : x_(cloud.positions()), complex_(complex), scale_(scale), stamp_(complex.simplices().size(), 0),
          onBoundary_(complex.simplices().size(), 0) {
        for (const OpenFace<D>& f : complex.openFaces())
            onBoundary_[f.simplex] = 1;
    }

    /// The simplices of the fans of i and of its fan neighbours (each once).
    const std::vector<std::uint32_t>& candidates(std::size_t i) {
        ++round_;
        if (round_ == 0) { // the stamp wrapped: start clean
            std::fill(stamp_.begin(), stamp_.end(), 0);
            round_ = 1;
        }
        candidates_.clear();
        const auto& offsets = complex_.fanOffsets();
        const auto& fans = complex_.fans();
        for (std::size_t a = offsets[i]; a < offsets[i + 1]; ++a)
            for (std::uint32_t k : complex_.simplices()[fans[a]].vertices)
                for (std::size_t b = offsets[k]; b < offsets[k + 1]; ++b)
                    if (stamp_[fans[b]] != round_) {
                        stamp_[fans[b]] = round_;
                        candidates_.push_back(fans[b]);
                    }
        return candidates_;
    }

    /// Half the side of a box around x_i holding every candidate simplex (their circumballs), scaled.
    double enclosingHalfWidth(std::size_t i) const {
        double half = 0;
        for (std::uint32_t t : candidates_) {
            const Simplex<D>& s = complex_.simplices()[t];
            half = std::max(half, (s.circumcentre - x_[i]).norm() + s.circumradius);
        }
        return 1.01 * half * scale_;
    }

    double clippedSize(std::size_t i, volumes::ConvexCell<D>& cell) {
        // The simplices that may meet the cell: their circumballs meet its bounding ball B.
        const double reach = std::sqrt(cell.maxRadiusSquared());
        meeting_.clear();
        bool boundary = false;
        for (std::uint32_t t : candidates_) {
            const Simplex<D>& s = complex_.simplices()[t];
            if ((s.circumcentre - x_[i]).norm() * scale_ > reach + s.circumradius * scale_) continue;
            meeting_.push_back(t);
            boundary = boundary || onBoundary_[t];
        }
        // No simplex meeting B has an open face, so the complex's boundary misses B, and B (around
        // x_i, which is in the complex) lies inside the complex: so does the cell.
        if (!boundary) return cell.size();
        double sum = 0;
        for (std::uint32_t t : meeting_) {
            const Simplex<D>& s = complex_.simplices()[t];
            std::array<Vec<D>, D + 1> p;
            for (int k = 0; k <= D; ++k)
                p[k] = (x_[s.vertices[k]] - x_[i]) * scale_;
            // The faces' half-spaces (face k opposite corner k, outward normal away from p[k]); a face
            // with the whole cell on its outside separates them, one with the whole cell inside does
            // not cut: only the others are cut, on a copy.
            int cuts = 0;
            bool disjoint = false;
            for (int k = 0; k <= D && !disjoint; ++k) {
                const Vec<D>& a = p[(k + 1) % (D + 1)];
                Vec<D> n;
                if constexpr (D == 2) {
                    const Vec<2> e = p[(k + 2) % 3] - a;
                    n = Vec<2>(e.y(), -e.x());
                } else {
                    n = (p[(k + 2) % 4] - a).cross(p[(k + 3) % 4] - a);
                }
                if (n.dot(p[k] - a) > 0) n = -n;
                n.normalize();
                const double c = n.dot(a);
                const auto [lo, hi] = cell.extent(n);
                if (lo >= c)
                    disjoint = true;
                else if (hi > c)
                    faces_[cuts++] = {n, c};
            }
            if (disjoint) continue;
            if (cuts == 0) {
                sum += cell.size();
                continue;
            }
            piece_ = cell;
            bool inside = true;
            for (int k = 0; k < cuts && inside; ++k)
                inside = piece_.cut(faces_[k].first, faces_[k].second);
            if (inside) sum += piece_.size();
        }
        return sum;
    }

private:
    const std::vector<Vec<D>>& x_;
    const FluidComplex<D>& complex_;
    double scale_;
    std::vector<std::uint32_t> stamp_;
    std::uint32_t round_ = 0;
    std::vector<char> onBoundary_; ///< the simplex has an open face
    std::vector<std::uint32_t> candidates_, meeting_;
    volumes::ConvexCell<D> piece_;
    std::array<std::pair<Vec<D>, double>, D + 1> faces_;
};

void voronoiCells(const Cloud<2>& cloud, const std::vector<std::uint32_t>& members, double scale, ComplexClip<2>& clip,
                  std::vector<double>& volumes) {
    const auto& x = cloud.positions();
    std::vector<std::pair<Kernel::Point_2, std::uint32_t>> points;
    points.reserve(members.size());
    for (std::uint32_t i : members)
        points.emplace_back(Kernel::Point_2(x[i].x(), x[i].y()), i);
    const Triangulation2 tri(points.begin(), points.end());
    volumes::ConvexCell<2> cell;
    for (auto v = tri.finite_vertices_begin(); v != tri.finite_vertices_end(); ++v) {
        const std::uint32_t i = v->info();
        clip.candidates(i);
        // The box only bounds the cells of hull points; it holds every simplex the cell may meet.
        cell.box(clip.enclosingHalfWidth(i));
        auto w = tri.incident_vertices(v);
        const auto first = w;
        if (w != nullptr) do {
                if (!tri.is_infinite(w)) cell.bisector((x[w->info()] - x[i]) * scale);
            } while (++w != first);
        volumes[i] = clip.clippedSize(i, cell) / (scale * scale);
    }
}

void voronoiCells(const Cloud<3>& cloud, const std::vector<std::uint32_t>& members, double scale, ComplexClip<3>& clip,
                  std::vector<double>& volumes) {
    const auto& x = cloud.positions();
    Vec<3> lo = Vec<3>::Constant(1e300), hi = Vec<3>::Constant(-1e300);
    for (std::uint32_t i : members) {
        lo = lo.cwiseMin(x[i] * scale);
        hi = hi.cwiseMax(x[i] * scale);
    }
    // The container's walls bound the hull cells; one h of margin keeps them clear of every simplex.
    lo.array() -= 1;
    hi.array() += 1;
    const Vec<3> extent = hi - lo;
    // About five points a block, voro++'s recommendation.
    const double side = std::cbrt(5 * extent.prod() / static_cast<double>(members.size()));
    int n[3];
    for (int k = 0; k < 3; ++k)
        n[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / side)));
    voro::container container(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), n[0], n[1], n[2], false, false, false, 8);
    for (std::uint32_t i : members)
        container.put(static_cast<int>(i), x[i].x() * scale, x[i].y() * scale, x[i].z() * scale);
    voro::c_loop_all loop(container);
    volumes::ConvexCell<3> cell;
    std::size_t done = 0;
    if (loop.start()) do {
            const auto i = static_cast<std::uint32_t>(loop.pid());
            if (!container.compute_cell(cell.voro(), loop))
                throw RuntimeError("volume globalVoronoi: voro++ found no cell for point " + std::to_string(i));
            clip.candidates(i);
            volumes[i] = clip.clippedSize(i, cell) / (scale * scale * scale);
            ++done;
        } while (loop.inc());
    if (done != members.size())
        throw RuntimeError("volume globalVoronoi: voro++ computed " + std::to_string(done) + " cells for " +
                           std::to_string(members.size()) + " points");
}

} // namespace

template <int D>
void GlobalVoronoiVolume<D>::compute(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                     std::vector<double>& volumes) const {
    this->checkSizes(cloud, complex, volumes);
    std::vector<std::uint32_t> members;
    double hSum = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (this->inNoSimplex(complex, i, volumes)) continue;
        members.push_back(static_cast<std::uint32_t>(i));
        hSum += cloud.h()[i];
    }
    if (members.empty()) return;
    // One length for the whole tessellation (the voro++ container is global): the mean h.
    const double scale = static_cast<double>(members.size()) / hSum;
    ComplexClip<D> clip(cloud, complex, scale);
    voronoiCells(cloud, members, scale, clip, volumes);
}

template class GlobalVoronoiVolume<2>;
template class GlobalVoronoiVolume<3>;

} // namespace conflux
