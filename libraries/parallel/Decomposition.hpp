// SPDX-License-Identifier: GPL-3.0-or-later
// Decomposition: which rank owns which region of space during a parallel run, and the points that move
// with it: the balance (a partition of all ranks' points, one part per rank) and the migration of points
// that crossed into another rank's region.
//
// Usage (one per run; every call is collective):
//     Decomposition<D> decomposition(settings, world);  // settings.subdomains == world.size()
//     decomposition.balance(cloud);                     // the regions from the points; points to their owners
//     ... move the points ...
//     const Migration m = decomposition.migrate(cloud); // points outside this rank's region go to its owner
//     if (decomposition.imbalance(cloud) > 1.1) decomposition.balance(cloud);
//
// Notes: the regions are those of Zoltan's cuts (KEEP_CUTS): every position has one owner (ownerOf), also
// one that no point had when the cuts were made, so that a new point (hole filling, inflow, drops) is
// created by the rank whose region holds it, and a point that moves is owned where it is. After balance
// and migrate this rank's points are sorted by global id, so that the order of a rank's points does not
// depend on where they came from (the serial order is by id too). The cloud must hold this rank's own
// points only (remove a Halo first).
#pragma once

#include "cloud/Cloud.hpp"
#include "parallel/Partitioner.hpp"

namespace conflux {

struct Migration {
    std::size_t left = 0;    ///< points this rank sent away
    std::size_t arrived = 0; ///< points it received
};

template <int D> class Decomposition {
public:
    /// RuntimeError when settings.subdomains is not the number of ranks.
    Decomposition(const DecompositionSettings& settings, const Communicator& comm);

    /// Partition all ranks' points anew (wall points weigh settings.wallPointWeight) and send each to its part's
    /// rank.
    Migration balance(Cloud<D>& cloud);
    /// The same with the caller's weight for each point (a run: what its points cost a step, a wetted wall
    /// point as much as a fluid one).
    Migration balance(Cloud<D>& cloud, const std::vector<double>& weights);
    /// Send every point outside this rank's region to the rank whose region holds it.
    Migration migrate(Cloud<D>& cloud);
    /// The rank whose region holds x (after the first balance).
    int ownerOf(const Vec<D>& x) const { return partitioner_.partOf(x); }
    /// The largest rank's weight over the mean weight (1: balanced).
    double imbalance(const Cloud<D>& cloud) const;
    /// The same with the caller's weights of this rank's points.
    double imbalance(const std::vector<double>& weights) const;
    /// The weights balance(cloud) gives the points: 1, a wall point wallPointWeight.
    std::vector<double> weights(const Cloud<D>& cloud) const;
    const Communicator& communicator() const { return comm_; }
    const DecompositionSettings& settings() const { return partitioner_.settings(); }

private:
    Migration send(Cloud<D>& cloud, const std::vector<int>& destination);
    Communicator comm_;
    GeometricPartitioner<D> partitioner_;
};

/// Give the points [first, cloud.size()) of every rank ids that no rank uses, after the largest of the ranks' id
/// counters before they were added (counterBefore: this rank's cloud.nextId() then), in rank order (collective;
/// one scan for all of them, none per point). Returns the new counter, which every rank's cloud continues from.
template <int D>
std::int64_t assignNewIds(Cloud<D>& cloud, std::size_t first, std::int64_t counterBefore, const Communicator& comm);

extern template class Decomposition<2>;
extern template class Decomposition<3>;
extern template std::int64_t assignNewIds<2>(Cloud<2>&, std::size_t, std::int64_t, const Communicator&);
extern template std::int64_t assignNewIds<3>(Cloud<3>&, std::size_t, std::int64_t, const Communicator&);

} // namespace conflux
