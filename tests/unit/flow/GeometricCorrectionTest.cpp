// SPDX-License-Identifier: GPL-3.0-or-later
// GeometricCorrection (volumeCorrection { method geometric; }): the displacement of least norm that changes each
// fluid point's share of the fluid complex (each simplex shared among its fluid corners) by what the point asks. In
// a channel a few points deep between a floor and a lid (the water under waterCrossing's car), where the GFDM
// displacement delivers least: each share changes by its ask to second order in the ask, the walls stay put, the
// complex's volume changes by the sum of the asks, and a decomposed run moves every point as the serial one. And
// where B Bᵀ is singular or nearly so: a lone tetrahedron (spray), a point caged by walls, points that would move
// beyond maxMove.
#include "FlowTestSupport.hpp"

#include "flow/GeometricCorrection.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/Decomposition.hpp"

#include <Eigen/LU>

#include <cmath>
#include <map>

namespace conflux::test {
namespace {

// Water filling a channel 0.05 m high (five points deep at h 0.02) between a floor and a lid, open at both ends.
const std::string channel2 = "dimension 2; spacing { h 0.02; } spacingRatio 0.37; seed 1;\n"
                             "fluid { type box; min (0.1 0); max (0.4 0.05); }\n"
                             "walls ( { name tank; shape { type box; min (0 0); max (0.5 0.05); } fluidSide inside; "
                             "wallPoints whole; } );\n";
const std::string channel3 = "dimension 3; spacing { h 0.03; } spacingRatio 0.37; seed 1;\n"
                             "fluid { type box; min (0.05 0 0); max (0.2 0.1 0.05); }\n"
                             "walls ( { name tank; shape { type box; min (0 0 0); max (0.25 0.1 0.05); } fluidSide inside; "
                             "wallPoints whole; } );\n";
const std::string solution = "walls { tank { type slip; } }\npressure { solver gmres; tolerance 1e-10; }\n"
                             "velocity { solver bicgstab; }\n";

// Each fluid point's share of the simplices at positions x (the complex's connectivity kept).
template <int D>
std::vector<double> shares(const FluidComplex<D>& complex, const std::vector<Vec<D>>& x) {
    std::vector<double> S(x.size(), 0.0);
    for (const Simplex<D>& t : complex.simplices()) {
        Eigen::Matrix<double, D, D> e;
        for (int c = 0; c < D; ++c) e.col(c) = x[t.vertices[c + 1]] - x[t.vertices[0]];
        const double size = std::abs(e.determinant()) / (D == 2 ? 2.0 : 6.0);
        int fluid = 0;
        for (std::uint32_t v : t.vertices) fluid += complex.isFluid(v);
        for (std::uint32_t v : t.vertices)
            if (complex.isFluid(v)) S[v] += size / fluid;
    }
    return S;
}

// The asks eps (1 + 0.5 sin(40 x)) S_i of each fluid point with a simplex, and when `walls` of each wall point
// with S_i its barycentric share Σ |T| / (D + 1) of its simplices.
template <int D>
std::vector<double> asks(const Cloud<D>& cloud, const FluidComplex<D>& complex, double eps, bool walls = false) {
    std::vector<double> S = shares(complex, cloud.positions());
    for (const Simplex<D>& t : complex.simplices())
        for (std::uint32_t v : t.vertices)
            if (!complex.isFluid(v)) S[v] += t.size / (D + 1);
    std::vector<double> a(cloud.size(), 0.0);
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (complex.isFluid(i) || walls) a[i] = eps * (1 + 0.5 * std::sin(40 * cloud.positions()[i][0])) * S[i];
    return a;
}

// The 2D channel's generated cloud and its complex.
struct Channel {
    Cloud<2> cloud;
    FluidComplex<2> complex;
};
Channel channel() {
    TestCase c(channel2, control(0.1, 0.1), solution);
    Channel ch{readCloud<2>(c.path() / "0" / "cloud.vtp"), {}};
    ch.complex.build(ch.cloud, 0.6);
    return ch;
}

struct Delivery {
    double worst = 0;    ///< the largest |ΔS_i - a_i| over the largest |a_i|
    double wallMove = 0; ///< the largest |Δx| of a wall point
};

template <int D> Delivery deliver(const std::string& cloudText, double eps) {
    TestCase c(cloudText, control(0.1, 0.1), solution);
    const Cloud<D> cloud = readCloud<D>(c.path() / "0" / "cloud.vtp");
    FluidComplex<D> complex;
    complex.build(cloud, 0.6);
    const std::vector<double> a = asks(cloud, complex, eps);
    GeometricCorrection<D> correction{LinearSolverSettings{}};
    std::vector<Vec<D>> dx;
    EXPECT_TRUE(correction.displacement(cloud, complex, a, 1e-12, 0.5, false, dx).converged);
    std::vector<Vec<D>> moved = cloud.positions();
    Delivery d;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        moved[i] += dx[i];
        if (!complex.isFluid(i)) d.wallMove = std::max(d.wallMove, dx[i].norm());
    }
    const std::vector<double> before = shares(complex, cloud.positions()), after = shares(complex, moved);
    double largest = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        largest = std::max(largest, std::abs(a[i]));
        if (complex.isFluid(i)) d.worst = std::max(d.worst, std::abs(after[i] - before[i] - a[i]));
    }
    d.worst /= largest;
    return d;
}

} // namespace

TEST(GeometricCorrection, EachShareChangesByItsAskToSecondOrderInAChannelBetweenWalls) {
    if (Communicator::world().size() > 1) GTEST_SKIP() << "serial";
    for (int D : {2, 3}) {
        const Delivery coarse = D == 2 ? deliver<2>(channel2, 4e-3) : deliver<3>(channel3, 4e-3);
        const Delivery fine = D == 2 ? deliver<2>(channel2, 2e-3) : deliver<3>(channel3, 2e-3);
        // The error relative to the largest ask halves with the ask when the error is of second order in it.
        const double order = 1 + std::log2(coarse.worst / fine.worst);
        std::printf("    %dD: largest |share change - ask| / largest ask %.2e (asks up to 0.6 %% of a share), %.2e (0.3 %%): "
                    "order %.2f in the ask\n", D, coarse.worst, fine.worst, order);
        // Measured: 2D 2.52e-2 and 1.26e-2, 3D 1.03e-2 and 5.15e-3, the order 2.00 in both. Bounds: a 0.6 % ask
        // delivered within 4 % of it (the largest ask), the order 2 within 0.1.
        EXPECT_LT(coarse.worst, 4e-2);
        EXPECT_NEAR(order, 2.0, 0.1);
        EXPECT_EQ(coarse.wallMove, 0.0);
    }
}

// The complex rebuilt on the moved points (the run's next step does so) holds the asked volume: the fluid points'
// asks and, handed to the fluid corners of their simplices (boundaryAsks walls), the wall points'.
TEST(GeometricCorrection, TheRebuiltComplexChangesByTheSumOfTheAsksWallsHandedOver) {
    if (Communicator::world().size() > 1) GTEST_SKIP() << "serial";
    const auto [cloud, complex] = channel();
    const double before = complex.volume();
    for (bool walls : {false, true}) {
        const std::vector<double> a = asks(cloud, complex, 5e-3, walls);
        double asked = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (complex.isFluid(i) || complex.isActiveWall(i)) asked += a[i];
        GeometricCorrection<2> correction{LinearSolverSettings{}};
        std::vector<Vec<2>> dx;
        ASSERT_TRUE(correction.displacement(cloud, complex, a, 1e-10, 0.5, walls, dx).converged);
        Cloud<2> moved = cloud;
        for (std::size_t i = 0; i < cloud.size(); ++i) moved.positions()[i] += dx[i];
        FluidComplex<2> after;
        after.build(moved, 0.6);
        const double delivered = (after.volume() - before) / asked;
        std::printf("    asks %s: the rebuilt complex holds %.4f of the %.3e m^2 asked\n", walls ? "of fluid and wall points" : "of fluid points",
                    delivered, asked);
        // Measured: 0.9992 and 0.9988 (the rest is the second order in the ask, and simplices that the rebuild
        // admits or drops). Bounds: within 1 %.
        EXPECT_NEAR(delivered, 1.0, 1e-2);
    }
}

// A lone tetrahedron of four fluid points (spray): its four shares are a quarter of its volume each, so B Bᵀ has
// rank one and asks that differ are not in its range. The solve converges (regularised) and delivers their sum.
TEST(GeometricCorrection, ASingularClusterGetsItsTotalAsk) {
    if (Communicator::world().size() > 1) GTEST_SKIP() << "serial";
    Cloud<3> cloud;
    for (const Vec<3>& x : {Vec<3>(0, 0, 0), Vec<3>(0.01, 0, 0), Vec<3>(0, 0.01, 0), Vec<3>(0, 0, 0.01)})
        cloud.add(x, PointKind::interior, Vec<3>::Zero(), 0.02);
    FluidComplex<3> complex;
    complex.build(cloud, 0.6);
    ASSERT_EQ(complex.simplices().size(), 1u);
    const double size = complex.volume();
    const std::vector<double> a{1e-3 * size, 2e-3 * size, 3e-3 * size, 4e-3 * size};
    GeometricCorrection<3> correction{LinearSolverSettings{}};
    std::vector<Vec<3>> dx;
    ASSERT_TRUE(correction.displacement(cloud, complex, a, 1e-8, 0.5, false, dx).converged);
    Cloud<3> moved = cloud;
    for (std::size_t i = 0; i < 4; ++i) moved.positions()[i] += dx[i];
    FluidComplex<3> after;
    after.build(moved, 0.6);
    const double delivered = (after.volume() - size) / (1e-2 * size);
    std::printf("    the lone tetrahedron gets %.6f of its total ask\n", delivered);
    // Measured: 1.0025 (the second order of a 1 % ask; without the regularisation PCG does not converge). Bound 1e-2.
    EXPECT_NEAR(delivered, 1.0, 1e-2);
}

// A fluid point whose neighbours are all wall points (water trapped between a car and the floor): its share is the
// volume of its star, which does not change as it moves inside it, so its ask cannot be delivered. It is left out
// (it stays put) and the rest of the fluid, here a lone triangle, still gets what it asks.
TEST(GeometricCorrection, APointThatNoMoveCanChangeIsLeftOutAndTheOthersGetTheirAsks) {
    if (Communicator::world().size() > 1) GTEST_SKIP() << "serial";
    Cloud<2> cloud;
    for (int k = 0; k < 6; ++k) { // an irregular ring, so that the share's derivative is round-off, not exactly 0
        const double angle = k * M_PI / 3 + 0.05 * k * k, radius = 0.01 * (1 + 0.07 * k);
        cloud.add(Vec<2>(radius * std::cos(angle), radius * std::sin(angle)), PointKind::wall,
                  Vec<2>(std::cos(angle), std::sin(angle)), 0.05);
    }
    const std::size_t trapped = cloud.add(Vec<2>(0.002, 0.001), PointKind::interior, Vec<2>::Zero(), 0.05);
    for (const Vec<2>& x : {Vec<2>(1, 0), Vec<2>(1.01, 0), Vec<2>(1, 0.01)}) cloud.add(x, PointKind::interior, Vec<2>::Zero(), 0.05);
    FluidComplex<2> complex;
    complex.build(cloud, 0.6);
    const double before = complex.volume();
    std::vector<double> a(cloud.size(), 0.0);
    a[trapped] = 1e-6;
    for (std::size_t i = trapped + 1; i < cloud.size(); ++i) a[i] = 5e-7;
    GeometricCorrection<2> correction{LinearSolverSettings{}};
    std::vector<Vec<2>> dx;
    ASSERT_TRUE(correction.displacement(cloud, complex, a, 1e-10, 0.5, false, dx).converged);
    EXPECT_EQ(dx[trapped].norm(), 0.0);
    Cloud<2> moved = cloud;
    for (std::size_t i = 0; i < cloud.size(); ++i) moved.positions()[i] += dx[i];
    FluidComplex<2> after;
    after.build(moved, 0.6);
    const double delivered = (after.volume() - before) / 1.5e-6;
    std::printf("    the triangle gets %.6f of its asks; the trapped point moved %.1e\n", delivered, dx[trapped].norm());
    // Measured: 1.0056, and the trapped point stays (without leaving it out it moved by 1e12 m). Bound 1e-2.
    EXPECT_NEAR(delivered, 1.0, 1e-2);
}

// maxMove: the rows around a point that would move further than maxMove h are left out and the system solved again
// (the cage of walls that made waterCrossing's λ grow a hundredfold). Here, with maxMove half the largest move of the
// channel's solve, fewer points move that far, and none as far as before.
TEST(GeometricCorrection, TheRowsAroundAPointThatWouldMoveTooFarAreLeftOut) {
    if (Communicator::world().size() > 1) GTEST_SKIP() << "serial";
    const auto [cloud, complex] = channel();
    const std::vector<double> a = asks(cloud, complex, 5e-3);
    GeometricCorrection<2> correction{LinearSolverSettings{}};
    std::vector<Vec<2>> free, limited;
    ASSERT_TRUE(correction.displacement(cloud, complex, a, 1e-12, 1e9, false, free).converged);
    double largest = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) largest = std::max(largest, free[i].norm() / cloud.h()[i]);
    const double maxMove = 0.5 * largest;
    ASSERT_TRUE(correction.displacement(cloud, complex, a, 1e-12, maxMove, false, limited).converged);
    double limitedLargest = 0;
    std::size_t beyond = 0, limitedBeyond = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        limitedLargest = std::max(limitedLargest, limited[i].norm() / cloud.h()[i]);
        beyond += free[i].norm() > maxMove * cloud.h()[i];
        limitedBeyond += limited[i].norm() > maxMove * cloud.h()[i];
    }
    std::printf("    largest move %.3e h, %zu points beyond %.3e h; with that maxMove %.3e h, %zu points\n", largest, beyond,
                maxMove, limitedLargest, limitedBeyond);
    // Measured: 5.50e-2 h, 71 points beyond 2.75e-2 h; then 2.58e-2 h, none (the rows around 71 points left out).
    EXPECT_LT(limitedLargest, largest);
    EXPECT_LT(limitedBeyond, beyond);
}

// No ask, no move.
TEST(GeometricCorrection, NoAskMovesNoPoint) {
    if (Communicator::world().size() > 1) GTEST_SKIP() << "serial";
    const auto [cloud, complex] = channel();
    GeometricCorrection<2> correction{LinearSolverSettings{}};
    std::vector<Vec<2>> dx;
    EXPECT_TRUE(correction.displacement(cloud, complex, std::vector<double>(cloud.size(), 0.0), 1e-10, 0.5, true, dx).converged);
    ASSERT_EQ(dx.size(), cloud.size());
    for (const Vec<2>& d : dx) EXPECT_EQ(d.norm(), 0.0);
}

// A decomposed run: every rank assembles its own points' rows from its complex of own and halo points and takes
// λ of its halo from the owners; each own point moves as in the serial run (to the solver's tolerance).
TEST(GeometricCorrection, TheDecomposedDisplacementIsTheSerialOneOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    TestCase c(channel2, control(0.1, 0.1), solution);
    const Cloud<2> all = readCloud<2>(c.path() / "0" / "cloud.vtp");
    const auto displaced = [&](Cloud<2>& cloud, const Halo<2>* halo) {
        FluidComplex<2> complex;
        complex.build(cloud, 0.6);
        std::vector<double> a = asks(cloud, complex, 5e-3, true);
        GeometricCorrection<2> correction{LinearSolverSettings{}};
        std::vector<Vec<2>> dx;
        EXPECT_TRUE(correction.displacement(cloud, complex, a, 1e-12, 0.5, true, dx, halo, world).converged);
        std::map<std::int64_t, Vec<2>> byId; // the own points'
        const std::size_t own = halo ? halo->owned() : cloud.size();
        for (std::size_t i = 0; i < own; ++i) byId[cloud.ids()[i]] = dx[i];
        return byId;
    };
    // The serial reference on rank 0 (the others hold no point and no halo), then the cloud decomposed.
    Cloud<2> whole = world.rank() == 0 ? all : emptyLike(all);
    const Halo<2> none = Halo<2>::append(whole, 0.0, world);
    const std::map<std::int64_t, Vec<2>> serial = displaced(whole, world.size() > 1 ? &none : nullptr);
    Cloud<2> cloud = world.rank() == 0 ? all : emptyLike(all);
    DecompositionSettings s;
    s.subdomains = world.size();
    Decomposition<2>(s, world).balance(cloud);
    const Halo<2> halo = Halo<2>::append(cloud, 6 * 0.02, world);
    const std::map<std::int64_t, Vec<2>> decomposed = displaced(cloud, &halo);
    std::vector<double> x(2 * all.size(), 0.0);
    double largest = 0;
    for (const auto& [id, d] : serial) {
        x[2 * static_cast<std::size_t>(id)] = d[0], x[2 * static_cast<std::size_t>(id) + 1] = d[1];
        largest = std::max(largest, d.norm());
    }
    for (double& v : x) v = world.sum(v);
    largest = world.max(largest);
    double worst = 0;
    for (const auto& [id, d] : decomposed)
        worst = std::max(worst, (d - Vec<2>(x[2 * static_cast<std::size_t>(id)], x[2 * static_cast<std::size_t>(id) + 1])).norm());
    worst = world.max(worst) / largest;
    EXPECT_EQ(world.sum(static_cast<std::int64_t>(decomposed.size())), static_cast<std::int64_t>(all.size()));
    if (world.rank() == 0) std::printf("    %d ranks: the serial displacement to %.1e of the largest\n", world.size(), worst);
    // Measured: 0 on one rank, 1.1e-13 and 1.2e-13 of the largest on 2 and 4 (PCG iterates of another distribution,
    // tolerance 1e-12). Bound 1e-8.
    EXPECT_GT(largest, 0.0);
    EXPECT_LE(worst, 1e-8);
}

} // namespace conflux::test
