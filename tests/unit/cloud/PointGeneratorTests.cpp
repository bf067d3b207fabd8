// Point generation acceptance: spacing, holes, refinement, normals, counts, bad input (issue: suite foundation).
#include "cloud/CloudQuality.hpp"
#include "cloud/NodeIndex.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <gtest/gtest.h>

#include <cmath>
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
        const bool onWall = x.y() < 1e-12 || x.x() < 1e-12 || x.x() > 1 - 1e-12;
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
