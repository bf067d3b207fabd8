// SPDX-License-Identifier: GPL-3.0-or-later
// PointExchange: points of a cloud sent to other ranks, with every column (core arrays and named fields).
//
// Usage:
//     std::vector<std::vector<std::size_t>> to(world.size());   // to[r]: indices of points for rank r
//     const std::size_t first = receivePoints(cloud, to, world); // appended at the end: [first, size())
//
// Notes: collective. What arrives from rank r comes after what arrives from ranks below r, each rank's
// points in the order it listed them; sending a point does not remove it (the caller removes migrated
// points). Every rank's cloud must have the same named fields and wall patches (a RuntimeError
// otherwise: the ranks read clouds of different runs). A rank may send to itself (copies).
#pragma once

#include "cloud/Cloud.hpp"
#include "linearSolvers/Communicator.hpp"

#include <cstdint>
#include <vector>

namespace conflux {

template <int D>
std::size_t receivePoints(Cloud<D>& cloud, const std::vector<std::vector<std::size_t>>& to, const Communicator& comm);

/// The bytes of a list of equal-sized items: item k of rank r's list goes to rank r (collective).
/// Returns what each rank sent here, by rank.
std::vector<std::vector<char>> exchangeBytes(const std::vector<std::vector<char>>& to, const Communicator& comm);

/// Every rank's values, concatenated in rank order, on every rank (collective; an allgatherv).
std::vector<double> gatherValues(const std::vector<double>& mine, const Communicator& comm);

/// Every rank's `mine`, by rank (collective; an allgather of equal-sized records).
std::vector<std::vector<double>> gatherAll(const std::vector<double>& mine, const Communicator& comm);

extern template std::size_t receivePoints<2>(Cloud<2>&, const std::vector<std::vector<std::size_t>>&,
                                             const Communicator&);
extern template std::size_t receivePoints<3>(Cloud<3>&, const std::vector<std::vector<std::size_t>>&,
                                             const Communicator&);

} // namespace conflux
