// SPDX-License-Identifier: GPL-3.0-or-later
// Boundaries: the walls of a case as the flow step sees them: per wall patch of the cloud its condition
// (BoundaryCondition.hpp, system/gfdmSolution `walls`), the body that moves it (constant/geometry, Bodies.hpp)
// and its shape where the body is now; how the wall points move, and the velocity and acceleration the wall
// has at any of its points.
//
// Usage (inside FlowSolver):
//     Boundaries<2> walls(settings.wallConditions, settings.wallConditionsAt, cloud.wallPatches(), spec.walls,
//                         readBodies<2>(geometry, wallNames), t0);
//     walls.moveWalls(cloud, t);                     // wall points carried rigidly from the last time to t
//     keepInsideWalls(cloud, walls.walls(), d);      // the shapes at time t
//     walls.hiddenWallPoints(cloud, 0.2, hidden);    // wall points another, moving wall covers
//     Vec<2> v = walls.wallVelocity(cloud.patch()[i], cloud.positions()[i]);
//     const BoundaryCondition<2>& c = walls.condition(cloud.patch()[i]);
//
// Notes: a patch with no body is static (its velocity and acceleration are zero and its points never move).
// A moving wall needs `wallPoints whole` (its points cover all of it and ride with it; InputError otherwise).
// A moving wall's points are carried by the map between the body's placements at the two times (rotation and
// translation; normals turn with it), not integrated, so a restart continues exactly. Hidden wall points: a
// wall point that lies on the wrong side of another wall, or closer to it than `distance` h, when the two walls
// move relative to each other (a piston sliding over a floor: the floor under the piston, the piston's points
// below the floor). They take no part until they are uncovered again. Walls that keep their relative placement
// are left as pointCloudGenerate made them.
#pragma once

#include "cloud/Cloud.hpp"
#include "cloud/PointGenerator.hpp"
#include "flow/BoundaryCondition.hpp"
#include "geometry/Bodies.hpp"
#include "geometry/WallCrossing.hpp"

#include <memory>
#include <string>
#include <vector>

namespace conflux {

template <int D> class Boundaries {
public:
    /// conditions: per cloud patch (in the order of `patches`, the cloud's wallPatches()), with where each was
    /// selected (an InputError there for a condition that cannot move, such as noSlip, on a moving patch);
    /// walls: the walls of system/pointCloudDict as written (the placement at t = 0); the bodies are placed at
    /// `time`.
    Boundaries(std::vector<std::shared_ptr<const BoundaryCondition<D>>> conditions,
               const std::vector<SourceLocation>& selectedAt, const std::vector<std::string>& patches,
               const std::vector<WallSurface<D>>& walls, Bodies<D> bodies, double time);

    const BoundaryCondition<D>& condition(std::int32_t patch) const {
        return *conditions_.at(static_cast<std::size_t>(patch));
    }
    /// Whether any patch moves.
    bool moving() const { return moving_; }
    /// Whether patch p moves.
    bool moves(std::int32_t patch) const { return patchBody_.at(static_cast<std::size_t>(patch)) >= 0; }
    /// The name of the body that moves patch p ("" for a static patch).
    std::string bodyOf(std::int32_t patch) const;
    /// The placement now of the body of that name, or null when there is none such.
    const RigidState<D>* placement(const std::string& body) const;
    std::vector<std::string> bodyNames() const;
    /// The time the bodies are placed at.
    double time() const { return time_; }

    /// Carry the wall points of moving patches (positions and normals) from the placement at time() to the one
    /// at t, and place the bodies there.
    void moveWalls(Cloud<D>& cloud, double t);
    /// Place the bodies at t without moving points (a failed step's state, a restart).
    void placeAt(double t);

    /// The walls of system/pointCloudDict where their bodies are now.
    const std::vector<WallSurface<D>>& walls() const { return placed_; }
    /// Those that keep the fluid in: all but the walls of outflow patches (fluid that crosses them leaves).
    const std::vector<WallSurface<D>>& closedWalls() const { return closed_; }
    /// The index in walls() of patch p's wall (-1: pointCloudDict has no wall of its name).
    int wallIndex(std::int32_t patch) const { return patchWall_.at(static_cast<std::size_t>(patch)); }
    /// The thin walls (fluidSide both) where their bodies are now: what no neighbour relation may cross.
    WallCrossing<D> thinWalls() const;
    /// Fluid points that the last move (from `before`, their positions when the walls were where moveWalls found
    /// them) took through a thin wall go back to their side (where they were relative to the wall), and those
    /// closer than wallDistance h / 2 to one are put at that distance on their side. Returns how many moved.
    std::size_t keepBehindThinWalls(Cloud<D>& cloud, const std::vector<Vec<D>>& before, double wallDistance) const;
    /// The velocity and acceleration of the wall of patch p at its point x (zero for static patches).
    Vec<D> wallVelocity(std::int32_t patch, const Vec<D>& x) const;
    Vec<D> wallAcceleration(std::int32_t patch, const Vec<D>& x) const;
    /// The wall's motion at its point x with unit normal n (out of the fluid): velocity, acceleration, the
    /// body's spin, and the wall's curvature for n, from the shape of system/pointCloudDict where the body is
    /// now. At an edge a wall point's normal is a blend of the pieces' normals: the curvature of the piece
    /// whose normal the shape gives is scaled by how far n turns with it (n.n_piece).
    WallMotion<D> wallMotion(std::int32_t patch, const Vec<D>& x, const Vec<D>& n) const;
    /// min h / |v_wall| over the points of moving patches (infinity when none moves).
    double wallTimeScale(const Cloud<D>& cloud) const;
    /// hidden[i] = 1 for the wall points covered by another wall that moves relative to theirs (see above), and
    /// for those beyond an inflow's or outflow's wall (or, on an open wall, beyond another): outside the fluid
    /// region; hidden is left empty when no wall moves and none is open. Returns the number hidden.
    std::size_t hiddenWallPoints(const Cloud<D>& cloud, double distance, std::vector<char>& hidden) const;

private:
    std::vector<std::shared_ptr<const BoundaryCondition<D>>> conditions_;
    std::vector<WallSurface<D>> walls0_; ///< as written (t = 0)
    std::vector<WallSurface<D>> placed_; ///< at time_
    std::vector<WallSurface<D>> closed_; ///< placed_ but the outflows' walls
    std::vector<char> outflowWall_;      ///< per wall of walls0_: a patch of it lets fluid out
    std::vector<char> openWall_;         ///< per wall of walls0_: a patch of it lets fluid in or out
    std::vector<int> patchWall_;         ///< per patch: its wall in walls0_ (-1: none of that name)
    std::vector<int> patchBody_;         ///< per patch: its body (-1: static)
    std::vector<int> wallBody_;          ///< per wall of walls0_
    Bodies<D> bodies_;
    std::vector<RigidState<D>> states_;   ///< per body, at time_
    std::vector<RigidState<D>> previous_; ///< per body, before the last moveWalls
    double time_ = 0;
    bool moving_ = false;
};

extern template class Boundaries<2>;
extern template class Boundaries<3>;

} // namespace conflux
