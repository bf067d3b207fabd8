// SPDX-License-Identifier: GPL-3.0-or-later
#include "gfdm/NeighbourSearch.hpp"

#include "core/Error.hpp"

// GCC 12 may see members of nanoflann's tree as used uninitialised after inlining (the bounding box is
// filled by buildIndex before any query reads it); see libraries/cloud/NodeIndex.cpp.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace conflux {

namespace {

template <int D> struct PositionsAdaptor {
    const std::vector<Vec<D>>& points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return points[i][k]; }
    template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};

/// A nanoflann result set that appends indices straight into a CSR index vector. nanoflann offers a
/// point only when its squared distance is strictly below worstDist(); reporting the next double
/// above r² makes the test "d² <= r²", so a point exactly at the radius is inside. `accept` filters
/// the offered points further (symmetric radii, self exclusion).
template <class Accept> struct AppendResult {
    using DistanceType = double;
    using IndexType = std::uint32_t;
    double worst;
    std::vector<std::uint32_t>& out;
    Accept accept;
    double worstDist() const { return worst; }
    bool addPoint(double distanceSquared, std::uint32_t index) {
        if (accept(distanceSquared, index)) out.push_back(index);
        return true;
    }
    bool full() const { return true; }
    void init() {}
    std::size_t size() const { return out.size(); }
};

double justAbove(double radiusSquared) {
    return std::nextafter(radiusSquared, std::numeric_limits<double>::infinity());
}

void checkSizes(std::size_t hSize, std::size_t treeSize) {
    if (hSize != treeSize)
        throw std::invalid_argument("NeighbourSearch: " + std::to_string(hSize) + " smoothing lengths for a tree of " +
                                    std::to_string(treeSize) + " points (rebuild the search after points change)");
}

// Below this many points the thread start-up costs more than the queries.
constexpr std::size_t parallelThreshold = 4096;

// Runs of points sharing one tree query (see Impl::lists): at most maxRun points, spread (half-
// diagonal of their box) at most runSpread times their smallest reach. Measured optimum on generated
// clouds (±10 % over 16-128 points and 1-2 h in 2D, 0.5-1.25 h in 3D); larger spreads cost more in
// the filter (its candidates grow like (spread + 1)^D) than they save in the tree.
constexpr std::size_t maxRun = 64;
template <int D> constexpr double runSpread = D == 2 ? 1.5 : 1.0;

} // namespace

template <int D> struct NeighbourSearch<D>::Impl {
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionsAdaptor<D>>,
                                                     PositionsAdaptor<D>, D, std::uint32_t>;
    // Leaf size 10 (performance-notes B2); 16-64 measured no different with the run queries below.
    explicit Impl(const std::vector<Vec<D>>& points)
        : adaptor{points}, tree(D, adaptor,
                                nanoflann::KDTreeSingleIndexAdaptorParams(
                                    10, nanoflann::KDTreeSingleIndexAdaptorFlags::SkipInitialBuildIndex)) {}
    PositionsAdaptor<D> adaptor;
    Tree tree;
    std::size_t size = 0;
    // Per-thread index buffers of supports()/pairs() beyond the first thread's, kept between calls
    // so that a time step does not pay fresh allocations and page faults.
    mutable std::vector<std::vector<std::uint32_t>> parts;

    template <class Accept>
    void query(const Vec<D>& x, double radiusSquared, std::vector<std::uint32_t>& out, Accept accept) const {
        if (size == 0) return;
        AppendResult<Accept> result{justAbove(radiusSquared), out, accept};
        tree.findNeighbors(result, x.data(), nanoflann::SearchParams(32, 0.0f, false));
    }

    /// Lists of the points [begin, end) appended to `part`, with offsets[i + 1] = part.size() after
    /// point i. Runs of consecutive points (near in space: the clouds are Morton-ordered) share one
    /// tree query about their bounding box, whose result is then filtered per point: one traversal
    /// per run instead of per point, and the filter is a unit-stride loop. A run ends after
    /// maxRun points or when its box's half-diagonal ρ would exceed runSpread times the smallest
    /// reach in it, so an unordered cloud degrades to single-point runs, never to huge candidate sets.
    /// reach(i) bounds the distance of every neighbour of i; accept(i, j, d²) is the exact test. Exact:
    /// |x_j - c| <= |x_j - x_i| + |x_i - c| <= reach(i) + ρ for the box centre c.
    template <class Reach, class Accept>
    void lists(std::size_t begin, std::size_t end, std::vector<std::uint32_t>& part, std::vector<std::size_t>& offsets,
               Reach reach, Accept accept) const {
        const auto& x = adaptor.points;
        std::vector<std::uint32_t> candidates, accepted;
        std::vector<double> coordinates, d2;
        for (std::size_t i = begin; i < end;) {
            Vec<D> lo = x[i], hi = x[i];
            double reachMin = reach(i), reachMax = reachMin;
            std::size_t next = i + 1;
            for (; next < end && next - i < maxRun; ++next) {
                const Vec<D> lo2 = lo.cwiseMin(x[next]), hi2 = hi.cwiseMax(x[next]);
                const double r = reach(next);
                if (0.5 * (hi2 - lo2).norm() > runSpread<D> * std::min(reachMin, r)) break;
                lo = lo2, hi = hi2;
                reachMin = std::min(reachMin, r), reachMax = std::max(reachMax, r);
            }
            // The margin covers the rounding of ρ and of the centre.
            const double radius = (0.5 * (hi - lo).norm() + reachMax) * (1 + 1e-12);
            candidates.clear();
            query(0.5 * (lo + hi), radius * radius, candidates, [](double, std::uint32_t) { return true; });
            const std::size_t m = candidates.size();
            coordinates.resize(D * m);
            d2.resize(m);
            accepted.resize(m);
            for (std::size_t c = 0; c < m; ++c)
                for (int a = 0; a < D; ++a)
                    coordinates[static_cast<std::size_t>(a) * m + c] = x[candidates[c]][a];
            for (std::size_t q = i; q < next; ++q) {
                // Summed axis by axis from zero, as nanoflann and a brute-force check compute it.
                std::fill(d2.begin(), d2.end(), 0.0);
                for (int a = 0; a < D; ++a) {
                    const double xa = x[q][a];
                    const double* ca = coordinates.data() + static_cast<std::size_t>(a) * m;
                    for (std::size_t c = 0; c < m; ++c)
                        d2[c] += (xa - ca[c]) * (xa - ca[c]);
                }
                // Branch-free compaction: most candidates are rejected, unpredictably.
                std::size_t kept = 0;
                for (std::size_t c = 0; c < m; ++c) {
                    accepted[kept] = candidates[c];
                    kept += accept(q, candidates[c], d2[c]) ? 1 : 0;
                }
                part.insert(part.end(), accepted.begin(), accepted.begin() + static_cast<std::ptrdiff_t>(kept));
                offsets[q + 1] = part.size();
            }
            i = next;
        }
    }

    /// Fill `out` with the lists of every point; `listsOf(begin, end, part, offsets)` as lists() above.
    template <class ListsOf> void fill(NeighbourLists& out, ListsOf listsOf) const {
        const std::size_t n = size;
        out.offsets.resize(n + 1);
        out.offsets[0] = 0;
        out.indices.clear();
#ifdef _OPENMP
        const int threads = n >= parallelThreshold ? omp_get_max_threads() : 1;
#else
        const int threads = 1;
#endif
        if (threads <= 1) {
            listsOf(0, n, out.indices, out.offsets);
            return;
        }
#ifdef _OPENMP
        // Each thread takes one contiguous block of points; thread 0 writes into out.indices, the
        // others into their own buffers, which are appended in order afterwards. Offsets are first
        // local to each block and then shifted.
        if (parts.size() < static_cast<std::size_t>(threads)) parts.resize(static_cast<std::size_t>(threads));
        std::vector<std::size_t> blockEnd(static_cast<std::size_t>(threads) + 1, 0);
#pragma omp parallel num_threads(threads)
        {
            const auto t = static_cast<std::size_t>(omp_get_thread_num());
            const auto nt = static_cast<std::size_t>(omp_get_num_threads());
            const std::size_t begin = n * t / nt, end = n * (t + 1) / nt;
            std::vector<std::uint32_t>& part = t == 0 ? out.indices : parts[t];
            part.clear();
            listsOf(begin, end, part, out.offsets);
#pragma omp barrier
#pragma omp single
            {
                blockEnd.assign(nt + 1, 0);
                for (std::size_t b = 0; b < nt; ++b)
                    blockEnd[b + 1] = blockEnd[b] + (b == 0 ? out.indices.size() : parts[b].size());
                out.indices.resize(blockEnd[nt]);
            }
            if (t > 0) {
                std::copy(parts[t].begin(), parts[t].end(),
                          out.indices.begin() + static_cast<std::ptrdiff_t>(blockEnd[t]));
                for (std::size_t i = begin; i < end; ++i)
                    out.offsets[i + 1] += blockEnd[t];
            }
        }
#endif
    }
};

template <int D>
NeighbourSearch<D>::NeighbourSearch(const std::vector<Vec<D>>& positions)
    : positions_(positions), impl_(std::make_unique<Impl>(positions)) {
    rebuild();
}

template <int D> NeighbourSearch<D>::~NeighbourSearch() = default;

template <int D> void NeighbourSearch<D>::rebuild() {
    if (positions_.size() > std::numeric_limits<std::uint32_t>::max())
        throw RuntimeError("NeighbourSearch: " + std::to_string(positions_.size()) +
                           " points exceed the 32-bit index range of the neighbour lists");
    impl_->size = positions_.size();
    if (impl_->size > 0) impl_->tree.buildIndex();
}

template <int D> std::size_t NeighbourSearch<D>::size() const {
    return impl_->size;
}

template <int D>
void NeighbourSearch<D>::within(const Vec<D>& x, double radius, std::vector<std::uint32_t>& out) const {
    out.clear();
    impl_->query(x, radius * radius, out, [](double, std::uint32_t) { return true; });
    if (walls_.empty() || walls_.distance(x) > radius) return;
    std::erase_if(out, [&](std::uint32_t j) { return walls_.crosses(x, positions_[j]); });
}

template <int D> double NeighbourSearch<D>::nearestDistance(const Vec<D>& x, double eps) const {
    if (impl_->size == 0) return std::numeric_limits<double>::infinity();
    std::uint32_t index = 0;
    double d2 = 0;
    nanoflann::KNNResultSet<double, std::uint32_t> result(1);
    result.init(&index, &d2);
    impl_->tree.findNeighbors(result, x.data(), nanoflann::SearchParams(32, static_cast<float>(eps)));
    return std::sqrt(d2);
}

template <int D>
void NeighbourSearch<D>::supports(const std::vector<double>& h, NeighbourLists& out, double factor) const {
    checkSizes(h.size(), size());
    impl_->fill(out, [&](std::size_t begin, std::size_t end, std::vector<std::uint32_t>& part,
                         std::vector<std::size_t>& offsets) {
        impl_->lists(
            begin, end, part, offsets, [&](std::size_t i) { return factor * h[i]; },
            [&](std::size_t i, std::uint32_t, double d2) {
                const double r = factor * h[i];
                return d2 <= r * r;
            });
    });
    if (walls_.empty()) return;
    std::vector<double> reach(h.size());
    for (std::size_t i = 0; i < h.size(); ++i) reach[i] = factor * h[i];
    excludeAcrossWalls(walls_, positions_, reach, out);
}

template <int D> NeighbourLists NeighbourSearch<D>::supports(const std::vector<double>& h, double factor) const {
    NeighbourLists out;
    supports(h, out, factor);
    return out;
}

template <int D> void NeighbourSearch<D>::pairs(const std::vector<double>& h, NeighbourLists& out) const {
    checkSizes(h.size(), size());
    const double hMax = h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
    // The largest h_ij any j can have bounds the reach; the exact test is per pair.
    impl_->fill(out, [&](std::size_t begin, std::size_t end, std::vector<std::uint32_t>& part,
                         std::vector<std::size_t>& offsets) {
        impl_->lists(
            begin, end, part, offsets, [&](std::size_t i) { return std::sqrt(0.5 * (h[i] * h[i] + hMax * hMax)); },
            [&](std::size_t i, std::uint32_t j, double d2) {
                return j != i && d2 <= 0.5 * (h[i] * h[i] + h[j] * h[j]);
            });
    });
    if (walls_.empty()) return;
    std::vector<double> reach(h.size());
    for (std::size_t i = 0; i < h.size(); ++i) reach[i] = std::sqrt(0.5 * (h[i] * h[i] + hMax * hMax));
    excludeAcrossWalls(walls_, positions_, reach, out);
}

template <int D>
void NeighbourSearch<D>::pairsOf(const std::vector<double>& h, const std::vector<char>& involved, NeighbourLists& out) const {
    checkSizes(h.size(), size());
    checkSizes(involved.size(), size());
    const std::size_t n = size();
    const double hMax = h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
    std::vector<std::pair<std::uint32_t, std::uint32_t>> found;
    std::vector<std::uint32_t> near;
    for (std::size_t i = 0; i < n; ++i) {
        if (!involved[i]) continue;
        within(positions_[i], std::sqrt(0.5 * (h[i] * h[i] + hMax * hMax)), near);
        for (std::uint32_t j : near) {
            if (j == i || (involved[j] && j < i)) continue; // a pair of two involved points: found from the lower
            if ((positions_[j] - positions_[i]).squaredNorm() <= 0.5 * (h[i] * h[i] + h[j] * h[j]))
                found.emplace_back(static_cast<std::uint32_t>(i), j);
        }
    }
    out.offsets.assign(n + 1, 0);
    for (const auto& [i, j] : found) ++out.offsets[i + 1], ++out.offsets[j + 1];
    for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] += out.offsets[i];
    out.indices.resize(out.offsets[n]);
    std::vector<std::size_t> next(out.offsets.begin(), out.offsets.end() - 1);
    for (const auto& [i, j] : found) {
        out.indices[next[i]++] = j;
        out.indices[next[j]++] = i;
    }
}

template <int D> NeighbourLists NeighbourSearch<D>::pairs(const std::vector<double>& h) const {
    NeighbourLists out;
    pairs(h, out);
    return out;
}

template <int D>
std::size_t excludeAcrossWalls(const WallCrossing<D>& walls, const std::vector<Vec<D>>& x, const std::vector<double>& reach,
                               NeighbourLists& lists) {
    if (walls.empty()) return 0;
    const std::vector<char> near = walls.near(x, reach);
    std::size_t removed = 0, out = 0;
    std::size_t begin = lists.offsets[0];
    for (std::size_t i = 0; i < lists.size(); ++i) {
        const std::size_t end = lists.offsets[i + 1];
        for (std::size_t k = begin; k < end; ++k) {
            const std::uint32_t j = lists.indices[k];
            // A wall between them is within |xi - xj| of both ends: both are near it.
            if (j != i && near[i] && near[j] && walls.crosses(x[i], x[j])) {
                ++removed;
                continue;
            }
            lists.indices[out++] = j;
        }
        begin = end;
        lists.offsets[i + 1] = out;
    }
    lists.indices.resize(out);
    return removed;
}

template class NeighbourSearch<2>;
template class NeighbourSearch<3>;

template std::size_t excludeAcrossWalls<2>(const WallCrossing<2>&, const std::vector<Vec<2>>&, const std::vector<double>&,
                                           NeighbourLists&);
template std::size_t excludeAcrossWalls<3>(const WallCrossing<3>&, const std::vector<Vec<3>>&, const std::vector<double>&,
                                           NeighbourLists&);

} // namespace conflux
