// SPDX-License-Identifier: GPL-3.0-or-later
// Decomposition: Zoltan's regions kept between steps, points sent to the ranks of their regions.
#include "parallel/Decomposition.hpp"

#include "core/Error.hpp"
#include "parallel/PointExchange.hpp"

#include <algorithm>
#include <numeric>

namespace conflux {

template <int D>
Decomposition<D>::Decomposition(const DecompositionSettings& settings, const Communicator& comm)
    : comm_(comm), partitioner_(settings, comm) {
    if (settings.subdomains != comm.size())
        throw RuntimeError("a decomposition into " + std::to_string(settings.subdomains) + " subdomains run on " +
                           std::to_string(comm.size()) + " ranks: one subdomain per rank");
}

template <int D> std::vector<double> Decomposition<D>::weights(const Cloud<D>& cloud) const {
    const double wall = partitioner_.settings().wallPointWeight;
    std::vector<double> w(cloud.size(), 1.0);
    if (wall != 1)
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (cloud.kinds()[i] == PointKind::wall) w[i] = wall;
    return w;
}

template <int D> Migration Decomposition<D>::balance(Cloud<D>& cloud) { return balance(cloud, weights(cloud)); }

template <int D> Migration Decomposition<D>::balance(Cloud<D>& cloud, const std::vector<double>& weights) {
    if (weights.size() != cloud.size()) throw RuntimeError("Decomposition::balance: one weight per point expected");
    // The partition draws the regions; each point then goes to the owner of its region, which for a point on a
    // cut may be the other side than the partition put it (Zoltan balances points on a cut either way, the point
    // assignment of the kept cuts decides one): ownership is by region, always.
    partitioner_.partition(cloud.positions(), cloud.ids(), weights);
    return migrate(cloud);
}

template <int D> Migration Decomposition<D>::migrate(Cloud<D>& cloud) {
    std::vector<int> destination(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i) destination[i] = ownerOf(cloud.positions()[i]);
    return send(cloud, destination);
}

template <int D> Migration Decomposition<D>::send(Cloud<D>& cloud, const std::vector<int>& destination) {
    const int me = comm_.rank();
    std::vector<std::vector<std::size_t>> to(static_cast<std::size_t>(comm_.size()));
    std::vector<bool> leaving(cloud.size(), false);
    Migration m;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (destination[i] != me) {
            to[static_cast<std::size_t>(destination[i])].push_back(i);
            leaving[i] = true;
            ++m.left;
        }
    const std::size_t first = receivePoints(cloud, to, comm_);
    m.arrived = cloud.size() - first;
    leaving.resize(cloud.size(), false);
    cloud.remove(leaving);
    // This rank's points by id: the order does not depend on the ranks' history.
    if (m.arrived > 0) {
        std::vector<std::size_t> order(cloud.size());
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return cloud.ids()[a] < cloud.ids()[b]; });
        cloud.reorder(order);
    }
    return m;
}

template <int D> double Decomposition<D>::imbalance(const Cloud<D>& cloud) const { return imbalance(weights(cloud)); }

template <int D> double Decomposition<D>::imbalance(const std::vector<double>& weights) const {
    double mine = 0;
    for (double w : weights) mine += w;
    const double total = comm_.sum(mine);
    const double largest = comm_.max(mine);
    return total > 0 ? largest * comm_.size() / total : 1.0;
}

template <int D>
std::int64_t assignNewIds(Cloud<D>& cloud, std::size_t first, std::int64_t counterBefore, const Communicator& comm) {
    const std::int64_t counter = comm.max(counterBefore);
    const std::int64_t fresh = static_cast<std::int64_t>(cloud.size() - std::min(first, cloud.size()));
    const std::int64_t mine = counter + comm.exclusiveSum(fresh);
    for (std::size_t i = first; i < cloud.size(); ++i) cloud.ids()[i] = mine + static_cast<std::int64_t>(i - first);
    const std::int64_t next = counter + comm.sum(fresh);
    cloud.continueIdsFrom(next);
    return next;
}

template class Decomposition<2>;
template class Decomposition<3>;
template std::int64_t assignNewIds<2>(Cloud<2>&, std::size_t, std::int64_t, const Communicator&);
template std::int64_t assignNewIds<3>(Cloud<3>&, std::size_t, std::int64_t, const Communicator&);

} // namespace conflux
