// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/OpenBoundaries.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "flow/FlowFieldNames.hpp"
#include "volumes/BoundaryAreas.hpp"

#include <algorithm>
#include <cmath>

namespace conflux {

template <int D> Vec<D> inwardNormal(const WallSurface<D>& w, const Vec<D>& x) {
    const Vec<D> outOfShape = w.shape->normal(x);
    return w.fluidInside ? Vec<D>(-outOfShape) : outOfShape;
}

namespace {

/// A new point closer than this (in spacings) to a fluid point already there is not added: the layer before it
/// has not moved off (the fluid at the inlet is slower than U there), and a pair that close makes a stencil that
/// point management would merge only in the next step.
constexpr double crowding = 0.5;

/// An inflow point injects when its inward normal lies within 60 degrees of U: a flat opening's points all do; of
/// a closed inlet body (a disc that turns with a screw) only the face U leaves through.
constexpr double facingCosine = 0.5;

/// Whether x lies on the fluid side of every wall but `except`, at least `clearance` from each.
template <int D>
bool clearOfOtherWalls(const std::vector<WallSurface<D>>& walls, int except, const Vec<D>& x, double clearance) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
        if (static_cast<int>(w) == except) continue;
        const double s = walls[w].shape->signedDistance(x);
        // signedDistance < 0 inside the shape: the fluid side of a container; > 0 the fluid side of a solid.
        const double fluidSide = walls[w].fluidInside ? -s : s;
        if (walls[w].twoSided) {
            if (std::abs(s) < clearance) return false;
        } else if (fluidSide < clearance) {
            return false;
        }
    }
    return true;
}

} // namespace

template <int D>
OpenBoundaries<D>::OpenBoundaries(const Boundaries<D>& boundaries, const Cloud<D>& cloud,
                                  const PointCloudSpec<D>& geometry, const std::vector<SourceLocation>& selectedAt,
                                  const Communicator* comm) {
    const std::vector<std::string>& patches = cloud.wallPatches();
    const std::vector<WallSurface<D>>& walls = boundaries.walls();
    for (std::size_t p = 0; p < patches.size(); ++p) {
        const BoundaryCondition<D>& c = boundaries.condition(static_cast<std::int32_t>(p));
        const bool in = c.entryVelocity(0.0).has_value(), out = c.letsFluidOut();
        if (!in && !out) continue;
        Patch patch;
        patch.index = static_cast<std::int32_t>(p);
        patch.name = patches[p];
        patch.wall = boundaries.wallIndex(patch.index);
        if (patch.wall < 0)
            throw InputError(selectedAt[p], "type",
                             std::string("a wall of system/pointCloudDict named '") + patches[p] + "' for the " +
                                 c.type() + " patch",
                             "none of that name");
        const WallSurface<D>& wall = walls[static_cast<std::size_t>(patch.wall)];
        std::size_t points = 0, usable = 0, reachable = 0;
        double spacingSum = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (cloud.kinds()[i] != PointKind::wall || cloud.patch()[i] != patch.index) continue;
            ++points;
            const Vec<D>& x = cloud.positions()[i];
            const double dx = geometry.spacingRatio * geometry.spacing(x);
            spacingSum += dx;
            if (clearOfOtherWalls(walls, patch.wall, Vec<D>(x + dx * inwardNormal(wall, x)), 0.5 * dx)) ++usable;
            if (clearOfOtherWalls(walls, patch.wall, x, -dx)) ++reachable;
        }
        if (comm) { // every rank's points of the patch
            points = static_cast<std::size_t>(comm->sum(static_cast<std::int64_t>(points)));
            usable = static_cast<std::size_t>(comm->sum(static_cast<std::int64_t>(usable)));
            reachable = static_cast<std::size_t>(comm->sum(static_cast<std::int64_t>(reachable)));
            spacingSum = comm->sum(spacingSum);
        }
        if (points == 0)
            throw InputError(selectedAt[p], "type",
                             std::string("a patch with points for ") + c.type() + ": the cloud has no point on wall '" +
                                 patches[p] + "' (regenerate the cloud with pointCloudGenerate?)",
                             c.type());
        if (in) {
            if (usable == 0)
                throw InputError(selectedAt[p], "type",
                                 "an inflow patch that opens onto the fluid region: every point of wall '" + patches[p] +
                                     "' would add its fluid outside another wall or within half a spacing of one",
                                 "inflow");
            patch.spacing = spacingSum / static_cast<double>(points);
            inflows_.push_back(patch);
        } else {
            if (reachable == 0)
                Log::warning("outflow patch '" + patches[p] + "' (" + selectedAt[p].str() +
                             "): all its points lie outside another wall by more than a spacing; no fluid can reach it");
            outflows_.push_back(patch);
        }
    }
}

template <int D>
std::vector<std::size_t> OpenBoundaries<D>::outflowed(const Cloud<D>& cloud, const Boundaries<D>& boundaries,
                                                      double wallDistance) const {
    std::vector<std::size_t> gone;
    std::vector<char> taken(cloud.size(), 0);
    for (const Patch& patch : outflows_) {
        const WallSurface<D>& wall = boundaries.walls()[static_cast<std::size_t>(patch.wall)];
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!flowFields::isFluidKind(cloud.kinds()[i]) || taken[i]) continue;
            const Vec<D>& x = cloud.positions()[i];
            const double s = wall.shape->signedDistanceBound(x); // its sign is exact
            const bool beyond = (wall.fluidInside ? s : -s) > 0;
            if (beyond || (x - wall.shape->closestPoint(x)).norm() < wallDistance * cloud.h()[i]) {
                taken[i] = 1;
                gone.push_back(i);
            }
        }
    }
    return gone;
}

template <int D>
std::size_t OpenBoundaries<D>::addLayers(Cloud<D>& cloud, const Boundaries<D>& boundaries, const std::vector<char>& hidden,
                                         double t, double dt, const SpacingField<D>& spacing, double spacingRatio,
                                         std::vector<std::size_t>* from, const Communicator* comm, std::size_t owned) {
    const std::vector<WallSurface<D>>& walls = boundaries.walls();
    const std::size_t before = cloud.size();
    if (from) from->clear();
    for (Patch& patch : inflows_) {
        const WallSurface<D>& wall = walls[static_cast<std::size_t>(patch.wall)];
        const std::optional<Vec<D>> u = boundaries.condition(patch.index).entryVelocity(t - 0.5 * dt);
        // The points whose inward normal faces U inject (the face of an inlet disc on a body that the fluid
        // enters through, not its back or rim); when none does (U = 0, or the fluid flows back out), all of them,
        // so that the travel owed is kept.
        std::vector<std::size_t> points, facing;
        Vec<D> meanInward = Vec<D>::Zero(), meanFacing = Vec<D>::Zero(); // over the own points (all in the serial run)
        for (std::size_t i = 0; i < before; ++i) {
            if (cloud.kinds()[i] != PointKind::wall || cloud.patch()[i] != patch.index) continue;
            if (!hidden.empty() && hidden[i]) continue;
            const Vec<D> inward = inwardNormal(wall, cloud.positions()[i]);
            const bool own = !comm || i < owned;
            points.push_back(i);
            if (own) meanInward += inward;
            if (inward.dot(*u) > facingCosine * u->norm()) {
                facing.push_back(i);
                if (own) meanFacing += inward;
            }
        }
        bool anyFacing = !facing.empty();
        bool anyPoint = !points.empty();
        if (comm) { // the same travel on every rank, also one that holds none of the patch's points now
            anyFacing = comm->max(anyFacing ? 1 : 0) > 0;
            anyPoint = comm->max(anyPoint ? 1 : 0) > 0;
            for (int d = 0; d < D; ++d) meanInward[d] = comm->sum(meanInward[d]), meanFacing[d] = comm->sum(meanFacing[d]);
        }
        if (anyFacing) {
            points.swap(facing);
            meanInward = meanFacing;
        }
        if (!anyPoint || !(meanInward.norm() > 0)) continue;
        meanInward.normalize();
        patch.travel += dt * u->dot(meanInward);
        if (patch.travel < patch.spacing) continue;
        // The fluid points near the patch, so that no new point lands on one that lags behind its layer.
        std::vector<std::size_t> near;
        for (std::size_t i = 0; i < before; ++i)
            if (flowFields::isFluidKind(cloud.kinds()[i]) &&
                std::abs(wall.shape->signedDistanceBound(cloud.positions()[i])) < 3 * patch.spacing)
                near.push_back(i);
        // A fluid that flows back out through the inlet (U.n_in < 0) adds nothing; the travel owed is kept.
        while (patch.travel >= patch.spacing) {
            const double excess = patch.travel - patch.spacing;
            patch.travel = excess;
            for (std::size_t i : points) {
                const Vec<D> x = cloud.positions()[i];
                const double dx = spacingRatio * spacing(x);
                const Vec<D> inward = inwardNormal(wall, x);
                const Vec<D> y = x + (dx + excess) * inward;
                if (!clearOfOtherWalls(walls, patch.wall, y, 0.5 * dx)) continue;
                bool crowded = false;
                for (std::size_t j : near) crowded = crowded || (cloud.positions()[j] - y).squaredNorm() < crowding * crowding * dx * dx;
                if (crowded) {
                    ++crowded_;
                    continue;
                }
                near.push_back(cloud.size());
                cloud.add(y, PointKind::interior, Vec<D>::Zero(), spacing(y));
                if (from) from->push_back(i);
            }
        }
    }
    return cloud.size() - before;
}

template <int D>
std::vector<double> OpenBoundaries<D>::inflowVolumes(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                                     const Boundaries<D>& boundaries, double t, double dt) const {
    std::vector<double> volume(cloud.size(), 0.0);
    const std::vector<WallSurface<D>>& walls = boundaries.walls();
    for (const Patch& patch : inflows_) {
        const WallSurface<D>& wall = walls[static_cast<std::size_t>(patch.wall)];
        // A face of the opening: every corner within 0.01 h of the patch's surface, and each a point of the patch
        // or an edge point where another wall meets it (the floor's corner: its normal is a blend). A point of
        // another wall that lies flat on the same plane (the gate above an opening, normal along the patch's)
        // ends the opening: its faces are no part of it.
        const auto ofTheOpening = [&](const OpenFace<D>& f) {
            if (!f.onWall) return false;
            for (std::uint32_t v : f.vertices) {
                const Vec<D>& x = cloud.positions()[v];
                const bool own = cloud.kinds()[v] == PointKind::wall && cloud.patch()[v] == patch.index;
                if (std::abs(wall.shape->signedDistance(x)) > 0.01 * cloud.h()[v]) return false;
                if (!own && std::abs(cloud.normals()[v].dot(inwardNormal(wall, x))) >= 0.99) return false;
            }
            return true;
        };
        const std::vector<double> area =
            boundaryAreas<D>(cloud, complex, std::function<bool(const OpenFace<D>&)>(ofTheOpening));
        const Vec<D> u = *boundaries.condition(patch.index).entryVelocity(t - 0.5 * dt);
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (area[i] > 0) volume[i] += dt * area[i] * std::max(0.0, u.dot(inwardNormal(wall, cloud.positions()[i])));
    }
    return volume;
}

template <int D> std::map<std::string, double> OpenBoundaries<D>::state() const {
    std::map<std::string, double> s;
    for (const Patch& p : inflows_) s[p.name] = p.travel;
    return s;
}

template <int D> void OpenBoundaries<D>::restore(const Dictionary* travel) {
    if (travel == nullptr) return;
    for (Patch& p : inflows_)
        if (travel->has(p.name)) p.travel = travel->get<double>(p.name);
}

template Vec<2> inwardNormal<2>(const WallSurface<2>&, const Vec<2>&);
template Vec<3> inwardNormal<3>(const WallSurface<3>&, const Vec<3>&);
template class OpenBoundaries<2>;
template class OpenBoundaries<3>;

} // namespace conflux
