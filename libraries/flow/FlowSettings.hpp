// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSettings: what the meshfreeFoam solver reads besides controlDict — system/gfdmSolution (the
// solution settings), constant/transportProperties and constant/g.
//
// Usage (system/gfdmSolution; -printDict gfdmSolution shows every key with its default):
//     movement            secondOrder;   // secondOrder (M2, METHOD §5) | firstOrder (M1) | frozen (points fixed)
//     divergenceFeedback  0;             // β of METHOD §4.4: the last step's divergence fed back, in [0, 1]
//     correctionLimit     2;             // corrected speed <= 2 x the largest predicted speed around (0: off)
//     freeSurface         { alpha 0.6; }                  // admissible circumradius / h (METHOD §6.2)
//     pointManagement     { enabled yes; rMin 0.2; rMax 0.45; }   // METHOD §7
//     volume              { type delaunayDual; }          // the point volume (libraries/volumes)
//     representativeMass  { enabled no; alphaK 2; smoothing yes; }    // the paper's §5 (libraries/masses)
//     volumeCorrection    { enabled no; gamma 0.01; method displacement; maxDisplacement 0.5; tolerance 1e-4;
//                           surfaceDisplacement 0; }
//                                        // §6 (needs representativeMass); maxDisplacement in h (skip beyond)
//     walls               { tank { type slip; } }         // one entry per wall patch: slip | noSlip | movingWall
//     pressure            { solver gmres; preconditioner boomerAMG; tolerance 1e-8; }
//     velocity            { solver bicgstab; preconditioner jacobi; tolerance 1e-10; }
//
//   constant/transportProperties:   rho 1000;  nu 1e-6;      // kg/m^3, m^2/s (nu >= 0)
//   constant/g:                     value (0 -9.81);         // m/s^2, as many components as the case
//
//     FlowSettings<2> s = readFlowSettings<2>(theCase, cloud.wallPatches());
//
// Notes: every wall patch of the cloud needs an entry in `walls` and every entry must name a patch
// of the cloud (InputError with file:line otherwise); its `type` selects its BoundaryCondition
// (-printDict wall). The pressure systems (hydrostatic and dynamic
// share one matrix) use `pressure`; the implicit viscous predictor uses `velocity` (with ν = 0 it is
// skipped: the predictor is explicit).
#pragma once

#include "cloud/PointManagement.hpp"
#include "core/Case.hpp"
#include "core/Keys.hpp"
#include "flow/BoundaryCondition.hpp"
#include "geometry/Shape.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "masses/RepresentativeMasses.hpp"

#include <memory>
#include <string>
#include <vector>

namespace conflux {

enum class Movement { secondOrder, firstOrder, frozen };
/// How the volume correction acts (the paper's §6.2): an artificial displacement of the points after the flow
/// step (velocity and pressure untouched), or the artificial divergence added to the projection; geometric: a
/// displacement after the flow step too, the least one that changes each fluid point's share of the complex by its
/// ask (GeometricCorrection.hpp).
enum class CorrectionMethod { displacement, pressure, geometric };
const char* toString(Movement movement);

struct VolumeCorrectionSettings {
    bool enabled = false;
    double gamma = 0.01; ///< the largest relative volume change asked of a point per step (Eq. 25, both signs)
    CorrectionMethod method = CorrectionMethod::displacement;
    /// a step whose displacement would move a point further than this (in h) is skipped (see correctVolume)
    double maxDisplacement = 0.5;
    /// relative residual of the artificial-pressure solve: the displacement asks at most gamma of a point's
    /// volume per step, so a few digits of it are all the volume needs
    double tolerance = 1e-4;
    /// method displacement: the free-surface points also move along their normals by this share of the volume
    /// they ask (FlowSolver::displaceSurface; 0: off)
    double surfaceDisplacement = 0;
    /// method displacement: hand the volume asked of wall rows (and, with AndSurface, of free-surface rows) to the
    /// interior rows of their supports, whose divergence the solve does deliver (FlowSolver::handOverAsks); method
    /// geometric (walls only): a wall point's ask to the fluid corners of its simplices (GeometricCorrection)
    enum class BoundaryAsks : std::uint8_t { dropped, walls, wallsAndSurface } boundaryAsks = BoundaryAsks::dropped;
};

template <int D>
struct FlowSettings {
    Movement movement = Movement::secondOrder;
    double divergenceFeedback = 0;
    double correctionLimit = 2; ///< corrected speed <= this x the largest predicted speed around (0: off)
    double alphaFS = 0.6;
    double closingAlphaFS = 0.45; ///< for simplices bridging a gap of the last step (FluidComplex::build); alphaFS: off
    bool managePoints = true;
    PointManagementSettings management;
    Dictionary volume;                      ///< the checked `volume { type ...; }` sub-dictionary
    MassSettings masses;
    VolumeCorrectionSettings correction;
    /// per wall patch of the cloud, in its order: its condition, and where its type was selected
    std::vector<std::shared_ptr<const BoundaryCondition<D>>> wallConditions;
    std::vector<SourceLocation> wallConditionsAt;
    LinearSolverSettings pressure;
    LinearSolverSettings velocity;
    double rho = 1000; ///< kg/m^3
    double nu = 1e-6;  ///< m^2/s
    Vec<D> g = Vec<D>::Zero();
};

/// The declared keys of system/gfdmSolution, constant/transportProperties and constant/g.
const Keys& gfdmSolutionKeys();
const Keys& transportPropertiesKeys();
const Keys& gravityKeys();

/// Read and check the three files of `theCase` for a cloud with these wall patches.
template <int D>
FlowSettings<D> readFlowSettings(const Case& theCase, const std::vector<std::string>& wallPatches);

extern template FlowSettings<2> readFlowSettings<2>(const Case&, const std::vector<std::string>&);
extern template FlowSettings<3> readFlowSettings<3>(const Case&, const std::vector<std::string>&);

} // namespace conflux
