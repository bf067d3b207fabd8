// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: the cost per point of a GFDM pressure solve, phase by phase, against the anchor measured in
// the same run: hypre on the 5-point (2D) / 7-point (3D) Poisson matrix of about the same size, with the
// same solver (GMRES + BoomerAMG, ‖b − A x‖/‖b‖ = 1e-8). Problem: −Δu = −f on the unit square / cube
// cloud of pointCloudGenerate's algorithm, Dirichlet on the top, embedded Neumann elsewhere.
//   neighbours  k-d tree build and the supports S_i        stencils  every operator of every point
//   fill        the CsrMatrix rows from the stencils         assemble  LinearSolver::setMatrix (to hypre)
//   setup       BoomerAMG setup                              solve     GMRES iterations
// ratio = (setup + solve) per unknown of the GFDM matrix / the same of the anchor.
//
//     benchmarkGfdmPoisson                    # 2D N ≈ 1e4, 1e5, 1e6; 3D N ≈ 1e4, 1e5, 3e5
//     benchmarkGfdmPoisson -quick             # the two smallest of each
//     benchmarkGfdmPoisson -weightCoeff 4     # c_W of the stencils (default: the library's, 10)
// A solve that does not reach 1e-8 in 300 iterations is reported with its iteration count marked "*".
// With c_W = 4 (the solver tutorials') the 3D matrices are hard for BoomerAMG: 60 iterations at 1e4 points
// (7 with c_W = 10), not converged at 1e5; strongThreshold 0.5-0.9, PMaxElmts 0 and BiCGSTAB do not change that.
// Writes gfdmPoisson.dat (a `#` header, one row per case) in the working directory.
#include "BenchmarkSupport.hpp"
#include "GridPoisson.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"
#include "gfdm/Stencils.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "linearSolvers/StencilAssembly.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace conflux;
using conflux::benchmark::loadAverage;
using conflux::benchmark::now;

namespace {

struct Anchor {
    double setup = 0, solve = 0;
    int iterations = 0;
};

// Not inlined: GCC 12 reports a false -Wfree-nonheap-object on its vectors when it is.
[[gnu::noinline]] Anchor anchor(int dim, std::size_t unknowns) {
    const int n = static_cast<int>(std::lround(std::pow(static_cast<double>(unknowns), 1.0 / dim)));
    const GlobalIndex N = dim == 2 ? GlobalIndex(n) * n : GlobalIndex(n) * n * n;
    CsrMatrix A(N);
    std::vector<LocalIndex> sizes;
    fillGridPoisson(A, dim, n, sizes);
    const auto size = static_cast<std::size_t>(N);
    std::vector<double> b(size);
    std::vector<double> x(size, 0.0);
    for (std::size_t i = 0; i < size; ++i)
        b[i] = 1.0 + 0.5 * std::sin(0.001 * double(i));
    LinearSolver solver(LinearSolverSettings{});
    solver.setMatrix(A);
    const SolveResult r = solver.solve(b, x);
    return {solver.lastTimings().setup / N, solver.lastTimings().solve / N, r.iterations};
}

template <int D> void run(double target, double strongThreshold, const StencilSettings& stencilSettings, std::FILE* dat) {
    const double packing = D == 2 ? 0.885 : 0.9;
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones());
    spec.spacing = SpacingField<D>(std::pow(packing / target, 1.0 / D) / spec.spacingRatio);
    const Cloud<D> cloud = generatePointCloud(spec);
    const std::size_t n = cloud.size();

    double t = now();
    NeighbourSearch<D> search(cloud.positions());
    const NeighbourLists supports = search.supports(cloud.h());
    const double neighbours = now() - t;
    t = now();
    Stencils<D> stencils(stencilSettings);
    stencils.compute(cloud, search, supports);
    const double stencilTime = now() - t;

    std::vector<Condition> bc(n, Condition::pde());
    std::vector<double> f(n, 1.0), rhs(n), x(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (!isBoundary(cloud.kinds()[i]) && stencils.hasLaplacian(i)) continue;
        const bool top = cloud.positions()[i][D - 1] > 1 - 1e-9;
        bc[i] = top || !stencils.hasLaplacian(i) ? Condition::dirichlet(0.0) : Condition::neumann(0.0);
    }
    CsrMatrix A(static_cast<GlobalIndex>(n));
    assembleScalarSystem(stencils, 0.0, -1.0, f, bc, A, rhs); // first fill: allocation
    t = now();
    assembleScalarSystem(stencils, 0.0, -1.0, f, bc, A, rhs);
    const double fill = now() - t;
    LinearSolverSettings settings;
    settings.strongThreshold = strongThreshold;
    LinearSolver solver(settings);
    solver.setMatrix(A);
    const SolveResult r = solver.trySolve(rhs, x);
    const SolverTimings timings = solver.lastTimings();
    const Anchor a = anchor(D, n);

    const double k = 1e9 / static_cast<double>(n);
    const double ratio = (timings.setup + timings.solve) * k / ((a.setup + a.solve) * 1e9);
    const double nnz = static_cast<double>(A.nonzeros()) / n;
    std::printf("%2dD %4.2f %8zu %6.1f %9.0f %9.0f %7.0f %8.0f %8.0f %8.0f %3d%s | %8.0f %8.0f %4d | %5.2f\n", D,
                strongThreshold, n, nnz, neighbours * k, stencilTime * k, fill * k, timings.assembly * k,
                timings.setup * k, timings.solve * k, r.iterations, r.converged ? " " : "*", a.setup * 1e9,
                a.solve * 1e9, a.iterations, ratio);
    std::fprintf(dat, "%d %.2f %zu %.3g %.6g %.6g %.6g %.6g %.6g %.6g %d %d %.6g %.6g %d %.4g %.3g\n", D, strongThreshold,
                 n, nnz, neighbours * k, stencilTime * k, fill * k, timings.assembly * k, timings.setup * k,
                 timings.solve * k, r.iterations, r.converged ? 1 : 0, a.setup * 1e9, a.solve * 1e9, a.iterations, ratio,
                 stencilSettings.weightCoeff);
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    bool quick = false;
    StencilSettings stencilSettings;
    for (int a = 1; a < argc; ++a) {
        const std::string arg = argv[a];
        if (arg == "-quick" || arg == "-full") { // -full: what tests/benchmark/run may pass
            quick = arg == "-quick";
            continue;
        }
        if (arg == "-weightCoeff" && a + 1 < argc) {
            char* end = nullptr;
            const double c = std::strtod(argv[a + 1], &end);
            if (end != argv[a + 1] && *end == 0 && c > 0) {
                stencilSettings.weightCoeff = c;
                ++a;
                continue;
            }
        }
        std::fprintf(stderr, "benchmarkGfdmPoisson: unknown or incomplete argument '%s' (expected -quick, -full or "
                             "-weightCoeff C with C > 0)\n", argv[a]);
        return 1;
    }
    Log::setQuiet(true);
    std::FILE* dat = std::fopen("gfdmPoisson.dat", "w");
    if (!dat) {
        std::perror("gfdmPoisson.dat");
        return 1;
    }
    std::fprintf(dat, "# dimension strongThreshold points nnzPerRow neighboursNs stencilsNs fillNs assembleNs setupNs "
                      "solveNs iterations converged "
                      "anchorSetupNs anchorSolveNs anchorIterations ratio weightCoeff\n");
    std::printf("GFDM Poisson (mixed Dirichlet / embedded Neumann), c_W %g, ns per point, one core; load %s\n",
                stencilSettings.weightCoeff, loadAverage().c_str());
    std::printf("%3s %4s %8s %6s %9s %9s %7s %8s %8s %8s %4s | %8s %8s %4s | %5s\n", "dim", "thr", "N", "nnz/r",
                "neighbrs", "stencils", "fill", "assemble", "setup", "solve", "its", "anchorSu", "anchorSo", "its",
                "ratio");
    const double sizes2[] = {1e4, 1e5, 1e6}, sizes3[] = {1e4, 1e5, 3e5};
    const int count = quick ? 2 : 3;
    // 3D also with the strength threshold 0.5, which performance-notes B4 found halves the setup.
    for (int k = 0; k < count; ++k)
        run<2>(sizes2[k], 0.25, stencilSettings, dat);
    for (int k = 0; k < count; ++k)
        run<3>(sizes3[k], 0.25, stencilSettings, dat);
    for (int k = 0; k < count; ++k)
        run<3>(sizes3[k], 0.5, stencilSettings, dat);
    std::fclose(dat);
    std::printf("anchor: hypre on the 5-/7-point Poisson matrix of the same size, same run; load now %s\n",
                loadAverage().c_str());
    return 0;
}
