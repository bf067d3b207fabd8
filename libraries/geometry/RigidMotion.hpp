// SPDX-License-Identifier: GPL-3.0-or-later
// RigidMotion: prescribed rigid-body motions after OpenFOAM's solidBodyMotionFunction, and the rigid
// placement they give at a time (RigidState): where a body point is, how fast it moves, how it accelerates.
//
// Usage (the `motion` entry of a body in constant/geometry; -printDict motion lists every type):
//     motion { type linearMotion;              velocity (1 0); acceleration (0 0); }      // x = U t + a t^2/2
//     motion { type oscillatingLinearMotion;   amplitude (0.02 0); omega 6.2832; }         // x = A sin(omega t)
//     motion { type rotatingMotion;            origin (0 0 0); axis (0 0 1); omega 10; }  // [rad/s], right hand
//     motion { type oscillatingRotatingMotion; origin (0 0); amplitude 10; omega 3.14; }   // angle = A sin(omega t)
//     [deg] motion { type tabulatedLinearMotion;     table ((0 0 0) (1 0.1 0) (2 0.4 0)); }      // rows (t dx dy)
//     motion { type tabulatedRotatingMotion;   origin (0 0 0); axis (0 1 0); table ((0 0) (1 90)); }  // (t deg)
//
//     std::unique_ptr<RigidMotion<2>> m = motionSelector<2>().create(dict, {.dimension = 2});
//     RigidState<2> s = m->state(t);           // s.place(x0): where the body point at x0 at t = 0 is now
//     Vec<2> v = s.velocity(x);                // the velocity of the body point that is at x now
//
// Notes: every motion is the displacement of the body from its placement at t = 0 (the placement of
// system/pointCloudDict), so state(0) is the identity; a table's value at t = 0 is that placement (only
// its changes move the body). In 2D rotations are about the out-of-plane axis, counter-clockwise for a
// positive omega or angle (no `axis` key); in 3D `axis` is normalised on input and must not be zero.
// Tables are cubic splines through their rows (not-a-knot ends: a table of a motion with constant
// acceleration gives it back exactly, from 4 rows on; 2 rows: linear, 3: a parabola), so velocity and
// acceleration are continuous; beyond the table the body rests at the nearest end (`outOfBounds clamp`,
// the default) or the run stops (`outOfBounds error`). Units: metres, seconds, radians per second;
// angles in degrees, as OpenFOAM's.
#pragma once

#include "core/Selector.hpp"
#include "geometry/Shape.hpp"

#include <memory>

namespace conflux {

/// A rigid placement x = R x0 + c of the body's points x0 (their positions at t = 0), with the first and
/// second time derivatives of R and c.
template <int D> struct RigidState {
    Mat<D> R = Mat<D>::Identity(), dR = Mat<D>::Zero(), ddR = Mat<D>::Zero();
    Vec<D> c = Vec<D>::Zero(), dc = Vec<D>::Zero(), ddc = Vec<D>::Zero();

    /// Where the body point that was at x0 at t = 0 is.
    Vec<D> place(const Vec<D>& x0) const { return R * x0 + c; }
    /// Where the body point that is at x now was at t = 0.
    Vec<D> origin(const Vec<D>& x) const { return R.transpose() * (x - c); }
    /// The velocity of the body point that is at x now.
    Vec<D> velocity(const Vec<D>& x) const { return dR * origin(x) + dc; }
    /// The acceleration of the body point that is at x now.
    Vec<D> acceleration(const Vec<D>& x) const { return ddR * origin(x) + ddc; }
    /// The angular velocity as the matrix W with W r = omega x r (zero for a translation).
    Mat<D> spin() const { return dR * R.transpose(); }
    /// Whether the body is at rest in this placement (no velocity, no acceleration).
    bool atRest() const { return dR.isZero(0) && ddR.isZero(0) && dc.isZero(0) && ddc.isZero(0); }
};

/// The placement of a child body that moves by `child` relative to a parent placed by `parent`: x = P(C(x0)),
/// with the derivatives by the product rule (a wheel turning on a car that drives).
template <int D> RigidState<D> compose(const RigidState<D>& parent, const RigidState<D>& child);

/// The map from placement `from` to placement `to` of the same body: the body point at x in `from` is at
/// rotation * x + translation in `to` (how wall points are carried from one time to the next).
template <int D> struct RigidStep {
    Mat<D> rotation = Mat<D>::Identity();
    Vec<D> translation = Vec<D>::Zero();
    Vec<D> apply(const Vec<D>& x) const { return rotation * x + translation; }
    Vec<D> turn(const Vec<D>& n) const { return rotation * n; }
};
template <int D> RigidStep<D> stepBetween(const RigidState<D>& from, const RigidState<D>& to);

template <int D> class RigidMotion {
public:
    virtual ~RigidMotion() = default;
    /// The placement at time t; state(0) is the identity.
    virtual RigidState<D> state(double t) const = 0;
};

/// The run-time selection table of motions in D dimensions (family "motion", the types above).
template <int D> const Selector<RigidMotion<D>>& motionSelector();

extern template RigidState<2> compose<2>(const RigidState<2>&, const RigidState<2>&);
extern template RigidState<3> compose<3>(const RigidState<3>&, const RigidState<3>&);
extern template RigidStep<2> stepBetween<2>(const RigidState<2>&, const RigidState<2>&);
extern template RigidStep<3> stepBetween<3>(const RigidState<3>&, const RigidState<3>&);
extern template const Selector<RigidMotion<2>>& motionSelector<2>();
extern template const Selector<RigidMotion<3>>& motionSelector<3>();

} // namespace conflux
