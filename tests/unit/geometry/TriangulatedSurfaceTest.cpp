// SPDX-License-Identifier: GPL-3.0-or-later
// STL surfaces as shapes: the file formats, the checks, and the shapes against the analytic ones they tessellate.
#include "../cloud/TemporaryDirectory.hpp"
#include "GeometryTestSupport.hpp"
#include "Tessellations.hpp"

#include "core/Dictionary.hpp"
#include "core/Error.hpp"
#include "core/Log.hpp"
#include "geometry/TriangulatedSurface.hpp"

#include <fstream>

using namespace conflux;
using namespace conflux::test;

namespace {

SurfaceOptions optionsFor(const std::filesystem::path& file) {
    SurfaceOptions o;
    o.file = file;
    o.where = {"test", 1};
    return o;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

void writeText(const std::filesystem::path& file, const std::string& text) {
    std::ofstream(file) << text;
}

} // namespace

TEST(StlFile, AsciiKeepsItsSolidsAndTheDoublesOfItsVertices) {
    TemporaryDirectory dir;
    const StlFile box = boxStl(Vec<3>(0.1, 0.2, 0.3), Vec<3>(1.0 / 3, 2, 3), true);
    writeStl(box, dir.path() / "box.stl");
    const StlFile read = readStl(dir.path() / "box.stl");
    EXPECT_FALSE(read.binary);
    ASSERT_EQ(read.regions, box.regions);
    ASSERT_EQ(read.triangles.size(), 12u);
    for (std::size_t t = 0; t < 12; ++t) {
        EXPECT_EQ(read.regions[read.region[t]], box.regions[box.region[t]]);
        for (int v = 0; v < 3; ++v) EXPECT_EQ(read.triangles[t][v], box.triangles[t][v]);
        EXPECT_GT(read.line[t], 1);
    }
}

TEST(StlFile, BinaryIsReadInSinglePrecisionAsOneSolid) {
    TemporaryDirectory dir;
    const StlFile sphere = sphereStl(Vec<3>(0, 0, 0), 0.5, 2);
    writeStl(sphere, dir.path() / "ball.stl", true);
    const StlFile read = readStl(dir.path() / "ball.stl");
    EXPECT_TRUE(read.binary);
    ASSERT_EQ(read.regions, std::vector<std::string>{"ball"});
    ASSERT_EQ(read.triangles.size(), sphere.triangles.size());
    for (std::size_t t = 0; t < read.triangles.size(); ++t)
        for (int v = 0; v < 3; ++v) EXPECT_LT((read.triangles[t][v] - sphere.triangles[t][v]).norm(), 1e-7);
}

TEST(StlFile, DefectsAreErrorsNamingTheFileAndLine) {
    TemporaryDirectory dir;
    const auto file = dir.path() / "bad.stl";
    EXPECT_NE(errorOf([&] { readStl(dir.path() / "missing.stl"); }).find("missing.stl: cannot open"), std::string::npos);
    writeText(file, "");
    EXPECT_NE(errorOf([&] { readStl(file); }).find("empty"), std::string::npos);
    writeText(file, "solid a\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n");
    EXPECT_NE(errorOf([&] { readStl(file); }).find("bad.stl:6: expected 'vertex' in an ASCII STL file, got the end of the file"),
              std::string::npos)
        << errorOf([&] { readStl(file); });
    writeText(file, "solid a\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 x\n");
    EXPECT_NE(errorOf([&] { readStl(file); }).find("bad.stl:5: expected a vertex coordinate"), std::string::npos);
    writeText(file, "solid a\nendsolid a\n");
    EXPECT_NE(errorOf([&] { readStl(file); }).find("no triangles"), std::string::npos);

    // A binary file cut short: its header counts more triangles than it holds.
    writeStl(boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)), file, true);
    std::filesystem::resize_file(file, 84 + 50 * 11 + 20);
    const std::string message = errorOf([&] { readStl(file); });
    EXPECT_NE(message.find("n = 12: 684 bytes), got 654 bytes"), std::string::npos) << message;
}

TEST(TriangulatedSurface, BoxAgreesWithTheAnalyticBoxOnAMillionPoints) {
    TemporaryDirectory dir;
    const Vec<3> lo(0, 0, 0), hi(0.6, 0.3, 0.4);
    writeStl(boxStl(lo, hi), dir.path() / "tank.stl");
    const TriangulatedSurface stl(optionsFor(dir.path() / "tank.stl"));
    const Box<3> box(lo, hi);
    const SurfaceSummary& s = stl.summary();
    EXPECT_TRUE(s.closed);
    EXPECT_FALSE(s.flipped);
    EXPECT_EQ(s.triangles, 12u);
    EXPECT_EQ(s.featureEdges, 12u) << "the face diagonals are not sharp";
    EXPECT_EQ(s.corners, 8u);
    EXPECT_EQ(s.smoothPatches, 6u);
    EXPECT_NEAR(s.volume, 0.6 * 0.3 * 0.4, 1e-15);
    EXPECT_FALSE(stl.open());

    std::size_t disagree = 0, compared = 0;
    double distanceError = 0;
    for (const Vec<3>& x : randomPoints<3>(grown(box.bounds(), 0.1), 1000000)) {
        const double d = box.signedDistance(x);
        if (std::abs(d) < 1e-9) continue;
        ++compared;
        if (stl.inside(x) != box.inside(x)) ++disagree;
        distanceError = std::max(distanceError, std::abs(stl.signedDistance(x) - d));
    }
    EXPECT_GT(compared, 999000u);
    EXPECT_EQ(disagree, 0u);
    EXPECT_LT(distanceError, 1e-14);

    // Closest points and normals where one face is nearest.
    for (const Vec<3>& x : randomPoints<3>(grown(box.bounds(), 0.05), 2000, 7)) {
        EXPECT_LT((stl.closestPoint(x) - box.closestPoint(x)).norm(), 1e-14);
        const Vec<3> q = box.closestPoint(x);
        int facesAt = 0;
        for (int k = 0; k < 3; ++k) facesAt += (std::abs(q[k] - lo[k]) < 1e-9) + (std::abs(q[k] - hi[k]) < 1e-9);
        if (facesAt == 1) {
            EXPECT_LT((stl.normal(x) - box.normal(x)).norm(), 1e-12) << x.transpose();
        }
        EXPECT_EQ(stl.curvature(x), Mat<3>::Zero());
    }
    const AxisBox<3> b = stl.bounds();
    EXPECT_EQ(b.min, lo);
    EXPECT_EQ(b.max, hi);

    BoundaryPieces<3> pieces;
    stl.boundaryPieces(b, false, pieces);
    EXPECT_EQ(pieces.corners.size(), 8u);
    EXPECT_EQ(pieces.curves.size(), 12u);
    ASSERT_EQ(pieces.patches.size(), 6u);
    double area = 0;
    for (const auto& p : pieces.patches) {
        area += p->area();
        const Vec<3> seed = p->seed();
        EXPECT_LT(std::abs(box.signedDistance(seed)), 1e-15);
        EXPECT_LT((p->normal(seed) - box.normal(seed)).norm(), 1e-12);
    }
    EXPECT_NEAR(area, 2 * (0.6 * 0.3 + 0.6 * 0.4 + 0.3 * 0.4), 1e-14);
    for (const auto& c : pieces.curves) {
        EXPECT_FALSE(c.closed);
        const double length = (c.point(1) - c.point(0)).norm();
        EXPECT_TRUE(std::abs(length - 0.6) < 1e-15 || std::abs(length - 0.3) < 1e-15 || std::abs(length - 0.4) < 1e-15) << length;
        EXPECT_LT(std::abs(box.signedDistance(c.point(0.37))), 1e-15);
    }
}

TEST(TriangulatedSurface, ScaleRotateTranslateInThatOrder) {
    TemporaryDirectory dir;
    writeStl(boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 2, 3)), dir.path() / "mm.stl");
    SurfaceOptions o = optionsFor(dir.path() / "mm.stl");
    o.scale = 0.001;
    o.rotationAxis = Vec<3>(0, 0, 2);
    o.rotationAngle = 90;
    o.translation = Vec<3>(1, 0, 0);
    const TriangulatedSurface s(o);
    EXPECT_LT((s.bounds().min - Vec<3>(1 - 0.002, 0, 0)).norm(), 1e-15);
    EXPECT_LT((s.bounds().max - Vec<3>(1, 0.001, 0.003)).norm(), 1e-15);
    EXPECT_TRUE(s.inside(Vec<3>(0.999, 0.0005, 0.001)));
}

TEST(TriangulatedSurface, SpheresAtThreeTessellationsLieWithinTheirTessellationError) {
    TemporaryDirectory dir;
    const Vec<3> c(0.1, 0.2, 0.3);
    const double r = 0.25;
    for (int level = 1; level <= 3; ++level) {
        const StlFile file = sphereStl(c, r, level);
        writeStl(file, dir.path() / "sphere.stl");
        // At the default featureAngle of 15 degrees the 80-triangle sphere (about 20 degrees between neighbours) is
        // a polyhedron; at 30 every level is one smooth surface.
        if (level == 1) {
            EXPECT_EQ(TriangulatedSurface(optionsFor(dir.path() / "sphere.stl")).summary().smoothPatches, 80u);
        }
        SurfaceOptions smooth = optionsFor(dir.path() / "sphere.stl");
        smooth.featureAngle = 30;
        const TriangulatedSurface s(smooth);
        EXPECT_TRUE(s.summary().closed);
        EXPECT_EQ(s.summary().corners, 0u);
        EXPECT_EQ(s.summary().featureEdges, 0u) << "level " << level;
        EXPECT_EQ(s.summary().smoothPatches, 1u);
        // The tessellation error: the largest distance of a triangle from the sphere (at its centroid).
        double tessellation = 0;
        for (const auto& t : file.triangles) tessellation = std::max(tessellation, r - ((t[0] + t[1] + t[2]) / 3 - c).norm());
        double normalError = 0, curvatureError = 0, worst = 0;
        for (const Vec<3>& x : randomPoints<3>({c.array() - 2 * r, c.array() + 2 * r}, 20000, 11)) {
            const Vec<3> q = s.closestPoint(x);
            worst = std::max(worst, std::abs((q - c).norm() - r));
            // Inside the inscribed sphere: inside; outside the sphere: outside; between them it depends.
            if ((x - c).norm() < r - tessellation) {
                EXPECT_TRUE(s.inside(x));
            }
            if ((x - c).norm() > r) {
                EXPECT_FALSE(s.inside(x));
            }
            // Against the sphere's normal where the radius through q meets it (exact at level 1 by symmetry).
            normalError = std::max(normalError, (s.normal(x) - (q - c).normalized()).norm());
            const Mat<3> k = s.curvature(x);
            curvatureError = std::max(curvatureError, std::abs(k.trace() * r / 2 - 1));
        }
        EXPECT_LE(worst, tessellation * (1 + 1e-9)) << "level " << level;
        EXPECT_LT(normalError, 0.015) << "level " << level;
        // The interpolated normal's derivative: the mean curvature 2/r within the tessellation's angle.
        EXPECT_LT(curvatureError, level == 1 ? 0.35 : (level == 2 ? 0.15 : 0.06)) << "level " << level;
        EXPECT_NEAR(s.summary().volume, 4.0 / 3 * std::numbers::pi * r * r * r, 4 * std::numbers::pi * r * r * tessellation);
    }
}

TEST(TriangulatedSurface, TheCheapBoundHasTheExactSignAndNeverExceedsTheDistance) {
    TemporaryDirectory dir;
    const Vec<3> c(0.1, 0.2, 0.3);
    writeStl(sphereStl(c, 0.25, 4), dir.path() / "sphere.stl");
    writeStl(boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1), true), dir.path() / "box.stl");
    SurfaceOptions lid = optionsFor(dir.path() / "box.stl");
    lid.regions = {"zMax"};
    const TriangulatedSurface sphere(optionsFor(dir.path() / "sphere.stl")), top(lid);
    for (const TriangulatedSurface* s : {&sphere, &top}) {
        std::size_t cheap = 0;
        for (const Vec<3>& x : randomPoints<3>(grown(s == &top ? AxisBox<3>{Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)} : s->bounds(), 0.3), 100000, 5)) {
            const double d = s->signedDistance(x), b = s->signedDistanceBound(x);
            ASSERT_EQ(d < 0, b < 0) << x.transpose();
            ASSERT_LE(std::abs(b), std::abs(d) * (1 + 1e-12) + 1e-15) << x.transpose();
            cheap += b != d;
        }
        // (The lid's bound is its box's distance, exact for a flat square: nothing to count there.)
        if (s == &sphere) {
            EXPECT_GT(cheap, 50000u) << "most points far from the surface are answered by the grid or the box";
        }
    }
}

TEST(TriangulatedSurface, RegionsSelectTrianglesButKeepTheInsideOfTheWholeSurface) {
    TemporaryDirectory dir;
    writeStl(boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1), true), dir.path() / "box.stl");
    SurfaceOptions o = optionsFor(dir.path() / "box.stl");
    o.regions = {"zMax"};
    const TriangulatedSurface top(o);
    EXPECT_FALSE(top.open()) << "a region of a closed surface has its inside";
    EXPECT_EQ(top.summary().triangles, 2u);
    EXPECT_NEAR(top.signedDistance(Vec<3>(0.5, 0.5, 0.2)), -0.8, 1e-15);
    EXPECT_NEAR(top.signedDistance(Vec<3>(0.5, 0.5, 1.5)), 0.5, 1e-15);
    BoundaryPieces<3> pieces;
    top.boundaryPieces(top.bounds(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 4u);
    EXPECT_EQ(pieces.curves.size(), 4u);
    ASSERT_EQ(pieces.patches.size(), 1u);
    EXPECT_EQ(pieces.patches[0]->normal(Vec<3>(0.5, 0.5, 1)), Vec<3>(0, 0, 1));

    // The whole file with its named faces: region borders are feature edges, each face a patch.
    const TriangulatedSurface all(optionsFor(dir.path() / "box.stl"));
    EXPECT_EQ(all.summary().smoothPatches, 6u);
    o.regions = {"lid"};
    const std::string message = errorOf([&] { TriangulatedSurface bad(o); });
    EXPECT_NE(message.find("expected solid names of"), std::string::npos) << message;
    EXPECT_NE(message.find("(xMin xMax yMin yMax zMin zMax), got 'lid'"), std::string::npos) << message;
}

TEST(TriangulatedSurface, CountsAndDropsDegenerateAndDuplicateTriangles) {
    TemporaryDirectory dir;
    StlFile box = boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    box.triangles.push_back(box.triangles[3]);
    box.region.push_back(0);
    addTriangle(box, Vec<3>(0, 0, 0), Vec<3>(0.5, 0.5, 0.5), Vec<3>(1, 1, 1)); // collinear
    addTriangle(box, Vec<3>(0, 0, 0), Vec<3>(0, 0, 0), Vec<3>(1, 0, 0));       // repeated corner
    writeStl(box, dir.path() / "dirty.stl");
    const TriangulatedSurface s(optionsFor(dir.path() / "dirty.stl"));
    EXPECT_EQ(s.summary().degenerate, 2u);
    EXPECT_EQ(s.summary().duplicate, 1u);
    EXPECT_EQ(s.summary().triangles, 12u);
    EXPECT_TRUE(s.summary().closed);
}

TEST(TriangulatedSurface, OrientationManifoldnessAndSelfIntersectionAreChecked) {
    TemporaryDirectory dir;
    const auto file = dir.path() / "bad.stl";
    // One triangle turned over: its three edges run the same way as its neighbours'.
    StlFile box = boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    std::swap(box.triangles[5][1], box.triangles[5][2]);
    writeStl(box, file);
    std::string message = errorOf([&] { TriangulatedSurface s(optionsFor(file)); });
    EXPECT_NE(message.find("bad.stl:"), std::string::npos) << message;
    EXPECT_NE(message.find("consistently oriented"), std::string::npos) << message;
    EXPECT_NE(message.find("got 3 edges"), std::string::npos) << message;

    // Inward-facing but consistent: turned outwards.
    box = boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    for (auto& t : box.triangles) std::swap(t[1], t[2]);
    writeStl(box, file);
    const TriangulatedSurface inward(optionsFor(file));
    EXPECT_TRUE(inward.summary().flipped);
    EXPECT_TRUE(inward.inside(Vec<3>(0.5, 0.5, 0.5)));
    EXPECT_EQ(inward.normal(Vec<3>(0.5, 0.5, 1.2)), Vec<3>(0, 0, 1));

    // A third triangle on an edge.
    box = boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    addTriangle(box, Vec<3>(0, 0, 0), Vec<3>(0, 0, 1), Vec<3>(-1, -1, 0.5));
    writeStl(box, file);
    message = errorOf([&] { TriangulatedSurface s(optionsFor(file)); });
    EXPECT_NE(message.find("a manifold surface"), std::string::npos) << message;

    // Two closed boxes through each other in one file: closed, but with no inside.
    box = boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1));
    const StlFile other = boxStl(Vec<3>(0.5, 0.5, 0.5), Vec<3>(1.5, 1.5, 1.5));
    for (std::size_t t = 0; t < other.triangles.size(); ++t) addTriangle(box, other.triangles[t][0], other.triangles[t][1], other.triangles[t][2]);
    writeStl(box, file);
    message = errorOf([&] { TriangulatedSurface s(optionsFor(file)); });
    EXPECT_NE(message.find("does not intersect itself"), std::string::npos) << message;
}

TEST(TriangulatedSurface, AnOpenPlateHasNoInsideAndSaysWhy) {
    TemporaryDirectory dir;
    writeStl(plateStl(Vec<3>(0.5, 0, 0), Vec<3>(0, 0.4, 0), Vec<3>(0, 0, 0.3)), dir.path() / "plate.stl");
    const TriangulatedSurface plate(optionsFor(dir.path() / "plate.stl"));
    EXPECT_TRUE(plate.open());
    EXPECT_NE(plate.openReason().find("plate.stl' is open: 4 boundary edges"), std::string::npos) << plate.openReason();
    EXPECT_NEAR(plate.signedDistance(Vec<3>(0.4, 0.2, 0.1)), 0.1, 1e-15);
    EXPECT_NEAR(plate.signedDistance(Vec<3>(0.6, 0.2, 0.1)), 0.1, 1e-15);
    BoundaryPieces<3> pieces;
    plate.boundaryPieces(plate.bounds(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 4u);
    EXPECT_EQ(pieces.curves.size(), 4u);
    EXPECT_EQ(pieces.patches.size(), 1u);
    // What it separates: segments through it, not beside or past its rim.
    EXPECT_TRUE(plate.separates(Vec<3>(0.4, 0.2, 0.1), Vec<3>(0.6, 0.2, 0.1)));
    EXPECT_TRUE(plate.separates(Vec<3>(0.4999, 0.01, 0.01), Vec<3>(0.5001, 0.01, 0.01)));
    EXPECT_FALSE(plate.separates(Vec<3>(0.4, 0.2, 0.1), Vec<3>(0.45, 0.3, 0.2)));
    EXPECT_FALSE(plate.separates(Vec<3>(0.4, 0.2, 0.35), Vec<3>(0.6, 0.2, 0.35))) << "above its upper edge";
    EXPECT_FALSE(plate.separates(Vec<3>(0.4999, 0.1, 0.1), Vec<3>(0.4999, 0.3, 0.2))) << "along it, off by 1e-4";
    // No CSG with it.
    const std::shared_ptr<const Shape<3>> p = std::make_shared<TriangulatedSurface>(optionsFor(dir.path() / "plate.stl"));
    EXPECT_THROW(Union<3>({p, std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1))}), std::invalid_argument);
}

TEST(SurfaceSection, TheSectionOfABoxSlabIsTheRectangle) {
    TemporaryDirectory dir;
    writeStl(boxStl(Vec<3>(0, 0, -0.05), Vec<3>(0.5, 0.4, 0.05)), dir.path() / "tank.stl");
    const SurfaceSection s(optionsFor(dir.path() / "tank.stl"));
    const Box<2> box(Vec<2>(0, 0), Vec<2>(0.5, 0.4));
    EXPECT_FALSE(s.open());
    EXPECT_EQ(s.bounds().min, Vec<2>(0, 0));
    EXPECT_EQ(s.bounds().max, Vec<2>(0.5, 0.4));
    std::size_t disagree = 0;
    double error = 0;
    for (const Vec<2>& x : randomPoints<2>(grown(box.bounds(), 0.1), 100000)) {
        const double d = box.signedDistance(x);
        if (std::abs(d) < 1e-9) continue;
        disagree += s.inside(x) != box.inside(x);
        error = std::max(error, std::abs(s.signedDistance(x) - d));
        const Vec<2> q = box.closestPoint(x);
        const bool atCorner = (std::abs(q.x()) < 1e-9 || std::abs(q.x() - 0.5) < 1e-9) && (std::abs(q.y()) < 1e-9 || std::abs(q.y() - 0.4) < 1e-9);
        if (!atCorner) {
            EXPECT_LT((s.normal(x) - box.normal(x)).norm(), 1e-12);
        }
    }
    EXPECT_EQ(disagree, 0u);
    EXPECT_LT(error, 1e-15);
    BoundaryPieces<2> pieces;
    s.boundaryPieces(s.bounds(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 4u);
    ASSERT_EQ(pieces.curves.size(), 4u);
    for (const auto& c : pieces.curves) {
        const Vec<2> mid = c.point(0.5);
        EXPECT_LT(std::abs(box.signedDistance(mid)), 1e-15);
        EXPECT_LT((c.normal(0.5) - box.normal(mid)).norm(), 1e-15);
    }
}

TEST(SurfaceSection, ACylinderGivesOneClosedCurveAndAPlateAnOpenWall) {
    TemporaryDirectory dir;
    writeStl(cylinderStl(0.2, -0.1, 0.1, 64), dir.path() / "cylinder.stl");
    SurfaceOptions o = optionsFor(dir.path() / "cylinder.stl");
    o.rotationAxis = Vec<3>(1, 0, 0);
    o.rotationAngle = 90; // the axis along -y: the section is a rectangle
    {
        const SurfaceSection side(o);
        EXPECT_EQ(side.bounds().max, Vec<2>(0.2, 0.1));
    }
    o.rotationAngle = 0; // the section is the 64-gon
    const SurfaceSection circle(o);
    BoundaryPieces<2> pieces;
    circle.boundaryPieces(circle.bounds(), false, pieces);
    EXPECT_EQ(pieces.corners.size(), 0u);
    ASSERT_EQ(pieces.curves.size(), 1u);
    EXPECT_TRUE(pieces.curves[0].closed);
    EXPECT_TRUE(circle.inside(Vec<2>(0.19, 0)));
    EXPECT_FALSE(circle.inside(Vec<2>(0.2, 0.2)));
    EXPECT_NEAR(circle.normal(Vec<2>(0.3, 0.001)).x(), std::cos(std::numbers::pi / 64), 1e-12);

    writeStl(plateStl(Vec<3>(0.3, 0, -0.1), Vec<3>(0, 0, 0.2), Vec<3>(0, 0.25, 0)), dir.path() / "plate.stl");
    const SurfaceSection plate(optionsFor(dir.path() / "plate.stl"));
    EXPECT_TRUE(plate.open());
    EXPECT_NEAR(plate.signedDistance(Vec<2>(0.2, 0.1)), 0.1, 1e-15);
    EXPECT_NEAR(plate.signedDistance(Vec<2>(0.4, 0.1)), 0.1, 1e-15);
    EXPECT_TRUE(plate.separates(Vec<2>(0.2, 0.1), Vec<2>(0.4, 0.12)));
    EXPECT_FALSE(plate.separates(Vec<2>(0.2, 0.3), Vec<2>(0.4, 0.3))) << "above its upper end";
    EXPECT_FALSE(plate.separates(Vec<2>(0.29, 0.0), Vec<2>(0.29, 0.25)));
    BoundaryPieces<2> platePieces;
    plate.boundaryPieces(plate.bounds(), false, platePieces);
    EXPECT_EQ(platePieces.corners.size(), 2u);
    EXPECT_EQ(platePieces.curves.size(), 1u);

    o.sliceAt = 0.5;
    const std::string message = errorOf([&] { SurfaceSection missed(o); });
    EXPECT_NE(message.find("the plane z = 0.5"), std::string::npos) << message;
}

TEST(StlShapeDictionary, FilesAreFoundInTheCasesTriSurfaceFolder) {
    TemporaryDirectory dir;
    std::filesystem::create_directories(dir.path() / "constant" / "triSurface");
    writeStl(boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)), dir.path() / "constant" / "triSurface" / "box.stl");
    const std::string name = (dir.path() / "system" / "pointCloudDict").string();
    const Dictionary d = Dictionary::readString("s { type stl; file \"box.stl\"; scale 2; translate (1 0 0); }\n", name);
    const auto shape = makeShape<3>(d.subDict("s"));
    EXPECT_EQ(shape->bounds().max, Vec<3>(3, 2, 2));
    const auto section = makeShape<2>(Dictionary::readString("s { type stl; file \"box.stl\"; sliceAt 0.5; }\n", name).subDict("s"));
    EXPECT_EQ(section->bounds().max, Vec<2>(1, 1));

    const Dictionary missing = Dictionary::readString("s { type stl; file \"car.stl\"; }\n", name);
    const std::string message = errorOf([&] { makeShape<3>(missing.subDict("s")); });
    EXPECT_NE(message.find("constant/triSurface/car.stl: cannot open"), std::string::npos) << message;
    const Dictionary zeroAxis = Dictionary::readString("s { type stl; file \"box.stl\"; rotate { axis (0 0 0); angle 3; } }\n", name);
    EXPECT_NE(errorOf([&] { makeShape<3>(zeroAxis.subDict("s")); }).find("a non-zero rotation axis"), std::string::npos);
}
