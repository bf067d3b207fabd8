// SPDX-License-Identifier: GPL-3.0-or-later
// OpenBoundaries: the wall patches through which fluid enters (type inflow) or leaves (type outflow) the case
// (system/gfdmSolution `walls`, BoundaryCondition.hpp; the paper's §5.5, METHOD §7.5, §9.4): the layers of new
// points an inflow adds and the volume it lets in, the points an outflow takes away.
//
// Usage (system/gfdmSolution; the inlet and outlet are walls of system/pointCloudDict like any other):
//     walls
//     {
//         channel { type slip; }
//         inlet   { type inflow; velocity (0.2 0); }            // or: table ((0 0 0) (0.5 0.2 0));
//         outlet  { type outflow; }
//     }
//
//     OpenBoundaries<2> open(boundaries, cloud, geometry, settings.wallConditionsAt);
//     std::vector<std::size_t> gone = open.outflowed(cloud, boundaries, wallDistance);  // they leave
//     std::size_t added = open.addLayers(cloud, boundaries, hidden, t, dt, spacing, spacingRatio, &from);
//     std::vector<double> q = open.inflowVolumes(cloud, complex, boundaries, t, dt);    // what entered [m³]
//
// Inflow (Eulerian points; they move only with their body): fluid enters at U(t) relative to the wall. Each inflow
// patch keeps the distance its fluid has travelled since its last layer, s += dt U(t - dt/2).n_in (n_in the mean
// inward normal of its points, from the wall's shape); when s reaches the patch's mean spacing Δx = spacingRatio h,
// a layer enters: one interior point in front of each of its points x_w, at x_w + (Δx_w + s - Δx) n_in (n_in of
// the shape at x_w), so that it is Δx behind the layer before it, and s -= Δx. A point whose new point would lie
// within Δx/2 of another wall, or beyond it, adds none (the corner with the floor), nor one that would land within
// Δx/2 of a fluid point already there (a layer that lags: crowded()). The inflow area is the
// patch's points whose inward normal lies within 60 degrees of U (of a closed inlet body, a disc on a turning
// screw, the face the fluid leaves through; the travel is along their mean normal): give the inlet a bounded shape
// or `wallPoints wetted`, or it injects wherever it has such points.
// A new point enters with the velocity of the inflow point it came from (v_wall + U, the condition's), its other
// fields interpolated (METHOD §7.4). The travel is written in uniform/time (`inflowTravel`), so a restart
// continues the sequence.
// The volume that entered is the flux through the patch, dt A_i max(0, U.n_in) at each of its points (the paper's
// Eq. 23 with the sign of an inflow; A_i the point's share, 1/D, of the complex's open faces of the opening, METHOD
// §9.4: every corner within 0.01 h of the patch's surface and a point of the patch or an edge point where another
// wall meets it, such as the floor's corner; a point of another wall lying flat on the same plane, a gate above the
// opening, ends it).
//
// Outflow: a fluid point beyond an outflow patch's wall (its signed distance past the surface), or closer to it
// than wallDistance h (where point management would delete it), leaves the case with its mass and its volume.
// (Not Eq. 23's flux at the outflow points: in openChannel the mass that the points reaching the outlet handed to
// it outran the flux dt rho (v.n) A by a few per cent, and with the flow carrying it there the outlet's wall points
// piled it up, 20 times their own mass after 3 s, while the fluid's volume fell 16 % below the ledger; issue 25.)
//
// Errors: an inflow or outflow patch with no point in the cloud, an inflow none of whose points can add one (every
// new point outside another wall or within Δx/2 of it): InputError at the patch's entry in gfdmSolution. An outflow
// patch whose points all lie outside another wall by more than Δx, where no fluid can reach it: a warning.
#pragma once

#include "cloud/Cloud.hpp"
#include "cloud/FluidComplex.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Dictionary.hpp"
#include "flow/Boundaries.hpp"
#include "linearSolvers/Communicator.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace conflux {

template <int D> class OpenBoundaries {
public:
    OpenBoundaries() = default;
    /// The inflow and outflow patches among the boundaries' (selectedAt: where each patch's condition was chosen).
    /// A decomposed run (comm): the cloud holds this rank's own points; the patches' points are counted over all.
    OpenBoundaries(const Boundaries<D>& boundaries, const Cloud<D>& cloud, const PointCloudSpec<D>& geometry,
                   const std::vector<SourceLocation>& selectedAt, const Communicator* comm = nullptr);

    bool empty() const { return inflows_.empty() && outflows_.empty(); }
    bool hasOutflows() const { return !outflows_.empty(); }

    /// The fluid points that leave through an outflow patch: beyond its wall, or closer to it than wallDistance h.
    std::vector<std::size_t> outflowed(const Cloud<D>& cloud, const Boundaries<D>& boundaries, double wallDistance) const;
    /// Advance the inflows' travel over the step (t - dt, t] and append the layers due (kind interior, fields zero:
    /// the caller interpolates them). hidden: the wall points another wall covers (empty: none). from (optional):
    /// for each new point, the inflow point it entered at. Returns how many.
    /// A decomposed run (comm): the travel is every rank's alike (the mean inward normal over all ranks' own
    /// points of the patch, the cloud's first `owned`); each rank adds the layer at all the patch points it holds
    /// (the renewal keeps each new point where it is owned).
    std::size_t addLayers(Cloud<D>& cloud, const Boundaries<D>& boundaries, const std::vector<char>& hidden, double t,
                          double dt, const SpacingField<D>& spacing, double spacingRatio,
                          std::vector<std::size_t>* from = nullptr, const Communicator* comm = nullptr,
                          std::size_t owned = 0);
    /// The volume that entered through each inflow point over the step (t - dt, t] [m³; m² in 2D]: dt A_i
    /// max(0, U.n_in); zero elsewhere. The complex must be built on the cloud as it is (RuntimeError otherwise).
    std::vector<double> inflowVolumes(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                      const Boundaries<D>& boundaries, double t, double dt) const;

    /// New points left out because a fluid point was closer than half a spacing to where they would enter, so far.
    std::size_t crowded() const { return crowded_; }
    /// inflow name -> its travel since its last layer [m] (uniform/time `inflowTravel`).
    std::map<std::string, double> state() const;
    /// A restart: the travel written (null: none, a new run or an older folder: every inflow starts at 0).
    void restore(const Dictionary* travel);

private:
    struct Patch {
        std::int32_t index = -1;
        std::string name;
        int wall = -1;            ///< in Boundaries::walls()
        double travel = 0;        ///< inflows: distance the fluid moved since the last layer [m]
        double spacing = 0;       ///< inflows: the mean spacing of its points at the start [m]
    };
    std::vector<Patch> inflows_, outflows_;
    std::size_t crowded_ = 0;
};

/// The inward unit normal of wall w at its point x (into the fluid side).
template <int D> Vec<D> inwardNormal(const WallSurface<D>& w, const Vec<D>& x);

extern template class OpenBoundaries<2>;
extern template class OpenBoundaries<3>;

} // namespace conflux
