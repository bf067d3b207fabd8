// SPDX-License-Identifier: GPL-3.0-or-later
// system/pointCloudDict: its declared keys, the specification read from it, and the estimate of the points it
// asks for (what pointCloudGenerate checks before generating; the generation itself is PointGenerator.cpp).
#include "cloud/PointGenerator.hpp"

#include <array>
#include <cmath>

namespace conflux {

template <int D>
double estimatedFluidPoints(const PointCloudSpec<D>& spec) {
    if (!spec.fluid) return 0;
    const AxisBox<D> b = spec.fluid->bounds();
    if (b.empty() || !b.finite()) return 0; // the generator says what is wrong with such a region
    constexpr int n = 48;
    const Vec<D> cell = (b.max - b.min) / n;
    const double cellVolume = cell.prod();
    double points = 0;
    std::array<int, D> k{};
    for (;;) {
        Vec<D> x;
        for (int d = 0; d < D; ++d) x[d] = b.min[d] + (k[d] + 0.5) * cell[d];
        if (spec.fluid->inside(x)) points += cellVolume / std::pow(spec.spacingRatio * spec.spacing(x), D);
        int d = 0;
        while (d < D && ++k[d] == n) k[d++] = 0;
        if (d == D) break;
    }
    return points;
}

template <int D>
const Keys& pointCloudDictKeys() {
    static const Keys wall = [] {
        Keys k("wall", "A wall surface: fluid-boundary points on its boundary become wall points, and with "
                       "wallPoints whole its dry boundary gets wall points too");
        k.word("name", "name of the wall patch (cloud.vtp field data wallPatches)").required();
        k.selected("shape", "the wall's shape", shapeSelector<D>()).required();
        k.word("fluidSide", "inside: the shape is a container holding the fluid; outside: a solid body in the fluid; "
                            "both: an open surface (a plate) with fluid on either side, a thin wall")
            .defaultValue("inside")
            .oneOf({"inside", "outside", "both"});
        k.word("wallPoints", "whole: wall points on the entire boundary of the shape (the dry parts too); "
                             "wetted: only where the fluid touches it")
            .defaultValue("whole")
            .oneOf({"whole", "wetted"});
        return k;
    }();
    static const Keys keys = [] {
        Keys k("pointCloudDict", "Initial point cloud of pointCloudGenerate (system/pointCloudDict)");
        k.integer("dimension", "space dimension of the case").required().min(2).max(3);
        k.dict("spacing", "the smoothing length h(x): a base value plus refinement zones", SpacingField<D>::keys())
            .required();
        k.scalar("spacingRatio", "point spacing / h (the paper's clouds: about 0.37-0.40)")
            .defaultValue("0.37")
            .min(0.1)
            .max(1.0);
        k.selected("fluid", "the region initially filled with fluid; absent: none, only the walls' points (the fluid "
                            "enters through injectors, constant/injectionProperties)",
                   shapeSelector<D>())
            .optional();
        k.dictList("walls", "wall surfaces; the rest of the fluid boundary is free surface", wall).defaultValue("()");
        k.integer("candidates", "candidates per expanded point of the advancing front (Slak-Kosec n)")
            .defaultValue("15")
            .min(6)
            .max(64);
        k.integer("seed", "random seed of the advancing front (pointCloudGenerate -seed overrides it)")
            .defaultValue("1")
            .min(0);
        k.scalar("maxPoints", "the most fluid points the spacing may ask for (estimated before generating)")
            .defaultValue("2e7")
            .min(1);
        return k;
    }();
    return keys;
}

template <int D>
PointCloudSpec<D> readPointCloudSpec(const Dictionary& dict) {
    const Dictionary d = pointCloudDictKeys<D>().check(dict, CheckContext{D});
    if (d.get<int>("dimension") != D)
        throw InputError(d.whereOf("dimension"), "dimension", std::to_string(D), std::to_string(d.get<int>("dimension")));
    PointCloudSpec<D> spec;
    spec.fluidWhere = d.has("fluid") ? d.whereOf("fluid") : d.where();
    if (d.has("fluid")) spec.fluid = makeShape<D>(d.subDict("fluid"));
    if (spec.fluid && spec.fluid->open())
        throw InputError(spec.fluidWhere, "fluid", "a closed region (an open surface has no inside)", spec.fluid->openReason());
    spec.spacing = SpacingField<D>::fromDict(d.subDict("spacing"));
    spec.spacingRatio = d.get<double>("spacingRatio");
    spec.candidates = d.get<int>("candidates");
    spec.seed = static_cast<std::uint64_t>(d.get<long>("seed"));
    spec.maxPoints = d.get<double>("maxPoints");
    spec.spacingWhere = d.whereOf("spacing");
    for (const Dictionary* w : d.dictList("walls")) {
        WallSurface<D> wall;
        wall.name = w->get<std::string>("name");
        for (const auto& other : spec.walls)
            if (other.name == wall.name)
                throw InputError(w->whereOf("name"), "name", "a wall name not used before", "'" + wall.name + "' again");
        wall.shape = makeShape<D>(w->subDict("shape"));
        wall.fluidInside = w->get<std::string>("fluidSide") == "inside";
        wall.twoSided = w->get<std::string>("fluidSide") == "both";
        if (wall.twoSided && !wall.shape->open())
            throw InputError(w->whereOf("fluidSide"), "fluidSide", "inside or outside for a closed shape (both is for an open surface, a plate)",
                             "both");
        if (wall.twoSided) wall.fluidInside = false;
        if (wall.shape->open() && !wall.twoSided)
            throw InputError(w->whereOf("fluidSide"), "fluidSide",
                             std::string("a closed surface for a wall with fluid ") + (wall.fluidInside ? "inside (a container)" : "outside (a solid body)"),
                             wall.shape->openReason());
        wall.points = w->get<std::string>("wallPoints") == "whole" ? WallPoints::whole : WallPoints::wetted;
        wall.where = w->where();
        // With no fluid nothing is wetted: such a wall would get no point, and the fluid that enters later would
        // find no wall there.
        if (!spec.fluid && wall.points == WallPoints::wetted)
            throw InputError(w->whereOf("wallPoints"), "wallPoints",
                             "whole: the case has no fluid region (the fluid enters through injectors), so no wall is wetted at the start",
                             "wetted");
        spec.walls.push_back(std::move(wall));
    }
    if (!spec.fluid && spec.walls.empty())
        throw InputError(d.where(), "fluid", "a fluid region, or walls for the fluid of injectors to enter between",
                         "neither");
    return spec;
}

template const Keys& pointCloudDictKeys<2>();
template const Keys& pointCloudDictKeys<3>();
template PointCloudSpec<2> readPointCloudSpec<2>(const Dictionary&);
template PointCloudSpec<3> readPointCloudSpec<3>(const Dictionary&);
template double estimatedFluidPoints<2>(const PointCloudSpec<2>&);
template double estimatedFluidPoints<3>(const PointCloudSpec<3>&);

} // namespace conflux
