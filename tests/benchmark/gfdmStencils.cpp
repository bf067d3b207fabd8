// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: per-point cost of the neighbour search (k-d tree build, supports query) and of the GFDM
// stencils (every operator of a point: ∂x, ∂y(, ∂z), Laplacian, and at wall points ∂n and the
// embedded-Neumann Laplacian), on generated unit-square / unit-cube clouds in the generator's Morton
// order, spacing 0.37 h (≈ 20 neighbours in 2D, ≈ 60-65 in 3D).
//
//     benchmarkGfdmStencils            # 2D: 1e4, 1e5, 1e6 points; 3D: 1e4, 1e5, 3e5
//     benchmarkGfdmStencils -quick     # 1e4 and 1e5 only
//     OMP_NUM_THREADS=1 benchmarkGfdmStencils     # per-core figures (default: every core)
// Each phase is timed 5 times (3 at the largest size); the table shows the fastest round, which is
// the least disturbed on a shared machine. Writes gfdmStencils.dat (columns in its # header) in the
// working directory. Targets (performance-notes B2/B3): stencils <= 1 µs/pt in 2D, <= 4 µs in 3D;
// neighbour search <= 0.5 µs in 2D, <= 1.5 µs in 3D at 1e6 points.
#include "BenchmarkSupport.hpp"

#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"
#include "gfdm/NeighbourSearch.hpp"
#include "gfdm/Stencils.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

using namespace conflux;

namespace {

using conflux::benchmark::loadAverage;
using conflux::benchmark::now;

template <class F> double fastest(int rounds, F&& f) {
    double best = 1e300;
    for (int r = 0; r < rounds; ++r) {
        const double t0 = now();
        f();
        best = std::min(best, now() - t0);
    }
    return best;
}

template <int D> void run(double target, std::FILE* dat) {
    // h for about `target` points (generator packing ≈ 0.8 in 2D, 0.7 in 3D).
    const double packing = D == 2 ? 0.80 : 0.70;
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones());
    spec.walls.push_back({"box", std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones()), true, {}});
    spec.spacing = SpacingField<D>(std::pow(packing / target, 1.0 / D) / spec.spacingRatio);
    const Cloud<D> cloud = generatePointCloud(spec);
    const double n = static_cast<double>(cloud.size());
    const int rounds = target > 5e5 || (D == 3 && target > 2e5) ? 3 : 5;

    NeighbourSearch<D> search(cloud.positions());
    NeighbourLists supports;
    const double build = fastest(rounds, [&] { search.rebuild(); });
    const double query = fastest(rounds, [&] { search.supports(cloud.h(), supports); });
    Stencils<D> stencils;
    const double stencil = fastest(rounds, [&] { stencils.compute(cloud, search, supports); });
    std::vector<double> phi(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
        phi[i] = cloud.positions()[i].squaredNorm();
    const double sweep = fastest(rounds, [&] {
        const auto g = stencils.gradient(phi);
        if (g.empty()) std::puts("");
    });
    const double neighbours = static_cast<double>(supports.entries()) / n;
    const StencilReport& r = stencils.report();
    std::printf("%3dD %9zu %7.1f %10.3f %10.3f %10.3f %10.3f %10.3f %8zu %8zu %8zu\n", D, cloud.size(), neighbours,
                1e6 * build / n, 1e6 * query / n, 1e6 * (build + query) / n, 1e6 * stencil / n, 1e6 * sweep / n,
                r.widened, r.qr, r.linear + r.isolated);
    std::fprintf(dat, "%d %zu %.3f %.6g %.6g %.6g %.6g %.6g %zu %zu %zu\n", D, cloud.size(), neighbours,
                 1e6 * build / n, 1e6 * query / n, 1e6 * (build + query) / n, 1e6 * stencil / n, 1e6 * sweep / n,
                 r.widened, r.qr, r.linear + r.isolated);
    std::fflush(stdout);
    std::fflush(dat);
}

} // namespace

int main(int argc, char** argv) {
    bool quick = false;
    for (int a = 1; a < argc; ++a) {
        if (std::strcmp(argv[a], "-quick") == 0)
            quick = true;
        else if (std::strcmp(argv[a], "-full") != 0) { // -full: what tests/benchmark/run may pass; the default
            std::fprintf(stderr, "usage: %s [-quick]\n", argv[0]);
            return 1;
        }
    }
    Log::setQuiet(true);
    std::FILE* dat = std::fopen("gfdmStencils.dat", "w");
    if (!dat) {
        std::perror("gfdmStencils.dat");
        return 1;
    }
    const char* threads = std::getenv("OMP_NUM_THREADS");
    const std::string threadText = threads ? threads : "all cores";
    std::fprintf(dat,
                 "# GFDM neighbour search and stencils, unit square/cube with walls, OMP_NUM_THREADS=%s, load %s\n",
                 threadText.c_str(), loadAverage().c_str());
    std::fprintf(dat, "# dimension points meanNeighbours buildUsPerPoint queryUsPerPoint searchUsPerPoint "
                      "stencilUsPerPoint gradientUsPerPoint widened qr linearOrIsolated\n");
    std::printf("GFDM neighbour search and stencils (µs per point, fastest round), OMP_NUM_THREADS=%s, load %s\n",
                threadText.c_str(), loadAverage().c_str());
    std::printf("%4s %9s %7s %10s %10s %10s %10s %10s %8s %8s %8s\n", "dim", "points", "nbrs", "kd build", "query",
                "search", "stencils", "gradient", "widened", "QR", "lin/iso");
    std::vector<double> sizes2{1e4, 1e5}, sizes3{1e4, 1e5};
    if (!quick) {
        sizes2.push_back(1e6);
        sizes3.push_back(3e5);
    }
    for (double n : sizes2)
        run<2>(n, dat);
    for (double n : sizes3)
        run<3>(n, dat);
    std::fprintf(dat, "# load at the end: %s\n", loadAverage().c_str());
    std::fclose(dat);
    std::printf("load at the end: %s\n", loadAverage().c_str());
    std::printf(
        "search = kd build + supports query; stencils = all operators of every point from given supports;\n"
        "gradient = one explicit gradient sweep. Targets: stencils <= 1 µs (2D), <= 4 µs (3D); search <= 0.5 µs\n"
        "(2D), <= 1.5 µs (3D) at 1e6 points.\n");
    return 0;
}
