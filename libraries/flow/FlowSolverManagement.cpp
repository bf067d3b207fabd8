// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's point management phase (step 5 of Algorithm 2): merges and new points from PointManagement, what
// enters through inflows and leaves through outflows (OpenBoundaries, the ledger), the fields of the new points
// interpolated from the fluid around them, the masses of the removed ones handed over; then the injectors' drops.
#include "flow/FlowSolver.hpp"
#include "flow/FlowSolverSubdomain.hpp"

#include "cloud/InitialFields.hpp"
#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"
#include "flow/FlowFieldNames.hpp"
#include "gfdm/Interpolation.hpp"

#include <algorithm>
#include <limits>

namespace conflux {

using namespace flowFields;

// 5. Point management (METHOD §7): the management's merges and new points, what the inflows let in and the
// outflows take (booked in the ledger); new points get interpolated fields, then flagged points go; then what the
// injectors release enters (its points follow the others).
template <int D>
void FlowSolver<D>::managePoints() {
    // The complex was built on the points before the changes; newIndex maps them to their indices after the
    // removals, and the new points (added, then let in, then released) follow them.
    std::vector<std::int64_t> newIndex(cloud_.size());
    for (std::size_t i = 0; i < newIndex.size(); ++i) newIndex[i] = static_cast<std::int64_t>(i);
    const bool moving = settings_.movement != Movement::frozen;
    bool changed = false;
    const std::int64_t counterBefore = cloud_.nextId(); // a decomposed run's new ids follow every rank's counter
    std::size_t firstAdded = cloud_.size();
    std::vector<bool> remove(cloud_.size(), false);
    std::vector<std::uint32_t> merged; // the points merges kept (moved, their fields averaged)
    std::size_t firstLayer = 0;          // the inflows' new points [firstLayer, firstLayer + enteredAt.size())
    std::vector<std::size_t> enteredAt;  // the inflow point each came in at
    if (!open_.empty() && moving) {
        ScopedPhase phase(timers_, "inflow and outflow");
        bookInflow(); // on the complex of the moved cloud, before anything is added to it
    }
    if (settings_.managePoints && moving) {
        ScopedPhase phase(timers_, "management");
        const PointChanges<D> changes =
            conflux::managePoints(cloud_, complex_, boundaries_->walls(), geometry_.spacing, settings_.management);
        firstAdded = changes.firstAdded;
        remove = changes.remove;
        merged = changes.merged;
        report_.added += cloud_.size() - changes.firstAdded;
    }
    if (!open_.empty() && moving) {
        ScopedPhase phase(timers_, "inflow and outflow");
        // A decomposed run: each rank books its own points that leave (the halo's are their owners'), and adds the
        // layers at every inflow point it holds (the renewal keeps each new point where it is owned).
        std::vector<std::size_t> gone = open_.outflowed(cloud_, *boundaries_, settings_.management.wallDistance);
        if (subdomain_) gone.erase(std::remove_if(gone.begin(), gone.end(), [&](std::size_t i) { return i >= owned(); }), gone.end());
        bookOutflow(gone);
        for (std::size_t i : gone) remove[i] = true;
        report_.outflowed = sumOverRanks(gone.size());
        firstLayer = cloud_.size();
        const std::size_t layers = open_.addLayers(cloud_, *boundaries_, hiddenWalls_, time_.time(), time_.deltaT(),
                                                   geometry_.spacing.at(time_.time()), geometry_.spacingRatio, &enteredAt,
                                                   subdomain_ ? &communicator() : nullptr, owned());
        report_.inflowAdded = subdomain_ ? ownedHere(firstLayer, layers) : layers;
        remove.resize(cloud_.size(), false);
    }
    std::size_t removed = 0;
    for (bool r : remove) removed += r;
    report_.removed += removed;
    // A decomposed run changes its points together: one rank's change renews every rank's halo. Its injectors
    // release before the renewal (every rank the whole drop, after the management's new points; the renewal keeps
    // each rank's part), the serial run's after the flagged points are gone: the same points either way.
    const bool changes = cloud_.size() != firstAdded || removed != 0;
    const bool releasing = subdomain_ && !injectors_.empty() && injectors_.due(time_.time());
    if (subdomain_ && !anywhere(changesOwnPoints(firstAdded, remove, merged)) && !releasing) {
        // What the management proposed only in the halo (its outer layers see a cut-off complex: holes to fill,
        // points near a wall to flag) is the owners' business, and no owner changed anything: the renewal would drop
        // it and bring the same halo back. The 3D dam break at 1.7e5 points on 2 ranks renewed its halo and updated
        // its complex in every step for that: to t = 0.015 s (22 steps) its time loop took 37.4 s, now 35.0 s; to
        // 0.03 s 51.1 s, now 50.3 s (the splash's steps change points anyway); the volume is the serial one to the
        // printed digits at every step as before.
        if (changes) {
            std::vector<bool> proposed(cloud_.size(), false);
            for (std::size_t i = firstAdded; i < proposed.size(); ++i) proposed[i] = true;
            cloud_.remove(proposed);
        }
        report_.added = report_.removed = report_.inflowAdded = report_.outflowed = 0;
        return;
    }
    if (subdomain_ || changes) {
        ScopedPhase phase(timers_, "management");
        changed = true;
        interpolateToNewPoints(firstAdded, remove);
        // What enters moves as its inflow point makes it: v_wall + U (the condition's velocity there).
        auto& v = cloud_.vectorField(velocityName);
        for (std::size_t k = 0; k < enteredAt.size(); ++k) {
            const std::size_t w = enteredAt[k];
            const std::int32_t patch = cloud_.patch()[w];
            v[firstLayer + k] = boundaries_->condition(patch).velocity(
                time_.time(), boundaries_->wallVelocity(patch, cloud_.positions()[w]), cloud_.normals()[w], Vec<D>::Zero());
        }
        if (settings_.masses.enabled) handOverMasses(firstAdded, remove);
        if (subdomain_) {
            if (releasing) {
                ScopedPhase phase(timers_, "injection");
                injectDue();
            }
            newIndex = renewHaloAfterManagement(firstAdded, remove, counterBefore);
        } else {
            newIndex.resize(firstAdded);
            std::int64_t next = 0;
            for (std::size_t i = 0; i < newIndex.size(); ++i) newIndex[i] = remove[i] ? -1 : next++;
            cloud_.remove(remove);
        }
    }
    if (!injectors_.empty() && !subdomain_) {
        ScopedPhase phase(timers_, "injection");
        changed = injectDue() || changed;
    }
    if (!changed) return;
    ScopedPhase phase(timers_, "triangulation");
    complex_.setWallCrossing(boundaries_->thinWalls());
    complex_.update(cloud_, newIndex, settings_.alphaFS, settings_.closingAlphaFS);
    classifyFreeSurface(cloud_, complex_);
}

// What entered through the inflow patches over the step (OpenBoundaries::inflowVolumes): the ledger books the
// volume; with representative masses rho q enters at the inflow point itself (its smoothing then shares it with the
// new points, which take theirs from their neighbours as any added point does, the paper's §5.5).
template <int D>
void FlowSolver<D>::bookInflow() {
    const std::vector<double> q = open_.inflowVolumes(cloud_, complex_, *boundaries_, time_.time(), time_.deltaT());
    std::vector<double>* m = settings_.masses.enabled ? &cloud_.scalarField(massName) : nullptr;
    if (!subdomain_) {
        for (std::size_t i = 0; i < q.size(); ++i) {
            if (q[i] == 0) continue;
            ledger_.enter(q[i], settings_.rho * q[i]);
            if (m) (*m)[i] += settings_.rho * q[i];
        }
        return;
    }
    // A decomposed run: each rank its own inflow points, the ledger the sum over the ranks (the same on every rank),
    // the halo's copies of the masses their owners'.
    double volume = 0;
    for (std::size_t i = 0; i < std::min(q.size(), owned()); ++i) {
        volume += q[i];
        if (m) (*m)[i] += settings_.rho * q[i];
    }
    volume = sumOverRanks(volume);
    if (volume != 0) ledger_.enter(volume, settings_.rho * volume);
    if (m) subdomain_->halo->update(*m);
}

// Points that leave through an outflow take their mass with them (the ledger's massOut) and the volume it stands for
// (m / rho; without representative masses their volume V_i of the last step, and rho V_i).
template <int D>
void FlowSolver<D>::bookOutflow(const std::vector<std::size_t>& gone) {
    const auto& V = cloud_.scalarField(volumeName);
    std::vector<double>* m = settings_.masses.enabled ? &cloud_.scalarField(massName) : nullptr;
    double left = 0; // a decomposed run: this rank's own points, then the sum over the ranks
    for (std::size_t i : gone) {
        const double mass = m ? (*m)[i] : settings_.rho * V[i];
        if (subdomain_)
            left += mass;
        else
            ledger_.leave(mass / settings_.rho, mass);
        if (m) (*m)[i] = 0; // nothing left to hand over
    }
    if (!subdomain_) return;
    left = sumOverRanks(left);
    if (left != 0) ledger_.leave(left / settings_.rho, left);
}

template <int D>
bool FlowSolver<D>::injectDue() {
    if (injectors_.empty()) return false;
    InjectionContext<D> context{geometry_, boundaries_->walls(), settings_.g};
    if (subdomain_) context.comm = &subdomain_->world, context.owned = owned();
    std::vector<Release> released = injectors_.inject(cloud_, time_.time(), context);
    for (const Release& r : released) {
        ledger_.enter(r.volume, 0.0);
        // With representative masses the drop's points get theirs once their volumes are known (updateMasses),
        // and the ledger books what they got; without, the mass is rho V.
        if (!settings_.masses.enabled) ledger_.enterMass(settings_.rho * r.volume);
        report_.injected += r.count;
        releases_.push_back(r);
    }
    return !released.empty();
}

template <int D>
void FlowSolver<D>::interpolateToNewPoints(std::size_t firstAdded, const std::vector<bool>& remove) {
    if (firstAdded == cloud_.size()) return;
    // Donors: the points of the fluid before the additions (not flagged, not isolated).
    std::vector<std::uint32_t> donors;
    std::vector<Vec<D>> positions;
    for (std::size_t i = 0; i < firstAdded; ++i) {
        const bool inFluid = (complex_.isFluid(i) && !complex_.isIsolated(i)) || complex_.isActiveWall(i);
        if (inFluid && !remove[i]) {
            donors.push_back(static_cast<std::uint32_t>(i));
            positions.push_back(cloud_.positions()[i]);
        }
    }
    if (donors.empty()) return;
    NeighbourSearch<D> search(positions);
    search.setWallCrossing(boundaries_->thinWalls());
    Interpolation<D> interpolation(search, active_->stencils.settings());
    std::vector<std::uint32_t> columns, nearest;
    std::vector<double> coefficients;
    auto& v = cloud_.vectorField(velocityName);
    auto& a = cloud_.vectorField(accelerationName);
    auto& p = cloud_.scalarField(pressureName);
    auto& pd = cloud_.scalarField(dynamicPressureName);
    // The users' own fields (setCloudFields: a dye) are carried too, bounded by their donors' values: a fit
    // that over- or undershoots would make a dye of 0 and 1 something else.
    std::vector<std::vector<double>*> carried;
    std::vector<std::vector<Vec<D>>*> carriedVectors;
    for (const auto& [name, field] : cloud_.scalarFields())
        if (name != pressureName && name != dynamicPressureName && whyNotSettable(name).empty()) carried.push_back(&cloud_.scalarField(name));
    for (const auto& [name, field] : cloud_.vectorFields())
        if (name != velocityName && whyNotSettable(name).empty()) carriedVectors.push_back(&cloud_.vectorField(name));
    for (std::size_t i = firstAdded; i < cloud_.size(); ++i) {
        const Vec<D>& x = cloud_.positions()[i];
        const double h = cloud_.h()[i];
        interpolation.stencil(x, h, columns, coefficients);
        if (columns.empty()) { // no fit: the nearest donor's values (Shepard fallback, METHOD §7.4)
            search.within(x, 2 * h, nearest);
            if (nearest.empty()) continue;
            std::uint32_t best = nearest[0];
            for (std::uint32_t k : nearest)
                if ((positions[k] - x).squaredNorm() < (positions[best] - x).squaredNorm()) best = k;
            columns = {best};
            coefficients = {1.0};
        }
        Vec<D> vi = Vec<D>::Zero(), ai = Vec<D>::Zero();
        double pi = 0, pdi = 0, vMax = 0, aMax = 0;
        for (std::size_t k = 0; k < columns.size(); ++k) {
            const std::size_t j = donors[columns[k]];
            vi += coefficients[k] * v[j];
            ai += coefficients[k] * a[j];
            pi += coefficients[k] * p[j];
            pdi += coefficients[k] * pd[j];
            vMax = std::max(vMax, v[j].norm());
            aMax = std::max(aMax, a[j].norm());
        }
        // A new surface point lies at the edge of its donors, where the quadratic fit extrapolates: it may
        // not move faster (or accelerate harder) than any of them.
        if (vi.norm() > vMax) vi *= vMax / vi.norm();
        if (ai.norm() > aMax) ai *= aMax / ai.norm();
        v[i] = vi;
        a[i] = ai;
        p[i] = pi;
        pd[i] = pdi;
        for (std::vector<double>* f : carried) {
            double value = 0, lo = std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::lowest();
            for (std::size_t k = 0; k < columns.size(); ++k) {
                const double fj = (*f)[donors[columns[k]]];
                value += coefficients[k] * fj;
                lo = std::min(lo, fj);
                hi = std::max(hi, fj);
            }
            (*f)[i] = std::clamp(value, lo, hi);
        }
        for (std::vector<Vec<D>>* f : carriedVectors) {
            Vec<D> value = Vec<D>::Zero(), lo = Vec<D>::Constant(std::numeric_limits<double>::max()),
                   hi = Vec<D>::Constant(std::numeric_limits<double>::lowest());
            for (std::size_t k = 0; k < columns.size(); ++k) {
                const Vec<D>& fj = (*f)[donors[columns[k]]];
                value += coefficients[k] * fj;
                lo = lo.cwiseMin(fj);
                hi = hi.cwiseMax(fj);
            }
            (*f)[i] = value.cwiseMax(lo).cwiseMin(hi);
        }
    }
}

// §5.3: a point flagged for deletion gives its mass to its neighbours (target 0) before it goes. New points
// (mass 0) take nothing here: the transfer to a point is proportional to its own mass. They get theirs in
// updateMasses, once their volume is known.
template void FlowSolver<2>::managePoints();
template void FlowSolver<3>::managePoints();
template void FlowSolver<2>::bookInflow();
template void FlowSolver<3>::bookInflow();
template void FlowSolver<2>::bookOutflow(const std::vector<std::size_t>&);
template void FlowSolver<3>::bookOutflow(const std::vector<std::size_t>&);
template bool FlowSolver<2>::injectDue();
template bool FlowSolver<3>::injectDue();
template void FlowSolver<2>::interpolateToNewPoints(std::size_t, const std::vector<bool>&);
template void FlowSolver<3>::interpolateToNewPoints(std::size_t, const std::vector<bool>&);

} // namespace conflux
