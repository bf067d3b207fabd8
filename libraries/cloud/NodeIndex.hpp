// SPDX-License-Identifier: GPL-3.0-or-later
// NodeIndex: a growing spatial index over a vector of positions, for algorithms that insert points one
// by one and ask "is any point within r of x?" (point generation, hole filling).
//
// Usage:
//     std::vector<Vec<2>> points;
//     NodeIndex<2> index(points);
//     points.push_back(x); index.added();          // index the newest point
//     if (!index.anyWithin(y, 0.5)) ...            // plain (not squared) distance
//
// Notes: the index keeps a reference to the vector, which may grow (reallocate) freely; points must not
// move or be removed while indexed. Backed by nanoflann's dynamic k-d tree (a logarithmic forest of
// static trees), so insertion is amortised O(log n) and queries O(log² n).
#pragma once

#include "geometry/Shape.hpp"

#include <memory>
#include <vector>

namespace conflux {

template <int D>
class NodeIndex {
public:
    explicit NodeIndex(const std::vector<Vec<D>>& points);
    ~NodeIndex();
    NodeIndex(const NodeIndex&) = delete;
    NodeIndex& operator=(const NodeIndex&) = delete;

    /// Index every point of the vector not indexed yet.
    void added();
    /// Whether some indexed point lies strictly closer than `radius` to x.
    bool anyWithin(const Vec<D>& x, double radius) const;
    std::size_t size() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

extern template class NodeIndex<2>;
extern template class NodeIndex<3>;

} // namespace conflux
