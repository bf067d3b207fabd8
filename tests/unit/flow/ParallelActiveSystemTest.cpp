// SPDX-License-Identifier: GPL-3.0-or-later
// ActiveSystem on a decomposed cloud (issue 27): each rank triangulates, classifies and computes the stencils of
// its own and halo points with the serial code and solves with its own rows; the pressures of the dam break's
// column at rest and its projection are the serial ones to the solver's tolerance, on any number of ranks.
#include "FlowTestSupport.hpp"

#include "flow/ActiveSystem.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/Decomposition.hpp"

#include <map>

namespace conflux::test {
namespace {

const std::string columnCloud = "dimension 2; spacing { h 0.01; } spacingRatio 0.37; seed 1;\n"
                                "fluid { type box; min (0 0); max (0.05715 0.1143); }\n"
                                "walls ( { name tank; shape { type box; min (0 0); max (0.28575 0.2286); } "
                                "fluidSide inside; wallPoints whole; } );\n";
const std::string tolerances = "walls { tank { type slip; } }\npressure { solver gmres; preconditioner boomerAMG; "
                               "tolerance 1e-12; }\nvelocity { solver bicgstab; tolerance 1e-12; }\n";

struct Pressures {
    std::map<std::int64_t, double> hydrostatic, dynamic; ///< by id, of the own rows
    double largest = 0;
};

// The column at rest with the velocity v = (y, -x) (not divergence free: the projection has work): its
// hydrostatic pressure and its projection's dynamic pressure, over the own rows of `cloud` (halo: its halo, or
// null for the whole cloud on one rank).
Pressures solve(Cloud<2>& cloud, const Halo<2>* halo, const TestCase& c, std::size_t* directSolves = nullptr) {
    const FlowSettings<2> settings = readFlowSettings<2>(Case(c.path()), cloud.wallPatches());
    const PointCloudSpec<2> spec = readPointCloudSpec<2>(Dictionary::readFile(c.path() / "system/pointCloudDict"));
    const Boundaries<2> boundaries(settings.wallConditions, settings.wallConditionsAt, cloud.wallPatches(), spec.walls,
                                   Bodies<2>(), 0.0);
    auto& v = cloud.vectorField("velocity");
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] != PointKind::wall) v[i] = Vec<2>(cloud.positions()[i][1], -cloud.positions()[i][0]);
    cloud.scalarField("pressure");
    cloud.scalarField("dynamicPressure");
    FluidComplex<2> complex;
    complex.build(cloud, settings.alphaFS, settings.closingAlphaFS);
    classifyFreeSurface(cloud, complex);
    ActiveSystem<2> active(readStencilSettings(Dictionary::readFile(c.path() / "system/gfdmSchemes")), settings.pressure,
                           settings.velocity);
    active.distribute(halo, Communicator::world());
    active.gather(cloud, complex, {}, boundaries);
    EXPECT_TRUE(active.computeStencils().empty());
    EXPECT_TRUE(active.solveHydrostatic(settings.rho, settings.g).converged);
    std::vector<Vec<2>> predicted;
    EXPECT_TRUE(active.solveViscous(v, 1e-3, settings.rho, 1e-3, settings.g, predicted).converged);
    const std::vector<double> noDivergence(cloud.size(), 0.0);
    EXPECT_TRUE(active.solveProjection(predicted, 1e-3, settings.rho, 0.0, noDivergence).converged);
    if (directSolves) *directSolves = active.directSolves;
    Pressures p;
    for (std::size_t k = 0; k < active.toFull.size(); ++k) {
        if (!active.ownsRow(k)) continue;
        p.hydrostatic[cloud.ids()[active.toFull[k]]] = active.pHyd[k];
        p.dynamic[cloud.ids()[active.toFull[k]]] = active.pDyn[k];
        p.largest = std::max(p.largest, std::abs(active.pHyd[k]) + std::abs(active.pDyn[k]));
    }
    return p;
}

} // namespace

namespace {

// The serial run's and the decomposed run's pressures (pressure solver settings `pressure`), the largest
// difference of an own row's relative to the largest pressure; the LU solves of each (directSolves).
double decomposedAgainstSerial(const std::string& pressure, std::size_t& serialDirect, std::size_t& decomposedDirect) {
    const Communicator world = Communicator::world();
    TestCase c(columnCloud, control(0.1, 0.1), pressure);
    const Cloud<2> all = readCloud<2>(c.path() / "0" / "cloud.vtp");
    // The serial reference: the whole cloud on every rank, each solving it alone is not possible (hypre's solvers
    // live on the run's communicator), so rank 0 holds it all and the others none.
    Cloud<2> whole = world.rank() == 0 ? all : emptyLike(all);
    Halo<2> none = Halo<2>::append(whole, 0.0, world); // the ranks but 0 have no points: no halo anywhere
    const Pressures serial = solve(whole, world.size() > 1 ? &none : nullptr, c, &serialDirect);

    Cloud<2> cloud = world.rank() == 0 ? all : emptyLike(all);
    DecompositionSettings s;
    s.subdomains = world.size();
    Decomposition<2>(s, world).balance(cloud);
    const Halo<2> halo = Halo<2>::append(cloud, 8 * 0.01, world);
    const Pressures decomposed = solve(cloud, &halo, c, &decomposedDirect);

    // Every own row's pressures against the serial ones of the same point (rank 0 has them; the sums share them).
    std::vector<double> hyd(all.size(), 0.0), dyn(all.size(), 0.0);
    for (const auto& [id, value] : serial.hydrostatic) hyd[static_cast<std::size_t>(id)] = value;
    for (const auto& [id, value] : serial.dynamic) dyn[static_cast<std::size_t>(id)] = value;
    for (std::size_t i = 0; i < all.size(); ++i) hyd[i] = world.sum(hyd[i]), dyn[i] = world.sum(dyn[i]);
    const double scale = world.max(serial.largest);
    double worst = 0;
    std::int64_t rows = 0;
    for (const auto& [id, value] : decomposed.hydrostatic) {
        worst = std::max(worst, std::abs(value - hyd[static_cast<std::size_t>(id)]));
        worst = std::max(worst, std::abs(decomposed.dynamic.at(id) - dyn[static_cast<std::size_t>(id)]));
        ++rows;
    }
    // The decomposed rows are the serial rows, each on one rank.
    EXPECT_EQ(world.sum(rows), world.sum(static_cast<std::int64_t>(serial.hydrostatic.size())));
    EXPECT_GT(scale, 500.0); // rho g H = 1121 Pa at the floor
    return world.max(worst) / scale;
}

} // namespace

TEST(ParallelActiveSystem, TheDecomposedSystemsSolveToTheSerialPressuresOnAnyNumberOfRanks) {
    std::size_t serialDirect = 0, decomposedDirect = 0;
    const double worst = decomposedAgainstSerial(tolerances, serialDirect, decomposedDirect);
    // Measured: 0 on one rank, 8.7e-13 and 4.6e-13 of the largest pressure on 2 and 4 (the GMRES iterates of
    // another distribution, tolerance 1e-12); with a halo of 2 h the same, of 1 h 1.7e-4 (the complex and the
    // stencils of the own points reach further than that).
    EXPECT_LE(worst, 1e-10);
    EXPECT_EQ(decomposedDirect, 0u);
}

// The last resort when the Krylov solver fails (here: two iterations allowed): the serial run's sparse LU, and in a
// decomposed run the same LU of the whole system gathered on rank 0 (ActiveSystem::gatheredDirectSolve), whose
// pressures are the serial ones to round-off.
TEST(ParallelActiveSystem, ASystemTheKrylovSolverFailsOnIsSolvedByTheGatheredLuOnAnyNumberOfRanks) {
    const std::string failing = "walls { tank { type slip; } }\npressure { solver gmres; preconditioner boomerAMG; "
                                "tolerance 1e-12; maxIter 2; }\nvelocity { solver bicgstab; tolerance 1e-12; }\n";
    std::size_t serialDirect = 0, decomposedDirect = 0;
    const double worst = decomposedAgainstSerial(failing, serialDirect, decomposedDirect);
    if (Communicator::world().rank() == 0)
        std::printf("gathered LU on %d ranks: the serial pressures to %.1e of the largest\n", Communicator::world().size(), worst);
    // Measured: 0 on one rank, 2.0e-11 and 1.5e-11 of the largest pressure on 2 and 4 (the assembled rows of another
    // distribution differ by round-off, which the LU of the hydrostatic system carries into the projection). Bound 1e-10.
    EXPECT_LE(worst, 1e-10);
    EXPECT_EQ(serialDirect, 2u); // the hydrostatic system and the projection
    EXPECT_EQ(decomposedDirect, 2u);
}

} // namespace conflux::test
