// SPDX-License-Identifier: GPL-3.0-or-later
// InterfaceHeight: the free surface's height above given locations (the function object `interfaceHeight`,
// named after OpenFOAM's, which does this for a VOF field).
//
//     height { type interfaceHeight; locations ((0 0 0) (0.05 0 0)); }        // system/controlDict functions
//
// For each location the line through it along `direction` (default: up, −g/|g|) is intersected with the tangent
// planes of the free-surface points near it: every upward-facing free-surface point (kind freeSurface, in the
// fluid, not isolated spray, n·up ≥ 0.5) within radius·h of the line gives the height s_i at which its plane
// n_i·(y − x_i) = 0 meets the line (s_i = up·p + n_i·(x_i − p)/(n_i·up)); the height is their weighted mean with
// weights (1 − (d_i / (radius h_i))²)², d_i the point's distance from the line, over the points within one h of
// the highest s_i (the top surface: a drop or a sheet below it is left out). The tangent planes take out the
// slope's bias where the points around the line are not symmetric about it; on a plane surface the height is
// exact whatever the sampling.
//
// Writes postProcessing/<name>/<t0>/<name>.dat: `time height_0 height_1 ... count_0 count_1 ...`, the height as
// the coordinate along `direction` [m] and the number of points that gave it; nan where no point is near the line
// (the line misses the fluid). With `frame BODY;` the locations and direction are given in the frame of that body
// of constant/geometry (where it is at t = 0), move with it, and the height is measured in that frame (the
// surface in a tank that tilts; without `direction`, up is -g turned into the body's frame). Without gravity and without `direction`: an InputError at the first execute.
#pragma once

#include "flow/FunctionObjects.hpp"

namespace conflux {

template <int D> class InterfaceHeight : public FunctionObject<D> {
public:
    /// up: the unit direction along which heights are measured, or nullopt for −g/|g|; radius in units of h;
    /// where: the entry (for the error without gravity).
    InterfaceHeight(const FunctionObjectSetup& setup, std::vector<Vec<D>> locations, std::optional<Vec<D>> up,
                    double radius, SourceLocation where, std::optional<BodyFrame> frame = std::nullopt);
    void execute(const FlowFields<D>& fields) override;

    /// The heights of the last execute, one per location (nan: no surface point near the line).
    const std::vector<double>& heights() const { return heights_; }
    const std::vector<std::size_t>& counts() const { return counts_; }

private:
    std::vector<Vec<D>> locations_;
    std::optional<Vec<D>> up_;
    double radius_;
    SourceLocation where_;
    std::optional<BodyFrame> frame_;
    std::vector<double> heights_;
    std::vector<std::size_t> counts_;
};

/// The keys of `interfaceHeight` and its factory, for the selection table of function objects.
template <int D> Keys interfaceHeightKeys();
template <int D>
std::unique_ptr<FunctionObject<D>> makeInterfaceHeight(const Dictionary& d, const CheckContext& context,
                                                       const FunctionObjectSetup& setup);

extern template class InterfaceHeight<2>;
extern template class InterfaceHeight<3>;

} // namespace conflux
