// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's decomposed run (private to libraries/flow): this rank's region (the run's Decomposition), its
// halo and the communicator. FlowSolver.hpp explains the scheme; FlowSolverParallel.cpp implements it.
#pragma once

#include "flow/FlowSolver.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/Halo.hpp"

#include <optional>

namespace conflux {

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
