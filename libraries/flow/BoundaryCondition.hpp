// BoundaryCondition: what one wall patch imposes in the flow step (the role of OpenFOAM's fvPatchField),
// selected by `type` per patch in system/gfdmSolution; Boundaries.hpp holds one per patch with its body.
//
// Usage (system/gfdmSolution; -printDict wall lists the types):
//     walls
//     {
//         tank    { type slip; }          // n.v = n.v_wall, no tangential stress
//         paddle  { type movingWall; }    // v = v_wall: no slip on a wall that moves (the body's velocity)
//         floor   { type noSlip; }        // v = 0: no slip on a static wall
//     }
//
//     std::unique_ptr<BoundaryCondition<2>> c = wallConditionSelector<2>().create(dict, {.dimension = 2});
//     Vec<2> v = c->velocity(wallVelocity, normal, fluidMean);     // the velocity of one of its points
//     double dpdn = c->hydrostaticNormalGradient(rho, g, wallAcceleration, normal);
//
// The rows (METHOD §4.3): the viscous predictor holds a wall point's velocity as given by velocity(); the
// hydrostatic pressure has the embedded Neumann condition dp/dn = rho (g - a_wall).n (the fluid at the wall
// accelerates with it along the normal, exactly so for no slip); the projection has dp_dyn/dn = 0, since the
// predictor already carries the wall's normal velocity; and the water line takes p_dyn = 0 (ActiveSystem).
// fluidMean is the Gaussian-weighted mean velocity of the fluid points in the wall point's stencil (zero when
// it has none); velocity() only uses it when usesFluidVelocity().
#pragma once

#include "core/Selector.hpp"
#include "geometry/Shape.hpp"

#include <memory>

namespace conflux {

template <int D> class BoundaryCondition {
public:
    virtual ~BoundaryCondition() = default;
    /// The type name, as in the dictionary.
    virtual const char* type() const = 0;
    /// The velocity of a wall point whose wall moves at wallVelocity there, with outward unit normal n.
    virtual Vec<D> velocity(const Vec<D>& wallVelocity, const Vec<D>& n, const Vec<D>& fluidMean) const = 0;
    /// Whether velocity() needs fluidMean (otherwise the caller may pass zero).
    virtual bool usesFluidVelocity() const = 0;
    /// Whether the condition holds on a moving wall (noSlip, v = 0, does not).
    virtual bool allowsMotion() const = 0;
    /// dp_hyd/dn at a wall point: rho (g - a_wall).n.
    double hydrostaticNormalGradient(double rho, const Vec<D>& g, const Vec<D>& wallAcceleration,
                                     const Vec<D>& n) const {
        return rho * (g - wallAcceleration).dot(n);
    }
};

/// The run-time selection table of wall conditions (family "wall": slip, noSlip, movingWall).
template <int D> const Selector<BoundaryCondition<D>>& wallConditionSelector();

extern template const Selector<BoundaryCondition<2>>& wallConditionSelector<2>();
extern template const Selector<BoundaryCondition<3>>& wallConditionSelector<3>();

} // namespace conflux
