// SPDX-License-Identifier: GPL-3.0-or-later
// Delaunay-dual point volumes (METHOD.md §9.2): totals against exact areas and volumes
// (validation-data.md §H.3), frozen volumes of isolated points, dry walls, the `volume` dictionary.
#include "../cloud/FluidComplexTestSupport.hpp"

#include "volumes/DelaunayDualVolume.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>

using namespace conflux;
using namespace conflux::test;

namespace {

constexpr double pi = std::numbers::pi;

template <int D> std::vector<double> volumesOf(const Cloud<D>& c, const FluidComplex<D>& complex) {
    std::vector<double> v(c.size(), 0.0);
    DelaunayDualVolume<D>().compute(c, complex, v);
    return v;
}

template <int D> double total(const Cloud<D>& c, double alphaFS = 0.75) {
    FluidComplex<D> complex;
    complex.build(c, alphaFS);
    const std::vector<double> v = volumesOf(c, complex);
    return std::accumulate(v.begin(), v.end(), 0.0);
}

} // namespace

TEST(DelaunayDualVolume, SumsToTheWaterInTheTankToRoundOff) {
    for (double dx : {0.05, 0.025, 0.0125}) {
        const Cloud<2> c = tankCloud<2>(dx);
        const double sum = total(c);
        std::printf("    tank 2D dx %-7g points %6zu  sum V %.15f  relative error %.2e\n", dx, c.size(), sum,
                    sum / 0.7 - 1);
        EXPECT_NEAR(sum / 0.7, 1.0, 1e-12) << "dx " << dx;
    }
}

TEST(DelaunayDualVolume, SumsToTheDiskAreaWithinATenthOfAPercent) {
    // The complex is the inscribed polygon: a deficit of second order, measured 0.167 dx^2.
    for (double dx : {0.05, 0.025, 0.0125}) {
        const Cloud<2> c = ballCloud<2>(dx);
        const double error = total(c) / pi - 1;
        std::printf("    disk dx %-7g points %6zu  relative error %+.3e  error / dx^2 %+.3f\n", dx, c.size(), error,
                    error / (dx * dx));
        EXPECT_LT(std::abs(error), 1e-3) << "dx " << dx;
        EXPECT_LT(error, 0) << "dx " << dx;
        EXPECT_GT(error, -0.2 * dx * dx) << "dx " << dx;
    }
}

TEST(DelaunayDualVolume, SumsToTheBoxInTheTankToRoundOff) {
    for (double dx : {0.1, 0.05}) {
        Cloud<3> c = tankCloud<3>(dx);
        const double raw = total(c) / 0.7 - 1;
        removeInteriorNearTankWalls(c, dx);
        const double sum = total(c);
        std::printf("    tank 3D dx %-7g points %6zu  relative error %.2e (generated cloud: %.2e)\n", dx, c.size(),
                    sum / 0.7 - 1, raw);
        EXPECT_NEAR(sum / 0.7, 1.0, 1e-12) << "dx " << dx;
        // The generated cloud's near-wall slivers (see removeInteriorNearTankWalls): measured
        // -2.1e-4 (dx 0.1) and -2.8e-5 (dx 0.05).
        EXPECT_LT(std::abs(raw), 5e-4) << "dx " << dx;
    }
}

TEST(DelaunayDualVolume, SumsToTheBallVolumeWithinMeasuredError) {
    // The inscribed polyhedron: measured -0.55 dx^2 at dx 0.1 and 0.07.
    for (double dx : {0.1, 0.07}) {
        const Cloud<3> c = ballCloud<3>(dx);
        const double error = total(c) / (4 * pi / 3) - 1;
        std::printf("    ball dx %-7g points %6zu  relative error %+.3e  error / dx^2 %+.3f\n", dx, c.size(), error,
                    error / (dx * dx));
        EXPECT_LT(error, 0) << "dx " << dx;
        EXPECT_GT(error, -0.7 * dx * dx) << "dx " << dx;
    }
}

TEST(DelaunayDualVolume, StaysCloseToTheDiskAreaOnAJitteredCloud) {
    const double dx = 0.025;
    Cloud<2> c = jitteredDisk(dx, 0.2 * dx);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    const std::vector<double> v = volumesOf(c, complex);
    const double sum = std::accumulate(v.begin(), v.end(), 0.0);
    std::printf("    jittered disk dx %g relative error %+.3e\n", dx, sum / pi - 1);
    EXPECT_NEAR(sum, complex.volume(), 1e-12 * sum);
    EXPECT_LT(std::abs(sum / pi - 1), 2e-3); // measured +8.8e-4
    for (std::size_t i = 0; i < c.size(); ++i)
        EXPECT_GT(v[i], 0) << i;
}

TEST(DelaunayDualVolume, KeepsThePreviousVolumeOfIsolatedPointsAndZeroesDryWalls) {
    const double dx = 0.05;
    Cloud<2> c = tankCloud<2>(dx);
    const std::size_t fluidCount = c.size();
    addDryWalls(c, dx);
    const std::size_t spray = c.add(Vec<2>(0.5, 3.0), PointKind::freeSurface, Vec<2>(0, 1), dx / spacingRatio);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    ASSERT_TRUE(complex.isIsolated(spray));
    std::vector<double> v(c.size(), 1.0);
    v[spray] = 0.123;
    DelaunayDualVolume<2>().compute(c, complex, v);
    EXPECT_EQ(v[spray], 0.123);
    std::size_t dry = 0;
    for (std::size_t i = fluidCount; i < c.size(); ++i) {
        if (i == spray) continue;
        if (complex.isActiveWall(i)) {
            EXPECT_GT(v[i], 0) << c.positions()[i].transpose();
        } else {
            EXPECT_EQ(v[i], 0.0) << c.positions()[i].transpose();
            ++dry;
        }
    }
    EXPECT_GT(dry, 0u);
    // Everything else adds up to the complex.
    double sum = 0;
    for (std::size_t i = 0; i < c.size(); ++i)
        if (i != spray) sum += v[i];
    EXPECT_NEAR(sum, complex.volume(), 1e-12);
}

TEST(DelaunayDualVolume, RejectsVolumesOfTheWrongSize) {
    const Cloud<2> c = tankCloud<2>(0.05);
    FluidComplex<2> complex;
    complex.build(c, 0.75);
    std::vector<double> v(c.size() - 1, 0.0);
    try {
        DelaunayDualVolume<2>().compute(c, complex, v);
        ADD_FAILURE() << "volumes of the wrong size accepted";
    } catch (const RuntimeError& e) {
        EXPECT_NE(std::string(e.what()).find("the volumes " + std::to_string(c.size() - 1)), std::string::npos) << e.what();
    }
}

TEST(VolumeDictionary, SelectsTheDelaunayDualVolume) {
    // The Usage snippet of VolumeDefinition.hpp.
    const Dictionary d = Dictionary::readString("volume { type delaunayDual; }", "fvSolution");
    const auto def2 = makeVolumeDefinition<2>(d.subDict("volume"));
    const auto def3 = makeVolumeDefinition<3>(d.subDict("volume"));
    EXPECT_STREQ(def2->name(), "delaunayDual");
    EXPECT_STREQ(def3->name(), "delaunayDual");
    EXPECT_NE(dynamic_cast<const DelaunayDualVolume<2>*>(def2.get()), nullptr);
    EXPECT_EQ(volumeSelector<2>().family(), "volume");
    EXPECT_TRUE(volumeSelector<3>().hasType("delaunayDual"));
    EXPECT_NE(volumeSelector<2>().annotated().find("delaunayDual"), std::string::npos);
}

TEST(VolumeDictionary, RejectsAnUnknownTypeListingTheValidOnes) {
    const Dictionary d = Dictionary::readString("volume\n{\n    type delaunayDaul;\n}\n", "fvSolution");
    try {
        makeVolumeDefinition<2>(d.subDict("volume"));
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.keyword(), "type");
        EXPECT_NE(what.find("fvSolution:3"), std::string::npos) << what;
        EXPECT_NE(what.find("delaunayDual"), std::string::npos) << what;
        EXPECT_NE(what.find("delaunayDaul"), std::string::npos) << what;
    }
}

TEST(VolumeDictionary, RejectsAMissingTypeAndUnknownKeys) {
    const Dictionary noType = Dictionary::readString("volume\n{\n}\n", "fvSolution");
    try {
        makeVolumeDefinition<3>(noType.subDict("volume"));
        ADD_FAILURE() << "a volume without a type accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "type") << e.what();
        EXPECT_EQ(e.where().file, "fvSolution") << e.what();
        EXPECT_NE(std::string(e.what()).find("delaunayDual"), std::string::npos) << e.what();
    }
    const Dictionary extra = Dictionary::readString("volume\n{\n    type delaunayDual;\n    alpha 1;\n}\n", "fvSolution");
    try {
        makeVolumeDefinition<2>(extra.subDict("volume"));
        ADD_FAILURE() << "an unknown key accepted";
    } catch (const InputError& e) {
        EXPECT_EQ(e.keyword(), "alpha") << e.what();
        EXPECT_EQ(e.where().str(), "fvSolution:4") << e.what();
    }
}
