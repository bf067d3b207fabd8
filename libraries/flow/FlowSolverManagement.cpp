// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's point management phase (step 5 of Algorithm 2): merges and new points from PointManagement, the
// fields of the new points interpolated from the fluid around them, the masses of the removed ones handed over.
#include "flow/FlowSolver.hpp"

#include "cloud/InitialFields.hpp"
#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"
#include "flow/FlowFieldNames.hpp"
#include "gfdm/Interpolation.hpp"

#include <algorithm>
#include <limits>

namespace conflux {

using namespace flowFields;

// 5. Point management (METHOD §7): new points get interpolated fields, then flagged points go; then what the
// injectors release enters (its points follow the others).
template <int D>
void FlowSolver<D>::managePoints() {
    // The complex was built on the points before the changes; newIndex maps them to their indices after the
    // removals, and the new points (added, then released) follow them.
    std::vector<std::int64_t> newIndex(cloud_.size());
    for (std::size_t i = 0; i < newIndex.size(); ++i) newIndex[i] = static_cast<std::int64_t>(i);
    bool changed = false;
    if (settings_.managePoints && settings_.movement != Movement::frozen) {
        ScopedPhase phase(timers_, "management");
        const PointChanges<D> changes =
            conflux::managePoints(cloud_, complex_, boundaries_->walls(), geometry_.spacing, settings_.management);
        std::size_t removed = 0;
        for (bool r : changes.remove) removed += r;
        report_.added += cloud_.size() - changes.firstAdded;
        report_.removed += removed;
        if (cloud_.size() != changes.firstAdded || removed != 0) {
            changed = true;
            interpolateToNewPoints(changes.firstAdded, changes.remove);
            if (settings_.masses.enabled) handOverMasses(changes.firstAdded, changes.remove);
            newIndex.resize(changes.firstAdded);
            std::int64_t next = 0;
            for (std::size_t i = 0; i < newIndex.size(); ++i) newIndex[i] = changes.remove[i] ? -1 : next++;
            cloud_.remove(changes.remove);
        }
    }
    if (!injectors_.empty()) {
        ScopedPhase phase(timers_, "injection");
        changed = injectDue() || changed;
    }
    if (!changed) return;
    ScopedPhase phase(timers_, "triangulation");
    complex_.setWallCrossing(boundaries_->thinWalls());
    complex_.update(cloud_, newIndex, settings_.alphaFS, settings_.closingAlphaFS);
    classifyFreeSurface(cloud_, complex_);
}

template <int D>
bool FlowSolver<D>::injectDue() {
    if (injectors_.empty()) return false;
    const InjectionContext<D> context{geometry_, boundaries_->walls(), settings_.g};
    std::vector<Release> released = injectors_.inject(cloud_, time_.time(), context);
    for (const Release& r : released) {
        ledger_.volumeIn += r.volume;
        // With representative masses the drop's points get theirs once their volumes are known (updateMasses),
        // and the ledger books what they got; without, the mass is rho V.
        if (!settings_.masses.enabled) ledger_.massIn += settings_.rho * r.volume;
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
template bool FlowSolver<2>::injectDue();
template bool FlowSolver<3>::injectDue();
template void FlowSolver<2>::interpolateToNewPoints(std::size_t, const std::vector<bool>&);
template void FlowSolver<3>::interpolateToNewPoints(std::size_t, const std::vector<bool>&);

} // namespace conflux
