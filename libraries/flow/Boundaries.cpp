// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/Boundaries.hpp"

#include "geometry/PlacedShape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conflux {

template <int D>
Boundaries<D>::Boundaries(std::vector<std::shared_ptr<const BoundaryCondition<D>>> conditions,
                          const std::vector<SourceLocation>& selectedAt, const std::vector<std::string>& patches,
                          const std::vector<WallSurface<D>>& walls, Bodies<D> bodies, double time)
    : conditions_(std::move(conditions)), walls0_(walls), bodies_(std::move(bodies)) {
    CONFLUX_ASSERT(conditions_.size() == patches.size() && selectedAt.size() == patches.size());
    wallBody_.resize(walls0_.size());
    for (std::size_t w = 0; w < walls0_.size(); ++w)
        wallBody_[w] = bodies_.bodyOfWall(w);
    patchWall_.assign(patches.size(), -1);
    patchBody_.assign(patches.size(), -1);
    for (std::size_t p = 0; p < patches.size(); ++p) {
        for (std::size_t w = 0; w < walls0_.size(); ++w)
            if (walls0_[w].name == patches[p]) patchWall_[p] = static_cast<int>(w);
        if (patchWall_[p] >= 0) patchBody_[p] = wallBody_[static_cast<std::size_t>(patchWall_[p])];
        if (patchBody_[p] < 0) continue;
        moving_ = true;
        if (!conditions_[p]->allowsMotion())
            throw InputError(selectedAt[p], "type",
                             std::string("a condition for a moving wall (movingWall: v = the wall's velocity, or "
                                         "slip): ") +
                                 conditions_[p]->type() + " holds v = 0, and wall '" + patches[p] +
                                 "' moves with body '" + bodyOf(static_cast<std::int32_t>(p)) + "' (constant/geometry)",
                             conditions_[p]->type());
        // Its points ride with it: only points on the whole of its surface keep it covered wherever it goes.
        const WallSurface<D>& wall = walls0_[static_cast<std::size_t>(patchWall_[p])];
        if (wall.points != WallPoints::whole)
            throw InputError(wall.where, "wallPoints",
                             "wallPoints whole for wall '" + wall.name + "', which moves with body '" +
                                 bodyOf(static_cast<std::int32_t>(p)) +
                                 "' (constant/geometry): points only where the water is at t = 0 leave the rest of "
                                 "it open as it moves",
                             "wetted");
    }
    outflowWall_.assign(walls0_.size(), 0);
    for (std::size_t p = 0; p < patches.size(); ++p)
        if (patchWall_[p] >= 0 && conditions_[p]->letsFluidOut()) outflowWall_[static_cast<std::size_t>(patchWall_[p])] = 1;
    openWall_ = outflowWall_;
    for (std::size_t p = 0; p < patches.size(); ++p)
        if (patchWall_[p] >= 0 && conditions_[p]->entryVelocity(0.0)) openWall_[static_cast<std::size_t>(patchWall_[p])] = 1;
    placeAt(time);
}

template <int D> std::string Boundaries<D>::bodyOf(std::int32_t patch) const {
    const int b = patchBody_.at(static_cast<std::size_t>(patch));
    return b < 0 ? std::string() : bodies_.body(static_cast<std::size_t>(b)).name;
}

template <int D> const RigidState<D>* Boundaries<D>::placement(const std::string& body) const {
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        if (bodies_.body(b).name == body) return &states_[b];
    return nullptr;
}

template <int D> std::vector<std::string> Boundaries<D>::bodyNames() const {
    std::vector<std::string> names;
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        names.push_back(bodies_.body(b).name);
    return names;
}

template <int D> void Boundaries<D>::placeAt(double t) {
    time_ = t;
    states_ = bodies_.states(t);
    placed_ = walls0_;
    for (std::size_t w = 0; w < placed_.size(); ++w)
        if (wallBody_[w] >= 0)
            placed_[w].shape =
                std::make_shared<PlacedShape<D>>(walls0_[w].shape, states_[static_cast<std::size_t>(wallBody_[w])]);
    closed_.clear();
    for (std::size_t w = 0; w < placed_.size(); ++w)
        if (!outflowWall_[w]) closed_.push_back(placed_[w]);
}

template <int D> void Boundaries<D>::moveWalls(Cloud<D>& cloud, double t) {
    if (!moving_) {
        time_ = t;
        return;
    }
    const std::vector<RigidState<D>> from = states_;
    placeAt(t);
    previous_ = from;
    std::vector<RigidStep<D>> steps(from.size());
    for (std::size_t b = 0; b < from.size(); ++b)
        steps[b] = stepBetween(from[b], states_[b]);
    auto& x = cloud.positions();
    auto& n = cloud.normals();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::wall) continue;
        const std::int32_t p = cloud.patch()[i];
        if (p < 0 || static_cast<std::size_t>(p) >= patchBody_.size() || patchBody_[static_cast<std::size_t>(p)] < 0)
            continue;
        const RigidStep<D>& step = steps[static_cast<std::size_t>(patchBody_[static_cast<std::size_t>(p)])];
        x[i] = step.apply(x[i]);
        n[i] = step.turn(n[i]);
    }
}

template <int D> WallCrossing<D> Boundaries<D>::thinWalls() const {
    std::vector<std::shared_ptr<const Shape<D>>> thin;
    for (const WallSurface<D>& w : placed_)
        if (w.twoSided) thin.push_back(w.shape);
    return WallCrossing<D>(thin);
}

template <int D>
std::size_t Boundaries<D>::keepBehindThinWalls(Cloud<D>& cloud, const std::vector<Vec<D>>& before, double wallDistance) const {
    if (before.size() != cloud.size()) return 0; // no move since the cloud changed (the start of a run)
    std::size_t moved = 0;
    auto& x = cloud.positions();
    for (std::size_t w = 0; w < walls0_.size(); ++w) {
        if (!walls0_[w].twoSided) continue;
        // In the wall's own frame (its placement at t = 0), where a moving wall stands still.
        const int b = wallBody_[w];
        const RigidState<D> now = b >= 0 ? states_[static_cast<std::size_t>(b)] : RigidState<D>{};
        const RigidState<D> was = b >= 0 && previous_.size() == states_.size() ? previous_[static_cast<std::size_t>(b)] : now;
        const Shape<D>& wall = *walls0_[w].shape;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (cloud.kinds()[i] == PointKind::wall) continue; // the fluid's points (inflow and outflow ones too)
            const double offset = 0.5 * wallDistance * cloud.h()[i];
            const Vec<D> from = was.origin(before[i]);
            Vec<D> to = now.origin(x[i]);
            const double d = wall.signedDistanceBound(to); // at most the distance: an open surface has no inside
            if (d >= offset && d > (to - from).norm()) continue; // too far from the wall to have crossed it
            bool changed = false;
            if (wall.separates(from, to)) {
                to = from;
                changed = true;
            }
            const Vec<D> c = wall.closestPoint(to);
            const double gap = (to - c).norm();
            if (gap < offset) {
                // Away from the wall's nearest point: along the normal off a face, radially off its rim (a point
                // under a plate's lower edge is not put onto the floor it stands on).
                Vec<D> away = to - c;
                if (gap < 1e-9 * offset) {
                    const Vec<D> m = wall.normal(c);
                    away = (from - c).dot(m) < 0 ? Vec<D>(-m) : m;
                }
                to = c + offset * away.normalized();
                changed = true;
            }
            if (!changed) continue;
            x[i] = now.place(to);
            ++moved;
        }
    }
    return moved;
}

template <int D> Vec<D> Boundaries<D>::wallVelocity(std::int32_t patch, const Vec<D>& x) const {
    if (patch < 0 || static_cast<std::size_t>(patch) >= patchBody_.size()) return Vec<D>::Zero();
    const int b = patchBody_[static_cast<std::size_t>(patch)];
    return b < 0 ? Vec<D>::Zero() : states_[static_cast<std::size_t>(b)].velocity(x);
}

template <int D> Vec<D> Boundaries<D>::wallAcceleration(std::int32_t patch, const Vec<D>& x) const {
    if (patch < 0 || static_cast<std::size_t>(patch) >= patchBody_.size()) return Vec<D>::Zero();
    const int b = patchBody_[static_cast<std::size_t>(patch)];
    return b < 0 ? Vec<D>::Zero() : states_[static_cast<std::size_t>(b)].acceleration(x);
}

template <int D> WallMotion<D> Boundaries<D>::wallMotion(std::int32_t patch, const Vec<D>& x, const Vec<D>& n) const {
    WallMotion<D> m;
    if (patch < 0 || static_cast<std::size_t>(patch) >= patchBody_.size()) return m;
    const int wall = patchWall_[static_cast<std::size_t>(patch)];
    if (wall >= 0) {
        const WallSurface<D>& w = placed_[static_cast<std::size_t>(wall)];
        // Out of a solid body's fluid side the normal and its derivative are the shape's negated: the sign
        // cancels in the product.
        const Mat<D> shapeCurvature = w.shape->curvature(x);
        if (!shapeCurvature.isZero(0)) m.curvature = n.dot(w.shape->normal(x)) * shapeCurvature;
    }
    const int b = patchBody_[static_cast<std::size_t>(patch)];
    if (b < 0) return m;
    const RigidState<D>& s = states_[static_cast<std::size_t>(b)];
    m.velocity = s.velocity(x);
    m.acceleration = s.acceleration(x);
    m.spin = s.spin();
    const auto turns = [](const RigidState<D>& state) { return !(state.dR.isZero(0) && state.ddR.isZero(0)); };
    if (!turns(s)) {
        m.frameAcceleration = m.acceleration;
    } else {
        const int parent = bodies_.body(static_cast<std::size_t>(b)).parent;
        if (parent >= 0 && !turns(states_[static_cast<std::size_t>(parent)]))
            m.frameAcceleration = states_[static_cast<std::size_t>(parent)].acceleration(x);
    }
    return m;
}

template <int D> double Boundaries<D>::wallTimeScale(const Cloud<D>& cloud) const {
    double scale = std::numeric_limits<double>::infinity();
    if (!moving_) return scale;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::wall) continue;
        const double speed = wallVelocity(cloud.patch()[i], cloud.positions()[i]).norm();
        if (speed > 0) scale = std::min(scale, cloud.h()[i] / speed);
    }
    return scale;
}

template <int D>
std::size_t Boundaries<D>::hiddenWallPoints(const Cloud<D>& cloud, double distance, std::vector<char>& hidden) const {
    hidden.clear();
    const bool anyOpen = std::find(openWall_.begin(), openWall_.end(), 1) != openWall_.end();
    if (!moving_ && !anyOpen) return 0;
    hidden.assign(cloud.size(), 0);
    std::size_t count = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::wall) continue;
        const std::int32_t p = cloud.patch()[i];
        if (p < 0 || static_cast<std::size_t>(p) >= patchWall_.size()) continue;
        const int own = patchWall_[static_cast<std::size_t>(p)];
        const int body = patchBody_[static_cast<std::size_t>(p)];
        const Vec<D>& x = cloud.positions()[i];
        const double reach = distance * cloud.h()[i];
        for (std::size_t w = 0; w < placed_.size() && !hidden[i]; ++w) {
            if (static_cast<int>(w) == own) continue;
            const WallSurface<D>& wall = placed_[w];
            const double s = wall.shape->signedDistanceBound(x); // exact sign, at most the distance
            const double fluidSide = wall.fluidInside ? -s : s; // > 0 on the fluid side
            // Where the fluid region ends at an inflow or outflow, the other walls' points beyond it (the floor
            // behind an inlet, an outlet's points below the floor) are outside the fluid: the complex could wet
            // them through the corner. Corner points, on both surfaces, stay.
            const bool open = own >= 0 && (openWall_[w] || openWall_[static_cast<std::size_t>(own)]) && !wall.twoSided;
            if (open && fluidSide < -0.01 * cloud.h()[i]) {
                hidden[i] = 1;
                ++count;
                continue;
            }
            if (!moving_ || wallBody_[w] == body) continue; // no motion relative to its own wall
            if (fluidSide >= reach) continue;
            // A CSG shape's distance is only a lower bound: measure the closest point on the fluid side.
            if (fluidSide > 0 && (x - wall.shape->closestPoint(x)).norm() >= reach) continue;
            hidden[i] = 1;
            ++count;
        }
    }
    return count;
}

template class Boundaries<2>;
template class Boundaries<3>;

} // namespace conflux
