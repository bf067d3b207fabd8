// SPDX-License-Identifier: GPL-3.0-or-later
// Small solver cases for the flow tests: a case directory in a temporary folder (core's TempDir;
// dictionaries from strings, the cloud from the real generator) and a runner stepping the solver as meshfreeFoam does.
//
// Usage:
//     TestCase c(pointCloudDictText, control(1.0, 0.25), gfdmSolutionText);
//     SolverRun<2> run(c);  run.steps(5);  run.toEnd();  run.solver().cloud() ...
#pragma once

#include "cloud/CloudIO.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/TimeControl.hpp"
#include "flow/FlowSolver.hpp"

#include "../core/TestSupport.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace conflux::test {

/// The sum of the representative masses of every point of the cloud (walls included).
template <int D> double totalMass(const Cloud<D>& cloud) {
    double m = 0;
    for (double x : cloud.scalarField("mass")) m += x;
    return m;
}

/// How far two clouds of the same run are apart: the same ids in the same order, the largest distance between
/// their points and difference of their masses (a restart against the run that went on).
struct CloudDifference {
    bool sameIds = false;
    double position = 0, mass = 0;
};
template <int D> CloudDifference difference(const Cloud<D>& a, const Cloud<D>& b) {
    CloudDifference d;
    d.sameIds = a.ids() == b.ids();
    if (!d.sameIds) d.position = d.mass = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; d.sameIds && i < a.size(); ++i) {
        d.position = std::max(d.position, (a.positions()[i] - b.positions()[i]).norm());
        d.mass = std::max(d.mass, std::abs(a.scalarField("mass")[i] - b.scalarField("mass")[i]));
    }
    return d;
}

inline std::string control(double endTime, double writeInterval) {
    return "startFrom latestTime; endTime " + std::to_string(endTime) +
           "; deltaT 1e-4; maxCo 0.2; writeControl adjustableRunTime; writeInterval " + std::to_string(writeInterval) +
           ";\n";
}

class TestCase : public TempDir {
public:
    /// files: more (path, text) pairs written before the cloud is generated (an STL its pointCloudDict reads).
    TestCase(const std::string& pointCloudDict, const std::string& controlDict, const std::string& gfdmSolution,
             const std::string& transport = "rho 1000; nu 1e-6;", const std::string& g = "value (0 -9.81);",
             const std::vector<std::pair<std::string, std::string>>& files = {}) {
        for (const auto& [file, text] : files)
            write(file, text);
        write("system/pointCloudDict", pointCloudDict);
        write("system/controlDict", controlDict);
        write("system/gfdmSolution", gfdmSolution);
        write("system/gfdmSchemes", "stencil { weightCoeff 4; }"); // as the solver tutorials (see their gfdmSchemes)
        write("constant/transportProperties", transport);
        write("constant/g", g);
        const Dictionary d = Dictionary::readFile(path() / "system/pointCloudDict");
        const int dimension = d.get<int>("dimension");
        if (dimension == 2) writeCloud(generatePointCloud(readPointCloudSpec<2>(d)), path() / "0" / "cloud.vtp", 0.0);
        else writeCloud(generatePointCloud(readPointCloudSpec<3>(d)), path() / "0" / "cloud.vtp", 0.0);
    }

    void setControl(const std::string& text) { write("system/controlDict", text); }

    /// Give every fluid point of the initial cloud the velocity u (a fluid moving with its tank).
    template <int D>
    void setInitialVelocity(const Vec<D>& u) const {
        setInitialVelocity<D>([&](const Vec<D>&) { return u; });
    }
    /// Give every fluid point x of the initial cloud the velocity u(x).
    template <int D, class Field>
    void setInitialVelocity(const Field& u) const {
        const auto file = path() / "0" / "cloud.vtp";
        Cloud<D> cloud = readCloud<D>(file);
        auto& v = cloud.vectorField("velocity");
        for (std::size_t i = 0; i < cloud.size(); ++i)
            if (cloud.kinds()[i] != PointKind::wall) v[i] = u(cloud.positions()[i]);
        writeCloud(cloud, file, 0.0);
    }
};

template <int D>
class SolverRun {
public:
    explicit SolverRun(const TestCase& c)
        : case_(c.path()), time_(case_, case_.readSystem("controlDict")), solver_(case_, time_),
          functions_(case_, time_.functions(), time_.startTime(), solver_.initialVolume()) {
        solver_.measureVolumeChanges(functions_.needVolumeChanges());
    }

    /// One time step of meshfreeFoam's loop.
    void step() {
        time_.advance(time_.nextDeltaT(solver_.stableDeltaT()));
        solver_.movePoints();
        solver_.updateFluid();
        solver_.managePoints();
        solver_.updateVolumes();
        solver_.updateMasses();
        solver_.solveFlow();
        solver_.correctVolume();
        functions_.execute(solver_.fields());
        if (time_.writeTime()) solver_.write();
    }
    void steps(int n) {
        for (int k = 0; k < n && time_.running(); ++k) step();
    }
    void toEnd() {
        while (time_.running()) step();
    }

    FlowSolver<D>& solver() { return solver_; }
    TimeControl& time() { return time_; }
    FunctionObjects<D>& functions() { return functions_; }

    double highestFluidPoint() const { return extreme(D - 1); }
    double largestFluidX() const { return extreme(0); }

private:
    double extreme(int axis) const {
        const Cloud<D>& c = solver_.cloud();
        double m = -1e300;
        for (std::size_t i = 0; i < c.size(); ++i)
            if (c.kinds()[i] != PointKind::wall) m = std::max(m, c.positions()[i][axis]);
        return m;
    }
    Case case_;
    TimeControl time_;
    FlowSolver<D> solver_;
    FunctionObjects<D> functions_;
};

} // namespace conflux::test
