// SPDX-License-Identifier: GPL-3.0-or-later
// Point management (METHOD.md §7.1-7.3, §7.6): fresh clouds are left alone, close pairs merge, holes and
// stretched surfaces are filled, points are kept inside the walls, bad settings are rejected.
#include "cloud/PointManagement.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace conflux;

namespace {

constexpr double alphaFS = 0.75;

/// Water of depth 0.6 in a unit tank (walls on the bottom and sides, free surface on top), uniform h.
template <int D> struct Tank {
    double h;
    Cloud<D> cloud;
    std::vector<WallSurface<D>> walls;
    SpacingField<D> spacing;

    explicit Tank(double hIn) : h(hIn), spacing(hIn) {
        PointCloudSpec<D> spec;
        Vec<D> top = Vec<D>::Ones();
        top[D - 1] = 0.6;
        spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), top);
        spec.spacing = spacing;
        spec.spacingRatio = 0.37;
        spec.walls.push_back({"tank", std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones()), true, {}});
        walls = spec.walls;
        cloud = generatePointCloud(spec);
    }
    Vec<D> middle() const {
        Vec<D> c = Vec<D>::Constant(0.5);
        c[D - 1] = 0.3;
        return c;
    }
    /// The interior point nearest point a (other than a).
    std::size_t nearestInterior(std::size_t a) const {
        std::size_t best = a;
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t j = 0; j < cloud.size(); ++j)
            if (j != a && cloud.kinds()[j] == PointKind::interior &&
                (cloud.positions()[j] - cloud.positions()[a]).norm() < d)
                d = (cloud.positions()[j] - cloud.positions()[a]).norm(), best = j;
        return best;
    }
    /// The fluid point nearest x.
    std::size_t nearestFluid(const Vec<D>& x) const {
        std::size_t best = 0;
        double d = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (cloud.kinds()[i] == PointKind::wall) continue;
            const double di = (cloud.positions()[i] - x).norm();
            if (di < d) d = di, best = i;
        }
        return best;
    }
    PointChanges<D> manage() {
        FluidComplex<D> complex;
        complex.build(cloud, alphaFS);
        return managePoints(cloud, complex, walls, spacing, PointManagementSettings{});
    }
};

/// Largest circumradius / h over the interior simplices (all corners fluid and not on the free surface).
template <int D> double maxInteriorCircumradius(const Cloud<D>& cloud) {
    FluidComplex<D> complex;
    complex.build(cloud, alphaFS);
    double worst = 0;
    for (const Simplex<D>& t : complex.simplices()) {
        const bool interior = std::all_of(t.vertices.begin(), t.vertices.end(), [&](std::uint32_t v) {
            return cloud.kinds()[v] != PointKind::wall && !complex.isFreeSurface(v);
        });
        if (interior) worst = std::max(worst, t.circumradius / t.h);
    }
    return worst;
}

template <int D> double distanceToOthers(const Cloud<D>& cloud, std::size_t i) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < cloud.size(); ++j)
        if (j != i) d = std::min(d, (cloud.positions()[j] - cloud.positions()[i]).norm());
    return d;
}

std::size_t flagged(const std::vector<bool>& flags) {
    return static_cast<std::size_t>(std::count(flags.begin(), flags.end(), true));
}

template <class T> class PointManagement : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

template <int N> struct Dim { static constexpr int value = N; };
using Dimensions = ::testing::Types<Dim<2>, Dim<3>>;
struct DimName {
    template <class T> static std::string GetName(int) { return std::to_string(T::value) + "D"; }
};
TYPED_TEST_SUITE(PointManagement, Dimensions, DimName);

/// h per dimension: ~1700 points in 2D, ~1100 in 3D.
template <int D> constexpr double testH = D == 2 ? 0.05 : 0.25;

} // namespace

TYPED_TEST(PointManagement, LeavesAFreshCloudUnchanged) {
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    const Cloud<D> before = tank.cloud;
    EXPECT_EQ(keepInsideWalls(tank.cloud, tank.walls, 0.2), 0u);
    const PointChanges<D> changes = tank.manage();
    EXPECT_EQ(changes.report.merged, 0u);
    EXPECT_EQ(changes.report.nearWall, 0u);
    EXPECT_EQ(changes.report.holesFilled, 0u);
    EXPECT_EQ(changes.report.surfaceAdded, 0u);
    EXPECT_EQ(changes.firstAdded, before.size());
    ASSERT_EQ(tank.cloud.size(), before.size());
    ASSERT_EQ(changes.remove.size(), before.size());
    EXPECT_EQ(flagged(changes.remove), 0u);
    for (std::size_t i = 0; i < before.size(); ++i) {
        EXPECT_EQ(tank.cloud.positions()[i], before.positions()[i]);
    }
}

TYPED_TEST(PointManagement, MergesTwoPointsPushedTogetherAtTheirMidpointWithMeanFields) {
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    Cloud<D>& c = tank.cloud;
    const std::size_t a = tank.nearestFluid(tank.middle());
    // Its nearest interior neighbour, moved to 0.1 h from it.
    const std::size_t b = tank.nearestInterior(a);
    ASSERT_NE(a, b);
    Vec<D> dir = Vec<D>::Zero();
    dir[0] = 1;
    c.positions()[b] = c.positions()[a] + 0.1 * tank.h * dir;
    auto& p = c.scalarField("pressure");
    auto& v = c.vectorField("velocity");
    p[a] = 1;
    p[b] = 3;
    v[a] = Vec<D>::Constant(2);
    v[b] = Vec<D>::Constant(-4);
    const Vec<D> mid = 0.5 * (c.positions()[a] + c.positions()[b]);
    const std::size_t n = c.size();

    const PointChanges<D> changes = tank.manage();
    EXPECT_EQ(changes.report.merged, 1u);
    EXPECT_EQ(changes.report.nearWall, 0u);
    const std::size_t kept = std::min(a, b), gone = std::max(a, b);
    EXPECT_TRUE(changes.remove[gone]);
    EXPECT_FALSE(changes.remove[kept]);
    EXPECT_EQ(flagged(changes.remove), 1u);
    EXPECT_LT((c.positions()[kept] - mid).norm(), 1e-14);
    EXPECT_DOUBLE_EQ(c.scalarField("pressure")[kept], 2.0);
    EXPECT_LT((c.vectorField("velocity")[kept] - Vec<D>::Constant(-1)).norm(), 1e-14);
    // The vacancy left by the moved point is at most one small hole.
    EXPECT_LE(changes.report.holesFilled, 1u);
    EXPECT_EQ(c.size(), n + changes.report.holesFilled);
}

TYPED_TEST(PointManagement, MergesAnInteriorPointIntoTheSurfacePointAtTheSurfacePointsPlace) {
    // The midpoint would lie 0.05 h below the surface: a notch in the surface, volume lost for good in the
    // standard method (in the 2D dam break with closingAlpha, point management then lost 35-41 % of the
    // volume over 3 s, against 4-7 % with this rule).
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    Cloud<D>& c = tank.cloud;
    Vec<D> top = tank.middle();
    top[D - 1] = 0.6;
    const std::size_t s = tank.nearestFluid(top);
    ASSERT_EQ(c.kinds()[s], PointKind::freeSurface);
    const std::size_t b = tank.nearestInterior(s);
    ASSERT_NE(b, s);
    Vec<D> down = Vec<D>::Zero();
    down[D - 1] = -0.1 * tank.h;
    const Vec<D> surfacePoint = c.positions()[s];
    c.positions()[b] = surfacePoint + down;
    FluidComplex<D> complex;
    complex.build(c, alphaFS);
    const double volume = complex.volume();

    const PointChanges<D> changes = tank.manage();
    EXPECT_EQ(changes.report.merged, 1u);
    const std::size_t kept = changes.remove[s] ? b : s;
    EXPECT_TRUE(changes.remove[kept == s ? b : s]);
    EXPECT_EQ(c.positions()[kept], surfacePoint);
    EXPECT_EQ(c.kinds()[kept], PointKind::freeSurface);
    c.remove(changes.remove);
    complex.build(c, alphaFS);
    EXPECT_NEAR(complex.volume(), volume, 1e-12 * volume);
}

TYPED_TEST(PointManagement, FillsAHoleInTheMiddleOfTheBlock) {
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    Cloud<D>& c = tank.cloud;
    // A hole of radius 0.65 h: its Delaunay simplices stay admissible (circumradius < alphaFS h), so
    // it is an interior hole, not a void with a free surface.
    const double radius = 0.65 * tank.h;
    std::vector<bool> drop(c.size(), false);
    for (std::size_t i = 0; i < c.size(); ++i)
        drop[i] = (c.positions()[i] - tank.middle()).norm() < radius;
    ASSERT_GE(flagged(drop), D == 2 ? 5u : 10u);
    c.remove(drop);
    EXPECT_GT(maxInteriorCircumradius(c), 0.55);

    const std::size_t n = c.size();
    const PointChanges<D> first = tank.manage();
    EXPECT_GE(first.report.holesFilled, 1u);
    EXPECT_EQ(first.report.merged, 0u);
    EXPECT_EQ(first.report.surfaceAdded, 0u);
    EXPECT_EQ(first.firstAdded, n);
    ASSERT_EQ(c.size(), n + first.report.holesFilled);
    for (std::size_t i = n; i < c.size(); ++i) {
        EXPECT_EQ(c.kinds()[i], PointKind::interior);
        // In the hole: the empty region reaches a little past the deleted disc, up to the surviving
        // points (measured: 0.73 h from the centre in 2D and 3D).
        EXPECT_LT((c.positions()[i] - tank.middle()).norm(), radius + 0.15 * tank.h) << c.positions()[i].transpose();
        EXPECT_GE(distanceToOthers(c, i), 0.2 * tank.h);
        EXPECT_DOUBLE_EQ(c.h()[i], tank.h);
    }
    // A few steps later (the triangulation is rebuilt every step) the hole is gone.
    std::size_t added = first.report.holesFilled;
    for (int step = 0; step < 3; ++step) {
        const PointChanges<D> next = tank.manage();
        EXPECT_EQ(next.report.merged + next.report.nearWall, 0u);
        added += next.report.holesFilled;
        if (next.report.holesFilled == 0) break;
    }
    EXPECT_LE(added, flagged(drop));
    EXPECT_LE(maxInteriorCircumradius(c), 0.45);
}

TYPED_TEST(PointManagement, PushesAPointOutsideTheTankBackInside) {
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    Cloud<D>& c = tank.cloud;
    const double offset = 0.5 * 0.2 * tank.h;
    // One point through the side wall x = 0, one through the bottom corner (x = 0, bottom).
    const std::size_t a = tank.nearestFluid(tank.middle());
    Vec<D> outside = tank.middle();
    outside[0] = -0.3 * tank.h;
    c.positions()[a] = outside;
    Vec<D> corner = tank.middle();
    corner[0] = 0.4;
    const std::size_t b = tank.nearestFluid(corner);
    Vec<D> beyondCorner = c.positions()[b];
    beyondCorner[0] = -0.1 * tank.h;
    beyondCorner[D - 1] = -0.2 * tank.h;
    c.positions()[b] = beyondCorner;
    const Cloud<D> before = c;

    EXPECT_EQ(keepInsideWalls(c, tank.walls, 0.2), 2u);
    Vec<D> expectA = outside;
    expectA[0] = offset;
    EXPECT_LT((c.positions()[a] - expectA).norm(), 1e-12) << c.positions()[a].transpose();
    Vec<D> expectB = beyondCorner;
    expectB[0] = offset;
    expectB[D - 1] = offset;
    EXPECT_LT((c.positions()[b] - expectB).norm(), 1e-12) << c.positions()[b].transpose();
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (i == a || i == b) continue;
        EXPECT_EQ(c.positions()[i], before.positions()[i]);
    }
    // A second pass has nothing left to do.
    EXPECT_EQ(keepInsideWalls(c, tank.walls, 0.2), 0u);
}

TYPED_TEST(PointManagement, FlagsAFluidPointWithinRMinHOfAWetWallPoint) {
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    Cloud<D>& c = tank.cloud;
    // The bottom wall point nearest the middle of the bottom, and the fluid point nearest above it.
    Vec<D> bottom = tank.middle();
    bottom[D - 1] = 0;
    std::size_t w = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.kinds()[i] == PointKind::wall && (c.positions()[i] - bottom).norm() < (c.positions()[w] - bottom).norm())
            w = i;
    Vec<D> up = Vec<D>::Zero();
    up[D - 1] = 1;
    const std::size_t f = tank.nearestFluid(c.positions()[w] + 0.37 * tank.h * up);
    c.positions()[f] = c.positions()[w] + 0.15 * tank.h * up;
    EXPECT_EQ(keepInsideWalls(c, tank.walls, 0.2), 0u); // 0.15 h > 0.5 rMin h from the wall

    FluidComplex<D> complex;
    complex.build(c, alphaFS);
    ASSERT_TRUE(complex.isActiveWall(w));
    const PointChanges<D> changes = managePoints(c, complex, tank.walls, tank.spacing, PointManagementSettings{});
    EXPECT_EQ(changes.report.nearWall, 1u);
    EXPECT_TRUE(changes.remove[f]);
    EXPECT_FALSE(changes.remove[w]);
    EXPECT_EQ(changes.report.merged, 0u);
}

TYPED_TEST(PointManagement, RejectsAComplexBuiltOnAnotherCloud) {
    constexpr int D = TypeParam::value;
    Tank<D> tank(testH<D>);
    FluidComplex<D> complex;
    complex.build(tank.cloud, alphaFS);
    tank.cloud.add(tank.middle(), PointKind::interior, Vec<D>::Zero(), tank.h);
    EXPECT_THROW(managePoints(tank.cloud, complex, tank.walls, tank.spacing, PointManagementSettings{}), RuntimeError);
}

TEST(PointManagement2D, AddsFreeSurfacePointsWhereTheSurfaceIsStretched) {
    Log::setQuiet(true);
    Tank<2> tank(0.05);
    Cloud<2>& c = tank.cloud;
    // Keep every third point of the top row (away from the walls): gaps of ~3 dx = 1.1 h > 2 rMax h.
    std::vector<std::size_t> top;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.kinds()[i] == PointKind::freeSurface && std::abs(c.positions()[i].y() - 0.6) < 1e-12 &&
            c.positions()[i].x() > 0.1 && c.positions()[i].x() < 0.9)
            top.push_back(i);
    std::sort(top.begin(), top.end(),
              [&](std::size_t i, std::size_t j) { return c.positions()[i].x() < c.positions()[j].x(); });
    std::vector<bool> drop(c.size(), false);
    for (std::size_t k = 0; k < top.size(); ++k)
        drop[top[k]] = k % 3 != 0;
    const std::size_t gaps = (top.size() - 1) / 3;
    c.remove(drop);
    const std::size_t n = c.size();

    const PointChanges<2> changes = tank.manage();
    Log::setQuiet(false);
    EXPECT_EQ(changes.report.merged + changes.report.nearWall, 0u);
    EXPECT_GE(changes.report.surfaceAdded, gaps * 8 / 10) << gaps << " gaps";
    EXPECT_LE(changes.report.surfaceAdded, gaps + 2) << gaps << " gaps";
    for (std::size_t i = n; i < c.size(); ++i) {
        if (c.kinds()[i] != PointKind::freeSurface) continue;
        EXPECT_NEAR(c.positions()[i].y(), 0.6, 0.25 * tank.h) << c.positions()[i].transpose();
        EXPECT_GT(c.normals()[i].y(), 0.9) << c.normals()[i].transpose();
        EXPECT_GE(distanceToOthers(c, i), 0.2 * tank.h);
    }
}

// A 3D surface with gaps: a ball of water (no walls) with every second surface point removed. The new surface
// points must lie on the ball's surface, not beyond it. The circumcentre of an obtuse open face lies outside the face (and,
// on a curved surface, outside the fluid), and its circumradius flags a flat sliver as a gap: with it, the
// 3D dam break at h = 0.011 grew its volume by 24 % in 0.1 s.
TEST(PointManagement3D, PutsNewSurfacePointsOnTheSurfaceNotBeyondIt) {
    Log::setQuiet(true);
    const double h = 0.1, radius = 0.4;
    const Vec<3> centre = Vec<3>::Constant(0.5);
    PointCloudSpec<3> spec;
    spec.fluid = std::make_shared<Sphere<3>>(centre, radius);
    spec.spacing = SpacingField<3>(h);
    spec.spacingRatio = 0.37;
    Cloud<3> cloud = generatePointCloud(spec);
    const auto surfaceDistance = [&](const Vec<3>& x) { return std::abs((x - centre).norm() - radius); };
    std::vector<bool> drop(cloud.size(), false);
    std::size_t surface = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i)
        if (cloud.kinds()[i] == PointKind::freeSurface && surfaceDistance(cloud.positions()[i]) < 1e-9)
            drop[i] = surface++ % 2 == 1;
    ASSERT_GT(surface, 100u);
    cloud.remove(drop);
    const std::size_t n = cloud.size();

    FluidComplex<3> complex;
    complex.build(cloud, alphaFS);
    const PointChanges<3> changes = managePoints(cloud, complex, {}, spec.spacing, PointManagementSettings{});
    Log::setQuiet(false);
    EXPECT_GE(changes.report.surfaceAdded, 25u) << surface << " surface points, half of them removed";
    double beyond = -radius, deepest = 0; // how far outside the ball / inside it a new point lies
    for (std::size_t i = n; i < cloud.size(); ++i) {
        if (cloud.kinds()[i] != PointKind::freeSurface) continue;
        const double d = (cloud.positions()[i] - centre).norm() - radius;
        beyond = std::max(beyond, d);
        deepest = std::max(deepest, -d);
    }
    // Measured: 50 new points, all inside the ball, the outermost 0.025 h below its surface and the deepest 0.2 h
    // (midpoints of long chords); with the circumcentres, 49 new points reaching 0.29 h beyond the surface.
    EXPECT_LT(beyond, 0.05 * h) << changes.report.surfaceAdded << " surface points added";
    EXPECT_LT(deepest, 0.3 * h) << changes.report.surfaceAdded << " surface points added";
}

TEST(PointManagementSettings, ParsesTheHeaderSnippet) {
    const Dictionary d = Dictionary::readString("pointManagement { rMin 0.25; wallDistance 0.2; rMax 0.45; }\n",
                                                "system/gfdmSolution");
    const PointManagementSettings s = readPointManagementSettings(d.subDict("pointManagement"));
    EXPECT_DOUBLE_EQ(s.rMin, 0.25);
    EXPECT_DOUBLE_EQ(s.wallDistance, 0.2);
    EXPECT_DOUBLE_EQ(s.rMax, 0.45);
    Log::setQuiet(true);
    const PointManagementSettings defaults = readPointManagementSettings(
        Dictionary::readString("pointManagement { }\n", "system/gfdmSolution").subDict("pointManagement"));
    Log::setQuiet(false);
    EXPECT_DOUBLE_EQ(defaults.rMin, PointManagementSettings{}.rMin);
    EXPECT_DOUBLE_EQ(defaults.wallDistance, PointManagementSettings{}.wallDistance);
    EXPECT_DOUBLE_EQ(defaults.rMax, PointManagementSettings{}.rMax);
    // The snippet's wallDistance is the default: values other than the defaults, or an ignored key would pass.
    const PointManagementSettings other = readPointManagementSettings(
        Dictionary::readString("pointManagement { rMin 0.15; wallDistance 0.35; rMax 0.4; }\n", "system/gfdmSolution")
            .subDict("pointManagement"));
    EXPECT_DOUBLE_EQ(other.rMin, 0.15);
    EXPECT_DOUBLE_EQ(other.wallDistance, 0.35);
    EXPECT_DOUBLE_EQ(other.rMax, 0.4);
    EXPECT_NE(other.rMin, PointManagementSettings{}.rMin);
    EXPECT_NE(other.wallDistance, PointManagementSettings{}.wallDistance);
    EXPECT_NE(other.rMax, PointManagementSettings{}.rMax);
}

TEST(PointManagementSettings, RejectsRMinNotBelowRMaxAtItsFileAndLine) {
    const Dictionary d =
        Dictionary::readString("pointManagement\n{\n    rMin 0.3;\n    rMax 0.25;\n}\n", "system/gfdmSolution");
    try {
        readPointManagementSettings(d.subDict("pointManagement"));
        FAIL() << "rMin >= rMax accepted";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("system/gfdmSolution:4"), std::string::npos) << m;
        EXPECT_NE(m.find("rMax"), std::string::npos) << m;
    }
    const Dictionary equal = Dictionary::readString("pointManagement\n{\n    rMin 0.45;\n}\n", "system/gfdmSolution");
    Log::setQuiet(true);
    try {
        readPointManagementSettings(equal.subDict("pointManagement"));
        FAIL() << "rMin = rMax accepted";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("system/gfdmSolution:3"), std::string::npos) << m;
        EXPECT_NE(m.find("rMin"), std::string::npos) << m;
    }
    Log::setQuiet(false);
}

TEST(PointManagementSettings, RejectsAnUnknownKey) {
    const Dictionary d = Dictionary::readString("pointManagement\n{\n    rmin 0.2;\n}\n", "system/gfdmSolution");
    try {
        readPointManagementSettings(d.subDict("pointManagement"));
        ADD_FAILURE() << "rmin accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "rmin") << e.what();
        EXPECT_EQ(e.where().str(), "system/gfdmSolution:3") << e.what();
        EXPECT_NE(std::string(e.what()).find("rMin"), std::string::npos) << e.what();
    }
}
