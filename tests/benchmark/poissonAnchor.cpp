// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: the Poisson anchor the GFDM pressure solve is compared with. Finite-difference Poisson
// (2D 5-point, 3D 7-point, homogeneous Dirichlet, interior unknowns) solved by LinearSolver with
// GMRES + BoomerAMG to ‖b − A x‖/‖b‖ = 1e-8, the settings of performance-notes B4. Per unknown it
// times each phase of a pressure solve:
//   fill      writing the rows into a CsrMatrix that already has the capacity (every time step)
//   fill0     the same into a new CsrMatrix (first step: allocation and page faults included)
//   assemble  LinearSolver::setMatrix, copying a new pattern into hypre (preallocated IJ assembly)
//   update    the same pattern again with new values: written in place into hypre's ParCSR arrays
//   setup     the BoomerAMG setup (and the GMRES set-up)
//   solve     GMRES iterations from x = 0, including the true-residual check
//
//     benchmarkPoissonAnchor            # 2D N = 1e4, 1e5, 1e6; 3D N = 1e4, 1e5, 3e5
//     benchmarkPoissonAnchor -quick     # the two smallest of each
// Each phase is the minimum over 3 rounds (2 for N > 1e5). Writes poissonAnchor.dat (a `#`
// header, then one row per case) in the working directory. Serial (one rank); the machine's load
// average is printed before and after, since the machine is shared.
#include "BenchmarkSupport.hpp"
#include "GridPoisson.hpp"
#include "core/Log.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "linearSolvers/MpiSession.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

using namespace conflux;
using conflux::benchmark::loadAverage;
using conflux::benchmark::now;

namespace {

struct Phases {
    double fill = 1e300, fill0 = 1e300, assemble = 1e300, update = 1e300, setup = 1e300, solve = 1e300;
    int iterations = 0;
    double residual = 0;
};

Phases run(int dim, int n, int rounds) {
    const GlobalIndex N = dim == 2 ? GlobalIndex(n) * n : GlobalIndex(n) * n * n;
    LinearSolverSettings settings; // GMRES(30) + BoomerAMG: HMIS, ext+i, PMaxElmts 4, l1-hybrid SGS, θ 0.25
    settings.tolerance = 1e-8;
    settings.relaxation = AmgRelaxation::l1HybridSymmetricGaussSeidel; // the anchor's (no longer the default)
    std::vector<LocalIndex> sizes;
    std::vector<double> b(static_cast<std::size_t>(N)), x(b.size());
    for (std::size_t i = 0; i < b.size(); ++i)
        b[i] = 1.0 + 0.5 * std::sin(0.001 * double(i));
    Phases best;
    for (int round = 0; round < rounds; ++round) {
        double t = now();
        CsrMatrix A(N);
        fillGridPoisson(A, dim, n, sizes);
        best.fill0 = std::min(best.fill0, now() - t);
        t = now();
        fillGridPoisson(A, dim, n, sizes);
        best.fill = std::min(best.fill, now() - t);

        LinearSolver solver(settings);
        solver.setMatrix(A);
        best.assemble = std::min(best.assemble, solver.lastTimings().assembly);
        best.setup = std::min(best.setup, solver.lastTimings().setup);
        std::fill(x.begin(), x.end(), 0.0);
        const SolveResult r = solver.solve(b, x);
        best.solve = std::min(best.solve, solver.lastTimings().solve);
        best.iterations = r.iterations;
        best.residual = r.finalRelativeResidual;

        for (double& v : A.values())
            v *= 1.5; // new values, same pattern
        solver.setMatrix(A);
        if (solver.valueUpdates() != 1) throw RuntimeError("poissonAnchor: the value update path was not taken");
        best.update = std::min(best.update, solver.lastTimings().assembly);
    }
    return best;
}

} // namespace

int main(int argc, char** argv) {
    try {
        MpiSession mpi(argc, argv);
        Log::setQuiet(true);
        bool quick = false;
        for (int i = 1; i < argc; ++i) {
            if (std::strcmp(argv[i], "-quick") == 0)
                quick = true;
            else if (std::strcmp(argv[i], "-full") != 0) { // -full (tests/benchmark/run): every size, the default
                std::fprintf(stderr, "usage: %s [-quick]\n", argv[0]);
                return 1;
            }
        }
        if (mpi.world().size() != 1) Log::warning("poissonAnchor times one rank; the other ranks idle");
        struct Case {
            int dim;
            double target;
        };
        std::vector<Case> cases{{2, 1e4}, {2, 1e5}, {2, 1e6}, {3, 1e4}, {3, 1e5}, {3, 3e5}};
        if (quick) cases = {{2, 1e4}, {2, 1e5}, {3, 1e4}, {3, 1e5}};

        std::FILE* dat = std::fopen("poissonAnchor.dat", "w");
        if (!dat) throw RuntimeError("poissonAnchor: cannot write poissonAnchor.dat");
        std::fprintf(dat, "# Poisson anchor: GMRES(30) + BoomerAMG (HMIS, extendedI, l1HybridSymmetricGaussSeidel, "
                          "theta 0.25, PMaxElmts 4), tolerance 1e-8, 1 rank\n");
        std::fprintf(dat, "# dimension unknowns nnzPerRow fillNs fill0Ns assembleNs updateNs setupNs solveNs "
                          "iterations relativeResidual   (ns per unknown)\n");
        std::printf("load average before: %s\n", loadAverage().c_str());
        std::printf("GMRES(30) + BoomerAMG to 1e-8, ns per unknown (min of 3 rounds; 2 above 1e5)\n");
        std::printf("%3s %9s %6s %7s %7s %9s %7s %8s %8s %4s %9s\n", "dim", "N", "nnz/r", "fill", "fill0", "assemble",
                    "update", "setup", "solve", "its", "residual");
        for (const Case& c : cases) {
            const int n = static_cast<int>(std::lround(std::pow(c.target, 1.0 / c.dim)));
            const double N = c.dim == 2 ? double(n) * n : double(n) * n * n;
            const double nnz = N * (2 * c.dim + 1) - 2.0 * c.dim * std::pow(n, c.dim - 1);
            const Phases p = run(c.dim, n, N > 1.5e5 ? 2 : 3);
            const double s = 1e9 / N;
            std::printf("%3d %9.0f %6.2f %7.1f %7.1f %9.1f %7.1f %8.1f %8.1f %4d %9.2e\n", c.dim, N, nnz / N,
                        s * p.fill, s * p.fill0, s * p.assemble, s * p.update, s * p.setup, s * p.solve, p.iterations,
                        p.residual);
            std::fprintf(dat, "%d %.0f %.4f %.4g %.4g %.4g %.4g %.4g %.4g %d %.3e\n", c.dim, N, nnz / N, s * p.fill,
                         s * p.fill0, s * p.assemble, s * p.update, s * p.setup, s * p.solve, p.iterations, p.residual);
            std::fflush(stdout);
        }
        std::fclose(dat);
        std::printf("load average after: %s\nwrote poissonAnchor.dat\n", loadAverage().c_str());
        return 0;
    } catch (const std::exception& e) {
        Log::fatal(e.what());
        return 1;
    }
}
