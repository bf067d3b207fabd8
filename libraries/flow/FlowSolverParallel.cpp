// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's decomposed run (meshfreeFoam -parallel): the region, the halo and its renewals, and the sums over
// the ranks. The scheme is in FlowSolver.hpp. In the serial run every function here is the identity or a no-op.
#include "flow/FlowSolver.hpp"
#include "flow/FlowSolverSubdomain.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/OwnedSimplices.hpp"

#include <algorithm>

namespace conflux {

namespace {

// The halo's width in units of the largest h: one step's reach at an own point. The complex and the free surface
// look 2 alpha h around (alpha <= 1 for every tutorial), point management's merges, deletions and fills rMax h,
// the masses' exchange three supports (the ζ of both ends of a pair, their outflow caps), the volumes the complex's,
// the stencils widenFactor h (1.25), and each of these reads what the one before left at its points. ActiveSystem
// alone needs 2 h (the ParallelActiveSystem test). Measured on the dam break (tutorials/damBreak with every solver
// tolerance at 1e-13, to t = 0.2 s, 2 ranks against 1): with 6, 8 and 12 the volume is the serial one to its 9
// printed digits until t = 0.15 at least (with 6 until 0.186), and the runs part where a point management decision
// falls the other way on round-off (the splash amplifies it); with 4 a merge differed at 0.164.
constexpr double haloReach = 6;

} // namespace

template <int D> std::size_t FlowSolver<D>::owned() const {
    return subdomain_ && subdomain_->halo ? subdomain_->halo->owned() : cloud_.size();
}

template <int D> const Communicator& FlowSolver<D>::communicator() const {
    static const Communicator self = Communicator::world();
    return subdomain_ ? subdomain_->world : self;
}

template <int D> bool FlowSolver<D>::anywhere(bool here) const {
    return subdomain_ ? subdomain_->world.max(here ? 1 : 0) > 0 : here;
}
template <int D> double FlowSolver<D>::sumOverRanks(double x) const { return subdomain_ ? subdomain_->world.sum(x) : x; }
template <int D> double FlowSolver<D>::maxOverRanks(double x) const { return subdomain_ ? subdomain_->world.max(x) : x; }
template <int D> double FlowSolver<D>::minOverRanks(double x) const { return subdomain_ ? subdomain_->world.min(x) : x; }
template <int D> std::size_t FlowSolver<D>::sumOverRanks(std::size_t n) const {
    return subdomain_ ? static_cast<std::size_t>(subdomain_->world.sum(static_cast<std::int64_t>(n))) : n;
}

template <int D> double FlowSolver<D>::complexVolume() const {
    if (!subdomain_) return complex_.volume();
    return subdomain_->world.sum(ownedSimplexVolume(cloud_, complex_, owned()));
}

template <int D> Cloud<D> FlowSolver<D>::ownedPart(const Cloud<D>& cloud, std::size_t own) const {
    Cloud<D> part = emptyLike(cloud);
    part.reserve(own);
    for (std::size_t i = 0; i < std::min(own, cloud.size()); ++i) appendPoint(part, cloud, i);
    return part;
}

template <int D> void FlowSolver<D>::startSubdomain(const ParallelRun& parallel) {
    const Communicator& world = parallel.world;
    // What the decomposed step does not do yet: refused with the place that asks for it, on every rank alike.
    if (!injectors_.empty())
        throw InputError(SourceLocation{injectors_.file(), 0}, "injectors",
                         "no injectors in a decomposed run (meshfreeFoam -parallel does not release drops yet: run "
                         "the case on one process)",
                         "constant/injectionProperties");
    if (!open_.empty())
        throw InputError(SourceLocation{case_.system("gfdmSolution").string(), 0}, "walls",
                         "no inflow or outflow patches in a decomposed run (not available with -parallel yet: run the "
                         "case on one process)",
                         "an inflow or outflow patch");
    if (!boundaries_->thinWalls().empty())
        throw InputError(SourceLocation{case_.system("pointCloudDict").string(), 0}, "fluidSide",
                         "no thin walls (fluidSide both) in a decomposed run (not available with -parallel yet: run "
                         "the case on one process)",
                         "both");
    const DecompositionSettings settings = readDecompositionSettings(case_.system("decomposeCloudDict"));
    if (settings.subdomains != world.size())
        throw InputError(case_.readSystem("decomposeCloudDict").whereOf("numberOfSubdomains"), "numberOfSubdomains",
                         "the number of ranks, " + std::to_string(world.size()) + " (mpirun -np " +
                             std::to_string(settings.subdomains) + ")",
                         std::to_string(settings.subdomains));
    subdomain_ = std::make_unique<Subdomain>(settings, world);
    // The regions of this run's partition of the points as decomposeCloud left them (the same method: the same
    // regions, give or take the points on a cut).
    const Migration m = subdomain_->decomposition.balance(cloud_);
    const std::size_t moved = sumOverRanks(m.arrived);
    Log::info("Decomposed run on " + std::to_string(world.size()) + " ranks (" + toString(settings.method) + "): " +
              std::to_string(moved) + " points changed rank at the start; imbalance " +
              std::to_string(subdomain_->decomposition.imbalance(cloud_)));
    double hMax = 0;
    for (double h : cloud_.h()) hMax = std::max(hMax, h);
    subdomain_->halo.emplace(Halo<D>::append(cloud_, haloReach * maxOverRanks(hMax), world));
    active_->distribute(&*subdomain_->halo, world);
}

template <int D> void FlowSolver<D>::renewHalo() {
    if (!subdomain_) return;
    Subdomain& s = *subdomain_;
    s.halo->remove(cloud_);
    s.decomposition.migrate(cloud_);
    // The fluid moves, the regions stay: when one rank carries too much, new regions.
    const double imbalance = s.decomposition.imbalance(cloud_);
    if (imbalance > s.decomposition.settings().maxImbalance) {
        s.decomposition.balance(cloud_);
        ++s.rebalances;
        Log::info("Rebalanced at t = " + Case::timeName(time_.time()) + ": imbalance " + std::to_string(imbalance) +
                  " > maxImbalance, now " + std::to_string(s.decomposition.imbalance(cloud_)));
    }
    double hMax = 0;
    for (double h : cloud_.h()) hMax = std::max(hMax, h);
    s.halo.emplace(Halo<D>::append(cloud_, haloReach * maxOverRanks(hMax), s.world));
    active_->distribute(&*s.halo, s.world);
}

template <int D>
void FlowSolver<D>::renewHaloAfterManagement(std::size_t firstAdded, const std::vector<bool>& remove,
                                              std::int64_t counterBefore) {
    Subdomain& s = *subdomain_;
    const std::size_t own = s.halo->owned();
    const int me = s.world.rank();
    // Kept: own points that were not flagged, then the new points in this rank's region.
    std::vector<bool> drop(cloud_.size(), false);
    std::size_t ownRemoved = 0, keptNew = 0;
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
        if (i < own) {
            drop[i] = remove[i];
            ownRemoved += remove[i];
        } else if (i < firstAdded) {
            drop[i] = true; // the halo: its owners' business
        } else {
            drop[i] = (i < remove.size() && remove[i]) || s.decomposition.ownerOf(cloud_.positions()[i]) != me;
            keptNew += !drop[i];
        }
    }
    cloud_.remove(drop);
    const std::size_t survivors = cloud_.size() - keptNew;
    assignNewIds(cloud_, survivors, counterBefore, s.world);
    s.decomposition.migrate(cloud_); // merged points moved (to a midpoint), maybe out of the region
    double hMax = 0;
    for (double h : cloud_.h()) hMax = std::max(hMax, h);
    s.halo.emplace(Halo<D>::append(cloud_, haloReach * maxOverRanks(hMax), s.world));
    active_->distribute(&*s.halo, s.world);
    report_.removed = sumOverRanks(ownRemoved);
    report_.added = sumOverRanks(keptNew);
}

#define CONFLUX_FLOW_SOLVER_PARALLEL(D)                                                                          \
    template std::size_t FlowSolver<D>::owned() const;                                                            \
    template const Communicator& FlowSolver<D>::communicator() const;                                             \
    template bool FlowSolver<D>::anywhere(bool) const;                                                            \
    template double FlowSolver<D>::sumOverRanks(double) const;                                                    \
    template double FlowSolver<D>::maxOverRanks(double) const;                                                    \
    template double FlowSolver<D>::minOverRanks(double) const;                                                    \
    template std::size_t FlowSolver<D>::sumOverRanks(std::size_t) const;                                          \
    template double FlowSolver<D>::complexVolume() const;                                                         \
    template Cloud<D> FlowSolver<D>::ownedPart(const Cloud<D>&, std::size_t) const;                               \
    template void FlowSolver<D>::startSubdomain(const ParallelRun&);                                              \
    template void FlowSolver<D>::renewHalo();                                                                     \
    template void FlowSolver<D>::renewHaloAfterManagement(std::size_t, const std::vector<bool>&, std::int64_t);
CONFLUX_FLOW_SOLVER_PARALLEL(2)
CONFLUX_FLOW_SOLVER_PARALLEL(3)
#undef CONFLUX_FLOW_SOLVER_PARALLEL

} // namespace conflux
