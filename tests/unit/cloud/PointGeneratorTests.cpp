// SPDX-License-Identifier: GPL-3.0-or-later
// Point generation acceptance: spacing, holes, refinement, normals, counts, bad input (issue: suite foundation),
// and whole walls (the dry parts of the tank discretised too).
#include "cloud/CloudQuality.hpp"
#include "cloud/NodeIndex.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

using namespace conflux;

namespace {

constexpr double pi = std::numbers::pi;

template <int D>
PointCloudSpec<D> specOf(std::shared_ptr<const Shape<D>> fluid, double h) {
    PointCloudSpec<D> spec;
    spec.fluid = std::move(fluid);
    spec.spacing = SpacingField<D>(h);
    return spec;
}

/// Every nearest-neighbour distance is at least 0.99 of the local spacing (min of the pair's).
template <int D>
double minSpacingRatio(const Cloud<D>& c, double ratio) {
    return assessCloud(c, *std::make_shared<Sphere<D>>(Vec<D>::Zero(), 1e-9), ratio).minSpacingRatio;
}

/// Largest distance from random fluid points to the cloud, over h: found by asking, for each sample,
/// whether a point lies within 0.45 h (sampling: an independent check of the Delaunay measure).
template <int D>
std::size_t samplesWithoutPointWithin(const Cloud<D>& c, const Shape<D>& fluid, const SpacingField<D>& h,
                                      double radiusOverH, int samples) {
    NodeIndex<D> index(c.positions());
    const AxisBox<D> box = fluid.bounds();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    std::size_t misses = 0;
    for (int s = 0; s < samples; ++s) {
        Vec<D> x;
        for (int k = 0; k < D; ++k) x[k] = box.min[k] + u(rng) * (box.max[k] - box.min[k]);
        if (!fluid.inside(x)) continue;
        if (!index.anyWithin(x, radiusOverH * h(x))) ++misses;
    }
    return misses;
}

double angleDegrees(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / pi;
}

class PointGeneration : public ::testing::Test {
protected:
    void SetUp() override { Log::setQuiet(true); }
    void TearDown() override { Log::setQuiet(false); }
};

} // namespace

TEST_F(PointGeneration, RectangleInTankHasWallsOnThreeSidesAndFreeSurfaceOnTop) {
    const double h = 0.05;
    auto spec = specOf<2>(std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 0.7)), h);
    spec.walls.push_back({"tank", std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1)), true, {}});
    const Cloud<2> c = generatePointCloud(spec);
    ASSERT_GT(c.size(), 1000u);
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<2>& x = c.positions()[i];
        // The whole tank: its dry top (y = 1) and the dry sides above the water are wall points too.
        const bool onWall = x.y() < 1e-12 || x.y() > 1 - 1e-12 || x.x() < 1e-12 || x.x() > 1 - 1e-12;
        const bool onTop = std::abs(x.y() - 0.7) < 1e-12;
        if (onWall) {
            EXPECT_EQ(c.kinds()[i], PointKind::wall) << x.transpose();
            EXPECT_EQ(c.patch()[i], 0);
        } else if (onTop) {
            EXPECT_EQ(c.kinds()[i], PointKind::freeSurface) << x.transpose();
            EXPECT_EQ(c.patch()[i], -1);
        } else {
            EXPECT_EQ(c.kinds()[i], PointKind::interior) << x.transpose();
            EXPECT_EQ(c.normals()[i].norm(), 0.0);
        }
    }
    // Corners of the fluid get a point.
    for (const Vec<2>& corner : {Vec<2>(0, 0), Vec<2>(1, 0), Vec<2>(0, 0.7), Vec<2>(1, 0.7)}) {
        double best = 1e9;
        for (const auto& x : c.positions()) best = std::min(best, (x - corner).norm());
        EXPECT_LT(best, 1e-12) << corner.transpose();
    }
    EXPECT_EQ(c.wallPatches(), std::vector<std::string>{"tank"});
}

TEST_F(PointGeneration, SpacingAndHolesMeetTheBoundsIn2D) {
    const double h = 0.04;
    auto square = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    auto disk = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.5);
    auto holed = std::make_shared<Difference<2>>(std::vector<std::shared_ptr<const Shape<2>>>{
        square, std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.2)});
    for (std::shared_ptr<const Shape<2>> fluid : {std::shared_ptr<const Shape<2>>(square), std::shared_ptr<const Shape<2>>(disk),
                                                   std::shared_ptr<const Shape<2>>(holed)}) {
        const auto spec = specOf<2>(fluid, h);
        const Cloud<2> c = generatePointCloud(spec);
        const CloudQuality q = assessCloud(c, *fluid, spec.spacingRatio);
        EXPECT_GE(q.minSpacingRatio, 0.99);
        EXPECT_LE(q.maxEmptyBall, 0.45);
        EXPECT_EQ(samplesWithoutPointWithin(c, *fluid, spec.spacing, 0.45, 20000), 0u);
        // At least the 6 monomials of the quadratic basis everywhere; a square's corner sees only a quarter
        // disc of radius h (7 points), which is why stencils widen their support there.
        EXPECT_GE(q.minNeighbours, 6);
    }
}

TEST_F(PointGeneration, SpacingAndHolesMeetTheBoundsIn3D) {
    const double h = 0.12;
    auto box = std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 0.5));
    auto sphere = std::make_shared<Sphere<3>>(Vec<3>(0, 0, 0), 0.5);
    auto cylinder = std::make_shared<Cylinder>(Vec<3>(0, 0, 0), Vec<3>(0.3, 0.2, 0.6), 0.3);
    for (std::shared_ptr<const Shape<3>> fluid : {std::shared_ptr<const Shape<3>>(box), std::shared_ptr<const Shape<3>>(sphere),
                                                   std::shared_ptr<const Shape<3>>(cylinder)}) {
        const auto spec = specOf<3>(fluid, h);
        const Cloud<3> c = generatePointCloud(spec);
        const CloudQuality q = assessCloud(c, *fluid, spec.spacingRatio);
        EXPECT_GE(q.minSpacingRatio, 0.99);
        EXPECT_LE(q.maxEmptyBall, 0.45);
        EXPECT_EQ(samplesWithoutPointWithin(c, *fluid, spec.spacing, 0.45, 20000), 0u);
        EXPECT_GE(q.minNeighbours, 15); // the quadratic basis has 10 monomials
    }
}

TEST_F(PointGeneration, NormalsMatchTheAnalyticOnesIn2D) {
    const double h = 0.03;
    auto square = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    auto hole = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.2);
    auto fluid = std::make_shared<Difference<2>>(std::vector<std::shared_ptr<const Shape<2>>>{square, hole});
    const Cloud<2> c = generatePointCloud(specOf<2>(fluid, h));
    std::size_t checked = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (!isBoundary(c.kinds()[i])) continue;
        const Vec<2>& x = c.positions()[i];
        const Vec<2>& n = c.normals()[i];
        EXPECT_NEAR(n.norm(), 1.0, 1e-12);
        Vec<2> exact;
        if (std::abs((x - hole->centre()).norm() - 0.2) < 1e-9) {
            exact = -(x - hole->centre()); // outward of the fluid: into the hole
        } else {
            const bool corner = (x.x() < 1e-12 || x.x() > 1 - 1e-12) && (x.y() < 1e-12 || x.y() > 1 - 1e-12);
            if (corner) {
                exact = Vec<2>(x.x() > 0.5 ? 1 : -1, x.y() > 0.5 ? 1 : -1); // the normalised sum of the two edges
            } else {
                exact = square->normal(x);
            }
        }
        EXPECT_LT(angleDegrees(n, exact), 5.0) << x.transpose();
        ++checked;
    }
    EXPECT_GT(checked, 100u);
}

TEST_F(PointGeneration, NormalsMatchTheAnalyticOnesIn3D) {
    const double h = 0.1;
    auto cylinder = std::make_shared<Cylinder>(Vec<3>(0, 0, 0), Vec<3>(0, 0, 0.6), 0.3);
    auto sphere = std::make_shared<Sphere<3>>(Vec<3>(0, 0, 0), 0.4);
    for (std::shared_ptr<const Shape<3>> fluid : {std::shared_ptr<const Shape<3>>(cylinder), std::shared_ptr<const Shape<3>>(sphere)}) {
        const Cloud<3> c = generatePointCloud(specOf<3>(fluid, h));
        std::size_t checked = 0;
        for (std::size_t i = 0; i < c.size(); ++i) {
            if (!isBoundary(c.kinds()[i])) continue;
            const Vec<3>& x = c.positions()[i];
            EXPECT_NEAR(c.normals()[i].norm(), 1.0, 1e-12);
            Vec<3> exact;
            if (fluid == sphere) {
                exact = x.normalized();
            } else {
                const double rho = x.head<2>().norm();
                const bool rim = std::abs(rho - 0.3) < 1e-9 && (x.z() < 1e-9 || x.z() > 0.6 - 1e-9);
                if (rim) exact = Vec<3>(x.x() / rho, x.y() / rho, x.z() > 0.3 ? 1 : -1); // the two pieces' sum
                else if (std::abs(rho - 0.3) < 1e-9) exact = Vec<3>(x.x(), x.y(), 0);
                else exact = Vec<3>(0, 0, x.z() > 0.3 ? 1 : -1);
            }
            EXPECT_LT(angleDegrees(c.normals()[i], exact), 5.0) << x.transpose();
            ++checked;
        }
        EXPECT_GT(checked, 100u);
    }
}

TEST_F(PointGeneration, LocalSpacingFollowsARefinementZone) {
    // Base h 0.04, a disk of radius 0.15 refined to h 0.02, blended over 0.2 (|grad h| = 0.15).
    auto fluid = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    auto zone = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.15);
    PointCloudSpec<2> spec;
    spec.fluid = fluid;
    spec.spacing = SpacingField<2>(0.04, {{zone, 0.02, 0.2}});
    const Cloud<2> c = generatePointCloud(spec);
    // The mean nearest-neighbour distance over the local spacing, inside the zone and far from it.
    double inside = 0, outside = 0;
    int nIn = 0, nOut = 0;
    NodeIndex<2> unused(c.positions());
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<2>& x = c.positions()[i];
        double nearest = 1e9;
        for (std::size_t j = 0; j < c.size(); ++j)
            if (j != i) nearest = std::min(nearest, (c.positions()[j] - x).norm());
        const double ratio = nearest / (spec.spacingRatio * spec.spacing(x));
        const double r = (x - zone->centre()).norm();
        if (r < 0.12) { inside += ratio; ++nIn; }
        if (r > 0.4 && x.minCoeff() > 0.05 && x.maxCoeff() < 0.95) { outside += ratio; ++nOut; }
    }
    ASSERT_GT(nIn, 50);
    ASSERT_GT(nOut, 50);
    inside /= nIn;
    outside /= nOut;
    // The spacing inside the zone is half the spacing outside, to within 15 %.
    EXPECT_NEAR(inside / outside, 1.0, 0.15);
    EXPECT_NEAR(inside, 1.0, 0.15);
}

TEST_F(PointGeneration, PointCountMatchesVolumeOverSpacingToTheDimension) {
    // Measured packing factors (Σ Δx^d / V): the report prints them; here they must stay in the band
    // the advancing front gives (2D ≈ 0.80, 3D ≈ 0.7), and agree with the count estimate.
    {
        const double h = 0.02;
        auto fluid = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
        const auto spec = specOf<2>(fluid, h);
        const Cloud<2> c = generatePointCloud(spec);
        const double dx = spec.spacingRatio * h;
        const double packing = c.size() * dx * dx / 1.0;
        EXPECT_GT(packing, 0.70);
        EXPECT_LT(packing, 0.95);
        EXPECT_NEAR(assessCloud(c, *fluid, spec.spacingRatio).volume, 1.0, 1e-9); // the square, exactly
    }
    {
        const double h = 0.1;
        auto fluid = std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
        const auto spec = specOf<3>(fluid, h);
        const Cloud<3> c = generatePointCloud(spec);
        const double dx = spec.spacingRatio * h;
        const double packing = c.size() * dx * dx * dx / 1.0;
        EXPECT_GT(packing, 0.55);
        EXPECT_LT(packing, 0.95);
    }
}

TEST_F(PointGeneration, IsDeterministicForASeedAndDiffersBetweenSeeds) {
    auto spec = specOf<2>(std::make_shared<Sphere<2>>(Vec<2>(0, 0), 0.5), 0.05);
    const Cloud<2> a = generatePointCloud(spec), b = generatePointCloud(spec);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a.positions()[i], b.positions()[i]);
    spec.seed = 2;
    const Cloud<2> c = generatePointCloud(spec);
    bool differs = c.size() != a.size();
    for (std::size_t i = 0; !differs && i < a.size(); ++i) differs = a.positions()[i] != c.positions()[i];
    EXPECT_TRUE(differs);
}

TEST_F(PointGeneration, EmptyFluidRegionIsAnInputError) {
    // Two disjoint boxes intersected: nothing is left.
    auto a = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    auto b = std::make_shared<Box<2>>(Vec<2>(2, 2), Vec<2>(3, 3));
    auto spec = specOf<2>(std::make_shared<Intersection<2>>(std::vector<std::shared_ptr<const Shape<2>>>{a, b}), 0.1);
    spec.fluidWhere = {"system/pointCloudDict", 12};
    try {
        generatePointCloud(spec);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("pointCloudDict:12"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("fluid"), std::string::npos) << e.what();
    }
}

TEST_F(PointGeneration, FluidOutsideTheWallsIsAnInputError) {
    auto spec = specOf<2>(std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1.2)), 0.1);
    spec.walls.push_back({"tank", std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1)), true, {"system/pointCloudDict", 20}});
    try {
        generatePointCloud(spec);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("pointCloudDict:20"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("tank"), std::string::npos) << e.what();
    }
}

TEST_F(PointGeneration, CoarseSphereGetsItsWholeSurface) {
    // Δx / R ≈ 0.2 (the paper's coarsest droplet, h = 0.04): on a strongly curved patch the projected
    // candidates must still be one spacing from their parent, or the surface front stalls at its seed.
    const double radius = 0.075, h = 0.04;
    auto sphere = std::make_shared<Sphere<3>>(Vec<3>(0, 0, 0), radius);
    const auto spec = specOf<3>(sphere, h);
    const Cloud<3> c = generatePointCloud(spec);
    const double dx = spec.spacingRatio * h;
    const double surfaceEstimate = 4 * pi * radius * radius / (dx * dx);
    EXPECT_GT(c.count(PointKind::freeSurface), 0.6 * surfaceEstimate);
    EXPECT_LT(c.count(PointKind::freeSurface), 1.2 * surfaceEstimate);
    const CloudQuality q = assessCloud(c, *sphere, spec.spacingRatio);
    EXPECT_GE(q.minSpacingRatio, 0.99);
    EXPECT_LE(q.maxEmptyBall, 0.45);
}

namespace {

constexpr double zeta = 1.0 - 1e-10;

/// The dam-break geometry (Martin & Moyce, a = 0.05715): the column a x 2a in the tank 5a x 4a.
PointCloudSpec<2> damBreakSpec(WallPoints points) {
    auto spec = specOf<2>(std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(0.05715, 0.1143)), 0.008);
    spec.walls.push_back({"tank", std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(0.28575, 0.2286)), true, {}, points});
    return spec;
}

/// The smallest distance between two points of the cloud (brute force).
template <int D>
double minimumDistance(const Cloud<D>& c) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t j = i + 1; j < c.size(); ++j)
            best = std::min(best, (c.positions()[i] - c.positions()[j]).norm());
    return best;
}

/// The positions of the points of one kind, sorted (the order of a cloud depends on its extent).
template <int D>
std::vector<std::array<double, D>> sortedPositions(const Cloud<D>& c, PointKind kind) {
    std::vector<std::array<double, D>> out;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] != kind) continue;
        std::array<double, D> x;
        for (int k = 0; k < D; ++k) x[k] = c.positions()[i][k];
        out.push_back(x);
    }
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

TEST_F(PointGeneration, WholeTankWallIsCoveredAtTheLocalSpacing) {
    const auto spec = damBreakSpec(WallPoints::whole);
    const Cloud<2> c = generatePointCloud(spec);
    const double dx = spec.spacingRatio * 0.008, width = 0.28575, height = 0.2286;
    // Each side of the tank, in order along it: its wall points from corner to corner.
    struct Side { int fixed; double value; Vec<2> normal; };
    const Side sides[] = {
        {1, 0.0, Vec<2>(0, -1)}, {0, width, Vec<2>(1, 0)}, {1, height, Vec<2>(0, 1)}, {0, 0.0, Vec<2>(-1, 0)}};
    std::size_t onTank = 0;
    for (const Side& side : sides) {
        const int along = 1 - side.fixed;
        const double length = side.fixed == 1 ? width : height;
        std::vector<std::pair<double, std::size_t>> points;
        for (std::size_t i = 0; i < c.size(); ++i)
            if (std::abs(c.positions()[i][side.fixed] - side.value) < 1e-12)
                points.push_back({c.positions()[i][along], i});
        std::sort(points.begin(), points.end());
        ASSERT_GT(points.size(), 50u);
        EXPECT_LT(points.front().first, 1e-12) << "a corner is missing";
        EXPECT_GT(points.back().first, length - 1e-12) << "a corner is missing";
        double smallest = 1e9, largest = 0;
        for (std::size_t k = 1; k < points.size(); ++k) {
            smallest = std::min(smallest, points[k].first - points[k - 1].first);
            largest = std::max(largest, points[k].first - points[k - 1].first);
        }
        EXPECT_GE(smallest, zeta * dx);
        EXPECT_LE(largest, 1.5 * dx);
        for (const auto& [s, i] : points) {
            EXPECT_EQ(c.kinds()[i], PointKind::wall) << c.positions()[i].transpose();
            EXPECT_EQ(c.patch()[i], 0);
            EXPECT_NEAR(c.normals()[i].norm(), 1.0, 1e-12);
            const bool corner = s < 1e-12 || s > length - 1e-12;
            // Away from the corners and the column's contact points, the side's own outward normal.
            const bool contact = (side.fixed == 1 && side.value == 0 && std::abs(s - 0.05715) < 1e-12) ||
                                 (side.fixed == 0 && side.value == 0 && std::abs(s - 0.1143) < 1e-12);
            if (!corner && !contact) {
                EXPECT_LT(angleDegrees(c.normals()[i], side.normal), 1e-6) << c.positions()[i].transpose();
            }
        }
        onTank += points.size();
    }
    // The corners: the normalised sum of the two sides' normals.
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<2>& x = c.positions()[i];
        const bool atX = x.x() < 1e-12 || x.x() > width - 1e-12, atY = x.y() < 1e-12 || x.y() > height - 1e-12;
        if (atX && atY) {
            EXPECT_LT(angleDegrees(c.normals()[i], Vec<2>(x.x() > 0.1 ? 1 : -1, x.y() > 0.1 ? 1 : -1)), 1e-6);
        }
    }
    // The dry left wall above the water: wall points with the wall's normal (-1, 0).
    std::size_t above = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.positions()[i].x() < 1e-12 && c.positions()[i].y() > 0.1143 + dx && c.positions()[i].y() < height - dx) {
            EXPECT_EQ(c.kinds()[i], PointKind::wall);
            EXPECT_LT(angleDegrees(c.normals()[i], Vec<2>(-1, 0)), 1e-6);
            ++above;
        }
    EXPECT_GT(above, 30u);
    EXPECT_EQ(c.count(PointKind::wall), onTank - 4); // each corner is on two sides; every wall point is on the tank
    // Every point (wall and fluid alike) at least ζΔx from all others; the fluid still hole-free.
    EXPECT_GE(minimumDistance(c), zeta * dx);
    const CloudQuality q = assessCloud(c, *spec.fluid, spec.spacingRatio);
    EXPECT_LE(q.maxEmptyBall, 0.45);
    EXPECT_EQ(samplesWithoutPointWithin(c, *spec.fluid, spec.spacing, 0.45, 20000), 0u);
}

TEST_F(PointGeneration, WettedWallPointsReproduceTheFormerCloudAndWholeWallsLeaveTheFluidAlone) {
    // The counts of the generator before whole walls (tutorials/damBreak at h 0.008, seed 1).
    const Cloud<2> wetted = generatePointCloud(damBreakSpec(WallPoints::wetted));
    EXPECT_EQ(wetted.count(PointKind::interior), 577u);
    EXPECT_EQ(wetted.count(PointKind::freeSurface), 56u);
    EXPECT_EQ(wetted.count(PointKind::wall), 58u);
    for (std::size_t i = 0; i < wetted.size(); ++i) {
        if (wetted.kinds()[i] != PointKind::wall) continue;
        const Vec<2>& x = wetted.positions()[i]; // only where the column touches the tank
        EXPECT_TRUE((x.y() < 1e-12 && x.x() < 0.05715 + 1e-12) || (x.x() < 1e-12 && x.y() < 0.1143 + 1e-12))
            << x.transpose();
    }
    // Whole walls add dry wall points only: the fluid's points (interior and free surface) are the same.
    const Cloud<2> whole = generatePointCloud(damBreakSpec(WallPoints::whole));
    EXPECT_EQ(sortedPositions(whole, PointKind::interior), sortedPositions(wetted, PointKind::interior));
    EXPECT_EQ(sortedPositions(whole, PointKind::freeSurface), sortedPositions(wetted, PointKind::freeSurface));
    EXPECT_GT(whole.count(PointKind::wall), 5 * wetted.count(PointKind::wall));
}

TEST_F(PointGeneration, QualityReportDescribesTheFluidNotTheDryWalls) {
    // The neighbour and packing figures of a whole-wall cloud are those of its fluid and wetted points:
    // the dry walls are counted apart (287 of them for the dam break) and change neither.
    const PointCloudSpec<2> wettedSpec = damBreakSpec(WallPoints::wetted), wholeSpec = damBreakSpec(WallPoints::whole);
    const CloudQuality wetted = assessCloud(generatePointCloud(wettedSpec), *wettedSpec.fluid, wettedSpec.spacingRatio);
    const CloudQuality whole = assessCloud(generatePointCloud(wholeSpec), *wholeSpec.fluid, wholeSpec.spacingRatio);
    EXPECT_EQ(wetted.dry, 0u);
    EXPECT_EQ(whole.dry, whole.points - wetted.points);
    EXPECT_NEAR(whole.packing, wetted.packing, 1e-12);
    EXPECT_NEAR(whole.volume, wetted.volume, 1e-12);
    EXPECT_GE(whole.minNeighbours, wetted.minNeighbours); // dry points only add neighbours to wetted ones
    EXPECT_GE(whole.minSpacingRatio, 1 - 1e-9);
}

TEST_F(PointGeneration, DrySurfaceOfASolidBodyPointsIntoTheBody) {
    // A cylinder (2D disk) half out of the water: fluid = the pool minus the disk, wall fluidSide outside.
    const double h = 0.04;
    auto pool = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 0.5));
    auto body = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.2);
    auto spec = specOf<2>(std::make_shared<Difference<2>>(std::vector<std::shared_ptr<const Shape<2>>>{pool, body}), h);
    spec.walls.push_back({"body", body, false, {}});
    const Cloud<2> c = generatePointCloud(spec);
    const double dx = spec.spacingRatio * h;
    std::size_t dry = 0, wet = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<2> r = c.positions()[i] - body->centre();
        if (std::abs(r.norm() - 0.2) > 1e-9) continue;
        EXPECT_EQ(c.kinds()[i], PointKind::wall) << c.positions()[i].transpose();
        EXPECT_EQ(c.patch()[i], 0);
        (r.y() > 1e-9 ? dry : wet) += 1;
        // Out of the fluid = into the body, above the water as below it (the contact points excepted).
        if (std::abs(r.y()) > 1e-9) {
            EXPECT_LT(angleDegrees(c.normals()[i], -r), 1e-6) << c.positions()[i].transpose();
        }
    }
    const double halfCircle = std::numbers::pi * 0.2 / dx;
    EXPECT_GT(static_cast<double>(dry), 0.9 * halfCircle);
    EXPECT_LT(static_cast<double>(dry), 1.1 * halfCircle);
    EXPECT_GT(static_cast<double>(wet), 0.9 * halfCircle);
    EXPECT_GE(minimumDistance(c), zeta * dx);
}

TEST_F(PointGeneration, UnboundedWallIsClippedAFewSpacingsBeyondTheFluid) {
    // A floor given as a half-plane (inside: y > 0) under a block of water.
    const double h = 0.04;
    auto spec = specOf<2>(std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(0.5, 0.3)), h);
    spec.walls.push_back({"floor", std::make_shared<HalfSpace<2>>(Vec<2>(0, 0), Vec<2>(0, -1)), true, {}});
    const Cloud<2> c = generatePointCloud(spec);
    double lo = 1e9, hi = -1e9;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] != PointKind::wall) continue;
        EXPECT_LT(std::abs(c.positions()[i].y()), 1e-12);
        lo = std::min(lo, c.positions()[i].x());
        hi = std::max(hi, c.positions()[i].x());
        if (c.positions()[i].x() < -1e-9 || c.positions()[i].x() > 0.5 + 1e-9) {
            EXPECT_LT(angleDegrees(c.normals()[i], Vec<2>(0, -1)), 1e-6);
        }
    }
    EXPECT_NEAR(lo, -3 * h, 1e-9);
    EXPECT_NEAR(hi, 0.5 + 3 * h, 1e-9);
    EXPECT_GE(minimumDistance(c), zeta * spec.spacingRatio * h);
}

TEST_F(PointGeneration, WholeTankIn3DCoversAllSixFaces) {
    const double h = 0.1;
    const Vec<3> tankMax(1.0, 0.8, 0.6);
    auto fluid = std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(0.4, 0.3, 0.3));
    auto spec = specOf<3>(fluid, h);
    spec.walls.push_back({"tank", std::make_shared<Box<3>>(Vec<3>(0, 0, 0), tankMax), true, {}});
    const Cloud<3> c = generatePointCloud(spec);
    const double dx = spec.spacingRatio * h;
    NodeIndex<3> index(c.positions());
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 3; ++k) {
        for (int sideOfAxis = 0; sideOfAxis < 2; ++sideOfAxis) {
            const double value = sideOfAxis ? tankMax[k] : 0.0;
            Vec<3> normal = Vec<3>::Zero();
            normal[k] = sideOfAxis ? 1 : -1;
            // Points on the face: wall points with the face's normal (away from its rim).
            std::size_t onFace = 0;
            for (std::size_t i = 0; i < c.size(); ++i) {
                const Vec<3>& x = c.positions()[i];
                if (std::abs(x[k] - value) > 1e-12) continue;
                ++onFace;
                EXPECT_EQ(c.kinds()[i], PointKind::wall) << x.transpose();
                EXPECT_EQ(c.patch()[i], 0);
                bool rim = false;
                for (int j = 0; j < 3; ++j) rim = rim || (j != k && (x[j] < 1e-12 || x[j] > tankMax[j] - 1e-12));
                // The fluid's own points on the tank (its wetted faces and their edges).
                const bool contact = (x.array() <= Vec<3>(0.4, 0.3, 0.3).array() + 1e-12).all();
                if (!rim && !contact) {
                    EXPECT_LT(angleDegrees(c.normals()[i], normal), 1e-6) << x.transpose();
                }
            }
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            const double area = tankMax[i] * tankMax[j];
            // Measured 0.94-0.97 of area / Δx² (the fluid's front on its own faces gives the same).
            EXPECT_GT(static_cast<double>(onFace), 0.85 * area / (dx * dx)) << "face " << k << " " << sideOfAxis;
            EXPECT_LT(static_cast<double>(onFace), 1.1 * area / (dx * dx)) << "face " << k << " " << sideOfAxis;
            // No hole: every sample of the face has a point within 0.45 h (measured: within 0.36 h).
            std::size_t misses = 0;
            for (int s = 0; s < 2000; ++s) {
                Vec<3> x;
                x[k] = value;
                x[i] = u(rng) * tankMax[i];
                x[j] = u(rng) * tankMax[j];
                if (!index.anyWithin(x, 0.45 * h)) ++misses;
            }
            EXPECT_EQ(misses, 0u) << "face " << k << " " << sideOfAxis;
        }
    }
    EXPECT_GE(minimumDistance(c), zeta * dx);
    const CloudQuality q = assessCloud(c, *fluid, spec.spacingRatio);
    EXPECT_LE(q.maxEmptyBall, 0.45);
}
