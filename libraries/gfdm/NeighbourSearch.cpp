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

} // namespace

template <int D> struct NeighbourSearch<D>::Impl {
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionsAdaptor<D>>,
                                                     PositionsAdaptor<D>, D, std::uint32_t>;
    // Leaf size 10: the measured optimum for radius queries with ~20-50 results (performance-notes B2).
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

    /// Fill `out` with one list per point; `listOf(i, indices)` appends the neighbours of point i.
    template <class ListOf> void fill(NeighbourLists& out, ListOf listOf) const {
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
            for (std::size_t i = 0; i < n; ++i) {
                listOf(i, out.indices);
                out.offsets[i + 1] = out.indices.size();
            }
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
            for (std::size_t i = begin; i < end; ++i) {
                listOf(i, part);
                out.offsets[i + 1] = part.size();
            }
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
}

template <int D>
void NeighbourSearch<D>::supports(const std::vector<double>& h, NeighbourLists& out, double factor) const {
    checkSizes(h.size(), size());
    impl_->fill(out, [&](std::size_t i, std::vector<std::uint32_t>& list) {
        const double r = factor * h[i];
        impl_->query(positions_[i], r * r, list, [](double, std::uint32_t) { return true; });
    });
}

template <int D> NeighbourLists NeighbourSearch<D>::supports(const std::vector<double>& h, double factor) const {
    NeighbourLists out;
    supports(h, out, factor);
    return out;
}

template <int D> void NeighbourSearch<D>::pairs(const std::vector<double>& h, NeighbourLists& out) const {
    checkSizes(h.size(), size());
    const double hMax = h.empty() ? 0.0 : *std::max_element(h.begin(), h.end());
    impl_->fill(out, [&](std::size_t i, std::vector<std::uint32_t>& list) {
        const double hi2 = h[i] * h[i];
        // The largest h_ij any j can have bounds the query; the exact test is per pair.
        impl_->query(positions_[i], 0.5 * (hi2 + hMax * hMax), list,
                     [&](double d2, std::uint32_t j) { return j != i && d2 <= 0.5 * (hi2 + h[j] * h[j]); });
    });
}

template <int D> NeighbourLists NeighbourSearch<D>::pairs(const std::vector<double>& h) const {
    NeighbourLists out;
    pairs(h, out);
    return out;
}

template class NeighbourSearch<2>;
template class NeighbourSearch<3>;

} // namespace conflux
