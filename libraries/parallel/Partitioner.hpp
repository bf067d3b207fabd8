// SPDX-License-Identifier: GPL-3.0-or-later
// Partitioner: which subdomain each point of a cloud belongs to, from Zoltan's geometric partitioners
// (recursive coordinate bisection, recursive inertial bisection, Hilbert space-filling curve).
//
// Usage (system/decomposeCloudDict; -printDict decomposeCloudDict is the reference):
//     numberOfSubdomains 2;
//     method             rcb;        // rcb | rib | hsfc
//
//     const DecompositionSettings s = readDecompositionSettings(theCase.system("decomposeCloudDict"));
//     const std::vector<int> part = partitionPoints<D>(cloud.positions(), cloud.ids(), weights, s, world);
//
// Notes: collective over the communicator: each rank passes its own points (decomposeCloud: all of them on
// the one rank) and gets each one's subdomain in [0, numberOfSubdomains), which need not equal the number
// of ranks. A fluid point weighs 1, a wall point wallPointWeight (dry walls cost a step little: a weight
// below 1 balances the fluid rather than the points). The same points in the same order give the same parts (Zoltan's
// bisections are deterministic). Zoltan's errors are RuntimeErrors naming the call.
#pragma once

#include "core/Keys.hpp"
#include "geometry/Shape.hpp"
#include "linearSolvers/Communicator.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

enum class PartitionMethod { rcb, rib, hsfc };

struct DecompositionSettings {
    int subdomains = 1;
    PartitionMethod method = PartitionMethod::rcb;
    double imbalanceTolerance = 1.01; ///< largest subdomain / mean subdomain that Zoltan may leave
    double wallPointWeight = 1;       ///< a wall point's weight against a fluid point's 1
    double maxImbalance = 1.05;        ///< a parallel run partitions anew when the largest rank's weight / the mean exceeds it
};

/// The declared keys of system/decomposeCloudDict.
const Keys& decomposeCloudDictKeys();
/// Read and check a decomposeCloudDict (InputError with file:line for a missing or bad key).
DecompositionSettings readDecompositionSettings(const std::filesystem::path& file);
/// "rcb", "rib", "hsfc".
const char* toString(PartitionMethod method);

/// The subdomain of each of this rank's points (positions x, 64-bit global ids).
struct ZoltanHandle;

/// Zoltan's partitioner with its cuts kept: after partition(), partOf(x) is the part whose region holds a
/// position (any position, also one no point had), as the bisections or the curve drew the regions.
template <int D> class GeometricPartitioner {
public:
    GeometricPartitioner(const DecompositionSettings& settings, const Communicator& comm);
    ~GeometricPartitioner();
    GeometricPartitioner(GeometricPartitioner&&) noexcept;
    GeometricPartitioner& operator=(GeometricPartitioner&&) noexcept;

    /// The part of each of this rank's points (collective); weights empty: every point 1.
    std::vector<int> partition(const std::vector<Vec<D>>& x, const std::vector<std::int64_t>& ids,
                               const std::vector<double>& weights);
    /// The part whose region holds x (after a partition(); RuntimeError before). Not collective.
    int partOf(const Vec<D>& x) const;
    const DecompositionSettings& settings() const { return settings_; }

private:
    DecompositionSettings settings_;
    Communicator comm_;
    std::unique_ptr<ZoltanHandle> zoltan_;
    bool cut_ = false;
};

extern template class GeometricPartitioner<2>;
extern template class GeometricPartitioner<3>;

/// weights: one per point (empty: every point 1). One partition, its cuts forgotten.
template <int D>
std::vector<int> partitionPoints(const std::vector<Vec<D>>& x, const std::vector<std::int64_t>& ids,
                                 const std::vector<double>& weights, const DecompositionSettings& settings,
                                 const Communicator& comm);

extern template std::vector<int> partitionPoints<2>(const std::vector<Vec<2>>&, const std::vector<std::int64_t>&,
                                                    const std::vector<double>&, const DecompositionSettings&,
                                                    const Communicator&);
extern template std::vector<int> partitionPoints<3>(const std::vector<Vec<3>>&, const std::vector<std::int64_t>&,
                                                    const std::vector<double>&, const DecompositionSettings&,
                                                    const Communicator&);

} // namespace conflux
