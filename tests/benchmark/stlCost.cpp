// SPDX-License-Identifier: GPL-3.0-or-later
// Benchmark: what an STL surface costs against the analytic shape it approximates, a sphere of radius
// 0.1 m tessellated as a UV sphere of 100488 triangles (at least 1e5), all measured in the same run:
//   1. loading it: readStl alone, and TriangulatedSurface (reading, welding, checks, features, AABB trees);
//   2. the queries the solver makes every step for each point and each wall of a moving body: the shape
//      placed by PlacedShape at a rotated and translated RigidState, then signedDistance, closestPoint and
//      normal, in µs per point, on 1e5 random points of the sphere's bounding box grown by 20% ("box")
//      and on 1e5 random points within 0.1 r of the sphere ("shell", where the solver asks for closest
//      points and normals); and the STL's signedDistance by the distance of the points from the centre;
//   3. point generation in a half-full spherical tank (fluid = container ∩ {z < 0}, wall = the container,
//      fluidSide inside, wallPoints whole), the container analytic or the STL: points per second.
// Times are CPU seconds of the process (see cpuNow). Ratios STL / analytic survive a noisy, shared
// machine; for comparisons across machines there are two baselines on the same query points: a plain
// loop computing |x - c| (arithmetic and memory only), and a nearest-vertex query of a nanoflann k-d tree
// over the STL's vertices (a tree search, the kind of work an AABB tree query does).
// Checked (exit code 1 when not): the STL's signed distances agree with the analytic ones within the
// tessellation error (a bound from the triangles, independent of CGAL); closest points and normals agree
// loosely away from the centre (near it the nearest boundary point is ill-defined); both clouds have
// about as many points.
//
//     benchmarkStlCost            # about 1e4 points generated (about 1 min on one core)
//     benchmarkStlCost -full      # also about 1e5 points generated (some 5 min more)
// Writes stlCost.dat (columns below) in the working directory.
#include "BenchmarkSupport.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/PlacedShape.hpp"
#include "geometry/Primitives.hpp"
#include "geometry/StlFile.hpp"
#include "geometry/TriangulatedSurface.hpp"

#include <Eigen/Geometry>
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iterator>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <unistd.h>

using namespace conflux;
using conflux::benchmark::loadAverage;
using conflux::benchmark::now;
namespace fs = std::filesystem;

namespace {

constexpr double radius = 0.1;
constexpr std::size_t queryPoints = 100000;
const double none = std::numeric_limits<double>::quiet_NaN(); ///< a ratio that does not apply

/// Keeps the compiler from dropping query loops whose results are otherwise unused.
volatile double sink = 0;

/// CPU seconds of this process (single-threaded here). The figures are timed by it rather than by the wall
/// clock (benchmark::now): on a shared machine the wall clock also counts the time other jobs hold the core,
/// half as much again at load 4 on two cores, and with it two queries of equal cost timed 40 % apart.
double cpuNow() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// A UV sphere about the origin: `bands` bands of latitude and 2 * bands sectors of longitude, vertices on
/// the sphere, outward oriented, 4 bands (bands - 1) triangles (fans at the poles, two triangles a quad
/// elsewhere). An odd number of bands puts no ring of vertices on the equator, where the free surface of
/// the tank is: the generator then sees a generic crossing, not triangle edges lying in its plane.
StlFile uvSphereStl(double r, int bands) {
    const int sectors = 2 * bands;
    // One formula for every use of a vertex, so that all give the same numbers (readStl welds equal ones).
    auto vertex = [&](int ring, int sector) -> Vec<3> {
        if (ring == 0) return {0, 0, r};
        if (ring == bands) return {0, 0, -r};
        const double theta = std::numbers::pi * ring / bands, phi = 2 * std::numbers::pi * (sector % sectors) / sectors;
        return {r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta)};
    };
    StlFile s;
    s.regions.push_back("sphere");
    auto add = [&](const Vec<3>& a, const Vec<3>& b, const Vec<3>& c) {
        s.triangles.push_back({a, b, c});
        s.region.push_back(0);
    };
    for (int i = 0; i < bands; ++i)
        for (int j = 0; j < sectors; ++j) {
            // The quad a (upper left), b (lower left), c (lower right), d (upper right) seen from outside:
            // a b c and a c d run counter-clockwise there. At the poles a = d or b = c: one triangle.
            const Vec<3> a = vertex(i, j), b = vertex(i + 1, j), c = vertex(i + 1, j + 1), d = vertex(i, j + 1);
            if (i > 0) add(a, c, d);
            if (i < bands - 1) add(a, b, c);
        }
    return s;
}

/// A bound on the distance between the sphere (centre 0, radius r) and a tessellation of it, as read
/// (single precision): the deepest face plane below the sphere plus the largest radial error of a vertex.
/// Both surfaces are star-shaped about the centre, so along every ray they are at most this far apart.
double tessellationError(const StlFile& stl, double r) {
    double plane = 0, vertex = 0;
    for (const auto& t : stl.triangles) {
        const Vec<3> n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
        plane = std::max(plane, r - std::abs(n.dot(t[0])));
        for (const auto& v : t)
            vertex = std::max(vertex, std::abs(v.norm() - r));
    }
    return plane + vertex;
}

/// n points uniformly distributed in the cube centre ± halfWidth, those where keep(x) holds.
template <class Keep>
std::vector<Vec<3>> randomPoints(std::size_t n, const Vec<3>& centre, double halfWidth, std::uint64_t seed,
                                 Keep&& keep) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-halfWidth, halfWidth);
    std::vector<Vec<3>> p;
    p.reserve(n);
    while (p.size() < n) {
        const Vec<3> x = centre + Vec<3>(u(rng), u(rng), u(rng));
        if (keep(x)) p.push_back(x);
    }
    return p;
}

/// Seconds per point of the best of several passes over n points (at least 2, and at least 0.3 s in all):
/// the fast analytic queries need many passes to be timed at all, and the best pass is the one the
/// other jobs on the machine disturbed least.
template <class Pass> double secondsPerPoint(std::size_t n, Pass&& pass) {
    double best = std::numeric_limits<double>::infinity(), total = 0;
    for (int passes = 0; passes < 2 || total < 0.3; ++passes) {
        const double t0 = cpuNow();
        sink = sink + pass();
        const double t = cpuNow() - t0;
        best = std::min(best, t);
        total += t;
    }
    return best / static_cast<double>(n);
}

/// The baseline tree search: the STL's distinct vertices in a nanoflann k-d tree.
struct VertexCloud {
    std::vector<Vec<3>> p;
    std::size_t kdtree_get_point_count() const { return p.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return p[i][k]; }
    template <class B> bool kdtree_get_bbox(B&) const { return false; }
};
using VertexTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexCloud>, VertexCloud,
                                                       3, std::uint32_t>;

VertexCloud verticesOf(const StlFile& stl) {
    std::vector<std::array<double, 3>> v;
    for (const auto& t : stl.triangles)
        for (const auto& x : t)
            v.push_back({x[0], x[1], x[2]});
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    VertexCloud out;
    for (const auto& x : v)
        out.p.emplace_back(x[0], x[1], x[2]);
    return out;
}

/// stlCost.dat, and the baselines (of the box points) its ratio columns refer to.
struct Table {
    std::FILE* dat = nullptr;
    double normUs = none, nearestUs = none;

    void row(const std::string& task, const char* shape, std::size_t items, double seconds,
             double ratioToAnalytic) const {
        const double us = 1e6 * seconds / static_cast<double>(items);
        std::fprintf(dat, "%s %s %zu %.6g %.6g %.6g %.6g %.6g %.6g\n", task.c_str(), shape, items, seconds, us,
                     static_cast<double>(items) / seconds, ratioToAnalytic, us / normUs, us / nearestUs);
    }
};

// signedDistanceBound is what the solver's per-step wall tests ask (keepInsideWalls, the near-wall deletion, the
// thin walls' and hidden walls' reach): the exact sign, and the distance itself only near the surface.
enum class Query { signedDistance, signedDistanceBound, closestPoint, normal };
constexpr Query queries[] = {Query::signedDistance, Query::signedDistanceBound, Query::closestPoint, Query::normal};
const char* name(Query q) {
    return q == Query::signedDistance        ? "signedDistance"
           : q == Query::signedDistanceBound ? "signedDistanceBound"
           : q == Query::closestPoint        ? "closestPoint"
                                             : "normal";
}

/// One step of the solver for one wall of a moving body: place the shape, then query it at every point.
/// Returns the sum of the results (for the sink).
template <Query q>
double step(const std::shared_ptr<const Shape<3>>& shape, const RigidState<3>& state,
            const std::vector<Vec<3>>& points) {
    const PlacedShape<3> placed(shape, state);
    double s = 0;
    for (const Vec<3>& x : points) {
        if constexpr (q == Query::signedDistance)
            s += placed.signedDistance(x);
        else if constexpr (q == Query::signedDistanceBound)
            s += placed.signedDistanceBound(x);
        else if constexpr (q == Query::closestPoint)
            s += placed.closestPoint(x).sum();
        else
            s += placed.normal(x).sum();
    }
    return s;
}

double secondsPerStep(Query q, const std::shared_ptr<const Shape<3>>& shape, const RigidState<3>& state,
                      const std::vector<Vec<3>>& points) {
    switch (q) {
    case Query::signedDistance:
        return secondsPerPoint(points.size(), [&] { return step<Query::signedDistance>(shape, state, points); });
    case Query::signedDistanceBound:
        return secondsPerPoint(points.size(), [&] { return step<Query::signedDistanceBound>(shape, state, points); });
    case Query::closestPoint:
        return secondsPerPoint(points.size(), [&] { return step<Query::closestPoint>(shape, state, points); });
    case Query::normal:
        break;
    }
    return secondsPerPoint(points.size(), [&] { return step<Query::normal>(shape, state, points); });
}

/// The baselines on the same points: |x - c| and the nearest vertex of the body (mapped back into the
/// frame of the file, as PlacedShape maps its queries).
double normSeconds(const RigidState<3>& state, const std::vector<Vec<3>>& points) {
    return secondsPerPoint(points.size(), [&] {
        double s = 0;
        for (const Vec<3>& x : points)
            s += (x - state.c).norm();
        return s;
    });
}

double nearestSeconds(const VertexTree& tree, const RigidState<3>& state, const std::vector<Vec<3>>& points) {
    return secondsPerPoint(points.size(), [&] {
        double s = 0, d2 = 0;
        std::uint32_t i = 0;
        for (const Vec<3>& x : points) {
            const Vec<3> x0 = state.origin(x);
            tree.knnSearch(x0.data(), 1, &i, &d2);
            s += d2;
        }
        return s;
    });
}

/// The STL against the analytic sphere at the same placement: signed distances within the tessellation
/// error everywhere; closest points and normals only loosely, at r/2 or more from the centre (nearer to
/// it every boundary point is about as near, and the two shapes may pick far-apart ones), which still
/// catches a gross error such as a transposed rotation.
bool agree(const Shape<3>& analytic, const Shape<3>& stl, const Vec<3>& centre, double error,
           const std::vector<const std::vector<Vec<3>>*>& sets) {
    double distance = 0, closest = 0, angle = 0;
    for (const auto* points : sets)
        for (std::size_t i = 0; i < points->size(); ++i) {
            const Vec<3>& x = (*points)[i];
            distance = std::max(distance, std::abs(stl.signedDistance(x) - analytic.signedDistance(x)));
            if (i % 10 != 0 || (x - centre).norm() < 0.5 * radius) continue; // a sample: these are only loose
            closest = std::max(closest, (stl.closestPoint(x) - analytic.closestPoint(x)).norm());
            angle = std::max(angle, std::acos(std::clamp(stl.normal(x).dot(analytic.normal(x)), -1.0, 1.0)) * 180 /
                                        std::numbers::pi);
        }
    const bool distanceOk = distance <= error * (1 + 1e-6), looseOk = closest < 0.1 * radius && angle < 5;
    std::printf("  check: max |signedDistance stl - analytic| %.3g m (tessellation error %.3g m): %s\n", distance,
                error, distanceOk ? "ok" : "FAILED");
    std::printf("  check: >= r/2 from the centre, max |closestPoint stl - analytic| %.3g m = %.3g r, max normal angle "
                "%.3g deg: %s\n",
                closest, closest / radius, angle, looseOk ? "ok" : "FAILED");
    return distanceOk && looseOk;
}

/// The half-full tank: fluid = container ∩ {z < 0}, the container its only wall (all of it gets points).
PointCloudSpec<3> tank(const std::shared_ptr<const Shape<3>>& container, double target) {
    // h for about `target` points: one per dx^3 of the water's volume (measured: the interior packs at
    // about 0.75, the wall points, dry upper half included, make up most of the rest).
    const double volume = 2.0 / 3.0 * std::numbers::pi * radius * radius * radius;
    const double dx = std::cbrt(volume / target);
    PointCloudSpec<3> spec;
    spec.fluid = std::make_shared<Intersection<3>>(std::vector<std::shared_ptr<const Shape<3>>>{
        container, std::make_shared<HalfSpace<3>>(Vec<3>::Zero(), Vec<3>::UnitZ())});
    spec.walls.push_back(
        {.name = "tank", .shape = container, .fluidInside = true, .where = {}, .points = WallPoints::whole});
    spec.spacing = SpacingField<3>(dx / spec.spacingRatio);
    return spec;
}

/// Generate the tank with the analytic and the STL container; false when the counts differ by more than 5 %
/// (the STL lies within the tessellation error of the sphere, far below the spacing).
bool generation(const Table& table, const std::shared_ptr<const Shape<3>>& sphere,
                const std::shared_ptr<const Shape<3>>& surface, double target) {
    double analyticUs = 0;
    std::size_t analyticPoints = 0;
    bool ok = true;
    for (const auto& [shape, container] : {std::pair{"analytic", sphere}, std::pair{"stl", surface}}) {
        const PointCloudSpec<3> spec = tank(container, target);
        const double t0 = cpuNow();
        const Cloud<3> cloud = generatePointCloud(spec);
        const double seconds = cpuNow() - t0;
        const std::size_t points = cloud.size();
        const double us = 1e6 * seconds / static_cast<double>(points);
        const bool analytic = container == sphere;
        if (analytic) {
            analyticUs = us;
            analyticPoints = points;
        }
        std::printf("  %-9s %9zu %9zu %9zu %7zu %10.3f %12.0f %10.2f %13.1f\n", shape, points,
                    cloud.count(PointKind::interior), cloud.count(PointKind::wall), cloud.count(PointKind::freeSurface),
                    seconds, points / seconds, us, us / analyticUs);
        table.row("generate", shape, points, seconds, us / analyticUs);
        std::fflush(stdout);
        if (!analytic && std::abs(static_cast<double>(points) / analyticPoints - 1) > 0.05) {
            std::printf("  check: %zu points on the STL against %zu on the analytic sphere: FAILED\n", points,
                        analyticPoints);
            ok = false;
        }
    }
    return ok;
}

} // namespace

int main(int argc, char** argv) {
    const bool full = argc > 1 && std::strcmp(argv[1], "-full") == 0;
    Log::setQuiet(true);
    Table table;
    table.dat = std::fopen("stlCost.dat", "w");
    if (!table.dat) {
        std::perror("stlCost.dat");
        return 1;
    }
    bool ok = true;
    const double wallStart = now(), cpuStart = cpuNow();

    // ---- The STL: written binary, as CAD tools usually do (single precision, hence the error bound from
    // the triangles as read rather than as made), then loaded.
    const fs::path dir = fs::temp_directory_path() / ("confluxStlCost." + std::to_string(::getpid()));
    fs::create_directories(dir);
    SurfaceOptions options;
    options.file = dir / "sphere.stl";
    writeStl(uvSphereStl(radius, 159), options.file, /*binary*/ true);
    double t0 = cpuNow();
    const StlFile stl = readStl(options.file);
    const double readSeconds = cpuNow() - t0;
    t0 = cpuNow();
    const auto surface = std::make_shared<const TriangulatedSurface>(options);
    const double loadSeconds = cpuNow() - t0;
    fs::remove_all(dir);
    const std::size_t triangles = surface->summary().triangles;
    const double error = tessellationError(stl, radius);
    const auto sphere = std::make_shared<const Sphere<3>>(Vec<3>::Zero(), radius);

    std::printf("STL cost: sphere r = %g m, analytic (Sphere<3>) and a UV-sphere STL of %zu triangles (binary); one "
                "core; load %s\n",
                radius, triangles, loadAverage().c_str());
    std::printf("tessellation error (a bound from the triangles): %.3g m = %.3g r\n\n", error, error / radius);
    std::fprintf(table.dat,
                 "# stlCost: sphere r = %g m, analytic and a UV-sphere STL of %zu triangles, same run; load %s\n",
                 radius, triangles, loadAverage().c_str());
    std::fprintf(
        table.dat,
        "# columns: task shape items cpuSeconds usPerItem itemsPerSecond ratioToAnalytic ratioToNorm "
        "ratioToNearest\n"
        "#   task: readStl; loadStl (TriangulatedSurface: read, weld, checks, features, trees); items = triangles\n"
        "#         baselineNorm.SET (|x - c|), baselineNearest.SET (nanoflann nearest STL vertex); items = query "
        "points\n"
        "#         signedDistance.SET, closestPoint.SET, normal.SET: one step of the placed body; items = query "
        "points,\n"
        "#           seconds = one pass; SET box (the grown bounding box) or shell (within 0.1 r of the sphere)\n"
        "#         signedDistance.rhoA-B: the box points A r <= |x - c| < B r\n"
        "#         generate: the half-full tank; items = points generated\n"
        "#   ratioToAnalytic: usPerItem over the analytic sphere's (nan: none); ratioToNorm, ratioToNearest:\n"
        "#   usPerItem over those of the two baselines on the box points\n");

    std::printf("Loading the STL                      seconds   triangles/s\n");
    std::printf("  readStl                         %10.3f %13.3g\n", readSeconds, triangles / readSeconds);
    std::printf("  TriangulatedSurface (all)       %10.3f %13.3g\n", loadSeconds, triangles / loadSeconds);
    std::printf("    of which checks, features, trees %7.3f\n\n", loadSeconds - readSeconds);
    table.row("readStl", "stl", triangles, readSeconds, none);
    table.row("loadStl", "stl", triangles, loadSeconds, none);

    // ---- Per-step queries of a moving body. Its placement now: turned by 40 degrees about a skew axis and
    // moved, so that PlacedShape maps every query back into the frame of the file (as for a body of
    // rotatingMotion at some time).
    RigidState<3> state;
    state.R = Eigen::AngleAxisd(40 * std::numbers::pi / 180, Vec<3>(1, 2, 3).normalized()).toRotationMatrix();
    state.c = Vec<3>(0.03, -0.02, 0.05);
    auto always = [](const Vec<3>&) { return true; };
    auto nearSurface = [&](const Vec<3>& x) { return std::abs((x - state.c).norm() - radius) < 0.1 * radius; };
    const std::vector<Vec<3>> box = randomPoints(queryPoints, state.c, 1.2 * radius, 2, always);
    const std::vector<Vec<3>> shell = randomPoints(queryPoints, state.c, 1.2 * radius, 3, nearSurface);
    const std::pair<const char*, const std::vector<Vec<3>>*> sets[] = {{"box", &box}, {"shell", &shell}};

    VertexCloud vertices = verticesOf(stl);
    VertexTree tree(3, vertices, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    double norm[2], nearest[2];
    for (int s = 0; s < 2; ++s) {
        norm[s] = normSeconds(state, *sets[s].second);
        nearest[s] = nearestSeconds(tree, state, *sets[s].second);
    }
    table.normUs = 1e6 * norm[0];
    table.nearestUs = 1e6 * nearest[0];
    for (int s = 0; s < 2; ++s) {
        table.row(std::string("baselineNorm.") + sets[s].first, "-", queryPoints, queryPoints * norm[s], none);
        table.row(std::string("baselineNearest.") + sets[s].first, "-", queryPoints, queryPoints * nearest[s], none);
    }

    std::printf("Per-step queries of the placed body (PlacedShape, rotated and moved), %zu points, one core\n",
                queryPoints);
    std::printf("  %-15s %-6s %12s %12s %13s %11s %12s\n", "query", "points", "analytic us", "stl us", "stl/analytic",
                "stl/|x-c|", "stl/nearest");
    double distanceShare[2];
    for (int s = 0; s < 2; ++s) {
        const auto& [set, points] = sets[s];
        double stlUs[3];
        for (Query q : queries) {
            const double analytic = secondsPerStep(q, sphere, state, *points),
                         triangulated = secondsPerStep(q, surface, state, *points);
            stlUs[static_cast<int>(q)] = 1e6 * triangulated;
            std::printf("  %-15s %-6s %12.4f %12.3f %13.0f %11.0f %12.2f\n", name(q), set, 1e6 * analytic,
                        1e6 * triangulated, triangulated / analytic, triangulated / norm[0], triangulated / nearest[0]);
            table.row(std::string(name(q)) + "." + set, "analytic", queryPoints, queryPoints * analytic, 1.0);
            table.row(std::string(name(q)) + "." + set, "stl", queryPoints, queryPoints * triangulated,
                      triangulated / analytic);
            std::fflush(stdout);
        }
        distanceShare[s] = stlUs[1] / stlUs[0];
    }
    // The STL's signedDistance is the AABB tree's distance query, then the inside test (Side_of_triangle_mesh);
    // closestPoint is the distance query alone. (Their difference is about 1 us, as large as the noise of the
    // box rows: a share says more.)
    std::printf("  stl closestPoint / signedDistance (the distance query's share of it): %.2f (box), %.2f (shell)\n",
                distanceShare[0], distanceShare[1]);
    std::printf("  baselines (us/point): |x - c| %.4f (box) %.4f (shell); nearest of %zu STL vertices (nanoflann) %.3f "
                "(box) %.3f (shell)\n",
                1e6 * norm[0], 1e6 * norm[1], vertices.p.size(), 1e6 * nearest[0], 1e6 * nearest[1]);
    std::printf("  (stl/|x-c| and stl/nearest: over the baselines of the box points)\n");
    ok = agree(PlacedShape<3>(sphere, state), PlacedShape<3>(surface, state), state.c, error, {&box, &shell}) && ok;

    // The cost of a tree's distance query grows as the point moves away from the surface towards the
    // centre, where every triangle (every vertex) is about as near and no branch of the tree can be skipped.
    std::printf("\n  STL signedDistance by the distance from the centre (box points)\n");
    std::printf("  %-14s %8s %12s %12s %13s %12s\n", "|x - c| / r", "points", "stl us", "nearest us", "stl/analytic",
                "stl/nearest");
    const double analyticUs = 1e6 * secondsPerStep(Query::signedDistance, sphere, state, box);
    const double edges[] = {0, 0.25, 0.5, 0.75, 0.9, 1.1, 1.5, 2.1};
    for (std::size_t b = 0; b + 1 < std::size(edges); ++b) {
        std::vector<Vec<3>> points;
        for (const Vec<3>& x : box)
            if (const double rho = (x - state.c).norm() / radius; rho >= edges[b] && rho < edges[b + 1])
                points.push_back(x);
        const double triangulated = secondsPerStep(Query::signedDistance, surface, state, points);
        const double nearestBin = nearestSeconds(tree, state, points);
        char range[32];
        std::snprintf(range, sizeof range, "%.2f-%.2f", edges[b], edges[b + 1]);
        std::printf("  %-14s %8zu %12.3f %12.3f %13.0f %12.2f\n", range, points.size(), 1e6 * triangulated,
                    1e6 * nearestBin, 1e6 * triangulated / analyticUs, triangulated / nearestBin);
        table.row(std::string("signedDistance.rho") + range, "stl", points.size(), points.size() * triangulated,
                  1e6 * triangulated / analyticUs);
        std::fflush(stdout);
    }

    // ---- Point generation.
    std::printf("\nPoint generation, half-full spherical tank (fluid = container ∩ {z < 0}, wall = container, "
                "wallPoints whole)\n");
    std::printf("  %-9s %9s %9s %9s %7s %10s %12s %10s %13s\n", "shape", "points", "interior", "wall", "free",
                "seconds", "points/s", "us/point", "stl/analytic");
    std::vector<double> targets{1e4};
    if (full) targets.push_back(1e5);
    for (double target : targets)
        ok = generation(table, sphere, surface, target) && ok;

    const double contention = (now() - wallStart) / (cpuNow() - cpuStart);
    std::fprintf(table.dat, "# wall clock / CPU time of the run: %.2f\n", contention);
    std::fclose(table.dat);
    std::printf(
        "\nAll times are CPU seconds; wall clock / CPU time of the run: %.2f (above 1: other jobs held the core)\n",
        contention);
    std::printf("%s\n", ok ? "all checks passed" : "SOME CHECKS FAILED");
    return ok ? 0 : 1;
}
