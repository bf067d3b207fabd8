// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's private state that more than one of its .cpp files reads (private to libraries/flow): the state a
// step starts from (Snapshot: what a failed step writes, what volumeBudget measures the movement against), and
// the decomposed run's: this rank's region (the run's Decomposition), its halo and the communicator.
// FlowSolver.hpp explains the scheme; FlowSolverParallel.cpp implements it.
#pragma once

#include "flow/FlowSolver.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/Halo.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>

namespace conflux {

template <int D>
struct FlowSolver<D>::Snapshot {
    Cloud<D> cloud;
    double time = 0;
    std::int64_t timeIndex = 0;
    double deltaT = 0, deltaT0 = 0;
    FlowLedger ledger;
    std::map<std::string, std::int64_t> injected;
    std::map<std::string, double> travel;
    bool valid = false;
};

template <int D> struct FlowSolver<D>::Subdomain {
    Subdomain(const DecompositionSettings& settings, const Communicator& comm) : world(comm), decomposition(settings, comm) {}
    Communicator world;
    Decomposition<D> decomposition;
    std::optional<Halo<D>> halo;
    std::size_t lastGoodOwned = 0; ///< own points of the last good state (the first of lastGood_'s cloud)
    std::size_t rebalances = 0;    ///< new partitions during the run (maxImbalance)
    bool migrates = true;          ///< this step's points go to their regions' owners (renewHalo)
    double hMax = 0;               ///< the largest h over the ranks when the halo was made
    std::size_t stepsWithoutMigration = 0;
};

} // namespace conflux
