// SPDX-License-Identifier: GPL-3.0-or-later
// FlowSolver's decomposed run (meshfreeFoam -parallel): the region, the halo and its renewals, and the sums over
// the ranks. The scheme is in FlowSolver.hpp. In the serial run every function here is the identity or a no-op.
#include "flow/FlowSolver.hpp"
#include "flow/FlowSolverSubdomain.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "flow/ActiveSystem.hpp"
#include "flow/Boundaries.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "parallel/CloudParts.hpp"
#include "parallel/OwnedSimplices.hpp"
#include "parallel/PointExchange.hpp"

#include <algorithm>
#include <cstdio>

namespace conflux {

namespace {

// The halo's width in units of the largest h: one step's reach at an own point. The complex and the free surface
// look 2 alpha h around (alpha <= 1 for every tutorial), point management's merges, deletions and fills rMax h,
// the masses' exchange three supports (the ζ of both ends of a pair, their outflow caps), the volumes the complex's,
// the stencils widenFactor h (1.25), and each of these reads what the one before left at its points. ActiveSystem
// alone needs 2 h (the ParallelActiveSystem test). Measured on the dam break (tutorials/damBreak with every solver
// tolerance at 1e-13, to t = 0.2 s, 2 ranks against 1): with 6, 8 and 12 the volume is the serial one to its 9
// printed digits until t = 0.15 at least (with 6 until 0.186), and the runs part where a point management decision
// falls the other way on round-off (the splash amplifies it); with 4 a merge differed at 0.164. Re-measured with the
// halo of occupied cells (tests/applications/parallel.sh): 4 loses the coarse 3D dam break's serial volume (1e-8),
// 3 the 2D dam break's points and masses as well.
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

template <int D> double FlowSolver<D>::complexVolume() const { return volumeOf(complex_); }

template <int D> double FlowSolver<D>::volumeOf(const FluidComplex<D>& complex) const {
    if (!subdomain_) return complex.volume();
    return subdomain_->world.sum(ownedSimplexVolume(cloud_, complex, owned()));
}

template <int D> bool FlowSolver<D>::counts(const Cloud<D>& cloud, const Simplex<D>& t, std::size_t own) const {
    if (!subdomain_) return true;
    std::uint32_t first = t.vertices[0];
    for (std::uint32_t k : t.vertices)
        if (cloud.ids()[k] < cloud.ids()[first]) first = k;
    return first < own;
}

template <int D> std::size_t FlowSolver<D>::ownedHere(std::size_t first, std::size_t count) const {
    std::size_t mine = 0;
    for (std::size_t i = first; i < first + count && i < cloud_.size(); ++i)
        mine += subdomain_->decomposition.ownerOf(cloud_.positions()[i]) == subdomain_->world.rank();
    return sumOverRanks(mine);
}

template <int D>
bool FlowSolver<D>::changesOwnPoints(std::size_t firstAdded, const std::vector<bool>& remove,
                                     const std::vector<std::uint32_t>& merged) const {
    for (std::size_t i = 0; i < std::min(owned(), remove.size()); ++i)
        if (remove[i]) return true;
    // A merge moves the point it keeps and averages its fields, also a halo point's: the renewal brings the owner's
    // back. (A merge among halo points is one their owners make too, as they see the same points around them.)
    if (!merged.empty()) return true;
    for (std::size_t i = firstAdded; i < cloud_.size(); ++i)
        if (!(i < remove.size() && remove[i]) && subdomain_->decomposition.ownerOf(cloud_.positions()[i]) == subdomain_->world.rank())
            return true;
    return false;
}

template <int D> std::vector<std::size_t> FlowSolver<D>::releasedHere(const Release& r) const {
    std::vector<std::size_t> points;
    if (!subdomain_) {
        for (std::size_t i = r.first; i < r.first + r.count; ++i) points.push_back(i);
        return points;
    }
    for (std::size_t i = 0; i < owned(); ++i)
        if (std::binary_search(r.ids.begin(), r.ids.end(), cloud_.ids()[i])) points.push_back(i);
    return points;
}

template <int D> std::string FlowSolver<D>::costTable() const {
    std::string table = timers_.table();
    if (!subdomain_) return table;
    const Communicator& world = subdomain_->world;
    // The phases every rank has seen, in rank 0's order, then the others' (a rank may have met one no other did).
    std::string mine;
    for (const std::string& name : timers_.phases()) mine += name + '\n';
    const std::vector<std::vector<char>> names =
        exchangeBytes(std::vector<std::vector<char>>(world.size(), std::vector<char>(mine.begin(), mine.end())), world);
    std::vector<std::string> phases;
    for (const std::vector<char>& list : names) {
        std::string name;
        for (char c : list) {
            if (c != '\n') {
                name += c;
                continue;
            }
            if (std::find(phases.begin(), phases.end(), name) == phases.end()) phases.push_back(name);
            name.clear();
        }
    }
    phases.push_back("total");
    std::size_t width = 5;
    for (const std::string& name : phases) width = std::max(width, name.size());
    const int w = static_cast<int>(width);
    char line[512];
    std::snprintf(line, sizeof line, "Over the %d ranks (the slowest sets the pace; the others wait in its collectives):\n  %-*s %12s %12s\n",
                  world.size(), w, "phase", "fastest [s]", "slowest [s]");
    table += line;
    for (const std::string& name : phases) {
        const double s = name == "total" ? timers_.total() : timers_.seconds(name);
        const double lo = world.min(s), hi = world.max(s);
        std::snprintf(line, sizeof line, "  %-*s %12.4f %12.4f\n", w, name.c_str(), lo, hi);
        table += line;
    }
    const std::int64_t steps = timers_.pointSteps();
    const std::int64_t least = world.min(steps), most = world.max(steps), all = world.sum(steps);
    std::snprintf(line, sizeof line, "  own point-steps per rank %lld to %lld (the most %.3f of the mean)\n",
                  static_cast<long long>(least), static_cast<long long>(most),
                  all > 0 ? static_cast<double>(most) * world.size() / static_cast<double>(all) : 1.0);
    table += line;
    return table;
}

template <int D> Cloud<D> FlowSolver<D>::ownedPart(const Cloud<D>& cloud, std::size_t own) const {
    Cloud<D> part = emptyLike(cloud);
    part.reserve(own);
    for (std::size_t i = 0; i < std::min(own, cloud.size()); ++i) appendPoint(part, cloud, i);
    return part;
}

template <int D> void FlowSolver<D>::startSubdomain(const ParallelRun& parallel) {
    const Communicator& world = parallel.world;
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
    subdomain_->hMax = maxOverRanks(hMax);
    subdomain_->halo.emplace(Halo<D>::append(cloud_, haloReach * subdomain_->hMax, world));
    active_->distribute(&*subdomain_->halo, world);
    const std::size_t halo = sumOverRanks(subdomain_->halo->size()), own = sumOverRanks(owned());
    char text[160];
    std::snprintf(text, sizeof text, "Halo of %g h_max: %zu points on all ranks, %.1f %% of the own points", haloReach, halo,
                  own > 0 ? 100.0 * static_cast<double>(halo) / static_cast<double>(own) : 0.0);
    Log::info(std::string(text) + " (each rank's phases run on its own points and its halo)");
}

template <int D> void FlowSolver<D>::renewHalo() {
    if (!subdomain_) return;
    ScopedPhase phase(timers_, "halo"); // the renewals' own line in the cost table (within move and management)
    Subdomain& s = *subdomain_;
    s.halo->remove(cloud_);
    // Points go to the owners of their regions when the pressure solver builds a fresh hierarchy anyway (its next
    // matrix), and at least every maxStepsOnTheirRank steps (with a fresh one then): in between a rank's pressure
    // rows are the same points, less those deleted and with those added, and the re-used hierarchy maps them as in
    // the serial run. A row that changed rank is new where it arrives (the hierarchy has it on the rank it left):
    // migrating every step, the 2D peer case's re-used solves took 11-13 iterations against 9 fresh (on a band of
    // 1.25 % of the rows moved across a cut, 17 against 7: HierarchyReuse.RowsThatChangeRank...). The halo is
    // built around where the points are, so a point a step or two past its region's cut is no different.
    constexpr std::size_t maxStepsOnTheirRank = 4;
    LinearSolver& pressure = active_->pressureSolver;
    s.migrates = pressure.setupDue() || ++s.stepsWithoutMigration >= maxStepsOnTheirRank;
    if (!s.migrates) {
        appendHalo();
        return;
    }
    if (!pressure.setupDue()) pressure.requestSetup();
    s.stepsWithoutMigration = 0;
    // What each own point cost the last step: a point of the fluid (or a wetted wall point) 1, a dry wall point
    // wallPointWeight (its neighbour search, the complex's candidates; decomposeCloud knew only the kinds).
    std::vector<double> cost = s.decomposition.weights(cloud_);
    for (std::size_t i = 0; i < cloud_.size() && i < inFluid_.size(); ++i)
        if (inFluid_[i]) cost[i] = 1;
    // The fluid moves, the regions stay: when one rank carries too much, new regions.
    const double imbalance = s.decomposition.imbalance(cost);
    if (imbalance > s.decomposition.settings().maxImbalance) {
        s.decomposition.balance(cloud_, cost);
        ++s.rebalances;
        char text[200];
        std::snprintf(text, sizeof text, "Rebalanced at t = %s: imbalance %.3f > maxImbalance (the costliest rank's own "
                      "points, a dry wall point wallPointWeight, over the mean)", Case::timeName(time_.time()).c_str(), imbalance);
        Log::info(text);
    } else {
        s.decomposition.migrate(cloud_);
    }
    appendHalo();
}

template <int D> void FlowSolver<D>::appendHalo() {
    Subdomain& s = *subdomain_;
    double hMax = 0;
    for (double h : cloud_.h()) hMax = std::max(hMax, h);
    s.hMax = maxOverRanks(hMax);
    s.halo.emplace(Halo<D>::append(cloud_, haloReach * s.hMax, s.world));
    active_->distribute(&*s.halo, s.world);
}

template <int D>
std::vector<std::int64_t> FlowSolver<D>::renewHaloAfterManagement(std::size_t firstAdded, const std::vector<bool>& remove,
                                                                  std::int64_t counterBefore) {
    ScopedPhase phase(timers_, "halo");
    Subdomain& s = *subdomain_;
    // The complex's points by id (ids are unique over the ranks and a point keeps its id), to find them after.
    std::vector<std::pair<std::int64_t, std::size_t>> before(complex_.size());
    for (std::size_t i = 0; i < before.size(); ++i) before[i] = {cloud_.ids()[i], i};
    std::sort(before.begin(), before.end());
    const std::size_t own = s.halo->owned();
    const int me = s.world.rank();
    // Kept: own points that were not flagged, then the new points in this rank's region.
    std::vector<bool> drop(cloud_.size(), false);
    std::size_t ownRemoved = 0, keptNew = 0;
    for (std::size_t i = 0; i < cloud_.size(); ++i) {
        if (i < own) {
            drop[i] = i < remove.size() && remove[i];
            ownRemoved += drop[i];
        } else if (i < firstAdded) {
            drop[i] = true; // the halo: its owners' business
        } else {
            drop[i] = (i < remove.size() && remove[i]) || s.decomposition.ownerOf(cloud_.positions()[i]) != me;
            keptNew += !drop[i];
        }
    }
    // The releases' points this rank keeps, by id once they have one (the migration below reorders the points).
    std::vector<std::pair<std::size_t, std::size_t>> kept; // (release, index among the kept new points)
    std::size_t k = 0;
    for (std::size_t i = firstAdded; i < drop.size(); ++i) {
        if (drop[i]) continue;
        for (std::size_t r = 0; r < releases_.size(); ++r)
            if (i >= releases_[r].first && i < releases_[r].first + releases_[r].count) kept.emplace_back(r, k);
        ++k;
    }
    cloud_.remove(drop);
    const std::size_t survivors = cloud_.size() - keptNew;
    assignNewIds(cloud_, survivors, counterBefore, s.world);
    for (const auto& [r, j] : kept) releases_[r].ids.push_back(cloud_.ids()[survivors + j]);
    for (Release& r : releases_) std::sort(r.ids.begin(), r.ids.end());
    if (s.migrates) s.decomposition.migrate(cloud_); // merged points moved (to a midpoint), maybe out of the region
    appendHalo();
    report_.removed = sumOverRanks(ownRemoved);
    report_.added = sumOverRanks(keptNew);
    // The halo is mostly the one before (the points moved with the move, not since): the complex is updated,
    // not built anew, as in the serial run.
    std::vector<std::int64_t> newIndex(before.size(), -1);
    for (std::size_t j = 0; j < cloud_.size(); ++j) {
        const auto at = std::lower_bound(before.begin(), before.end(), std::pair<std::int64_t, std::size_t>{cloud_.ids()[j], 0});
        if (at != before.end() && at->first == cloud_.ids()[j]) newIndex[at->second] = static_cast<std::int64_t>(j);
    }
    return newIndex;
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
    template double FlowSolver<D>::volumeOf(const FluidComplex<D>&) const;                                        \
    template bool FlowSolver<D>::counts(const Cloud<D>&, const Simplex<D>&, std::size_t) const;                  \
    template std::string FlowSolver<D>::costTable() const;                                                         \
    template std::vector<std::size_t> FlowSolver<D>::releasedHere(const Release&) const;                         \
    template std::size_t FlowSolver<D>::ownedHere(std::size_t, std::size_t) const;                               \
    template bool FlowSolver<D>::changesOwnPoints(std::size_t, const std::vector<bool>&,                           \
                                                  const std::vector<std::uint32_t>&) const;                        \
    template Cloud<D> FlowSolver<D>::ownedPart(const Cloud<D>&, std::size_t) const;                               \
    template void FlowSolver<D>::startSubdomain(const ParallelRun&);                                              \
    template void FlowSolver<D>::renewHalo();                                                                     \
    template void FlowSolver<D>::appendHalo();                                                                    \
    template std::vector<std::int64_t> FlowSolver<D>::renewHaloAfterManagement(std::size_t, const std::vector<bool>&, std::int64_t);
CONFLUX_FLOW_SOLVER_PARALLEL(2)
CONFLUX_FLOW_SOLVER_PARALLEL(3)
#undef CONFLUX_FLOW_SOLVER_PARALLEL

} // namespace conflux
