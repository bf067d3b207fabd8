// SPDX-License-Identifier: GPL-3.0-or-later
// NeighbourSearch: the one neighbour search of Conflux, a static k-d tree over a vector of positions,
// answering "which points lie within r of x" with plain (not squared) distances, and filling compact
// CSR neighbour lists for every point at once (METHOD.md §2.2).
//
// Usage:
//     NeighbourSearch<2> search(cloud.positions());           // builds the tree
//     NeighbourLists s = search.supports(cloud.h());          // S_i = {j : |x_j - x_i| <= h_i}, i included
//     for (std::uint32_t j : s[i]) ...                         // unsorted
//     NeighbourLists p = search.pairs(cloud.h());             // {j != i : |x_j - x_i| <= h_ij}, symmetric
//     search.within(x, 0.01, found);                          // any location, any radius
//     ... points move ...
//     search.rebuild();                                       // mandatory after positions change
//
// Notes: lifetimes: the search keeps a reference to the positions vector, which must outlive it. The
// tree is a snapshot taken by the constructor and by rebuild(): after points move, are added or are
// removed, call rebuild() before the next query (a stale tree returns wrong neighbours, and after
// removals reads past the end of the vector; size() tells how many points the tree holds). Radii are plain distances in
// the units of the positions (metres); a point at exactly the radius counts as inside. Lists are unsorted (sorting
// costs ~60 % more and no consumer needs it). h_ij = sqrt((h_i² + h_j²)/2) is the symmetric length
// of the seed's Eq. 19, so j ∈ pairs[i] exactly when i ∈ pairs[j]; pairs() queries the radius
// sqrt((h_i² + max h²)/2) and filters, so strong refinement makes it dearer than supports().
// Thin walls: setWallCrossing() makes every query leave out the points behind one.
// Threads: within() is const and thread-safe; supports() and pairs() run in parallel themselves
// (OpenMP) and keep per-thread buffers between calls, so one search must not run two of them at once.
// Indices are 32-bit: rebuild() throws RuntimeError beyond 2^32 - 1 points.
#pragma once

#include "geometry/Shape.hpp"
#include "geometry/WallCrossing.hpp"

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace conflux {

/// Compact neighbour lists (CSR): the neighbours of point i are indices[offsets[i] .. offsets[i+1]).
struct NeighbourLists {
    std::vector<std::size_t> offsets{0}; ///< size() + 1 entries, offsets[0] = 0
    std::vector<std::uint32_t> indices;

    std::size_t size() const { return offsets.size() - 1; }
    std::size_t count(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
    std::span<const std::uint32_t> operator[](std::size_t i) const {
        return {indices.data() + offsets[i], offsets[i + 1] - offsets[i]};
    }
    /// Total number of entries (sum of all counts).
    std::size_t entries() const { return indices.size(); }
};

template <int D> class NeighbourSearch {
public:
    /// Index `positions` (kept by reference; see the lifetime note above).
    explicit NeighbourSearch(const std::vector<Vec<D>>& positions);
    ~NeighbourSearch();
    NeighbourSearch(const NeighbourSearch&) = delete;
    NeighbourSearch& operator=(const NeighbourSearch&) = delete;

    /// Rebuild the tree from the current contents of the positions vector.
    void rebuild();

    /// Number of points in the tree (the size of the positions vector at the last build).
    std::size_t size() const;
    /// The positions vector this search indexes.
    const std::vector<Vec<D>>& positions() const { return positions_; }

    /// Thin walls (open surfaces, METHOD.md §2.2): from now on no query returns a point with a thin wall between
    /// it and the query's centre (within, supports and pairs alike; a point keeps itself). Empty: none (the
    /// default, at no cost). The pointers are shared with the caller; set it again when the walls move.
    void setWallCrossing(WallCrossing<D> walls) { walls_ = std::move(walls); }
    const WallCrossing<D>& wallCrossing() const { return walls_; }

    /// Replace `out` by the indices of all points with |x_j - x| <= radius, unsorted.
    void within(const Vec<D>& x, double radius, std::vector<std::uint32_t>& out) const;
    /// The distance from x to the nearest point (infinity when the tree is empty); thin walls not considered. With
    /// eps > 0 an approximate search, faster: the distance to a point within (1 + eps) times the nearest's.
    double nearestDistance(const Vec<D>& x, double eps = 0) const;

    /// S_i = {j : |x_j - x_i| <= factor h_i} for every point (i itself included). Reuses the capacity
    /// of `out`. std::invalid_argument unless h.size() == size() (a stale tree).
    void supports(const std::vector<double>& h, NeighbourLists& out, double factor = 1.0) const;
    NeighbourLists supports(const std::vector<double>& h, double factor = 1.0) const;

    /// P_i = {j != i : |x_j - x_i|² <= (h_i² + h_j²)/2}: the symmetric pairs for exchanges between
    /// points (mass transfer); i itself is not listed. Reuses the capacity of `out`; h as for supports().
    void pairs(const std::vector<double>& h, NeighbourLists& out) const;
    NeighbourLists pairs(const std::vector<double>& h) const;
    /// The pairs of pairs() that have an involved point (involved[i] != 0): an involved point's list is its
    /// whole P_i, another point's lists only its involved partners (symmetric still). For exchanges in which
    /// only a few points take part (the masses of deleted and added points), at the cost of their queries.
    void pairsOf(const std::vector<double>& h, const std::vector<char>& involved, NeighbourLists& out) const;

private:
    struct Impl;
    const std::vector<Vec<D>>& positions_;
    std::unique_ptr<Impl> impl_;
    WallCrossing<D> walls_;
};

/// Remove from `lists` (over the points x) every pair with a thin wall between its points (METHOD.md §2.2), in
/// both directions; a point keeps itself. `reach`: per point, the largest distance of its listed neighbours (h_i
/// for supports, a bound for pairs): only points that near a wall are tested. Returns the number of entries
/// removed. Nothing to do (and nothing spent) without thin walls.
template <int D>
std::size_t excludeAcrossWalls(const WallCrossing<D>& walls, const std::vector<Vec<D>>& x, const std::vector<double>& reach,
                               NeighbourLists& lists);

extern template class NeighbourSearch<2>;
extern template class NeighbourSearch<3>;
extern template std::size_t excludeAcrossWalls<2>(const WallCrossing<2>&, const std::vector<Vec<2>>&,
                                                  const std::vector<double>&, NeighbourLists&);
extern template std::size_t excludeAcrossWalls<3>(const WallCrossing<3>&, const std::vector<Vec<3>>&,
                                                  const std::vector<double>&, NeighbourLists&);

} // namespace conflux
