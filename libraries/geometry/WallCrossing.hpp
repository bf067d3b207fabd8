// SPDX-License-Identifier: GPL-3.0-or-later
// WallCrossing: the thin walls of a case (open surfaces, fluid on both sides) as obstacles between points: two
// points with a thin wall between them are no neighbours (METHOD.md §2.2, MESHFREE's geometry-based exclusion:
// the segment between them passes through the wall).
//
// Usage:
//     WallCrossing<3> crossing(shapes);                 // keeps the open ones (shape->open())
//     if (crossing.crosses(xi, xj)) ...                  // a wall between them
//     std::vector<char> near = crossing.near(x, reach);  // the points a wall can be between them and another
//
// Notes: a segment crosses a wall when it meets it anywhere (an end on the wall counts). Only a point within
// |xi - xj| of a wall can have a wall between itself and xj, so near() with reach = the largest neighbour
// distance picks every point a test is needed for (the others cost one distance query). Empty (no thin walls):
// crosses() is false and near() all zero, at no cost. Const and thread-safe.
#pragma once

#include "geometry/Shape.hpp"

#include <algorithm>
#include <limits>
#include <memory>
#include <vector>

namespace conflux {

template <int D> class WallCrossing {
public:
    WallCrossing() = default;
    explicit WallCrossing(const std::vector<std::shared_ptr<const Shape<D>>>& shapes) {
        for (const auto& s : shapes)
            if (s && s->open()) walls_.push_back(s);
    }

    bool empty() const { return walls_.empty(); }
    std::size_t size() const { return walls_.size(); }

    bool crosses(const Vec<D>& a, const Vec<D>& b) const {
        for (const auto& w : walls_)
            if (w->separates(a, b)) return true;
        return false;
    }

    /// At most the distance to the nearest thin wall (infinity when there is none): signedDistanceBound.
    double distance(const Vec<D>& x) const {
        double d = std::numeric_limits<double>::infinity();
        for (const auto& w : walls_) d = std::min(d, w->signedDistanceBound(x));
        return d;
    }

    /// near[i] = 1 when x[i] is within reach[i] of a thin wall.
    std::vector<char> near(const std::vector<Vec<D>>& x, const std::vector<double>& reach) const {
        std::vector<char> out(x.size(), 0);
        if (walls_.empty()) return out;
        for (std::size_t i = 0; i < x.size(); ++i) out[i] = distance(x[i]) <= reach[i];
        return out;
    }

    const std::vector<std::shared_ptr<const Shape<D>>>& walls() const { return walls_; }

private:
    std::vector<std::shared_ptr<const Shape<D>>> walls_;
};

} // namespace conflux
