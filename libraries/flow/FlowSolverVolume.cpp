// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's volume correction (steps 12-14 of Algorithm 2: the asks of Eq. 25, the artificial displacement,
// surfaceDisplacement's part) and what volumeBudget measures (what the correction asked, the deficit; where the
// movement changes the volume, the gaps that closed).
#include "flow/FlowSolver.hpp"
#include "flow/FlowSolverSubdomain.hpp"

#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"
#include "flow/FlowFieldNames.hpp"
#include "flow/GeometricCorrection.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace conflux {

using namespace flowFields;

namespace {

// How much a simplex's size changes when its corners move from `from` to `to` (signed: with the orientation at
// `from`, so that a simplex the move turned inside out counts negative).
template <int D> double sizeChange(const std::array<Vec<D>, D + 1>& from, const std::array<Vec<D>, D + 1>& to) {
    Eigen::Matrix<double, D, D> a0, a1;
    for (int c = 0; c < D; ++c) {
        a0.col(c) = from[c + 1] - from[0];
        a1.col(c) = to[c + 1] - to[0];
    }
    const double d0 = a0.determinant();
    return (a1.determinant() * (d0 > 0 ? 1 : -1) - std::abs(d0)) / (D == 2 ? 2.0 : 6.0);
}

} // namespace

// Eq. 25 with a symmetric clamp (METHOD §10.3): the relative volume change clamp((ρ̂ - ρ)/ρ, -γ, γ) asked
// of each active point this step; ρ̂ > ρ means the points hold more mass than their volume should, so they
// must spread.
template <int D>
std::vector<double> FlowSolver<D>::volumeChangeAsked() const {
    const auto& rhoHat = cloud_.scalarField(densityName);
    const double gamma = settings_.correction.gamma;
    std::vector<double> e(active_->toFull.size(), 0.0);
    for (std::size_t k = 0; k < e.size(); ++k) {
        const double r = rhoHat[active_->toFull[k]];
        if (r > 0) e[k] = std::clamp((r - settings_.rho) / settings_.rho, -gamma, gamma);
    }
    return e;
}

// 12-14. Volume correction (§6.2, METHOD §10.3): the artificial displacement moves the fluid points after
// the flow step without touching velocity or pressure; wall points stay where they are.
template <int D>
void FlowSolver<D>::correctVolume() {
    std::vector<Vec<D>> before;
    if (measureVolumeChanges_) before = cloud_.positions();
    const bool moved = displaceForVolume();
    if (!measureVolumeChanges_) return;
    measureAsked();
    volumeChanges_.volume = complexVolume();
    volumeChanges_.correctionOfSimplices = moved ? changeOfSimplices(complex_, before) : 0.0;
    lastDisplaced_ = moved;
    if (moved) {
        ScopedPhase phase(timers_, "triangulation");
        displacedComplex_.hideWallPoints(complex_.hiddenWallPoints()); // after management: the complex's own
        displacedComplex_.build(cloud_, settings_.alphaFS, settings_.closingAlphaFS);
        const double displaced = volumeOf(displacedComplex_);
        volumeChanges_.correction = displaced - volumeChanges_.volume;
        volumeChanges_.volume = displaced;
    }
}

// What this step's correction asked (Eq. 25, clamped), split by the rows that hold it: the Poisson solve
// delivers the asks of the rows that carry the divergence; free-surface and water-line rows hold q = 0 and wall
// rows a Neumann condition, so theirs arrive only through their neighbours (or surfaceDisplacement). And the
// volume the masses say is missing, Σ m̂/ρ - Σ V over the fluid, before the correction.
template <int D>
void FlowSolver<D>::measureAsked() {
    volumeChanges_.asked = volumeChanges_.askedAtSurface = volumeChanges_.askedAtWalls = volumeChanges_.deficit = 0;
    if (!settings_.masses.enabled) return;
    // Over the own points (a decomposed run: then over the ranks).
    const auto& V = cloud_.scalarField(volumeName);
    const auto& m = cloud_.scalarField(massName);
    const std::size_t own = owned();
    double deficit = 0;
    for (std::size_t i = 0; i < own; ++i)
        if (inFluid_[i] && !isolated_[i]) deficit += m[i] / settings_.rho - V[i];
    volumeChanges_.deficit = sumOverRanks(deficit);
    if (!settings_.correction.enabled) return;
    const std::vector<double> e = volumeChangeAsked();
    double asked = 0, atSurface = 0, atWalls = 0;
    for (std::size_t k = 0; k < e.size(); ++k) {
        const std::size_t i = active_->toFull[k];
        if (i >= own) continue;
        const double ask = e[k] * V[i];
        asked += ask;
        if (active_->dirichlet[k] || active_->contactLine[k])
            atSurface += ask;
        else if (cloud_.kinds()[i] == PointKind::wall)
            atWalls += ask;
    }
    volumeChanges_.asked = sumOverRanks(asked);
    volumeChanges_.askedAtSurface = sumOverRanks(atSurface);
    volumeChanges_.askedAtWalls = sumOverRanks(atWalls);
}

template <int D>
bool FlowSolver<D>::displaceForVolume() {
    report_.maxDisplacement = 0;
    report_.artificial = SolveResult{};
    if (!settings_.correction.enabled || settings_.correction.method == CorrectionMethod::pressure) return false;
    ScopedPhase phase(timers_, "volume correction");
    std::vector<Vec<D>> dx;
    std::vector<double> asked = volumeChangeAsked();
    if (geometric_) {
        report_.artificial = geometricDisplacement(asked, dx);
    } else {
        if (settings_.correction.boundaryAsks != VolumeCorrectionSettings::BoundaryAsks::dropped) handOverAsks(asked);
        report_.artificial = active_->solveArtificialDisplacement(asked, settings_.correction.tolerance, dx);
    }
    // The system is the projection's; when the Krylov solver fails on it, the matrix has a near-null mode
    // (3D dam break: an odd-even mode on close pairs of points near the floor), and its exact solution
    // moved points by 26 h. The correction is only asked of this step, so it waits for the next one.
    if (!report_.artificial.converged) {
        ++report_.correctionsSkipped;
        return false;
    }
    // A converged solve can carry the same mode: the dam break at h = 0.008 asks at most 0.15 h in 99.9 % of
    // its steps, but 14 steps of 20 runs (seeds 1-10, both movements) asked 0.3-20 h, each where the
    // projection of that step had to cap the corrections of dozens of points (a wall point at the column's
    // water line had p_dyn = -1.1 MPa against 1 kPa around). Moving points by 20 h threw the column up the
    // wall. No volume error asks that much of one step (gamma bounds it), so the step is skipped.
    if (settings_.correction.surfaceDisplacement > 0) displaceSurface(asked, dx);
    // Over the own points: a halo point near the halo's edge has a cut-off support, and its displacement is its
    // owner's to compute (the next halo renewal brings it).
    double largest = 0;
    const std::size_t own = owned();
    for (std::size_t k = 0; k < dx.size(); ++k) {
        const std::size_t i = active_->toFull[k];
        if (i < own && isFluidKind(cloud_.kinds()[i])) largest = std::max(largest, dx[k].norm() / cloud_.h()[i]);
    }
    largest = maxOverRanks(largest); // a decomposed run skips (or takes) the correction on every rank alike
    if (largest > settings_.correction.maxDisplacement) {
        ++report_.correctionsSkipped;
        return false;
    }
    report_.maxDisplacement = largest;
    auto& x = cloud_.positions();
    for (std::size_t k = 0; k < dx.size(); ++k) {
        const std::size_t i = active_->toFull[k];
        if (isFluidKind(cloud_.kinds()[i])) x[i] += dx[k];
    }
    return true;
}

// method geometric: the asks e_k V_k of the active points, as volumes per cloud point, to GeometricCorrection;
// its displacement back per active point.
template <int D>
SolveResult FlowSolver<D>::geometricDisplacement(const std::vector<double>& e, std::vector<Vec<D>>& dx) {
    const auto& V = cloud_.scalarField(volumeName);
    std::vector<double> asked(cloud_.size(), 0.0);
    for (std::size_t k = 0; k < e.size(); ++k) asked[active_->toFull[k]] = e[k] * V[active_->toFull[k]];
    std::vector<Vec<D>> atPoints;
    const bool walls = settings_.correction.boundaryAsks == VolumeCorrectionSettings::BoundaryAsks::walls;
    const double tolerance = settings_.correction.tolerance, maxMove = settings_.correction.maxDisplacement;
    const SolveResult r = subdomain_ ? geometric_->displacement(cloud_, complex_, asked, tolerance, maxMove, walls, atPoints,
                                                                &*subdomain_->halo, subdomain_->world)
                                     : geometric_->displacement(cloud_, complex_, asked, tolerance, maxMove, walls, atPoints);
    dx.resize(e.size());
    for (std::size_t k = 0; k < e.size(); ++k) dx[k] = atPoints[active_->toFull[k]];
    return r;
}

// boundaryAsks walls | wallsAndSurface: the rows of wall points hold a Neumann condition and those of free-surface
// points q = 0, so the solve drops what they ask; a film or a fluid in a narrow channel (a screw conveyor) has few
// other rows. Each such row's ask e_k V_k goes to the rows of its support that carry the divergence, in proportion
// to V_j exp(-2 r²/h²); it stays dropped where the support has none.
template <int D>
void FlowSolver<D>::handOverAsks(std::vector<double>& e) const {
    const bool surface = settings_.correction.boundaryAsks == VolumeCorrectionSettings::BoundaryAsks::wallsAndSurface;
    const auto& V = cloud_.scalarField(volumeName);
    const auto& x = cloud_.positions();
    std::vector<double> handed(e.size(), 0.0);
    std::vector<std::pair<std::uint32_t, double>> receivers; // (row, weight) of one boundary row's support
    for (std::size_t k = 0; k < e.size(); ++k) {
        if (e[k] == 0 || active_->enforcesDivergence(k)) continue;
        const bool wall = cloud_.kinds()[active_->toFull[k]] == PointKind::wall;
        if (!wall && !surface) continue;
        const std::size_t i = active_->toFull[k];
        const double h2 = cloud_.h()[i] * cloud_.h()[i];
        receivers.clear();
        double sum = 0;
        for (std::uint32_t j : active_->stencils.columns(k)) {
            if (!active_->enforcesDivergence(j)) continue;
            const std::size_t fj = active_->toFull[j];
            const double w = V[fj] * std::exp(-2 * (x[fj] - x[i]).squaredNorm() / h2);
            receivers.emplace_back(j, w);
            sum += w;
        }
        if (!(sum > 0)) continue;
        // Row j receives ask w_j / sum of volume, a relative change of that over V_j.
        const double ask = e[k] * V[i];
        for (const auto& [j, w] : receivers) handed[j] += ask * w / sum / V[active_->toFull[j]];
        e[k] = 0;
    }
    for (std::size_t k = 0; k < e.size(); ++k) e[k] += handed[k];
}

// surfaceDisplacement: the free-surface rows of the artificial-pressure solve hold q = 0, so it does not deliver
// what the surface points ask (in the dam break about half of all asks, in a film nearly all). Each surface point
// is moved along its outward normal by its asked volume over its share of the surface, e V_i / (Σ |F| / D over its
// free-surface faces F), scaled by surfaceDisplacement; never towards a wall within h (a tip pushed that close to
// the floor got a near-singular stencil: 11 m/s in one step, dam break seed 4).
template <int D>
void FlowSolver<D>::displaceSurface(const std::vector<double>& e, std::vector<Vec<D>>& dx) const {
    std::vector<double> share(cloud_.size(), 0.0);
    for (const OpenFace<D>& f : complex_.openFaces())
        if (!f.onWall)
            for (std::uint32_t i : f.vertices) share[i] += f.size / D;
    const auto& V = cloud_.scalarField(volumeName);
    for (std::size_t k = 0; k < dx.size(); ++k) {
        const std::size_t i = active_->toFull[k];
        if (!active_->dirichlet[k] || !isFluidKind(cloud_.kinds()[i]) || share[i] <= 0) continue;
        const Vec<D>& n = complex_.surfaceNormal(i);
        if (n.squaredNorm() == 0) continue;
        Vec<D> d = (settings_.correction.surfaceDisplacement * e[k] * V[i] / share[i]) * n;
        const Vec<D>& xi = cloud_.positions()[i];
        const double h = cloud_.h()[i];
        for (const WallSurface<D>& w : boundaries_->walls()) {
            if (std::abs(w.shape->signedDistanceBound(xi)) >= h) continue; // a lower bound on the distance
            const Vec<D> towards = w.shape->closestPoint(xi) - xi;
            const double distance = towards.norm();
            if (distance >= h || distance == 0) continue;
            const double into = d.dot(towards) / distance;
            if (into > 0) d -= (into / distance) * towards;
        }
        dx[k] += d;
    }
}

// Where the movement changes the volume (volumeBudget): the simplices of the last step's complex (the one its
// volume was measured on) at the moved points, by whether they have a free-surface corner, else a wall corner,
// else neither. With static walls their sum is the flux of the moved free surface (the wall points stay put);
// the rest of the movement's change is the complex's: simplices that become or stop being admissible, and flips.
// The moved points are found by id (a decomposed run's halo was renewed since; each rank counts the simplices
// it counted in the last step, and a simplex with a corner its cloud no longer holds is left out: none is when the
// halo is as wide as one step's reach).
template <int D>
void FlowSolver<D>::measureMovementOfSimplices() {
    volumeChanges_.movementAtSurface = volumeChanges_.movementAtWalls = volumeChanges_.movementInside = 0;
    lastSimplices_.clear();
    const FluidComplex<D>& last = lastDisplaced_ ? displacedComplex_ : complex_;
    const Cloud<D>& before = lastGood_->cloud;
    lastOwnIds_.clear();
    if (subdomain_ && lastGood_->valid) {
        lastOwnIds_.assign(before.ids().begin(), before.ids().begin() + static_cast<std::ptrdiff_t>(subdomain_->lastGoodOwned));
        std::sort(lastOwnIds_.begin(), lastOwnIds_.end());
    }
    if (!lastGood_->valid || last.size() != before.size()) return;
    std::vector<std::int64_t> now; // the last cloud's points in the moved cloud (-1: not here)
    if (subdomain_) {
        std::vector<std::pair<std::int64_t, std::size_t>> byId(cloud_.size());
        for (std::size_t i = 0; i < cloud_.size(); ++i) byId[i] = {cloud_.ids()[i], i};
        std::sort(byId.begin(), byId.end());
        now.assign(before.size(), -1);
        for (std::size_t i = 0; i < before.size(); ++i) {
            const auto at = std::lower_bound(byId.begin(), byId.end(), std::pair<std::int64_t, std::size_t>{before.ids()[i], 0});
            if (at != byId.end() && at->first == before.ids()[i]) now[i] = static_cast<std::int64_t>(at->second);
        }
    } else if (before.size() != cloud_.size()) {
        return;
    }
    const std::size_t own = subdomain_ ? subdomain_->lastGoodOwned : before.size();
    double atSurface = 0, atWalls = 0, inside = 0;
    const auto& x0 = before.positions();
    const auto& kinds = before.kinds();
    // Where point i of the last cloud is now. A decomposed run's rank may no longer hold a corner of a simplex it
    // counts (its own corner left for another rank, and the others are not near its points now): moved as the
    // move moved it (without keepInsideWalls' push back, which only changes points at a wall).
    const auto movedPosition = [&](std::size_t i, const std::vector<std::int64_t>& at) -> Vec<D> {
        if (!subdomain_) return cloud_.positions()[i];
        if (at[i] >= 0) return cloud_.positions()[static_cast<std::size_t>(at[i])];
        if (!isFluidKind(kinds[i]) || settings_.movement == Movement::frozen) return x0[i];
        const double dt = time_.deltaT(), a2 = settings_.movement == Movement::secondOrder ? 0.5 * dt * dt : 0.0;
        return x0[i] + dt * before.vectorField(velocityName)[i] + a2 * before.vectorField(accelerationName)[i];
    };
    for (const Simplex<D>& t : last.simplices()) {
        std::array<std::int64_t, D + 1> sorted;
        for (int c = 0; c <= D; ++c) sorted[c] = before.ids()[t.vertices[c]];
        std::sort(sorted.begin(), sorted.end());
        lastSimplices_.push_back(sorted);
        if (!counts(before, t, own)) continue;
        std::array<Vec<D>, D + 1> corners, moved;
        for (int c = 0; c <= D; ++c) corners[c] = x0[t.vertices[c]], moved[c] = movedPosition(t.vertices[c], now);
        const double change = sizeChange<D>(corners, moved);
        bool surface = false, wall = false;
        for (std::uint32_t c : t.vertices) {
            surface = surface || kinds[c] == PointKind::freeSurface;
            wall = wall || kinds[c] == PointKind::wall;
        }
        (surface ? atSurface : wall ? atWalls : inside) += change;
    }
    std::sort(lastSimplices_.begin(), lastSimplices_.end());
    volumeChanges_.movementAtSurface = sumOverRanks(atSurface);
    volumeChanges_.movementAtWalls = sumOverRanks(atWalls);
    volumeChanges_.movementInside = sumOverRanks(inside);
}

// A decomposed run: each simplex is counted by the rank that owns its smallest-id corner.
template <int D>
double FlowSolver<D>::changeOfSimplices(const FluidComplex<D>& complex, const std::vector<Vec<D>>& before) const {
    const auto& x = cloud_.positions();
    double change = 0;
    for (const Simplex<D>& t : complex.simplices()) {
        if (!counts(cloud_, t, owned())) continue;
        std::array<Vec<D>, D + 1> corners, moved;
        for (int c = 0; c <= D; ++c) corners[c] = before[t.vertices[c]], moved[c] = x[t.vertices[c]];
        change += sizeChange<D>(corners, moved);
    }
    return sumOverRanks(change);
}

// The simplices the moved complex has and the last one had not, whose corners were all free-surface points in
// the last step: gaps that closed (surfaces that met, air they enclosed), volume without mass (volumeBudget).
// A decomposed run: each rank looks at the simplices whose smallest-id corner was its own in the last step, so
// that it compares its complex with its own last one. (By the current owners, a rank that took a point over
// compared its complex with a last one that had the other diagonal of four cocircular points, which the owner's
// had not: a gap in the 4-rank dam break's first step.)
template <int D>
void FlowSolver<D>::measureClosedGaps() {
    volumeChanges_.closedGaps = 0;
    if (!lastGood_->valid) return;
    double closed = 0;
    for (const Simplex<D>& t : complex_.simplices()) {
        bool bridging = true;
        for (std::uint32_t c : t.vertices) bridging = bridging && c < kindsBefore_.size() && kindsBefore_[c] == PointKind::freeSurface;
        if (!bridging) continue;
        std::array<std::int64_t, D + 1> v;
        for (int c = 0; c <= D; ++c) v[c] = cloud_.ids()[t.vertices[c]];
        std::sort(v.begin(), v.end());
        if (subdomain_ && !std::binary_search(lastOwnIds_.begin(), lastOwnIds_.end(), v[0])) continue;
        if (!std::binary_search(lastSimplices_.begin(), lastSimplices_.end(), v)) closed += t.size;
    }
    volumeChanges_.closedGaps = sumOverRanks(closed);
}

#define CONFLUX_FLOW_SOLVER_VOLUME(D)                                                                            \
    template std::vector<double> FlowSolver<D>::volumeChangeAsked() const;                                       \
    template double FlowSolver<D>::changeOfSimplices(const FluidComplex<D>&, const std::vector<Vec<D>>&) const;   \
    template void FlowSolver<D>::correctVolume();                                                                 \
    template void FlowSolver<D>::measureAsked();                                                                  \
    template void FlowSolver<D>::measureMovementOfSimplices();                                                    \
    template void FlowSolver<D>::measureClosedGaps();                                                             \
    template bool FlowSolver<D>::displaceForVolume();                                                             \
    template void FlowSolver<D>::handOverAsks(std::vector<double>&) const;                                        \
    template SolveResult FlowSolver<D>::geometricDisplacement(const std::vector<double>&, std::vector<Vec<D>>&);  \
    template void FlowSolver<D>::displaceSurface(const std::vector<double>&, std::vector<Vec<D>>&) const;
CONFLUX_FLOW_SOLVER_VOLUME(2)
CONFLUX_FLOW_SOLVER_VOLUME(3)
#undef CONFLUX_FLOW_SOLVER_VOLUME

} // namespace conflux
