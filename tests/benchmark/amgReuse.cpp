// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: how well an AMG hierarchy preconditions the GFDM Poisson matrix of a cloud whose points changed
// since it was built, through LinearSolver's row keys (the residual of a point goes to its old row, new
// points get Jacobi), against a fresh hierarchy of the new matrix; the measurement behind maxNewRowShare.
// Cloud and problem as benchmarkGfdmPoisson (2D unit square, Dirichlet on top, embedded Neumann elsewhere,
// GMRES + BoomerAMG to 1e-8, zero initial guess). A share s of the interior points is either
//   replaced  removed, and as many new points (new ids) put 0.3 spacings from where they were, or
//   removed   removed only (the hierarchy keeps rows that no current point has).
// The other points do not move, so the columns isolate the row-set change (motion: performance-notes B6).
//   its        GMRES iterations with the old hierarchy (mapped) / a fresh one (negative: not converged)
//   solve      the mapped solve, ns per unknown;  fresh  setup + solve of the fresh one, ns per unknown
//
//     benchmarkAmgReuse             # N ≈ 2e4
//     benchmarkAmgReuse 1e5         # another size
// Writes amgReuse.dat (a `#` header, one row per case) in the working directory.
#include "BenchmarkSupport.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"
#include "gfdm/Stencils.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "linearSolvers/StencilAssembly.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace conflux;
using conflux::benchmark::loadAverage;

namespace {

struct System {
    CsrMatrix matrix;
    std::vector<double> rhs;
    std::vector<RowKey> keys;
};

// The Poisson system of the cloud, rows keyed by point id and kind of row (as ActiveSystem keys them).
System assemble(const Cloud<2>& cloud) {
    const std::size_t n = cloud.size();
    NeighbourSearch<2> search(cloud.positions());
    Stencils<2> stencils;
    stencils.setFallbackWarnings(false);
    stencils.compute(cloud, search);
    std::vector<Condition> bc(n, Condition::pde());
    std::vector<double> f(n, 1.0);
    System s{CsrMatrix(static_cast<GlobalIndex>(n)), std::vector<double>(n), std::vector<RowKey>(n)};
    for (std::size_t i = 0; i < n; ++i) {
        if (isBoundary(cloud.kinds()[i]) || !stencils.hasLaplacian(i)) {
            const bool top = cloud.positions()[i][1] > 1 - 1e-9;
            bc[i] = top || !stencils.hasLaplacian(i) ? Condition::dirichlet(0.0) : Condition::neumann(0.0);
        }
        s.keys[i] = static_cast<RowKey>(cloud.ids()[i]) * 4 + static_cast<RowKey>(bc[i].type);
    }
    assembleScalarSystem(stencils, 0.0, -1.0, f, bc, s.matrix, s.rhs);
    return s;
}

// The cloud with a share of its interior points removed and, if `replace`, new points near where they were.
Cloud<2> changed(const Cloud<2>& original, double share, bool replace, double spacing, std::mt19937& random) {
    Cloud<2> cloud = original;
    std::uniform_real_distribution<double> uniform(0, 1);
    std::vector<bool> remove(cloud.size(), false);
    std::vector<Vec<2>> added;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::interior || uniform(random) >= share) continue;
        remove[i] = true;
        const double angle = 2 * std::numbers::pi * uniform(random);
        const Vec<2> x = cloud.positions()[i] + 0.3 * spacing * Vec<2>(std::cos(angle), std::sin(angle));
        if (replace && x.minCoeff() > 0 && x.maxCoeff() < 1) added.push_back(x);
    }
    const double h = cloud.h()[0];
    cloud.remove(remove);
    for (const Vec<2>& x : added)
        cloud.add(x, PointKind::interior, Vec<2>::Zero(), h);
    return cloud;
}

struct Solve {
    int iterations = 0;          // negative: did not converge within maxIter
    double setup = 0, solve = 0; // seconds
};

Solve solve(LinearSolver& solver, const System& s) {
    solver.setMatrix(s.matrix, s.keys);
    std::vector<double> x(s.rhs.size(), 0.0);
    const SolveResult r = solver.trySolve(s.rhs, x);
    return {r.converged ? r.iterations : -r.iterations, solver.lastTimings().setup, solver.lastTimings().solve};
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    const double target = argc > 1 ? std::atof(argv[1]) : 2e4;
    Log::setQuiet(true);
    std::FILE* dat = std::fopen("amgReuse.dat", "w");
    if (!dat) {
        std::perror("amgReuse.dat");
        return 1;
    }
    PointCloudSpec<2> spec;
    spec.fluid = std::make_shared<Box<2>>(Vec<2>::Zero(), Vec<2>::Ones());
    spec.spacing = SpacingField<2>(std::sqrt(0.885 / target) / spec.spacingRatio);
    const Cloud<2> cloud = generatePointCloud(spec);
    const double spacing = spec.spacing(Vec<2>::Zero()) * spec.spacingRatio;
    const System original = assemble(cloud);

    LinearSolverSettings reuse;
    reuse.reuseSetup = 1000000; // keep the first hierarchy throughout
    reuse.maxNewRowShare = 1;
    LinearSolver stale(reuse);
    const Solve first = solve(stale, original);

    std::printf("AMG hierarchy of a changed cloud (GFDM Poisson 2D, N = %zu, fresh: %d its), one core; load %s\n",
                cloud.size(), first.iterations, loadAverage().c_str());
    std::printf("%-9s %7s %8s %8s %9s %9s %9s %9s\n", "change", "share", "newRows", "gone", "its", "freshIts",
                "solveNs", "freshNs");
    std::fprintf(dat,
                 "# change share newRowShare vanishedShare iterations freshIterations solveNs freshSetupSolveNs\n");
    std::mt19937 random(1);
    for (const bool replace : {true, false}) {
        for (const double share : {0.0, 0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.4}) {
            const Cloud<2> now = changed(cloud, share, replace, spacing, random);
            const System s = assemble(now);
            const Solve mapped = solve(stale, s);
            const double newShare = stale.newRowShare();
            const double gone = 1 - double(s.matrix.rows()) * (1 - newShare) / double(original.matrix.rows());
            LinearSolver freshSolver(LinearSolverSettings{});
            const Solve fresh = solve(freshSolver, s);
            const double k = 1e9 / double(s.matrix.rows());
            const char* change = replace ? "replaced" : "removed";
            std::printf("%-9s %7.3f %8.4f %8.4f %9d %9d %9.0f %9.0f\n", change, share, newShare, gone,
                        mapped.iterations, fresh.iterations, mapped.solve * k, (fresh.setup + fresh.solve) * k);
            std::fprintf(dat, "%s %.3f %.5f %.5f %d %d %.6g %.6g\n", change, share, newShare, gone, mapped.iterations,
                         fresh.iterations, mapped.solve * k, (fresh.setup + fresh.solve) * k);
            std::fflush(stdout);
        }
    }
    std::fclose(dat);
    std::printf("(the old hierarchy is never rebuilt here: reuseSetup and maxNewRowShare are out of play)\n");
    return 0;
}
