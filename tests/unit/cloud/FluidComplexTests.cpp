// SPDX-License-Identifier: GPL-3.0-or-later
// FluidComplex (METHOD.md §6.2, §6.3, §6.5, §7.6): free surface, normals, wall activation, contact
// line, isolated points and the structure of the complex, on generated clouds (validation-data.md §H.3).
#include "FluidComplexTestSupport.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace conflux;
using namespace conflux::test;

namespace {

bool onTankWall(const Vec<2>& x) {
    return x.y() < 1e-12 || x.x() < 1e-12 || x.x() > 1 - 1e-12;
}

/// Mean and max angle (degrees) between the complex's normals and `exact` over the points that are
/// free-surface points of the generated cloud.
template <int D, class Exact>
std::pair<double, double> normalErrors(const Cloud<D>& c, const FluidComplex<D>& complex, Exact exact) {
    double sum = 0, worst = 0;
    int count = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] != PointKind::freeSurface) continue;
        const double a = angleDegrees<D>(complex.surfaceNormal(i), exact(c.positions()[i]));
        sum += a;
        worst = std::max(worst, a);
        ++count;
    }
    return {sum / count, worst};
}

} // namespace

TEST(FluidComplex, FindsTheFlatSurfaceOfTheTankExactly) {
    for (double dx : {0.05, 0.025}) {
        const Cloud<2> c = tankCloud<2>(dx);
        for (double alpha : {0.5, 0.75, 1.0}) {
            FluidComplex<2> complex;
            complex.build(c, alpha);
            ASSERT_EQ(complex.size(), c.size());
            std::size_t surface = 0;
            for (std::size_t i = 0; i < c.size(); ++i) {
                const Vec<2>& x = c.positions()[i];
                const bool top = std::abs(x.y() - 0.7) < 1e-12;
                if (onTankWall(x)) {
                    EXPECT_FALSE(complex.isFluid(i));
                    EXPECT_TRUE(complex.isActiveWall(i)) << x.transpose();
                    EXPECT_FALSE(complex.isFreeSurface(i));
                    EXPECT_EQ(complex.isContactLine(i), top) << x.transpose() << " alpha " << alpha;
                    continue;
                }
                EXPECT_TRUE(complex.isFluid(i));
                EXPECT_FALSE(complex.isIsolated(i));
                EXPECT_EQ(complex.isFreeSurface(i), top) << x.transpose() << " alpha " << alpha;
                if (!top) {
                    EXPECT_EQ(complex.surfaceNormal(i), Vec<2>::Zero());
                    continue;
                }
                ++surface;
                EXPECT_LT(angleDegrees<2>(complex.surfaceNormal(i), Vec<2>(0, 1)), 1e-6) << x.transpose();
            }
            EXPECT_EQ(surface, c.count(PointKind::freeSurface));
        }
    }
}

TEST(FluidComplex, ActivatesTheWallsUnderTheWaterOnly) {
    const double dx = 0.025, alpha = 0.75, h = dx / spacingRatio;
    Cloud<2> c = tankCloud<2>(dx);
    const std::size_t wet = c.size();
    addDryWalls(c, dx);
    FluidComplex<2> complex;
    complex.build(c, alpha);
    for (std::size_t i = 0; i < wet; ++i)
        if (c.kinds()[i] == PointKind::wall) {
            EXPECT_TRUE(complex.isActiveWall(i)) << c.positions()[i].transpose();
        }
    int leftLine = 0, rightLine = 0;
    double highestActive = 0;
    for (std::size_t i = wet; i < c.size(); ++i) {
        const Vec<2>& x = c.positions()[i];
        // Farther than 2 alpha h from every fluid point: not even triangulated.
        if (x.y() > 0.7 + 2 * alpha * h) {
            EXPECT_FALSE(complex.isActiveWall(i)) << x.transpose();
        }
        if (complex.isActiveWall(i)) highestActive = std::max(highestActive, x.y());
        if (complex.isContactLine(i)) ++(x.x() < 0.5 ? leftLine : rightLine);
        if (!complex.isActiveWall(i)) {
            EXPECT_FALSE(complex.isContactLine(i));
            EXPECT_EQ(complex.fanOffsets()[i + 1], complex.fanOffsets()[i]);
        }
    }
    std::printf("    highest active dry wall point: %.4f (%.2f dx above the water)\n", highestActive,
                (highestActive - 0.7) / dx);
    // Measured: the wetted wall reaches 2 dx above the surface (the meniscus of the complex).
    EXPECT_LE(highestActive, 0.7 + 3 * dx + 1e-12);
    EXPECT_GE(leftLine, 1);
    EXPECT_GE(rightLine, 1);
    // Contact-line points are active wall points on the side walls, at or above the water.
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (!complex.isContactLine(i)) continue;
        EXPECT_TRUE(complex.isActiveWall(i));
        EXPECT_GE(c.positions()[i].y(), 0.7 - 1e-12) << c.positions()[i].transpose();
    }
}

TEST(FluidComplex, FindsTheWholeBoundaryOfADiskWithRadialNormals) {
    const double dx = 0.025;
    for (double alpha : {0.5, 0.75, 1.0}) {
        const Cloud<2> c = ballCloud<2>(dx);
        FluidComplex<2> complex;
        complex.build(c, alpha);
        for (std::size_t i = 0; i < c.size(); ++i)
            EXPECT_EQ(complex.isFreeSurface(i), c.kinds()[i] == PointKind::freeSurface) << c.positions()[i].transpose();
        const auto [mean, worst] = normalErrors(c, complex, [](const Vec<2>& x) { return x; });
        EXPECT_LT(mean, 0.1);
        EXPECT_LT(worst, 1.0);
    }
}

TEST(FluidComplex, KeepsFindingTheSurfaceOfAJitteredDisk) {
    // validation-data.md §H.3: 0.1 dx jitter, mean normal error 1.9 deg, max 6.0 deg; 0.2 dx jitter of
    // every point: 94-98 % detected, no false interior detections.
    const double dx = 0.025;
    Cloud<2> c = jitteredDisk(dx, 0.1 * dx);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    const auto [mean, worst] = normalErrors(c, complex, [](const Vec<2>& x) { return x; });
    std::printf("    disk, 0.1 dx jitter: normal error mean %.2f deg, max %.2f deg\n", mean, worst);
    EXPECT_LT(mean, 3.0);
    EXPECT_LT(worst, 10.0);

    Cloud<2> d = ballCloud<2>(dx);
    jitter(d, PointKind::interior, 0.2 * dx, 7);
    jitter(d, PointKind::freeSurface, 0.2 * dx, 9);
    complex.build(d, 0.75);
    std::size_t found = 0, falsePositives = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        if (d.kinds()[i] == PointKind::freeSurface)
            found += complex.isFreeSurface(i);
        else
            falsePositives += complex.isFreeSurface(i);
    }
    const double detected = double(found) / double(d.count(PointKind::freeSurface));
    std::printf("    disk, 0.2 dx jitter: %.1f %% detected, %zu false positives\n", 100 * detected, falsePositives);
    EXPECT_GT(detected, 0.9);
    EXPECT_EQ(falsePositives, 0u);
}

TEST(FluidComplex, IsolatesAFarAwayPointAndClassifyKeepsItsNormal) {
    Cloud<2> c = tankCloud<2>(0.05);
    const Vec<2> oldNormal = Vec<2>(0.6, 0.8);
    const std::size_t spray = c.add(Vec<2>(0.5, 2.0), PointKind::interior, oldNormal, 0.05 / spacingRatio);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    EXPECT_TRUE(complex.isIsolated(spray));
    EXPECT_TRUE(complex.isFreeSurface(spray));
    EXPECT_EQ(complex.surfaceNormal(spray), Vec<2>::Zero());
    EXPECT_EQ(complex.fanOffsets()[spray + 1], complex.fanOffsets()[spray]);
    for (std::size_t i = 0; i < c.size(); ++i)
        if (i != spray) {
            EXPECT_FALSE(complex.isIsolated(i));
        }
    classifyFreeSurface(c, complex);
    EXPECT_EQ(c.kinds()[spray], PointKind::freeSurface);
    EXPECT_EQ(c.normals()[spray], oldNormal);
}

namespace {

/// Two slabs of fluid, 1 wide and 8 rows of spacing dx = 0.37 h thick, the upper one offset by dx / 2,
/// a gap `gap` (in h) between the lower's top row and the upper's bottom row. The triangles bridging the
/// gap have circumradius ((dx/2)^2 + gap^2) / (2 gap): 0.517 h at a gap of 1 h, 0.284 h at 0.5 h.
Cloud<2> twoSlabs(double gap) {
    const double h = 0.05, dx = spacingRatio * h;
    Cloud<2> c;
    for (int row = 0; row < 8; ++row)
        for (int i = 0; i * dx <= 1; ++i) {
            c.add(Vec<2>(i * dx, row * dx), PointKind::interior, Vec<2>::Zero(), h);
            c.add(Vec<2>((i + 0.5) * dx, 7 * dx + gap * h + row * dx), PointKind::interior, Vec<2>::Zero(), h);
        }
    return c;
}

/// Move the upper slab (the points above y0) down by `by`.
void lowerUpperSlab(Cloud<2>& c, double y0, double by) {
    for (Vec<2>& x : c.positions())
        if (x.y() > y0) x.y() -= by;
}

} // namespace

TEST(FluidComplex, TwoSurfacesMergeOnlyWithinTheClosingAlpha) {
    const double h = 0.05, dx = spacingRatio * h, slabs = 2 * 7 * dx * (std::floor(1 / dx) * dx);
    Cloud<2> c = twoSlabs(3.0);
    FluidComplex<2> complex;
    complex.build(c, 0.6, 0.45);
    EXPECT_NEAR(complex.volume(), slabs, 1e-12); // apart: the interior points' kinds do not matter
    classifyFreeSurface(c, complex);
    std::size_t facing = 0; // the lower's top row and the upper's bottom row
    for (std::size_t i = 0; i < c.size(); ++i) {
        const double y = c.positions()[i].y();
        if (std::abs(y - 7 * dx) < 1e-9 || std::abs(y - (7 * dx + 3 * h)) < 1e-9) {
            EXPECT_EQ(c.kinds()[i], PointKind::freeSurface);
            ++facing;
        }
    }
    EXPECT_GT(facing, 2 * std::size_t(1 / dx));

    // The surfaces come within 1 h: the bridging triangles (0.517 h) are below alpha but above the
    // closing alpha. Without the last step's kinds the gap is fluid; with them it stays air.
    lowerUpperSlab(c, 7 * dx + h, 2 * h);
    const double bridged = slabs + std::floor(1 / dx) * dx * h;
    complex.build(c, 0.6);
    EXPECT_GT(complex.volume(), bridged - 2 * dx * h);
    complex.build(c, 0.6, 0.6); // closingAlpha >= alpha: off
    EXPECT_GT(complex.volume(), bridged - 2 * dx * h);
    complex.build(c, 0.6, 0.45);
    EXPECT_NEAR(complex.volume(), slabs, 1e-12);
    for (std::size_t i = 0; i < c.size(); ++i)
        if (std::abs(c.positions()[i].y() - 7 * dx) < 1e-9) {
            EXPECT_TRUE(complex.isFreeSurface(i));
        }
    classifyFreeSurface(c, complex);

    // Within 0.5 h (triangles of 0.284 h) they merge: the facing rows are interior points then.
    lowerUpperSlab(c, 7 * dx + 0.75 * h, 0.5 * h);
    complex.build(c, 0.6, 0.45);
    EXPECT_NEAR(complex.volume(), slabs + std::floor(1 / dx) * dx * 0.5 * h, 2 * dx * h);
    std::size_t merged = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Vec<2>& x = c.positions()[i];
        if (std::abs(x.y() - 7 * dx) < 1e-9 && x.x() > 2 * dx && x.x() < 1 - 2 * dx) {
            EXPECT_FALSE(complex.isFreeSurface(i)) << x.transpose();
            ++merged;
        }
    }
    EXPECT_GT(merged, std::size_t(1 / dx) - 5);
}

TEST(FluidComplex, TheClosingAlphaLeavesAThinSheetWhole) {
    // A sheet two rows thick (0.4 h apart, points 1 h apart along a row, the rows offset by half of that):
    // every point is a free-surface point and every triangle (0.5125 h) lies between the closing alpha
    // and alpha. The triangles lie inside the sheet, not beyond their corners' normals, so they stay.
    // Restricting every simplex of free-surface corners would break the sheet up (and, in the 2D dam
    // break, eat its film and splash layer by layer: all the water was lost).
    const double h = 0.05;
    Cloud<2> c;
    for (int i = 0; i < 20; ++i) {
        c.add(Vec<2>(i * h, 0), PointKind::interior, Vec<2>::Zero(), h);
        c.add(Vec<2>((i + 0.5) * h, 0.4 * h), PointKind::interior, Vec<2>::Zero(), h);
    }
    FluidComplex<2> complex;
    complex.build(c, 0.6);
    classifyFreeSurface(c, complex);
    const std::size_t simplices = complex.simplices().size();
    EXPECT_EQ(simplices, 38u);
    for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_EQ(c.kinds()[i], PointKind::freeSurface);
    for (const Simplex<2>& t : complex.simplices())
        EXPECT_NEAR(t.circumradius, 0.5125 * h, 1e-12);
    const double volume = complex.volume();
    complex.build(c, 0.6, 0.45);
    EXPECT_EQ(complex.simplices().size(), simplices);
    EXPECT_DOUBLE_EQ(complex.volume(), volume);
}

TEST(FluidComplex, ClassifySetsTheKindsAndNormalsOfTheFluidOnly) {
    Cloud<2> c = tankCloud<2>(0.05);
    const Cloud<2> generated = c;
    // Forget the surface, add an inflow point inside the water.
    for (std::size_t i = 0; i < c.size(); ++i)
        if (c.kinds()[i] == PointKind::freeSurface) {
            c.kinds()[i] = PointKind::interior;
            c.normals()[i].setZero();
        }
    const std::size_t inflow = c.add(Vec<2>(0.5, 0.35 + 0.01), PointKind::inflow, Vec<2>(-1, 0), 0.05 / spacingRatio);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    classifyFreeSurface(c, complex);
    for (std::size_t i = 0; i < generated.size(); ++i) {
        EXPECT_EQ(c.kinds()[i], generated.kinds()[i]) << c.positions()[i].transpose();
        if (c.kinds()[i] == PointKind::freeSurface) {
            EXPECT_LT((c.normals()[i] - Vec<2>(0, 1)).norm(), 1e-12);
        }
        if (c.kinds()[i] == PointKind::wall) {
            EXPECT_EQ(c.normals()[i], generated.normals()[i]);
        }
        if (c.kinds()[i] == PointKind::interior) {
            EXPECT_EQ(c.normals()[i], Vec<2>::Zero());
        }
    }
    EXPECT_EQ(c.kinds()[inflow], PointKind::inflow);
    EXPECT_EQ(c.normals()[inflow], Vec<2>(-1, 0));
    c.add(Vec<2>(0.5, 0.5), PointKind::interior, Vec<2>::Zero(), 0.1);
    EXPECT_THROW(classifyFreeSurface(c, complex), RuntimeError);
}

template <int D> void expectConsistentComplex(const Cloud<D>& c, const FluidComplex<D>& complex) {
    // Simplices: admissible, with a fluid corner or only active corners.
    for (const Simplex<D>& t : complex.simplices()) {
        EXPECT_LE(t.circumradius, complex.alphaFS() * t.h * (1 + 1e-12));
        EXPECT_GT(t.size, 0);
        bool anyFluid = false, allActive = true;
        for (std::uint32_t v : t.vertices) {
            EXPECT_NEAR((c.positions()[v] - t.circumcentre).norm(), t.circumradius, 1e-9 * t.h);
            anyFluid = anyFluid || complex.isFluid(v);
            allActive = allActive && (complex.isFluid(v) || complex.isActiveWall(v));
        }
        EXPECT_TRUE(anyFluid || allActive);
    }
    // Fans: every corner lists its simplex, and nothing else.
    std::size_t entries = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t k = complex.fanOffsets()[i]; k < complex.fanOffsets()[i + 1]; ++k) {
            const auto& v = complex.simplices()[complex.fans()[k]].vertices;
            EXPECT_NE(std::find(v.begin(), v.end(), i), v.end());
            ++entries;
        }
    EXPECT_EQ(entries, (D + 1) * complex.simplices().size());
    // Divergence theorem over the boundary of the complex: Σ |F| n = 0 and Σ |F| (c·n) / D = volume.
    Vec<D> closure = Vec<D>::Zero();
    double flux = 0, area = 0;
    for (const OpenFace<D>& f : complex.openFaces()) {
        EXPECT_NEAR(f.normal.norm(), 1.0, 1e-12);
        const Simplex<D>& t = complex.simplices()[f.simplex];
        Vec<D> centroid = Vec<D>::Zero();
        for (std::uint32_t v : t.vertices)
            centroid += c.positions()[v] / (D + 1);
        EXPECT_LT(f.normal.dot(centroid - f.centre), 0); // out of its simplex
        for (std::uint32_t v : f.vertices)
            EXPECT_NEAR((c.positions()[v] - f.centre).norm(), f.circumradius, 1e-9);
        bool allWall = true;
        for (std::uint32_t v : f.vertices)
            allWall = allWall && !complex.isFluid(v);
        EXPECT_EQ(f.onWall, allWall);
        closure += f.size * f.normal;
        flux += f.size * f.centre.dot(f.normal) / D;
        area += f.size;
    }
    EXPECT_LT(closure.norm(), 1e-12 * area);
    EXPECT_NEAR(flux, complex.volume(), 1e-12 * area);
}

TEST(FluidComplex, IsAClosedComplexWithConsistentFansAndFaces) {
    Cloud<2> tank = tankCloud<2>(0.05);
    addDryWalls(tank, 0.05);
    FluidComplex<2> c2;
    c2.build(tank, 0.75);
    expectConsistentComplex(tank, c2);
    Cloud<2> disk = ballCloud<2>(0.05);
    jitter(disk, PointKind::interior, 0.2 * 0.05);
    c2.build(disk, 0.75);
    expectConsistentComplex(disk, c2);
    const Cloud<3> box = tankCloud<3>(0.1);
    FluidComplex<3> c3;
    c3.build(box, 0.75);
    expectConsistentComplex(box, c3);
}

TEST(FluidComplex, FindsTheFlatSurfaceOfTheTankIn3D) {
    const double dx = 0.1;
    Cloud<3> c = tankCloud<3>(dx);
    removeInteriorNearTankWalls(c, dx); // see there: slivers against the walls
    for (double alpha : {0.5, 0.75, 1.0}) {
        FluidComplex<3> complex;
        complex.build(c, alpha);
        for (std::size_t i = 0; i < c.size(); ++i) {
            const Vec<3>& x = c.positions()[i];
            const bool top = std::abs(x.z() - 0.7) < 1e-12;
            if (c.kinds()[i] == PointKind::wall) {
                EXPECT_TRUE(complex.isActiveWall(i)) << x.transpose();
                // The top corners of the vertical tank edges are corners of all-wall faces only
                // (onWall by definition, though they bound the water): not on the contact line.
                const bool edge = (x.x() < 1e-12 || x.x() > 1 - 1e-12) && (x.y() < 1e-12 || x.y() > 1 - 1e-12);
                if (!edge) {
                    EXPECT_EQ(complex.isContactLine(i), top) << x.transpose();
                }
                if (!top) {
                    EXPECT_FALSE(complex.isContactLine(i)) << x.transpose();
                }
                continue;
            }
            EXPECT_EQ(complex.isFreeSurface(i), top) << x.transpose() << " alpha " << alpha;
            if (top) {
                EXPECT_LT(angleDegrees<3>(complex.surfaceNormal(i), Vec<3>(0, 0, 1)), 1e-6) << x.transpose();
            }
        }
        EXPECT_NEAR(complex.volume(), 0.7, 1e-12);
    }
}

TEST(FluidComplex, FindsTheSurfaceOfABallWithRadialNormals) {
    const double dx = 0.1;
    const Cloud<3> c = ballCloud<3>(dx);
    FluidComplex<3> complex;
    complex.build(c, 0.75);
    std::size_t deepFalse = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (c.kinds()[i] == PointKind::freeSurface) {
            EXPECT_TRUE(complex.isFreeSurface(i)) << c.positions()[i].transpose();
        } else if (complex.isFreeSurface(i)) {
            ++deepFalse;
        }
    }
    EXPECT_EQ(deepFalse, 0u);
    const auto [mean, worst] = normalErrors(c, complex, [](const Vec<3>& x) { return x; });
    std::printf("    ball dx %g: normal error mean %.2f deg, max %.2f deg\n", dx, mean, worst);
    EXPECT_LT(mean, 1.0);
    EXPECT_LT(worst, 5.0);
}

TEST(FluidComplex, HandlesDegenerateInput) {
    Cloud<2> c;
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    EXPECT_EQ(complex.size(), 0u);
    EXPECT_EQ(complex.volume(), 0.0);
    c.add(Vec<2>(0, 0), PointKind::interior, Vec<2>::Zero(), 1);
    c.add(Vec<2>(1, 0), PointKind::interior, Vec<2>::Zero(), 1);
    c.add(Vec<2>(2, 0), PointKind::wall, Vec<2>(0, -1), 1); // collinear: no simplex
    complex.build(c, 0.75);
    EXPECT_TRUE(complex.simplices().empty());
    EXPECT_TRUE(complex.isIsolated(0) && complex.isIsolated(1));
    EXPECT_FALSE(complex.isActiveWall(2));
    EXPECT_THROW(complex.build(c, 0.0), RuntimeError);
}

namespace {

/// The simplices as sorted corner lists, in sorted order (two triangulations number their cells differently).
template <int D> std::vector<std::array<std::uint32_t, D + 1>> simplexSet(const FluidComplex<D>& complex) {
    std::vector<std::array<std::uint32_t, D + 1>> set;
    for (const Simplex<D>& s : complex.simplices()) {
        std::array<std::uint32_t, D + 1> v = s.vertices;
        std::sort(v.begin(), v.end());
        set.push_back(v);
    }
    std::sort(set.begin(), set.end());
    return set;
}

/// What point management does to a cloud (PointManagement: merges, deletions, additions): a few fluid points
/// removed, a few moved (one surface point raised), new fluid points appended (one beside the dry wall, which
/// makes wall points candidates that were not), then the removal. Returns the new index of every old point.
template <int D> std::vector<std::int64_t> managePointsByHand(Cloud<D>& c, double dx) {
    const std::size_t n = c.size();
    std::vector<bool> remove(n, false);
    std::size_t moved = 0, fluid = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (c.kinds()[i] == PointKind::wall) continue;
        if (++fluid % 41 == 0) remove[i] = true;
        else if (fluid % 53 == 0 && moved++ < 4) c.positions()[i][0] += 0.15 * dx;
    }
    std::size_t top = 0;
    for (std::size_t i = 0; i < n; ++i)
        if (c.kinds()[i] != PointKind::wall && c.positions()[i][D - 1] > c.positions()[top][D - 1]) top = i;
    c.positions()[top][D - 1] += 0.3 * dx;
    Vec<D> beside = Vec<D>::Constant(0.5);
    beside[0] = 0.4 * dx;
    beside[D - 1] = 0.7 + 0.6 * dx;
    const double h = dx / spacingRatio;
    c.add(beside, PointKind::freeSurface, Vec<D>::Unit(D - 1), h, c.nextId(), -1);
    for (int k = 1; k <= 3; ++k) {
        Vec<D> x = Vec<D>::Constant(0.3);
        x[0] = 0.2 * k + 0.013;
        c.add(x, PointKind::interior, Vec<D>::Zero(), h, c.nextId(), -1);
    }
    remove.resize(c.size(), false);
    std::vector<std::int64_t> newIndex(n);
    std::int64_t next = 0;
    for (std::size_t i = 0; i < n; ++i)
        newIndex[i] = remove[i] ? -1 : next++;
    c.remove(remove);
    return newIndex;
}

template <int D> void expectSameComplex(const FluidComplex<D>& a, const FluidComplex<D>& b, std::size_t n) {
    ASSERT_EQ(a.size(), n);
    ASSERT_EQ(b.size(), n);
    EXPECT_EQ(simplexSet(a), simplexSet(b));
    EXPECT_NEAR(a.volume(), b.volume(), 1e-12 * b.volume());
    EXPECT_EQ(a.openFaces().size(), b.openFaces().size());
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(a.isFluid(i), b.isFluid(i)) << i;
        EXPECT_EQ(a.isActiveWall(i), b.isActiveWall(i)) << i;
        EXPECT_EQ(a.isIsolated(i), b.isIsolated(i)) << i;
        EXPECT_EQ(a.isFreeSurface(i), b.isFreeSurface(i)) << i;
        EXPECT_EQ(a.isContactLine(i), b.isContactLine(i)) << i;
        EXPECT_LT((a.surfaceNormal(i) - b.surfaceNormal(i)).norm(), 1e-12) << i;
    }
}

template <int D> void expectUpdateIsTheFreshComplex(Cloud<D> c, double dx) {
    FluidComplex<D> updated;
    updated.build(c, 0.75, 0.6);
    classifyFreeSurface(c, updated);
    FluidComplex<D> copied = updated; // a copy keeps no triangulation: its update is a new build
    const std::size_t before = c.size();
    const std::vector<std::int64_t> newIndex = managePointsByHand(c, dx);
    ASSERT_LT(c.size(), before); // more points removed than added, so the indices shift
    updated.update(c, newIndex, 0.75, 0.6);
    copied.update(c, newIndex, 0.75, 0.6);
    FluidComplex<D> fresh;
    fresh.build(c, 0.75, 0.6);
    expectSameComplex(updated, fresh, c.size());
    expectSameComplex(copied, fresh, c.size());
    expectConsistentComplex(c, updated);
}

} // namespace

// Point management changes a few points between the complex after the movement and the one after management;
// updating the Delaunay triangulation gives the complex of a new triangulation. The fluid points are jittered
// (0.2 dx), so that no four points of the 2D cloud are cocircular (the 3D triangulation is unique anyway).
TEST(FluidComplex, AnUpdateAfterPointManagementIsTheNewComplex) {
    Cloud<2> tank = tankCloud<2>(0.05);
    addDryWalls(tank, 0.05);
    jitter(tank, PointKind::interior, 0.2 * 0.05);
    jitter(tank, PointKind::freeSurface, 0.1 * 0.05, 5);
    expectUpdateIsTheFreshComplex(tank, 0.05);
    Cloud<3> box = tankCloud<3>(0.1);
    removeInteriorNearTankWalls(box, 0.1);
    jitter(box, PointKind::interior, 0.2 * 0.1);
    expectUpdateIsTheFreshComplex(box, 0.1);
}

TEST(FluidComplex, AnUpdateNeedsTheNewIndexOfEveryOldPoint) {
    const Cloud<2> tank = tankCloud<2>(0.05);
    FluidComplex<2> complex;
    complex.build(tank, 0.75);
    EXPECT_THROW(complex.update(tank, std::vector<std::int64_t>(tank.size() - 1, 0), 0.75, 0.75), RuntimeError);
    std::vector<std::int64_t> beyond(tank.size(), 0);
    beyond.back() = static_cast<std::int64_t>(tank.size());
    EXPECT_THROW(complex.update(tank, beyond, 0.75, 0.75), RuntimeError);
}
