// SPDX-License-Identifier: GPL-3.0-or-later
// ProcessorDirectories: the processor<N> folders of a decomposed case (OpenFOAM's layout).
//
// Usage:
//     const auto dirs = processorDirectories(theCase.root());   // processor0 ... processorN-1
//     const Case mine(processorDirectory(theCase.root(), world.rank()));
//
// Notes: each processor<N> folder is a case of its own as far as time folders go (<time>/cloud.vtp,
// <time>/uniform/time, cloud.pvd); system/ and constant/ stay in the case. processorDirectories throws an
// InputError (keyword -case) when there is none or the numbers have a gap.
#pragma once

#include <filesystem>
#include <vector>

namespace conflux {

std::filesystem::path processorDirectory(const std::filesystem::path& caseRoot, int rank);
/// The processor folders of the case in rank order; an empty list when the case is not decomposed.
std::vector<std::filesystem::path> existingProcessorDirectories(const std::filesystem::path& caseRoot);
/// As existingProcessorDirectories, but none or a gap is an InputError.
std::vector<std::filesystem::path> processorDirectories(const std::filesystem::path& caseRoot);
/// Copy what a time folder holds besides cloud.vtp (uniform/time: the run's ledger, step and ids) into `to`.
void copyTimeExtras(const std::filesystem::path& from, const std::filesystem::path& to);

} // namespace conflux
