// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's representative masses (steps 7-10 of Algorithm 2, METHOD §10): m̂ = ρV at the start, the masses of
// released drops, of deleted and added points, the smoothing, and the representative density.
#include "flow/FlowSolver.hpp"
#include "flow/FlowSolverSubdomain.hpp"

#include "core/Log.hpp"
#include "flow/Boundaries.hpp"
#include "flow/FlowFieldNames.hpp"
#include "masses/RepresentativeMasses.hpp"

namespace conflux {

using namespace flowFields;

// m̂ = ρ V (Eq. 8), at the start of a run or when a restart turns the masses on.
template <int D>
void FlowSolver<D>::initialiseMasses() {
    auto& m = cloud_.scalarField(massName);
    const auto& V = cloud_.scalarField(volumeName);
    for (std::size_t i = 0; i < cloud_.size(); ++i) m[i] = inFluid_[i] ? settings_.rho * V[i] : 0.0;
    Log::info("Representative masses initialised: m = rho V, total " + std::to_string(settings_.rho * complexVolume()) + " kg");
}

template <int D>
void FlowSolver<D>::handOverMasses(std::size_t firstAdded, const std::vector<bool>& remove) {
    auto& m = cloud_.scalarField(massName);
    std::vector<MassRole> role(cloud_.size(), MassRole::added);
    for (std::size_t i = 0; i < firstAdded; ++i) {
        const bool inFluid = (complex_.isFluid(i) && !complex_.isIsolated(i)) || complex_.isActiveWall(i);
        role[i] = remove[i] ? MassRole::flagged : inFluid ? MassRole::regular : MassRole::frozen;
    }
    const std::vector<double> target(cloud_.size(), 0.0);
    NeighbourSearch<D> search(cloud_.positions());
    search.setWallCrossing(boundaries_->thinWalls()); // no mass flows through a plate
    // Only the deleted and added points exchange here: their pairs are all the exchange needs (all pairs cost
    // 2 µs per point-step in the 3D dam break, a tenth of the step).
    std::vector<char> involved(cloud_.size(), 0);
    for (std::size_t i = 0; i < cloud_.size(); ++i) involved[i] = role[i] == MassRole::flagged || role[i] == MassRole::added;
    NeighbourLists pairs;
    search.pairsOf(cloud_.h(), involved, pairs);
    const MassExchange<D> exchange(cloud_.positions(), cloud_.h(), pairs, settings_.masses.alphaK);
    exchange.adapt(role, target, m, false);
    // A deleted point without a neighbour with mass in its support (spray next to a dry wall) gives its
    // mass to the nearest point of the fluid that stays.
    giveToNearest(search, [&](std::size_t i) { return i < firstAdded && remove[i] && m[i] > 0; },
                  [&](std::size_t j) { return role[j] == MassRole::regular && m[j] > 0; });
    double lost = 0;
    for (std::size_t i = 0; i < owned(); ++i)
        if (remove[i]) lost += m[i];
    report_.massLost += sumOverRanks(lost);
}

// All the mass of each point i with gives(i) to the nearest point j with takes(j), the search widening from 3 h
// until one is found (rare: a few points per run, so the cost does not matter). Conserves the total exactly. A
// decomposed run: each rank gives its own points' (the search may reach past its halo, beyond which only the
// owner sees the nearest: behind a thin wall the nearest point on the same side can be far), what goes to a halo
// point reaches its owner, and the halo's copies are then their owners'.
template <int D>
template <class Gives, class Takes>
void FlowSolver<D>::giveToNearest(const NeighbourSearch<D>& search, Gives&& gives, Takes&& takes) {
    auto& m = cloud_.scalarField(massName);
    const std::size_t giving = subdomain_ ? owned() : cloud_.size();
    std::vector<double> toOthers;
    bool any = false;
    std::vector<std::uint32_t> near;
    for (std::size_t i = 0; i < giving; ++i) {
        if (!gives(i)) continue;
        any = true;
        const Vec<D>& x = cloud_.positions()[i];
        for (double radius = 3 * cloud_.h()[i]; radius < 1e3 * cloud_.h()[i]; radius *= 2) {
            search.within(x, radius, near);
            std::size_t best = cloud_.size();
            double bestD2 = 0;
            for (std::uint32_t j : near) {
                const double d2 = (cloud_.positions()[j] - x).squaredNorm();
                if (j != i && takes(j) && (best == cloud_.size() || d2 < bestD2)) best = j, bestD2 = d2;
            }
            if (best == cloud_.size()) continue;
            if (best < giving) {
                m[best] += m[i];
            } else {
                if (toOthers.empty()) toOthers.assign(cloud_.size(), 0.0);
                toOthers[best] += m[i];
            }
            m[i] = 0;
            break;
        }
    }
    if (!subdomain_ || !anywhere(any)) return;
    toOthers.resize(cloud_.size(), 0.0);
    subdomain_->halo->addToOwners(toOthers);
    for (std::size_t i = 0; i < giving; ++i) m[i] += toOthers[i];
    subdomain_->halo->update(m);
}

// 7-10. Representative masses (§5.2-5.4) and densities (Eq. 24). Points of the fluid without mass (added
// this step, or wall points just wetted) take ρV from their neighbours; points that left the fluid (wall
// points that dried) give theirs away; then every point adapts towards ρV (smoothing); isolated points keep
// their mass. Σ m̂ only changes by what deleted points could not hand over (report_.massLost).
template <int D>
void FlowSolver<D>::updateMasses() {
    if (!settings_.masses.enabled) return;
    ScopedPhase phase(timers_, "masses");
    giveReleasesTheirMasses();
    auto& m = cloud_.scalarField(massName);
    const auto& V = cloud_.scalarField(volumeName);
    const std::size_t n = cloud_.size();
    std::vector<char> inside(n, 0);
    std::vector<MassRole> role(n, MassRole::frozen);
    std::vector<double> target(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        inside[i] = inFluid_[i] && !isolated_[i];
        target[i] = inside[i] ? settings_.rho * V[i] : 0.0;
        if (inside[i])
            role[i] = m[i] > 0 ? MassRole::regular : MassRole::added;
        else if (!isolated_[i] && m[i] > 0)
            role[i] = MassRole::flagged;
    }
    NeighbourSearch<D> search(cloud_.positions());
    search.setWallCrossing(boundaries_->thinWalls()); // no mass flows through a plate
    const NeighbourLists pairs = search.pairs(cloud_.h());
    const MassExchange<D> exchange(cloud_.positions(), cloud_.h(), pairs, settings_.masses.alphaK);
    report_.massUnmatched = exchange.adapt(role, target, m, false).unmatched;
    // A wall point the fluid left behind may have no neighbour with mass within its support (a splash that
    // touched the wall and flew on as spray): its mass goes to the nearest fluid point instead.
    giveToNearest(search, [&](std::size_t i) { return role[i] == MassRole::flagged && m[i] > 0; },
                  [&](std::size_t j) { return inFluid_[j] && m[j] > 0; });
    if (settings_.masses.smoothing) {
        for (std::size_t i = 0; i < n; ++i) role[i] = inside[i] ? MassRole::regular : MassRole::frozen;
        exchange.adapt(role, target, m, true);
    }
    exchange.representativeDensity(m, V, inside, cloud_.scalarField(densityName));
}

// A released drop carries the mass of its exact volume, rho V_drop, shared among its points in proportion to their
// volumes (issue 25's choice): its points' volumes add up to a little less than V_drop (the free surface's
// truncated supports), so the correction grows the drop to the volume it stands for, the paper's V_analytical.
// Points of a release that are not in the fluid (none in a drop released clear of everything) get none.
template <int D>
void FlowSolver<D>::giveReleasesTheirMasses() {
    auto& m = cloud_.scalarField(massName);
    const auto& V = cloud_.scalarField(volumeName);
    for (const Release& r : releases_) {
        const std::vector<std::size_t> points = releasedHere(r); // a decomposed run: this rank's part of it
        double sum = 0;
        std::size_t counted = 0;
        for (std::size_t i : points)
            if (inFluid_[i] && V[i] > 0) sum += V[i], ++counted;
        sum = sumOverRanks(sum);
        counted = sumOverRanks(counted);
        const double mass = settings_.rho * r.volume;
        double given = 0;
        for (std::size_t i : points) {
            m[i] = inFluid_[i] && V[i] > 0 ? mass * V[i] / sum : 0.0;
            given += m[i];
        }
        if (counted == 0)
            fail("injector " + r.injector + "'s release " + std::to_string(r.index) + " has no point in the fluid");
        ledger_.enterMass(sumOverRanks(given)); // rho V_drop to round-off; booked as given, so that the ledger closes exactly
    }
    // The halo's copies of the drops' points carry their owners' masses into the exchange.
    if (subdomain_ && anywhere(!releases_.empty())) subdomain_->halo->update(m);
}

template void FlowSolver<2>::initialiseMasses();
template void FlowSolver<3>::initialiseMasses();
template void FlowSolver<2>::handOverMasses(std::size_t, const std::vector<bool>&);
template void FlowSolver<3>::handOverMasses(std::size_t, const std::vector<bool>&);
template void FlowSolver<2>::updateMasses();
template void FlowSolver<3>::updateMasses();
template void FlowSolver<2>::giveReleasesTheirMasses();
template void FlowSolver<3>::giveReleasesTheirMasses();

} // namespace conflux
