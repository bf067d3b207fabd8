// SPDX-License-Identifier: GPL-3.0-or-later
// RestLevel: the tank from pointCloudDict and constant/g; the median free-surface height.
#include "RestLevel.hpp"

#include "parallel/PointExchange.hpp"

#include "cloud/PointGenerator.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace conflux {

template <int D> Tank<D> readTank(const Case& theCase, const Vec<D>& g) {
    Tank<D> tank;
    int axis = -1;
    for (int k = 0; k < D; ++k)
        if (std::abs(g[k]) > 1e-12 * g.norm()) axis = axis < 0 ? k : D; // D: more than one component
    if (axis < 0 || axis >= D) {
        const Dictionary gDict = theCase.readConstant("g");
        std::ostringstream got;
        got << "(" << g.transpose() << ")";
        throw InputError(gDict.whereOf("value"), "value",
                         "gravity along a coordinate axis (-restHeight measures the level along it)", got.str());
    }
    tank.axis = axis;
    tank.up = g[axis] < 0 ? 1.0 : -1.0;

    const Dictionary dict = theCase.readSystem("pointCloudDict");
    const PointCloudSpec<D> spec = readPointCloudSpec<D>(dict);
    tank.box = AxisBox<D>::everything();
    bool any = false;
    for (const WallSurface<D>& wall : spec.walls)
        if (wall.fluidInside) {
            tank.box = tank.box.intersect(wall.shape->bounds());
            any = true;
        }
    if (!any || !tank.box.finite() || tank.box.empty())
        throw InputError(dict.whereOf("walls"), "walls",
                         "a bounded container wall (fluidSide inside): -restHeight needs the tank's floor and width");
    tank.width = 1;
    for (int k = 0; k < D; ++k)
        if (k != axis) tank.width *= tank.box.max[k] - tank.box.min[k];
    return tank;
}

template <int D>
RestLevelResult restLevel(const Cloud<D>& cloud, std::size_t owned, const FluidComplex<D>& complex, const Tank<D>& tank,
                          const Communicator& world) {
    Vec<D> up = Vec<D>::Zero();
    up[tank.axis] = tank.up;
    std::vector<double> heights;
    for (std::size_t i = 0; i < owned; ++i) {
        if (!complex.isFluid(i) || !complex.isFreeSurface(i) || complex.isIsolated(i)) continue;
        if (complex.surfaceNormal(i).dot(up) < 0.5) continue; // cos 60°: the top of the pool, not its sides
        heights.push_back(tank.up * cloud.positions()[i][tank.axis]);
    }
    if (world.size() > 1) heights = gatherValues(heights, world);
    if (heights.empty())
        throw RuntimeError("-restHeight: no free surface faces up (no fluid, or all of it in the air)");
    std::sort(heights.begin(), heights.end());
    auto quantile = [&](double q) { // linear interpolation between order statistics
        const double r = q * static_cast<double>(heights.size() - 1);
        const std::size_t k = static_cast<std::size_t>(r);
        const double f = r - static_cast<double>(k);
        return k + 1 < heights.size() ? (1 - f) * heights[k] + f * heights[k + 1] : heights[k];
    };
    return {quantile(0.5) - tank.floor(), quantile(0.75) - quantile(0.25), heights.size()};
}

template Tank<2> readTank<2>(const Case&, const Vec<2>&);
template Tank<3> readTank<3>(const Case&, const Vec<3>&);
template RestLevelResult restLevel<2>(const Cloud<2>&, std::size_t, const FluidComplex<2>&, const Tank<2>&,
                                      const Communicator&);
template RestLevelResult restLevel<3>(const Cloud<3>&, std::size_t, const FluidComplex<3>&, const Tank<3>&,
                                      const Communicator&);

} // namespace conflux
