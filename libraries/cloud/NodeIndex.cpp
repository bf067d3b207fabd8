// SPDX-License-Identifier: GPL-3.0-or-later
#include "cloud/NodeIndex.hpp"

// nanoflann 1.4.3's dynamic index copies a tree whose root_bbox is filled only on build; GCC 12 sees the
// copy after inlining and warns. The member is always written before it is read.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>

namespace conflux {

namespace {

template <int D>
struct PositionsAdaptor {
    const std::vector<Vec<D>>& points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return points[i][k]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const { return false; }
};

/// A nanoflann result set that only records whether anything lies within the radius, and prunes
/// every further branch once something does.
struct AnyWithinResult {
    using DistanceType = double;
    using IndexType = std::uint32_t;
    double radiusSquared;
    bool found = false;
    double worstDist() const { return found ? -1.0 : radiusSquared; }
    bool addPoint(double distanceSquared, IndexType) {
        if (distanceSquared < radiusSquared) found = true;
        return !found;
    }
    bool full() const { return found; }
    std::size_t size() const { return found ? 1 : 0; }
};

} // namespace

template <int D>
struct NodeIndex<D>::Impl {
    using Tree = nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, PositionsAdaptor<D>>,
                                                            PositionsAdaptor<D>, D, std::uint32_t>;
    explicit Impl(const std::vector<Vec<D>>& points)
        : adaptor{points}, tree(D, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16), 1u << 30) {}
    PositionsAdaptor<D> adaptor;
    Tree tree;
    std::size_t indexed = 0;
};

template <int D>
NodeIndex<D>::NodeIndex(const std::vector<Vec<D>>& points) : impl_(std::make_unique<Impl>(points)) {
    impl_->indexed = points.size();
}

template <int D>
NodeIndex<D>::~NodeIndex() = default;

template <int D>
void NodeIndex<D>::added() {
    const std::size_t n = impl_->adaptor.points.size();
    if (n > impl_->indexed) {
        impl_->tree.addPoints(static_cast<std::uint32_t>(impl_->indexed), static_cast<std::uint32_t>(n - 1));
        impl_->indexed = n;
    }
}

template <int D>
bool NodeIndex<D>::anyWithin(const Vec<D>& x, double radius) const {
    if (impl_->indexed == 0) return false;
    AnyWithinResult result{radius * radius};
    impl_->tree.findNeighbors(result, x.data(), nanoflann::SearchParams(32, 0.0f, false));
    return result.found;
}

template <int D>
std::size_t NodeIndex<D>::size() const {
    return impl_->indexed;
}

template class NodeIndex<2>;
template class NodeIndex<3>;

} // namespace conflux
