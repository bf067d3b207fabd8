// SPDX-License-Identifier: GPL-3.0-or-later
// pointCloudGenerate: the initial point cloud of a case.
//
//     pointCloudGenerate -case damBreak            # system/pointCloudDict -> 0/cloud.vtp, cloud.pvd
//     pointCloudGenerate -case damBreak -seed 3    # another random cloud of the same geometry
//     pointCloudGenerate -printDict pointCloudDict # the annotated dictionary reference
//
// Walls and free surface are discretised first, then the interior is filled by the advancing front;
// a quality report (points by kind, spacing, holes, neighbours per point) closes the run.
#include "cloud/CloudIO.hpp"
#include "cloud/CloudQuality.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Arguments.hpp"
#include "core/Case.hpp"
#include "core/Log.hpp"

#include <chrono>
#include <sstream>

using namespace conflux;

namespace {

template <int D>
int generate(const Case& theCase, const Dictionary& dict, const Arguments& args) {
    PointCloudSpec<D> spec = readPointCloudSpec<D>(dict);
    if (args.has("seed")) spec.seed = static_cast<std::uint64_t>(args.integer("seed"));

    const auto start = std::chrono::steady_clock::now();
    const Cloud<D> cloud = generatePointCloud(spec);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const auto file = theCase.timeDir(0) / "cloud.vtp";
    writeCloud(cloud, file, 0.0);
    writePvd(theCase.root());

    std::ostringstream os;
    os << "pointCloudGenerate: " << cloud.size() << " points in " << D << "D in " << seconds << " s ("
       << static_cast<long>(cloud.size() / std::max(seconds, 1e-9)) << " points/s), seed " << spec.seed << "\n";
    if (!spec.fluid)
        os << "No fluid region: only the walls' points (the fluid enters through injectors)\n";
    else if (!args.has("noReport"))
        os << assessCloud(cloud, *spec.fluid, spec.spacingRatio).table();
    os << "Wrote " << file.string() << " and " << (theCase.root() / "cloud.pvd").string();
    Log::info(os.str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    Arguments args("pointCloudGenerate", "Generate the initial point cloud <case>/0/cloud.vtp from system/pointCloudDict");
    args.option("seed", "N", "random seed of the advancing front (overrides the dictionary's seed)")
        .flag("noReport", "skip the quality report (its Delaunay triangulation costs about as much as the generation)")
        .printable(pointCloudDictKeys<2>())
        .printable(shapeSelector<2>())
        .printable(shapeSelector<3>())
        .printable(SpacingField<2>::keys());
    return runMain(args, argc, argv, [](const Arguments& a) {
        const Case theCase(a.casePath());
        const Dictionary dict = theCase.readSystem("pointCloudDict");
        const int dimension = dict.get<int>("dimension");
        if (dimension != 2 && dimension != 3)
            throw InputError(dict.whereOf("dimension"), "dimension", "2 or 3", std::to_string(dimension));
        return dimension == 2 ? generate<2>(theCase, dict, a) : generate<3>(theCase, dict, a);
    });
}
