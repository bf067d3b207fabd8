// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMasses: total and per-region representative mass, and the mass ledger.
#include "masses/RegionMasses.hpp"

#include "core/Error.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace conflux {

template <int D> RegionMasses<D>::RegionMasses(std::vector<MassRegion<D>> regions) : regions_(std::move(regions)) {
    std::set<std::string> names;
    for (const MassRegion<D>& r : regions_) {
        if (r.name.empty()) throw std::invalid_argument("RegionMasses: a region without a name");
        if (!r.shape) throw std::invalid_argument("RegionMasses: region '" + r.name + "' has no shape");
        if (!names.insert(r.name).second)
            throw std::invalid_argument("RegionMasses: two regions named '" + r.name + "'");
    }
}

template <int D> const Keys& RegionMasses<D>::keys() {
    static const Keys k = [] {
        Keys keys("massRegions", "named regions for massReport: the representative mass inside each");
        keys.anyDict("regions", "one entry per region: NAME { type box; min (0 0); max (1 1); } with any shape "
                                "(-printDict shape: box, sphere, cylinder (3D), halfSpace, polygon (2D), union, "
                                "intersection, difference); closed: boundary points count; `frame BODY;` in "
                                "an entry: the region is given where body BODY of constant/geometry is at t = 0 "
                                "and moves with it")
            .required();
        return keys;
    }();
    return k;
}

template <int D> RegionMasses<D> RegionMasses<D>::read(const Dictionary& massRegions) {
    const Dictionary checked = keys().check(massRegions, CheckContext{.dimension = D});
    return fromRegions(checked.subDict("regions"));
}

template <int D> RegionMasses<D> RegionMasses<D>::fromRegions(const Dictionary& list) {
    std::vector<MassRegion<D>> regions;
    for (const std::string& name : list.keys()) {
        if (!list.isDict(name))
            throw InputError(list.whereOf(name), name, "a region sub-dictionary NAME { type box; ... } (any shape)");
        Dictionary d = list.subDict(name);
        std::string frame;
        SourceLocation frameWhere;
        if (d.has("frame")) {
            frame = d.get<std::string>("frame");
            frameWhere = d.whereOf("frame");
            d.remove("frame"); // the shape's own keys are checked without it
        }
        // makeShape reports an unknown type (listing the valid ones) or a bad key at its file:line.
        std::shared_ptr<const Shape<D>> shape = makeShape<D>(d);
        regions.push_back({name, std::move(shape), d.get<std::string>("type"), list.whereOf(name), frame, frameWhere});
    }
    return RegionMasses(std::move(regions));
}

template <int D> bool RegionMasses<D>::contains(std::size_t k, const Vec<D>& x, double h) const {
    // Closed, with a tolerance far below any spacing: wall points generated on a boundary sit at
    // round-off distance on either side of it.
    return regions_[k].shape->signedDistance(x) <= 1e-9 * h;
}

template <int D> bool RegionMasses<D>::moving() const {
    for (const MassRegion<D>& r : regions_)
        if (!r.frame.empty()) return true;
    return false;
}

template <int D>
std::vector<const RigidState<D>*>
RegionMasses<D>::placements(const std::function<const RigidState<D>*(const std::string&)>& placementOf,
                            const std::vector<std::string>& bodyNames) const {
    std::vector<const RigidState<D>*> placed(regions_.size(), nullptr);
    for (std::size_t k = 0; k < regions_.size(); ++k) {
        const MassRegion<D>& r = regions_[k];
        if (r.frame.empty()) continue;
        placed[k] = placementOf(r.frame);
        if (!placed[k])
            throw InputError(r.frameWhere, "frame",
                             "a body of constant/geometry (" + (bodyNames.empty() ? std::string("none") : joinWords(bodyNames)) + ")",
                             "'" + r.frame + "'");
    }
    return placed;
}

template <int D>
RegionMassTally RegionMasses<D>::measure(const Cloud<D>& cloud, const std::vector<double>& mass,
                                         const std::vector<char>* counted,
                                         const std::vector<const RigidState<D>*>* placements) const {
    const std::size_t n = cloud.size();
    if (mass.size() != n || (counted && counted->size() != n))
        throw RuntimeError("RegionMasses: the cloud has " + std::to_string(n) + " points, the masses " +
                           std::to_string(mass.size()) +
                           (counted ? ", the mask " + std::to_string(counted->size()) : std::string()));
    if (placements && placements->size() != regions_.size())
        throw RuntimeError("RegionMasses: " + std::to_string(placements->size()) + " placements for " +
                           std::to_string(regions_.size()) + " regions");
    std::vector<const RigidState<D>*> placed(regions_.size(), nullptr);
    for (std::size_t k = 0; k < regions_.size(); ++k) {
        if (placements) placed[k] = (*placements)[k];
        if (!regions_[k].frame.empty() && !placed[k])
            throw RuntimeError("RegionMasses: region '" + regions_[k].name + "' moves with body '" + regions_[k].frame +
                               "', but no placement of it was given");
    }
    RegionMassTally t;
    t.mass.assign(regions_.size(), 0.0);
    t.count.assign(regions_.size(), 0);
    const auto& x = cloud.positions();
    const auto& h = cloud.h();
    for (std::size_t i = 0; i < n; ++i) {
        if (counted && !(*counted)[i]) continue;
        t.total += mass[i];
        ++t.points;
        for (std::size_t k = 0; k < regions_.size(); ++k)
            if (contains(k, placed[k] ? placed[k]->origin(x[i]) : x[i], h[i])) {
                t.mass[k] += mass[i];
                ++t.count[k];
            }
    }
    return t;
}

MassLedger::MassLedger(double initialMass) : initial_(initialMass) {
    if (!std::isfinite(initialMass) || initialMass < 0)
        throw RuntimeError("mass ledger: the initial mass " + std::to_string(initialMass) + " kg is not a mass >= 0");
}

void MassLedger::add(double inflow, double outflow) {
    if (!(inflow >= 0) || !(outflow >= 0) || !std::isfinite(inflow) || !std::isfinite(outflow))
        throw RuntimeError("mass ledger: inflow and outflow must be finite and >= 0 (got " + std::to_string(inflow) +
                           ", " + std::to_string(outflow) + ")");
    inflow_ += inflow;
    outflow_ += outflow;
}

double MassLedger::closureError(double mass) const {
    const double m = expected();
    if (!(m > 0))
        throw RuntimeError("mass ledger: the expected mass M(0) + inflow - outflow = " + std::to_string(m) +
                           " kg is not positive (no mass in the case: are representative masses enabled?)");
    return std::abs(mass - m) / m;
}

template class RegionMasses<2>;
template class RegionMasses<3>;

} // namespace conflux
