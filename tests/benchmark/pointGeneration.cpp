// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: points generated per second by pointCloudGenerate's algorithm, 2D and 3D, against a
// baseline measured in the same run on the same points (a static k-d tree build plus one nearest-
// neighbour query per point), so the ratio survives a noisy, shared machine.
//
//     benchmarkPointGeneration            # 1e4 and 1e5 points in 2D and 3D
//     benchmarkPointGeneration -full      # also 1e6
// Writes pointGeneration.dat (columns below) in the working directory.
#include "BenchmarkSupport.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <nanoflann.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

using namespace conflux;
using conflux::benchmark::loadAverage;
using conflux::benchmark::now;

namespace {

template <int D> struct Adaptor {
    const std::vector<Vec<D>>& p;
    std::size_t kdtree_get_point_count() const { return p.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return p[i][k]; }
    template <class B> bool kdtree_get_bbox(B&) const { return false; }
};

template <int D> double baselineSeconds(const std::vector<Vec<D>>& points) {
    const double t0 = now();
    Adaptor<D> a{points};
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor<D>>, Adaptor<D>, D, std::uint32_t>
        tree(D, a, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    std::uint32_t idx[2];
    double d2[2], sum = 0;
    for (const auto& x : points) {
        tree.knnSearch(x.data(), 2, idx, d2);
        sum += d2[1];
    }
    const double t = now() - t0;
    if (sum < 0) std::puts(""); // keep the queries from being optimised away
    return t;
}

template <int D> void run(double target, std::FILE* dat) {
    // The unit square or cube, h chosen for about `target` points (packing ≈ 0.8 in 2D, 0.7 in 3D).
    const double packing = D == 2 ? 0.80 : 0.70;
    const double dx = std::pow(packing / target, 1.0 / D);
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones());
    spec.spacing = SpacingField<D>(dx / spec.spacingRatio);
    const double t0 = now();
    const Cloud<D> c = generatePointCloud(spec);
    const double seconds = now() - t0;
    const double base = baselineSeconds<D>(c.positions());
    const double n = static_cast<double>(c.size());
    std::printf("%4dD %10zu %12.3f %14.0f %14.3f %10.3f %8.1f\n", D, c.size(), seconds, n / seconds, 1e6 * seconds / n,
                1e6 * base / n, seconds / base);
    std::fprintf(dat, "%d %zu %.6g %.6g %.6g %.6g %.6g\n", D, c.size(), seconds, n / seconds, 1e6 * seconds / n,
                 1e6 * base / n, seconds / base);
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
    const bool full = argc > 1 && std::strcmp(argv[1], "-full") == 0;
    Log::setQuiet(true);
    std::FILE* dat = std::fopen("pointGeneration.dat", "w");
    if (!dat) {
        std::perror("pointGeneration.dat");
        return 1;
    }
    std::fprintf(dat, "# dimension points seconds pointsPerSecond usPerPoint baselineUsPerPoint ratioToBaseline\n");
    std::printf("Point generation (advancing front), unit square / cube, one core; load %s\n", loadAverage().c_str());
    std::printf("%5s %10s %12s %14s %14s %10s %8s\n", "dim", "points", "seconds", "points/s", "us/point", "base us/pt",
                "ratio");
    std::vector<double> sizes{1e4, 1e5};
    if (full) sizes.push_back(1e6);
    for (double n : sizes)
        run<2>(n, dat);
    for (double n : sizes)
        run<3>(n, dat);
    std::fclose(dat);
    std::printf("baseline: k-d tree build + one nearest-neighbour query per point, same points, same run\n");
    return 0;
}
