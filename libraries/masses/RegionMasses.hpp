// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMasses: how much representative mass m̂ is where — the total and the mass inside named regions
// (any shape of the geometry library) — and the mass ledger M(t) = M(0) + inflow − outflow whose closure
// error says whether the budget adds up. massReport uses them after a run; an in-run function object
// uses the same classes, so the two agree.
//
// Usage (system/massRegions; massReport -printDict massRegions):
//     regions
//     {
//         column   { type box; min (0 0); max (0.06 0.12); }
//         drop     { type sphere; centre (0.2 0.1); radius 0.02; }
//         right    { type halfSpace; point (0.15 0); normal (-1 0); }     // x > 0.15
//         basin    { type difference; shapes ( { type box; min (0 0); max (0.3 0.1); }
//                                              { type sphere; centre (0.15 0); radius 0.05; } ); }
//     }
//
//     RegionMasses<2> regions = RegionMasses<2>::read(Dictionary::readFile("system/massRegions"));
//     RegionMassTally t = regions.measure(cloud, cloud.scalarField("mass"));   // t.total, t.mass[k]
//     MassLedger ledger(m0);            // Σ m̂ at the start of the run
//     ledger.add(inflow, outflow);      // what crossed inflow / outflow boundaries since [kg]
//     double e = ledger.closureError(t.total);
//
// Definitions: the total is Σ m̂_i over every point of the cloud (a dry wall point still holding mass
// counts: drying never destroys mass), or over the points with counted[i] != 0 when a mask is given
// (the solver's inFluid). A point is inside a region when the region's signed distance at it is
// <= 1e-9 h_i: regions are closed, so the wall points on a tank's boundary belong to a region drawn
// on that boundary, and a point on a boundary shared by two regions counts in both. Regions may
// overlap and need not cover the fluid. The ledger's expected mass is M(0) + inflow − outflow and
// closureError(M) = |M − expected| / expected.
//
// A region with `frame BODY;` is given where body BODY of constant/geometry is at t = 0 and moves with it (a wheel
// arch of a car that drives): measure() then needs the body's placement at that time for it (placements[k], as
// Boundaries::placement or Bodies::states give it; RuntimeError without).
// Notes: masses in kg (kg/m in 2D), positions in m. Region shapes have the dimension of the case (2D
// `cylinder` does not exist: use `circle` or `box`). read() throws InputError with file:line for a
// missing `regions`, an entry that is not a sub-dictionary, or a bad shape (an unknown type lists the
// valid ones). measure() throws RuntimeError when mass or counted do not have one entry per point.
// MassLedger::closureError throws RuntimeError when the expected mass is not positive (nothing to close),
// add() for a negative or non-finite inflow or outflow.
#pragma once

#include "cloud/Cloud.hpp"
#include "core/Dictionary.hpp"
#include "core/Keys.hpp"
#include "geometry/RigidMotion.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

template <int D> struct MassRegion {
    std::string name;
    std::shared_ptr<const Shape<D>> shape;
    std::string type;     ///< the shape's type name as written ("box"), for reports
    SourceLocation where; ///< the region's entry, for reports
    std::string frame;    ///< the body it moves with (empty: fixed in space)
    SourceLocation frameWhere; ///< the `frame` entry
};

struct RegionMassTally {
    double total = 0;               ///< Σ m̂ [kg]
    std::size_t points = 0;         ///< points summed
    std::vector<double> mass;       ///< per region, in the order of regions()
    std::vector<std::size_t> count; ///< points per region
};

template <int D> class RegionMasses {
public:
    /// std::invalid_argument for an empty or repeated name or a null shape.
    explicit RegionMasses(std::vector<MassRegion<D>> regions);

    /// The declared keys of system/massRegions (-printDict massRegions).
    static const Keys& keys();
    /// The regions of a massRegions dictionary (as read from its file): keys() checked, then fromRegions.
    static RegionMasses read(const Dictionary& massRegions);
    /// The regions of a `regions { NAME { type ...; } ... }` sub-dictionary itself (what a function object
    /// whose dictionary declares keys() passes after its own check).
    static RegionMasses fromRegions(const Dictionary& regions);

    const std::vector<MassRegion<D>>& regions() const { return regions_; }

    /// Region k closed-contains x (signed distance <= 1e-9 h).
    bool contains(std::size_t k, const Vec<D>& x, double h) const;

    /// Whether some region moves with a body.
    bool moving() const;
    /// One placement per region for measure(): null for a fixed one; for one with a `frame`, placementOf(body) (the
    /// body's placement now). A body placementOf does not know (null) is an InputError at the region's `frame` entry
    /// naming the bodies there are (bodyNames).
    std::vector<const RigidState<D>*>
    placements(const std::function<const RigidState<D>*(const std::string&)>& placementOf,
               const std::vector<std::string>& bodyNames) const;
    /// The total and per-region masses of a cloud; mass[i] is m̂ of point i; counted (optional) masks points;
    /// placements (optional, one per region, null for a fixed one): where each moving region's body is now.
    RegionMassTally measure(const Cloud<D>& cloud, const std::vector<double>& mass,
                            const std::vector<char>* counted = nullptr,
                            const std::vector<const RigidState<D>*>* placements = nullptr) const;

private:
    std::vector<MassRegion<D>> regions_;
};

class MassLedger {
public:
    /// initialMass: M(0), Σ m̂ at the start of the run [kg].
    explicit MassLedger(double initialMass);

    /// Mass that entered through inflow and left through outflow boundaries (both >= 0) [kg].
    void add(double inflow, double outflow);

    double initial() const { return initial_; }
    double inflow() const { return inflow_; }
    double outflow() const { return outflow_; }
    /// M(0) + inflow − outflow.
    double expected() const { return initial_ + inflow_ - outflow_; }
    /// |mass − expected()| / expected(); RuntimeError when expected() is not positive.
    double closureError(double mass) const;

private:
    double initial_;
    double inflow_ = 0, outflow_ = 0;
};

extern template class RegionMasses<2>;
extern template class RegionMasses<3>;

} // namespace conflux
