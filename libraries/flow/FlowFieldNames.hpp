// SPDX-License-Identifier: GPL-3.0-or-later
// FlowFieldNames: the named fields of the cloud the solver keeps (cloud.vtp arrays), shared by the files of
// FlowSolver. Internal to libraries/flow.
#pragma once

#include "cloud/Cloud.hpp"

namespace conflux::flowFields {

constexpr const char* velocityName = "velocity";
constexpr const char* accelerationName = "acceleration"; // a^n of the second-order movement
constexpr const char* pressureName = "pressure";
constexpr const char* dynamicPressureName = "dynamicPressure";
constexpr const char* volumeName = "volume";
constexpr const char* divergenceName = "divergence"; // GFDM div v after the projection
constexpr const char* massName = "mass";             // representative mass m̂ (libraries/masses)
constexpr const char* densityName = "density";       // representative density ρ̂ (Eq. 24)

inline bool isFluidKind(PointKind kind) { return kind != PointKind::wall; }

} // namespace conflux::flowFields
