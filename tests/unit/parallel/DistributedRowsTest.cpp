// SPDX-License-Identifier: GPL-3.0-or-later
// The GFDM Poisson problem of a generated cloud, solved on one rank and on several: each rank computes the
// stencils of its own and halo points with the serial code, keeps its own rows (DistributedRows), and hypre
// solves the distributed system. The rows are the serial rows and the solution is the serial one.
#include "cloud/PointGenerator.hpp"
#include "geometry/Primitives.hpp"
#include "gfdm/NeighbourSearch.hpp"
#include "gfdm/StencilSettings.hpp"
#include "gfdm/Stencils.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "linearSolvers/StencilAssembly.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/Decomposition.hpp"
#include "parallel/DistributedRows.hpp"
#include "parallel/Halo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace conflux;

namespace {

struct Poisson {
    CsrMatrix A;
    std::vector<double> rhs;
};

// -Δu = 1 with u = 0 on top and ∂u/∂n = 0 on the other sides, over the points of `cloud`.
Poisson assemble(const Cloud<2>& cloud) {
    NeighbourSearch<2> search(cloud.positions());
    Stencils<2> stencils(readStencilSettings(Dictionary("gfdmSchemes")));
    stencils.compute(cloud, search, search.supports(cloud.h()));
    const std::size_t n = cloud.size();
    std::vector<Condition> bc(n, Condition::pde());
    for (std::size_t i = 0; i < n; ++i) {
        if (!isBoundary(cloud.kinds()[i]) && stencils.hasLaplacian(i)) continue;
        const bool top = cloud.positions()[i][1] > 1 - 1e-9;
        bc[i] = top || !stencils.hasLaplacian(i) ? Condition::dirichlet(0.0) : Condition::neumann(0.0);
    }
    Poisson p{CsrMatrix(static_cast<GlobalIndex>(n)), std::vector<double>(n)};
    const std::vector<double> f(n, 1.0);
    assembleScalarSystem(stencils, 0.0, -1.0, f, bc, p.A, p.rhs);
    return p;
}

Cloud<2> unitSquare() {
    PointCloudSpec<2> spec;
    spec.fluid = std::make_shared<Box<2>>(Vec<2>::Zero(), Vec<2>::Ones());
    spec.spacing = SpacingField<2>(0.08);
    return generatePointCloud(spec);
}

} // namespace

TEST(DistributedRows, TheGfdmPoissonProblemOnOwnAndHaloPointsIsTheSerialOneOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const Cloud<2> all = unitSquare();
    LinearSolverSettings settings;
    settings.tolerance = 1e-12;

    // The serial reference, on every rank alike; its solution below is solved on the same ranks with rank 0
    // holding every row (hypre's solvers live on the run's communicator).
    const Poisson serial = assemble(all);
    std::map<std::int64_t, std::size_t> serialRow;
    for (std::size_t i = 0; i < all.size(); ++i) serialRow[all.ids()[i]] = i;

    // The decomposed problem.
    Cloud<2> cloud = world.rank() == 0 ? all : emptyLike(all);
    DecompositionSettings s;
    s.subdomains = world.size();
    Decomposition<2> d(s, world);
    d.balance(cloud);
    const Halo<2> halo = Halo<2>::append(cloud, 3.0 * all.h()[0], world);
    const Poisson local = assemble(cloud);
    std::vector<std::size_t> pointOfRow(cloud.size());
    for (std::size_t k = 0; k < cloud.size(); ++k) pointOfRow[k] = k;
    const DistributedRows rows = numberRows(halo, pointOfRow, world);
    EXPECT_EQ(rows.globalRows(), static_cast<GlobalIndex>(all.size()));
    const CsrMatrix A = rows.ownedRows(local.A);
    A.validate();

    // Own rows against the serial rows of the same points: the same entries, column by column (by id).
    std::map<GlobalIndex, std::int64_t> idOfRow;
    for (std::size_t k = 0; k < cloud.size(); ++k)
        if (rows.globalRowOf(k) >= 0) idOfRow[rows.globalRowOf(k)] = cloud.ids()[k];
    double worst = 0;
    for (LocalIndex r = 0; r < A.rows(); ++r) {
        const std::int64_t id = cloud.ids()[static_cast<std::size_t>(r)]; // own points come first, in order
        const CsrMatrix::ConstRow mine = A.row(r);
        const CsrMatrix::ConstRow theirs = serial.A.row(static_cast<LocalIndex>(serialRow.at(id)));
        ASSERT_EQ(mine.columns.size(), theirs.columns.size()) << "id " << id;
        std::map<std::int64_t, double> byId;
        for (std::size_t j = 0; j < theirs.columns.size(); ++j) byId[all.ids()[static_cast<std::size_t>(theirs.columns[j])]] = theirs.values[j];
        for (std::size_t j = 0; j < mine.columns.size(); ++j) {
            ASSERT_TRUE(idOfRow.count(mine.columns[j]));
            const std::int64_t column = idOfRow.at(mine.columns[j]);
            ASSERT_TRUE(byId.count(column)) << "id " << id << " has column " << column << " the serial row has not";
            worst = std::max(worst, std::abs(mine.values[j] - byId[column]) / std::max(1.0, std::abs(byId[column])));
        }
    }
    // Measured: 0 on one rank (the same stencils), 7.1e-14 on 2 and 1.1e-13 on 4 (the supports' points in
    // another order: the least-squares solves round otherwise).
    EXPECT_LE(world.max(worst), 1e-11);

    // The solution: the serial problem solved on the same ranks (rank 0 holds every row) against the decomposed.
    std::vector<double> x(static_cast<std::size_t>(A.rows()), 0.0);
    LinearSolver solver(settings);
    solver.setMatrix(A);
    const std::vector<double> b = rows.ownedEntries(local.rhs);
    ASSERT_TRUE(solver.solve(b, x).converged);

    CsrMatrix whole(static_cast<GlobalIndex>(all.size()), 0, world.rank() == 0 ? static_cast<LocalIndex>(all.size()) : 0);
    whole.reset(static_cast<GlobalIndex>(all.size()), world.rank() == 0 ? 0 : static_cast<GlobalIndex>(all.size()),
                world.rank() == 0 ? static_cast<LocalIndex>(all.size()) : 0);
    if (world.rank() == 0)
        for (LocalIndex r = 0; r < serial.A.rows(); ++r) whole.appendRow(serial.A.row(r).columns, serial.A.row(r).values);
    std::vector<double> wholeB = world.rank() == 0 ? serial.rhs : std::vector<double>{};
    std::vector<double> wholeX(wholeB.size(), 0.0);
    LinearSolver reference(settings);
    reference.setMatrix(whole);
    ASSERT_TRUE(reference.solve(wholeB, wholeX).converged);
    // Rank 0 knows the serial solution; every rank compares its own points with it (broadcast through sums).
    std::vector<double> byId(all.size(), 0.0);
    if (world.rank() == 0)
        for (std::size_t i = 0; i < all.size(); ++i) byId[static_cast<std::size_t>(all.ids()[i])] = wholeX[i];
    double largest = 0, difference = 0;
    for (std::size_t i = 0; i < all.size(); ++i) byId[i] = world.sum(byId[i]);
    for (double v : byId) largest = std::max(largest, std::abs(v));
    for (LocalIndex r = 0; r < A.rows(); ++r)
        difference = std::max(difference, std::abs(x[static_cast<std::size_t>(r)] -
                                                   byId[static_cast<std::size_t>(cloud.ids()[static_cast<std::size_t>(r)])]));
    EXPECT_GT(largest, 0.1); // -Δu = 1 over a unit depth: u(bottom) = 1/2
    // Measured: 0 on one rank, 8.0e-14 and 6.7e-14 of max |u| on 2 and 4 (solver tolerance 1e-12).
    EXPECT_LE(world.max(difference), 1e-10 * largest);
}
