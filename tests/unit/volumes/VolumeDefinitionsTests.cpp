// SPDX-License-Identifier: GPL-3.0-or-later
// Every volume definition (METHOD.md §9) against the exact volume of four shapes at three resolutions:
// the ε_V table (definition × shape × resolution, with the cost per point), the exact cells of a
// lattice, the shared rule for isolated and dry points, and each definition's own keys and errors.
//
// The table (and the costs) print with
//     build/tests/volumesTests --gtest_filter='VolumeDefinitions.TotalVolumeErrorTable*'
#include "VolumeTestSupport.hpp"

#include "volumes/GlobalVoronoiVolume.hpp"
#include "volumes/LocalVoronoiVolume.hpp"
#include "volumes/MassOverDensityVolume.hpp"
#include "volumes/SphereVolume.hpp"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <map>
#include <vector>

using namespace conflux;
using namespace conflux::test;

namespace {

constexpr double pi = std::numbers::pi;

struct Shape {
    std::string name;
    double exact;
    std::vector<double> dx;
};

/// Bounds on ε_V = |Σ V - V_exact| / V_exact per definition and shape, over the three resolutions:
/// the largest measured value (in the comment, signed, at the coarsest resolution unless said) with
/// a margin. delaunayDual (and globalVoronoi, which shares out the same complex) meet the acceptance
/// bound 1e-3 on the rectangle, the disk and the box at every resolution; on the ball the complex is
/// the inscribed polyhedron, -0.55 dx^2, which is 1e-3 only from dx 0.042 (55 000 points): see
/// DelaunayDualIsWithinATenthOfAPercentOfTheFineBall.
const std::map<std::string, std::map<std::string, double>>& tolerances() {
    static const std::map<std::string, std::map<std::string, double>> t{
        // rectangle, box: round-off; disk -4.2e-4 (-0.17 dx^2); ball -1.07e-2 (-0.55 dx^2).
        {"delaunayDual", {{"rectangle", 1e-12}, {"disk", 6e-4}, {"box", 1e-12}, {"ball", 1.6e-2}}},
        // rectangle round-off; disk +2.1e-4; box +1.26e-3, +8.5e-4, +2.4e-4 (the generated cloud's
        // near-wall points: local cells overlap); ball +5.3e-3.
        {"localVoronoi", {{"rectangle", 1e-12}, {"disk", 3.5e-4}, {"box", 2e-3}, {"ball", 8e-3}}},
        // The complex exactly, as delaunayDual.
        {"globalVoronoi", {{"rectangle", 1e-12}, {"disk", 6e-4}, {"box", 1e-12}, {"ball", 1.6e-2}}},
        // The packing, growing towards fine clouds: 2D -0.25 .. -0.31, box -0.41 .. -0.49, ball
        // -0.46 .. -0.52 (finest).
        {"sphere", {{"rectangle", 0.35}, {"disk", 0.35}, {"box", 0.55}, {"ball", 0.58}}},
        // Masses m = rho V_delaunayDual: delaunayDual's errors.
        {"massOverDensity", {{"rectangle", 1e-12}, {"disk", 6e-4}, {"box", 1e-12}, {"ball", 1.6e-2}}},
    };
    return t;
}

template <int D> Cloud<D> shapeCloud(const std::string& shape, double dx) {
    return shape == "rectangle" || shape == "box" ? tankCloud<D>(dx) : ballCloud<D>(dx);
}

double seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <int D> void table(const std::vector<Shape>& shapes) {
    const bool quiet = Log::quiet();
    Log::setQuiet(true); // the sphere's defaults, once per cloud
    for (const Shape& shape : shapes)
        for (double dx : shape.dx) {
            Cloud<D> c = shapeCloud<D>(shape.name, dx);
            FluidComplex<D> complex;
            double t0 = seconds();
            complex.build(c, 0.75);
            const double complexNs = 1e9 * (seconds() - t0) / static_cast<double>(c.size());
            initialiseMasses(c, complex);
            std::printf("    %-9s dx %-7g points %6zu (complex %6.0f ns/pt)", shape.name.c_str(), dx, c.size(),
                        complexNs);
            for (const auto& [type, text] : volumeDictionaries()) {
                const auto def = volumeDefinition<D>(type);
                std::vector<double> v(c.size(), 0.0);
                t0 = seconds();
                def->compute(c, complex, v);
                const double ns = 1e9 * (seconds() - t0) / static_cast<double>(c.size());
                const double error = (sum(v) - shape.exact) / shape.exact;
                std::printf("  %s %+.2e %.0fns", type.c_str(), error, ns);
                EXPECT_LE(std::abs(error), tolerances().at(type).at(shape.name))
                    << type << " " << shape.name << " dx " << dx;
            }
            std::printf("\n");
            std::fflush(stdout);
        }
    Log::setQuiet(quiet);
}

} // namespace

// ε_V of every definition, with the cost per point of each compute() (beside the complex's build,
// which all but sphere and massOverDensity need anyway). Rectangle and box: water of depth 0.7 in the
// unit tank (walls on three / five sides, free surface on top); disk and ball: radius 1, all free
// surface; generated clouds (spacing dx, h = dx / 0.37). massOverDensity reads masses initialised as
// rho times the Delaunay-dual volume, as the solver does, so its row repeats delaunayDual's.
TEST(VolumeDefinitions, TotalVolumeErrorTable2D) {
    table<2>({{"rectangle", 0.7, {0.05, 0.025, 0.0125}}, {"disk", pi, {0.05, 0.025, 0.0125}}});
}

TEST(VolumeDefinitions, TotalVolumeErrorTable3D) {
    table<3>({{"box", 0.7, {0.1, 0.07, 0.05}}, {"ball", 4 * pi / 3, {0.14, 0.1, 0.07}}});
}

TEST(VolumeDefinitions, DelaunayDualIsWithinATenthOfAPercentOfTheFineBall) {
    // The acceptance bound on the ball, where the complex's deficit is -0.55 dx^2 (58 000 points).
    const double dx = 0.04;
    const Cloud<3> c = ballCloud<3>(dx);
    FluidComplex<3> complex;
    complex.build(c, 0.75);
    std::vector<double> v(c.size(), 0.0);
    volumeDefinition<3>("delaunayDual")->compute(c, complex, v);
    const double error = sum(v) / (4 * pi / 3) - 1;
    std::printf("    ball dx %g points %zu delaunayDual %+.3e\n", dx, c.size(), error);
    EXPECT_LT(std::abs(error), 1e-3);
}

TEST(VolumeDefinitions, VoronoiCellsOfALatticeAreTheGridCells) {
    // On a grid the Voronoi cell of every point is known: dx^D in the fluid, halved on each face of
    // the tank it lies on (the free surface included). Both Voronoi definitions must find it.
    for (const char* type : {"localVoronoi", "globalVoronoi"}) {
        {
            const double dx = 0.05;
            const Cloud<2> c = latticeTank<2>(dx);
            FluidComplex<2> complex;
            complex.build(c, 0.75);
            std::vector<double> v(c.size(), 0.0);
            volumeDefinition<2>(type)->compute(c, complex, v);
            for (std::size_t i = 0; i < c.size(); ++i)
                ASSERT_NEAR(v[i], dx * dx / (1 << facesOfLatticePoint(c.positions()[i])), 1e-12 * dx * dx)
                    << type << " " << c.positions()[i].transpose();
            EXPECT_NEAR(sum(v), 0.7, 1e-12) << type;
        }
        {
            const double dx = 0.1;
            const Cloud<3> c = latticeTank<3>(dx);
            FluidComplex<3> complex;
            complex.build(c, 0.75);
            std::vector<double> v(c.size(), 0.0);
            volumeDefinition<3>(type)->compute(c, complex, v);
            for (std::size_t i = 0; i < c.size(); ++i)
                ASSERT_NEAR(v[i], dx * dx * dx / (1 << facesOfLatticePoint(c.positions()[i])), 1e-10 * dx * dx * dx)
                    << type << " " << c.positions()[i].transpose();
            EXPECT_NEAR(sum(v), 0.7, 1e-10) << type;
        }
    }
}

TEST(VolumeDefinitions, GlobalVoronoiSharesOutExactlyTheComplex) {
    // The cells partition space, so their parts in the complex add up to it, also on a jittered
    // cloud (where cells reach beyond the fans: obtuse triangles) and in 3D.
    const double dx = 0.025;
    const Cloud<2> disk = jitteredDisk(dx, 0.2 * dx);
    FluidComplex<2> complex2;
    complex2.build(disk, 0.75);
    std::vector<double> v2(disk.size(), 0.0);
    GlobalVoronoiVolume<2>().compute(disk, complex2, v2);
    EXPECT_NEAR(sum(v2), complex2.volume(), 1e-12 * complex2.volume());
    for (std::size_t i = 0; i < disk.size(); ++i)
        EXPECT_GT(v2[i], 0) << i;

    Cloud<3> ball = ballCloud<3>(0.14);
    jitter(ball, PointKind::interior, 0.2 * 0.14);
    FluidComplex<3> complex3;
    complex3.build(ball, 0.75);
    std::vector<double> v3(ball.size(), 0.0);
    GlobalVoronoiVolume<3>().compute(ball, complex3, v3);
    EXPECT_NEAR(sum(v3), complex3.volume(), 1e-10 * complex3.volume());
    for (std::size_t i = 0; i < ball.size(); ++i)
        if (!complex3.isIsolated(i)) {
            EXPECT_GT(v3[i], 0) << i;
        }
}

TEST(VolumeDefinitions, LocalVoronoiStaysCloseToTheDiskOnAJitteredCloud) {
    const double dx = 0.025;
    const Cloud<2> c = jitteredDisk(dx, 0.2 * dx);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    std::vector<double> v(c.size(), 0.0);
    LocalVoronoiVolume<2>().compute(c, complex, v);
    const double error = sum(v) / pi - 1;
    std::printf("    jittered disk dx %g localVoronoi relative error %+.3e\n", dx, error);
    EXPECT_LT(std::abs(error), 2e-3);
    for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_GT(v[i], 0) << i;
}

TEST(VolumeDefinitions, EveryDefinitionKeepsIsolatedVolumesAndZeroesDryWalls) {
    const double dx = 0.05;
    Cloud<2> c = tankCloud<2>(dx);
    const std::size_t fluidCount = c.size();
    addDryWalls(c, dx);
    const std::size_t spray = c.add(Vec<2>(0.5, 3.0), PointKind::freeSurface, Vec<2>(0, 1), dx / spacingRatio);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    ASSERT_TRUE(complex.isIsolated(spray));
    initialiseMasses(c, complex);
    c.scalarField("mass")[spray] = 7.0; // its mass stays; its volume is frozen all the same
    for (const auto& [type, text] : volumeDictionaries()) {
        std::vector<double> v(c.size(), 1.0);
        v[spray] = 0.123;
        volumeDefinition<2>(type)->compute(c, complex, v);
        EXPECT_EQ(v[spray], 0.123) << type;
        std::size_t dry = 0;
        for (std::size_t i = fluidCount; i < c.size(); ++i) {
            if (i == spray) continue;
            if (complex.isActiveWall(i)) {
                EXPECT_GT(v[i], 0) << type << " " << c.positions()[i].transpose();
            } else {
                EXPECT_EQ(v[i], 0.0) << type << " " << c.positions()[i].transpose();
                ++dry;
            }
        }
        EXPECT_GT(dry, 0u) << type;
        for (std::size_t i = 0; i < fluidCount; ++i)
            EXPECT_GT(v[i], 0) << type << " " << i;
    }
}

TEST(VolumeDefinitions, SphereVolumeIsTheBallOfTheSpacing) {
    const Cloud<3> c = ballCloud<3>(0.2);
    FluidComplex<3> complex;
    complex.build(c, 0.75);
    const Dictionary d = Dictionary::readString("volume { type sphere; diameterFrom spacing; spacingRatio 0.37; }\n"
                                                "hVolume { type sphere; diameterFrom h; }",
                                                "fvSolution");
    std::vector<double> fromSpacing(c.size(), 0.0), fromH(c.size(), 0.0);
    makeVolumeDefinition<3>(d.subDict("volume"))->compute(c, complex, fromSpacing);
    makeVolumeDefinition<3>(d.subDict("hVolume"))->compute(c, complex, fromH);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (complex.isIsolated(i)) continue;
        const double h = c.h()[i];
        EXPECT_NEAR(fromSpacing[i], pi / 6 * std::pow(0.37 * h, 3), 1e-15) << i;
        EXPECT_NEAR(fromH[i], pi / 6 * h * h * h, 1e-15) << i;
    }
    // The default is diameterFrom spacing with the generator's ratio.
    const Dictionary bare = Dictionary::readString("volume { type sphere; }", "fvSolution");
    std::vector<double> v(c.size(), 0.0);
    makeVolumeDefinition<3>(bare.subDict("volume"))->compute(c, complex, v);
    EXPECT_EQ(v, fromSpacing);
    const Dictionary disk = Dictionary::readString("volume { type sphere; diameterFrom h; }", "fvSolution");
    const Cloud<2> c2 = tankCloud<2>(0.1);
    FluidComplex<2> complex2;
    complex2.build(c2, 0.75);
    std::vector<double> v2(c2.size(), 0.0);
    makeVolumeDefinition<2>(disk.subDict("volume"))->compute(c2, complex2, v2);
    EXPECT_NEAR(v2[0], pi / 4 * c2.h()[0] * c2.h()[0], 1e-15);
}

TEST(VolumeDefinitions, MassOverDensityIsTheMassesVolume) {
    Cloud<2> c = tankCloud<2>(0.05);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    std::vector<double>& m = c.scalarField("mass");
    for (std::size_t i = 0; i < c.size(); ++i)
        m[i] = 0.5 + 0.001 * static_cast<double>(i);
    std::vector<double> v(c.size(), 0.0);
    volumeDefinition<2>("massOverDensity")->compute(c, complex, v);
    for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_DOUBLE_EQ(v[i], m[i] / testRho) << i;
}

TEST(VolumeDefinitions, MassOverDensityWithoutMassesFailsNamingTheField) {
    const Cloud<2> c = tankCloud<2>(0.1);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    std::vector<double> v(c.size(), 0.0);
    try {
        volumeDefinition<2>("massOverDensity")->compute(c, complex, v);
        FAIL() << "no RuntimeError";
    } catch (const RuntimeError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("massOverDensity"), std::string::npos) << what;
        EXPECT_NE(what.find("`mass`"), std::string::npos) << what;
        EXPECT_NE(what.find("representativeMass"), std::string::npos) << what;
    }
}

TEST(VolumeDefinitions, EveryDefinitionRejectsVolumesOfTheWrongSize) {
    Cloud<3> c = ballCloud<3>(0.3);
    FluidComplex<3> complex;
    complex.build(c, 0.75);
    initialiseMasses(c, complex);
    for (const auto& [type, text] : volumeDictionaries()) {
        std::vector<double> v(c.size() + 1, 0.0);
        try {
            volumeDefinition<3>(type)->compute(c, complex, v);
            ADD_FAILURE() << type << " accepted volumes of the wrong size";
        } catch (const RuntimeError& e) {
            EXPECT_NE(std::string(e.what()).find("the volumes " + std::to_string(c.size() + 1)), std::string::npos) << type << ": " << e.what();
        }
    }
}

TEST(VolumeDictionary, SelectsEveryDefinitionByItsType) {
    for (const auto& [type, text] : volumeDictionaries()) {
        EXPECT_EQ(volumeDefinition<2>(type)->name(), type);
        EXPECT_EQ(volumeDefinition<3>(type)->name(), type);
        EXPECT_NE(volumeSelector<3>().annotated().find(type), std::string::npos) << type;
    }
    EXPECT_NE(dynamic_cast<const LocalVoronoiVolume<2>*>(volumeDefinition<2>("localVoronoi").get()), nullptr);
    EXPECT_NE(dynamic_cast<const GlobalVoronoiVolume<3>*>(volumeDefinition<3>("globalVoronoi").get()), nullptr);
    EXPECT_NE(dynamic_cast<const SphereVolume<2>*>(volumeDefinition<2>("sphere").get()), nullptr);
    const auto mass = volumeDefinition<3>("massOverDensity");
    ASSERT_NE(dynamic_cast<const MassOverDensityVolume<3>*>(mass.get()), nullptr);
    EXPECT_EQ(dynamic_cast<const MassOverDensityVolume<3>*>(mass.get())->rho(), testRho);
}

TEST(VolumeDictionary, AnUnknownTypeListsEveryValidType) {
    const Dictionary d = Dictionary::readString("volume\n{\n    type voronoi;\n}\n", "fvSolution");
    try {
        makeVolumeDefinition<3>(d.subDict("volume"));
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.keyword(), "type");
        EXPECT_NE(what.find("fvSolution:3"), std::string::npos) << what;
        for (const auto& [type, text] : volumeDictionaries())
            EXPECT_NE(what.find(type), std::string::npos) << type << ": " << what;
    }
}

TEST(VolumeDictionary, RejectsBadKeysOfTheDefinitions) {
    // Each error names the key at fault (and its line: the dictionary's where a key is missing).
    for (const auto& [text, keyword, where] : std::vector<std::array<std::string, 3>>{
             {"volume\n{\n type massOverDensity;\n}\n", "rho", "fvSolution:2"},                 // required
             {"volume\n{\n type massOverDensity;\n rho -1;\n}\n", "rho", "fvSolution:4"},      // and positive
             {"volume\n{\n type sphere;\n diameterFrom radius;\n}\n", "diameterFrom", "fvSolution:4"}, // spacing or h
             {"volume\n{\n type sphere;\n spacingRatio 0;\n}\n", "spacingRatio", "fvSolution:4"},      // in (0, 1]
             {"volume\n{\n type localVoronoi;\n spacingRatio 0.37;\n}\n", "spacingRatio", "fvSolution:4"}, // no keys
             {"volume\n{\n type globalVoronoi;\n rho 1000;\n}\n", "rho", "fvSolution:4"},               // no keys
         }) {
        const Dictionary d = Dictionary::readString(text, "fvSolution");
        try {
            makeVolumeDefinition<2>(d.subDict("volume"));
            ADD_FAILURE() << "accepted: " << text;
        } catch (const InputError& e) {
            EXPECT_EQ(e.keyword(), keyword) << e.what();
            EXPECT_EQ(e.where().str(), where) << e.what();
            EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
        }
    }
}
