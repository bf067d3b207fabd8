// SPDX-License-Identifier: GPL-3.0-or-later
// RepresentativeMasses: the paper's representative masses m̂ and densities ρ̂ (its §5–6.1, METHOD §10.1–10.2).
//
// Every point carries a mass m̂ that only moves between neighbours, so Σ m̂ is conserved to round-off while
// the point volumes V drift. One adaptation sweep moves mass towards the targets (ρV for a point of the fluid,
// 0 for a point about to be deleted or to leave the fluid) through the symmetric pairs of NeighbourSearch::pairs:
//
//     S_i = Σ_j K_ij m̂_j,   K_ij = exp(-α_K |x_j - x_i|² / ((h_i² + h_j²)/2)),   ζ_i = (target_i - m̂_i) / S_i,
//     Δm̂_i = Σ_j (ζ_i K_ij m̂_j - ζ_j K_ij m̂_i)                                        (Eqs. 16-20)
//
// with every ζ computed from the old masses and all changes applied at once. Roles (MassRole) say which
// points adapt and which pairs exchange: two added points, or two flagged points, do not (§5.2-5.3), and
// frozen points (isolated spray, dry walls) take no part. Guards: a point with S_i = 0 cannot adapt (it is
// counted as unmatched); the outflow of a point is scaled so that its mass never becomes negative (the pair
// terms stay antisymmetric, so the total is still conserved).
//
// Usage:
//     NeighbourSearch<2> search(x);  NeighbourLists pairs = search.pairs(h);
//     MassExchange<2> exchange(x, h, pairs, settings.alphaK);
//     exchange.adapt(role, target, mass);              // one sweep; role[i] = regular | added | flagged | frozen
//     exchange.representativeDensity(mass, volume, inside, rhoHat);   // Eq. 24 over i and its pairs
//
// Settings (system/gfdmSolution): representativeMass { enabled yes; alphaK 2; smoothing yes; }
#pragma once

#include "core/Dictionary.hpp"
#include "core/Keys.hpp"
#include "gfdm/NeighbourSearch.hpp"

#include <cstdint>
#include <vector>

namespace conflux {

enum class MassRole : std::uint8_t {
    regular, ///< adapts towards its target when asked, gives and takes mass
    added,   ///< new this step (m̂ = 0): takes mass, no exchange with another added point
    flagged, ///< to be deleted or leaving the fluid (target 0): gives its mass away, none with another flagged point
    frozen   ///< isolated or outside the fluid: keeps its mass, no exchange at all
};

struct MassSettings {
    bool enabled = false;
    double alphaK = 2;     ///< α_K of Eq. 18
    bool smoothing = true; ///< the general adaptation of every point after additions and deletions (§5.4)
};

/// The keys of the `representativeMass` sub-dictionary of system/gfdmSolution.
const Keys& representativeMassKeys();
/// Read a checked `representativeMass` dictionary.
MassSettings readMassSettings(const Dictionary& checked);

struct MassAdaptation {
    std::size_t unmatched = 0; ///< points that needed mass but had no neighbour with mass (S_i = 0)
    std::size_t capped = 0;    ///< points whose outflow was scaled down to keep their mass >= 0
};

template <int D> class MassExchange {
public:
    /// The pairs must be NeighbourSearch::pairs of these positions and smoothing lengths (all kept by reference).
    MassExchange(const std::vector<Vec<D>>& x, const std::vector<double>& h, const NeighbourLists& pairs, double alphaK);

    /// One sweep: points with role regular, added or flagged move towards `target` (added and flagged
    /// always; regular only if `regularAdapt`), all changes applied at once.
    MassAdaptation adapt(const std::vector<MassRole>& role, const std::vector<double>& target, std::vector<double>& mass,
                         bool regularAdapt = true) const;

    /// ρ̂_i = Σ m̂_j / Σ V_j over i and its pairs with inside[j] (Eq. 24); 0 where the sum of volumes is 0.
    void representativeDensity(const std::vector<double>& mass, const std::vector<double>& volume,
                               const std::vector<char>& inside, std::vector<double>& rhoHat) const;

private:
    double weight(std::size_t i, std::size_t j) const;

    const std::vector<Vec<D>>& x_;
    const std::vector<double>& h_;
    const NeighbourLists& pairs_;
    double alphaK_;
};

extern template class MassExchange<2>;
extern template class MassExchange<3>;

} // namespace conflux
