// SPDX-License-Identifier: GPL-3.0-or-later
// ConvexCell: a bounded convex polygon (2D) / polyhedron (3D) around the origin, cut by half-spaces
// {p : n·p <= c}: the one geometric primitive of the Voronoi volume definitions (METHOD.md §9.3).
//
// Internal to libraries/volumes: included only by its .cpp files, because the 3D cell is a voro++
// cell (the style keeps voro++ out of public headers). The 2D cell is our own Sutherland–Hodgman
// clip of a convex polygon (a handful of vertices; voro++ has no 2D cell in Debian's package).
//
// Usage:
//     ConvexCell<3> cell;
//     cell.box(1.0);                              // [-1, 1]^3
//     cell.bisector(v);                           // keep the side of the origin against a point at v
//     if (!cell.cut(n, c)) ... empty ...          // keep n·p <= c
//     double v = cell.size(), r2 = cell.maxRadiusSquared();
//
// Notes: coordinates are relative to the cell's own point and should be O(1) (the volume
// definitions scale by h): voro++'s tolerance (1e-11) is absolute. An emptied cell has size 0 and
// stays empty. Copying is cheap (2D: a small vector; 3D: voro++'s own copy).
#pragma once

#include "geometry/Shape.hpp"

#include <voro++/voro++.hh>

#include <algorithm>
#include <utility>
#include <vector>

namespace conflux::volumes {

template <int D> class ConvexCell;

template <> class ConvexCell<2> {
public:
    void box(double half) {
        vertices_ = {Vec<2>(-half, -half), Vec<2>(half, -half), Vec<2>(half, half), Vec<2>(-half, half)};
    }

    /// Keep {p : n·p <= c}; false when nothing is left.
    bool cut(const Vec<2>& n, double c) {
        if (vertices_.empty()) return false;
        scratch_.clear();
        const std::size_t m = vertices_.size();
        bool outside = false;
        for (std::size_t k = 0; k < m; ++k) {
            const Vec<2>& a = vertices_[k];
            const Vec<2>& b = vertices_[(k + 1) % m];
            const double da = n.dot(a) - c, db = n.dot(b) - c;
            if (da <= 0)
                scratch_.push_back(a);
            else
                outside = true;
            // The edge crosses the line: keep the crossing (strict signs, so a vertex on the line is
            // not duplicated).
            if ((da < 0 && db > 0) || (da > 0 && db < 0)) scratch_.push_back(a + (da / (da - db)) * (b - a));
        }
        if (outside) vertices_.swap(scratch_);
        if (vertices_.size() < 3) vertices_.clear();
        return !vertices_.empty();
    }

    /// The Voronoi bisector against a point at v: keep the points closer to the origin.
    bool bisector(const Vec<2>& v) { return cut(v, 0.5 * v.squaredNorm()); }

    double size() const {
        double twice = 0;
        const std::size_t m = vertices_.size();
        for (std::size_t k = 0; k < m; ++k) {
            const Vec<2>& a = vertices_[k];
            const Vec<2>& b = vertices_[(k + 1) % m];
            twice += a.x() * b.y() - a.y() * b.x();
        }
        return 0.5 * twice;
    }

    double maxRadiusSquared() const {
        double r2 = 0;
        for (const Vec<2>& a : vertices_)
            r2 = std::max(r2, a.squaredNorm());
        return r2;
    }

    bool empty() const { return vertices_.empty(); }

    /// The least and the greatest n·p over the vertices (what a cut by n would keep or remove).
    std::pair<double, double> extent(const Vec<2>& n) const {
        std::pair<double, double> r{1e300, -1e300};
        for (const Vec<2>& a : vertices_) {
            const double d = n.dot(a);
            r = {std::min(r.first, d), std::max(r.second, d)};
        }
        return r;
    }

private:
    std::vector<Vec<2>> vertices_; // counter-clockwise
    std::vector<Vec<2>> scratch_;
};

template <> class ConvexCell<3> {
public:
    ConvexCell() = default;
    ConvexCell(const ConvexCell& other) { *this = other; }
    ConvexCell& operator=(const ConvexCell& other) {
        // voro++'s copy takes a non-const reference but does not modify its source.
        if (!other.empty_) cell_ = const_cast<voro::voronoicell&>(other.cell_);
        empty_ = other.empty_;
        return *this;
    }

    void box(double half) {
        cell_.init(-half, half, -half, half, -half, half);
        empty_ = false;
    }

    /// The cell voro++ computed for a particle (coordinates relative to it).
    voro::voronoicell& voro() {
        empty_ = false;
        return cell_;
    }

    bool cut(const Vec<3>& n, double c) {
        // voro++ keeps {p : 2 p·n <= rsq}.
        if (!empty_ && !cell_.plane(n.x(), n.y(), n.z(), 2 * c)) empty_ = true;
        return !empty_;
    }

    bool bisector(const Vec<3>& v) {
        if (!empty_ && !cell_.plane(v.x(), v.y(), v.z())) empty_ = true;
        return !empty_;
    }

    double size() { return empty_ ? 0.0 : cell_.volume(); }

    // voro++ stores doubled coordinates: its max_radius_squared is 4 r^2.
    double maxRadiusSquared() { return empty_ ? 0.0 : 0.25 * cell_.max_radius_squared(); }

    bool empty() const { return empty_; }

    std::pair<double, double> extent(const Vec<3>& n) const {
        std::pair<double, double> r{1e300, -1e300};
        if (empty_) return r;
        for (int k = 0; k < cell_.p; ++k) { // voro++'s vertices, doubled
            const double* q = cell_.pts + 3 * k;
            const double d = 0.5 * (n.x() * q[0] + n.y() * q[1] + n.z() * q[2]);
            r = {std::min(r.first, d), std::max(r.second, d)};
        }
        return r;
    }

private:
    voro::voronoicell cell_;
    bool empty_ = true;
};

} // namespace conflux::volumes
