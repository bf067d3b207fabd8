// SPDX-License-Identifier: GPL-3.0-or-later
// setCloudFields: initial fields of the cloud, as OpenFOAM's setFields — run between pointCloudGenerate and
// the solver.
//
//     pointCloudGenerate -case jet
//     setCloudFields -case jet                    # system/setFieldsDict -> 0/cloud.vtp, rewritten in place
//     setCloudFields -printDict setFieldsDict     # the annotated dictionary reference
//
// Default values first, then the regions in order (InitialFields.hpp); each field set is logged with the
// number of points each region set. The solver starts from the velocity it finds (projected onto the
// divergence-free fields its walls allow, FlowSolver) and computes the start's pressure from it.
#include "cloud/CloudIO.hpp"
#include "cloud/InitialFields.hpp"
#include "core/Arguments.hpp"
#include "core/Case.hpp"
#include "core/Log.hpp"

#include <sstream>

using namespace conflux;

namespace {

template <int D>
int setFields(const Case& theCase, const std::filesystem::path& file) {
    Cloud<D> cloud = readCloud<D>(file);
    const double time = readCloudTime(file);
    const Dictionary dict = theCase.readSystem("setFieldsDict");
    const InitialFields<D> fields = readInitialFields<D>(dict, cloud);
    const std::vector<std::size_t> counts = fields.apply(cloud);

    std::ostringstream os;
    os << "setCloudFields: " << file.string() << " (" << cloud.size() << " points, "
       << cloud.size() - cloud.count(PointKind::wall) << " of them fluid)\n";
    for (const FieldAssignment& a : fields.defaults)
        os << "    default " << a.field << " on every fluid point\n";
    for (std::size_t r = 0; r < fields.regions.size(); ++r) {
        os << "    region " << r + 1 << " (" << fields.regions[r].where.str() << "): " << counts[r] << " points:";
        for (const FieldAssignment& a : fields.regions[r].values) os << " " << a.field;
        os << "\n";
    }
    writeCloud(cloud, file, time);
    os << "Wrote " << file.string();
    Log::info(os.str());
    auto sets = [&](const std::string& name) {
        for (const FieldAssignment& a : fields.defaults)
            if (a.field == name) return true;
        for (const auto& region : fields.regions)
            for (const FieldAssignment& a : region.values)
                if (a.field == name) return true;
        return false;
    };
    if (sets("pressure"))
        Log::warning("pressure is set, but meshfreeFoam computes the pressure at the start from the velocity and "
                     "gravity (an incompressible flow's pressure is not a state of its own): the values set here are "
                     "what ParaView shows of 0/cloud.vtp, not what the run starts from");
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    Arguments args("setCloudFields", "Set initial fields of <case>/0/cloud.vtp from system/setFieldsDict (as setFields)");
    args.printable(setFieldsDictKeys<2>());
    return runMain(args, argc, argv, [](const Arguments& a) {
        const Case theCase(a.casePath());
        const auto file = theCase.timeDir(0) / "cloud.vtp";
        if (!std::filesystem::exists(file))
            throw InputError::syntax({file.string(), 0}, "no initial cloud: run pointCloudGenerate on the case first");
        return readCloudDimension(file) == 2 ? setFields<2>(theCase, file) : setFields<3>(theCase, file);
    });
}
