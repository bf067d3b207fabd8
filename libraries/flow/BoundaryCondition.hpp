// SPDX-License-Identifier: GPL-3.0-or-later
// BoundaryCondition: what one wall patch imposes in the flow step (the role of OpenFOAM's fvPatchField),
// selected by `type` per patch in system/gfdmSolution; Boundaries.hpp holds one per patch with its body.
//
// Usage (system/gfdmSolution; -printDict wall lists the types):
//     walls
//     {
//         tank    { type slip; }          // n.v = n.v_wall, no tangential stress
//         paddle  { type movingWall; }    // v = v_wall: no slip on a wall that moves (the body's velocity)
//         floor   { type noSlip; }        // v = 0: no slip on a static wall
//         inlet   { type inflow; velocity (0.2 0); }   // fluid enters at v = v_wall + U (or a table in time)
//         outlet  { type outflow; }       // fluid leaves: dv/dn = 0, p_dyn = 0 (OpenBoundaries.hpp)
//         drain   { type outflow; pressure atmospheric; }   // ... and p = 0: it opens onto the air
//     }
//
//     std::unique_ptr<BoundaryCondition<2>> c = wallConditionSelector<2>().create(dict, {.dimension = 2});
//     Vec<2> v = c->velocity(t, wallVelocity, normal, fluidMean);  // the velocity of one of its points at time t
//     double an = motion.fluidNormalAcceleration(normal, fluidVelocity);   // in dp/dn = rho (g.n - an)
//
// The rows (METHOD §4.3): the viscous predictor holds a wall point's velocity as given by velocity(); the
// pressure has the embedded Neumann condition dp/dn = rho (g - a).n with a.n the normal acceleration of the
// fluid that slides along the wall (WallMotion::fluidNormalAcceleration), in two parts: the hydrostatic system
// takes gravity and the acceleration that is the same at all the wall's points (WallMotion::frameAcceleration: a
// tilted gravity, whose linear field it solves exactly), the projection the rest (a turning wall's, the sliding
// along a curved or turning one), with the divergence of what the fluid's velocity carries
// (ActiveSystem::solveProjection);
// and the water line takes p_dyn = 0 (ActiveSystem).
// fluidMean is the Gaussian-weighted mean velocity of the fluid points in the wall point's stencil (zero when
// it has none); velocity() only uses it when usesFluidVelocity().
// Open patches (issue 25): an inflow holds v = v_wall + U(t) at its points (U constant, `velocity`, or a `table`
// of rows (t Ux Uy [Uz]) interpolated linearly and held at its ends), and OpenBoundaries adds fluid along its inward
// normal as the fluid moves off; an outflow takes the fluid's own velocity (dv/dn = 0 to lowest order) and
// p_dyn = 0 in the projection (the outside's pressure), and OpenBoundaries removes fluid that reaches it. Its
// `pressure` is zeroGradient (the default: the hydrostatic system keeps the wall's Neumann condition, as for a
// channel that goes on beyond the outlet) or atmospheric (p = 0 there as well: a drain or an outfall onto the air,
// where the pressure drives the fluid out). Their
// points are Eulerian: they move only with their body.
#pragma once

#include "core/Selector.hpp"
#include "geometry/Shape.hpp"

#include <memory>
#include <optional>

namespace conflux {

/// The rigid motion of a wall at one of its points, and the wall's curvature there.
template <int D> struct WallMotion {
    Vec<D> velocity = Vec<D>::Zero();
    Vec<D> acceleration = Vec<D>::Zero();
    Mat<D> spin = Mat<D>::Zero();      ///< the body's angular velocity: spin r = omega x r
    Mat<D> curvature = Mat<D>::Zero(); ///< the derivative of the wall's normal (out of the fluid) along the wall
    /// The part of acceleration that is the same at every point of the wall: all of it for a wall that only
    /// translates, the translating parent's for a turning wall that rides on one (a wheel on a car), else 0
    Vec<D> frameAcceleration = Vec<D>::Zero();

    /// Whether the normal acceleration of the fluid depends on how it slides (a rotating or a curved wall).
    bool needsSliding() const { return !spin.isZero(0) || !curvature.isZero(0); }
    /// n.a of a fluid particle that slides along the wall at velocity u (its component along the wall moves
    /// relative to the wall at w = (I - n n^T)(u - v_wall)): n.a_wall + 2 n.(omega x w) - w.S.w (the wall's
    /// acceleration, Coriolis and the curvature of the path). Exact for rigid walls; for fluid at rest beside
    /// a cylinder turning about its axis the three cancel, for fluid turning with it it is the centripetal
    /// -omega^2 r. METHOD §4.3's a_wall is the first term: the fluid at the wall moves with the wall (w = 0).
    double fluidNormalAcceleration(const Vec<D>& n, const Vec<D>& u) const {
        const double wall = acceleration.dot(n);
        if (!needsSliding()) return wall;
        Vec<D> w = u - velocity;
        w -= w.dot(n) * n;
        return wall + 2 * n.dot(spin * w) - w.dot(curvature * w);
    }
};

template <int D> class BoundaryCondition {
public:
    virtual ~BoundaryCondition() = default;
    /// The type name, as in the dictionary.
    virtual const char* type() const = 0;
    /// The velocity at time t of a wall point whose wall moves at wallVelocity there, with outward unit normal n.
    virtual Vec<D> velocity(double t, const Vec<D>& wallVelocity, const Vec<D>& n, const Vec<D>& fluidMean) const = 0;
    /// Whether velocity() needs fluidMean (otherwise the caller may pass zero).
    virtual bool usesFluidVelocity() const = 0;
    /// Whether the condition holds on a moving wall (noSlip, v = 0, does not).
    virtual bool allowsMotion() const = 0;
    /// dp/dn at a wall point whose fluid accelerates at a (its normal part the fluid's sliding along the wall):
    /// rho (g - a).n. The hydrostatic system asks it with gravity and the wall's uniform acceleration, the projection
    /// with g = 0 and the rest (ActiveSystem).
    virtual double hydrostaticNormalGradient(double rho, const Vec<D>& g, const Vec<D>& a, const Vec<D>& n) const {
        return rho * (g - a).dot(n);
    }
    /// An inflow: the velocity U(t) at which fluid enters, relative to the wall (none: fluid does not enter here).
    virtual std::optional<Vec<D>> entryVelocity(double) const { return std::nullopt; }
    /// An outflow: fluid that reaches the patch leaves the case.
    virtual bool letsFluidOut() const { return false; }
    /// Whether the projection holds p_dyn = 0 at the patch's points (the pressure of the outside).
    virtual bool fixesDynamicPressure() const { return false; }
    /// Whether the hydrostatic system holds p = 0 there too (an outflow onto the air: the whole pressure is the
    /// outside's), instead of the wall's Neumann condition (an outflow into more of the same channel).
    virtual bool opensToTheAir() const { return false; }
};

/// The run-time selection table of wall conditions (family "wall": slip, noSlip, movingWall, inflow, outflow).
template <int D> const Selector<BoundaryCondition<D>>& wallConditionSelector();

extern template const Selector<BoundaryCondition<2>>& wallConditionSelector<2>();
extern template const Selector<BoundaryCondition<3>>& wallConditionSelector<3>();

} // namespace conflux
