// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: FluidComplex::build (Delaunay triangulation, admissible complex, open faces, fans,
// flags, normals; METHOD.md §6.2) in ns per point, 2D and 3D, on water in a tank (walls on the bottom
// and the sides, free surface on top), against the bare CGAL Delaunay triangulation of the same
// points timed in the same run — the part no implementation can avoid.
//
//     benchmarkFluidComplex            # 2e4 and 1e5 points in 2D and 3D
//     benchmarkFluidComplex -full      # also 1e6
// Writes fluidComplex.dat (columns below) in the working directory.
#include "cloud/FluidComplex.hpp"
#include "BenchmarkSupport.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

using namespace conflux;
using conflux::benchmark::loadAverage;
using conflux::benchmark::now;

namespace {

template <int D> Cloud<D> tank(double target) {
    const double packing = D == 2 ? 0.80 : 0.70;
    const double depth = 0.7;
    const double dx = std::pow(packing * depth / target, 1.0 / D);
    Vec<D> top = Vec<D>::Ones();
    top[D - 1] = depth;
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), top);
    spec.spacing = SpacingField<D>(dx / spec.spacingRatio);
    Cloud<D> c = generatePointCloud(spec);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<D>& x = c.positions()[i];
        bool wall = x[D - 1] < 1e-12;
        for (int k = 0; k < D - 1; ++k)
            wall = wall || x[k] < 1e-12 || x[k] > 1 - 1e-12;
        if (wall) c.kinds()[i] = PointKind::wall;
    }
    return c;
}

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using Vb3 = CGAL::Triangulation_vertex_base_with_info_3<std::uint32_t, Kernel>;

/// Seconds for the bare CGAL Delaunay triangulation of all the points (with the index as info).
double baselineSeconds(const Cloud<2>& c) {
    const double t0 = now();
    std::vector<std::pair<Kernel::Point_2, std::uint32_t>> p;
    p.reserve(c.size());
    for (std::size_t i = 0; i < c.size(); ++i)
        p.emplace_back(Kernel::Point_2(c.positions()[i].x(), c.positions()[i].y()), static_cast<std::uint32_t>(i));
    CGAL::Delaunay_triangulation_2<Kernel, CGAL::Triangulation_data_structure_2<Vb2>> tri(p.begin(), p.end());
    const double t = now() - t0;
    if (tri.number_of_faces() == 0) std::puts("");
    return t;
}

double baselineSeconds(const Cloud<3>& c) {
    const double t0 = now();
    std::vector<std::pair<Kernel::Point_3, std::uint32_t>> p;
    p.reserve(c.size());
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<3>& x = c.positions()[i];
        p.emplace_back(Kernel::Point_3(x.x(), x.y(), x.z()), static_cast<std::uint32_t>(i));
    }
    CGAL::Delaunay_triangulation_3<Kernel, CGAL::Triangulation_data_structure_3<Vb3>> tri(p.begin(), p.end());
    const double t = now() - t0;
    if (tri.number_of_cells() == 0) std::puts("");
    return t;
}

template <int D> void run(double target, std::FILE* dat) {
    const Cloud<D> c = tank<D>(target);
    FluidComplex<D> complex;
    complex.build(c, 0.75); // warm-up: first-touch of the complex's arrays
    double best = 1e30;
    for (int r = 0; r < 3; ++r) {
        const double t0 = now();
        complex.build(c, 0.75);
        best = std::min(best, now() - t0);
    }
    double base = 1e30;
    for (int r = 0; r < 3; ++r)
        base = std::min(base, baselineSeconds(c));
    const double n = static_cast<double>(c.size());
    std::printf("%4dD %10zu %12.0f %12.0f %8.2f %12zu %12zu %10.4f\n", D, c.size(), 1e9 * best / n, 1e9 * base / n,
                best / base, complex.simplices().size(), complex.openFaces().size(), complex.volume());
    std::fprintf(dat, "%d %zu %.6g %.6g %.6g %.6g %zu %zu\n", D, c.size(), best, 1e9 * best / n, 1e9 * base / n,
                 best / base, complex.simplices().size(), complex.openFaces().size());
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv) {
    const bool full = argc > 1 && std::strcmp(argv[1], "-full") == 0;
    Log::setQuiet(true);
    std::FILE* dat = std::fopen("fluidComplex.dat", "w");
    if (!dat) {
        std::perror("fluidComplex.dat");
        return 1;
    }
    std::fprintf(dat, "# dimension points seconds nsPerPoint baselineNsPerPoint ratioToBaseline simplices openFaces\n");
    std::printf("FluidComplex::build, water in a tank, alphaFS 0.75, best of 3, one core; load %s\n",
                loadAverage().c_str());
    std::printf("%5s %10s %12s %12s %8s %12s %12s %10s\n", "dim", "points", "ns/point", "base ns/pt", "ratio",
                "simplices", "open faces", "volume");
    std::vector<double> sizes{2e4, 1e5};
    if (full) sizes.push_back(1e6);
    for (double n : sizes)
        run<2>(n, dat);
    for (double n : sizes)
        run<3>(n, dat);
    std::fclose(dat);
    std::printf("baseline: the bare CGAL Delaunay triangulation of the same points, same run\n");
    return 0;
}
