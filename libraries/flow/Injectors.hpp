// SPDX-License-Identifier: GPL-3.0-or-later
// Injectors: fluid that enters a case as whole drops (the paper's §7.3, rain onto a plate), read from
// constant/injectionProperties; each release is booked in the solver's ledger (the expected volume and mass).
//
// Usage (constant/injectionProperties; meshfreeFoam -printDict injector lists the types and their keys):
//     injectors
//     {
//         rain
//         {
//             type       drops;
//             diameter   0.15;                                // a sphere (a disc in 2D) [m]
//             positions  ((-0.15 -0.1 0.9) (-0.15 0.1 0.9));  // the centres, taken in turn
//             // or:     region { type box; min (-0.2 -0.1 0.9); max (-0.1 0.1 0.9); }  seed 1;  // at random
//             period     0.1;                                 // s between releases (or: rate 10; drops per second)
//             start      0;                                   // the first release [s]
//             end        3;                                   // none after this time [s] (absent: to the end)
//             velocity   (0 0 0);                             // of a new drop [m/s]
//         }
//     }
//
//     Injectors<3> injectors(theCase, walls);           // none when the case has no constant/injectionProperties
//     std::vector<Release> r = injectors.inject(cloud, t, spec, walls, g);   // what is due by time t, appended
//
// A drop is released at times start + k period (k = 0, 1, ...; not after end) at its centre (the list taken in
// turn, or drawn in the region: k and the seed give the same centre in a restarted run), with the given
// velocity and the acceleration g, as a cloud of its own from the point generator at the case's spacing h(x)
// (pointCloudDict's spacing, spacingRatio and candidates; the seed plus k): interior points and free-surface
// points with their normals. A release due within a step appears at the end of that step (at most one step
// late). Its exact volume is π d³/6 (π d²/4 per metre in 2D): the paper's V_analytical counts whole drops.
//
// Errors: a drop that would touch a wall (its centre closer than d/2 + Δx/2 to a wall, or on the wrong side)
// is an InputError at `positions` (the list is checked at the start); one that would overlap fluid already there
// (closer than d/2 + Δx to a fluid point: the last drop has not fallen clear), or a region in which 100 draws
// found no place clear of walls and fluid, is a RuntimeError naming the injector's entry, the release and the
// reason: lower the rate or spread the positions. A negative or zero diameter, period or rate, both or neither of
// positions and region, of period and rate, and an end before start are InputErrors at the entry.
#pragma once

#include "cloud/Cloud.hpp"
#include "cloud/PointGenerator.hpp"
#include "core/Case.hpp"
#include "core/Selector.hpp"
#include "linearSolvers/Communicator.hpp"

#include <cstdint>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace conflux {

/// One release: the new points [first, first + count) of the cloud and the fluid volume they stand for.
struct Release {
    std::string injector;
    std::int64_t index = 0;  ///< the injector's release number (0, 1, ...)
    std::size_t first = 0, count = 0;
    double volume = 0;       ///< the exact volume released [m³; m² in 2D]
    /// A decomposed run (every rank releases the whole drop and keeps the points in its region): the ids of the
    /// points this rank kept, sorted; first and count are then where the whole drop was appended.
    std::vector<std::int64_t> ids;
};

/// What an injector sees of the case when it releases.
template <int D> struct InjectionContext {
    const PointCloudSpec<D>& geometry;        ///< the spacing field h(x), spacingRatio, candidates
    const std::vector<WallSurface<D>>& walls; ///< where they are now
    Vec<D> g = Vec<D>::Zero();
    /// A decomposed run: the ranks, and the cloud's first `owned` points are this rank's (whether a drop would
    /// overlap the fluid is decided over all ranks' own points). Null: the serial run.
    const Communicator* comm = nullptr;
    std::size_t owned = 0;
};

template <int D> class Injector {
public:
    virtual ~Injector() = default;
    const std::string& name() const { return name_; }
    const SourceLocation& where() const { return where_; }
    /// Append to `cloud` what is due at times up to t that was not released yet.
    virtual std::vector<Release> inject(Cloud<D>& cloud, double t, const InjectionContext<D>& context) = 0;
    /// Whether inject(cloud, t, ...) would release anything.
    virtual bool due(double t) const = 0;
    /// The time of the first release (a case with no fluid at its start needs one then).
    virtual double firstRelease() const = 0;
    /// How many releases fall before time t (a restart of an injector added since the time was written).
    virtual std::int64_t releasesBefore(double t) const = 0;
    /// Check fixed release places against the walls as pointCloudDict has them (InputError).
    virtual void check(const std::vector<WallSurface<D>>& walls, const PointCloudSpec<D>& geometry) const = 0;
    /// Releases so far (written in uniform/time, so that a restart continues the sequence).
    std::int64_t released() const { return released_; }
    void restore(std::int64_t released) { released_ = released; }

protected:
    Injector(std::string name, SourceLocation where) : name_(std::move(name)), where_(std::move(where)) {}
    std::int64_t released_ = 0;

private:
    std::string name_;
    SourceLocation where_;
};

/// The run-time selection table of injectors (family "injector": drops); the factory gets the entry's name.
template <int D> const Selector<Injector<D>, const std::string&>& injectorSelector();

/// The injectors of constant/injectionProperties (none without the file).
template <int D> class Injectors {
public:
    Injectors() = default;
    /// Reads constant/injectionProperties if the case has it and checks the release places against `walls`.
    Injectors(const Case& theCase, const PointCloudSpec<D>& geometry);

    bool empty() const { return injectors_.empty(); }
    std::vector<Release> inject(Cloud<D>& cloud, double t, const InjectionContext<D>& context);
    /// Whether inject at time t would release anything.
    bool due(double t) const;
    /// The earliest first release (infinity when there is none).
    double firstRelease() const;
    /// name -> releases so far.
    std::map<std::string, std::int64_t> state() const;
    /// A restart at `time`: the releases so far, from uniform/time's `injected` (null: none written); an injector
    /// it does not name is new and begins with its first release after `time`.
    void restore(const Dictionary* injected, double time);
    /// The file, for messages.
    const std::string& file() const { return file_; }

private:
    std::vector<std::unique_ptr<Injector<D>>> injectors_;
    std::string file_;
};

/// π d³/6 in 3D, π d²/4 in 2D: the volume of a drop of diameter d.
template <int D> double dropVolume(double diameter);

extern template const Selector<Injector<2>, const std::string&>& injectorSelector<2>();
extern template const Selector<Injector<3>, const std::string&>& injectorSelector<3>();
extern template class Injectors<2>;
extern template class Injectors<3>;

} // namespace conflux
