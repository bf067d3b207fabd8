// SPDX-License-Identifier: GPL-3.0-or-later
// FunctionObjects: per-time-step observables of a run (the `functions` of system/controlDict), each
// written to postProcessing/<name>/<startTime>/<name>.dat, plus the volume and mass balance
// (`conservation`), which is always on.
//
// Usage (system/controlDict; -printDict functionObject lists the types and their keys):
//     functions
//     {
//         conservation { type conservation; volumeExpected 0.08; }   // optional: always on anyway
//         front  { type extent; region { type box; min (0 0); max (1 0.02); } axis x; direction max; }
//         energy { type energy; }
//         probes { type probes; locations ((0.1 0.01) (0.2 0.01)); fields (pressure velocity); }
//         massBudget { type regionMass; regions { left { type box; min (0 0); max (0.1 1); } } }
//     }
//
//     FunctionObjects<2> functions(theCase, time.functions(), time.startTime(), solver.initialVolume());
//     ... after each completed time step:  functions.execute(solver.fields());
//     const Conservation<2>& c = functions.conservation();   // c.volumeError() for the log line
//
// Files: postProcessing/<name>/<t0>/<name>.dat with t0 = Case::timeName(startTime), so a restart
// writes a new folder (as OpenFOAM does; a rerun from the same time replaces the file). The first line
// is `# time <columns...>`, further `#` lines describe the data, then one row per execute (every time
// step), whitespace separated, %.9g, flushed at once. A file is created at the first execute.
//
// Types:
//  * conservation: `time nPoints volume volumeExpected volumeError mass massExpected massError`. nPoints
//    counts the points in the fluid (inFluid), volume = Σ V_i over them, volumeError =
//    |volumeExpected - volume| / volumeExpected (seed Eq. 28, METHOD §10.4). volumeExpected is the
//    option, else the initial volume the solver passes, plus the exact volume that entered since (the drops
//    of constant/injectionProperties: V_drop times their number, the paper's V_analytical) minus what left. mass = Σ m̂_i with representative masses
//    (gfdmSolution representativeMass), else rho·volume; massExpected = rho·volumeExpected (the file
//    says which in its second line). An entry of type conservation in the list replaces the default one (named
//    `conservation`), whose name other types may not take.
//  * extent and probes take an optional `frame NAME;`: the region and the locations are then given in the frame
//    of body NAME of constant/geometry (where it is at t = 0) and move with it, and extent's coordinate is
//    measured in that frame (a surface height in a tank that drives); an unknown body is an InputError at the
//    first execute.
//  * extent: `time value count`: the largest (direction max) or smallest (min) coordinate along axis
//    (x, y, or z in 3D) of the fluid points (interior or freeSurface, and inFluid, not isolated spray) inside region (any
//    shape of geometry/Shape.hpp), and how many there are. With no point inside, value is the region's
//    lower bound along axis for direction max (upper bound for min) — for a region unbounded that way,
//    the lowest (highest) coordinate of any cloud point — and count is 0: the file never holds NaN.
//  * energy: `time kinetic potential`: Σ ½ m |v|² and -Σ m g·x over the fluid points (interior, free
//    surface, isolated; m = m̂ with representative masses, else rho V) [J, J/m in 2D]. The dam break's
//    "nearly at rest" is kinetic(t) against potential(0) - potential(t).
//  * ledger: `time volumeIn volumeOut massIn massOut`: what entered (drops, inflow patches) and left (outflow
//    patches) since the run's start [m³, kg; per metre in 2D], cumulative: a flow rate is the slope.
//  * probes: `time p_0 p_1 ... Ux_0 Uy_0 Ux_1 ...`: fields at the locations by the GFDM interpolation
//    (gfdm/Interpolation.hpp, the `stencil` settings of system/gfdmSchemes when the case has one) over
//    the points in the fluid, with h of the fluid point nearest the location (the mean fluid h when
//    none is that near). pressure is written `p`, velocity `U`, any other field under its own name; a
//    field is pressure, velocity or any scalar or vector field of the cloud. A location where no
//    stencil can be built (no fluid points within widenFactor·h: outside the fluid) writes nan; one
//    just outside the free surface (within h of fluid points) gets the extrapolated fit.
//  * regionMass: `time mass massLedger closureError <name>Mass <name>Points ...`: the representative
//    masses summed over every point of the cloud and over each region of `regions` (the classes and
//    the rules of masses/RegionMasses.hpp, which massReport uses after the run, so the figures agree),
//    and the ledger M(t0) + inflow − outflow with its closure error; M(t0) is the total at the first
//    execute of this run (a restart starts a new ledger with its new file); inflow is the mass the injectors'
//    releases got since, outflow what left. Needs representative masses (RuntimeError at the first
//    execute otherwise). A region with `frame BODY;` moves with that body of constant/geometry (given where
//    it is at t = 0: the wheel arch of a car); an unknown body is an InputError at the first execute.
//  * volumeBudget: `time volume movement management correction`: where the fluid's volume goes. volume is
//    the fluid complex's volume (its admissible simplices: fluid and wetted wall points, spray left out; with
//    the default delaunayDual definition and no spray it is conservation's volume) after each step; the
//    other columns sum since the start of this run how the step's phases changed it: the movement (with
//    keepInsideWalls and the new h), the point management (merges, near-wall deletions, added points) and
//    the volume correction's displacement, so that volume = volume(t0) + movement + management +
//    correction (the second header line gives volume(t0)). Then `movementAtSurface movementAtWalls
//    movementInside`: the sums of the parts of movement that the last step's simplices account for at the moved
//    points, by whether a simplex has a free-surface corner, else a wall corner, else neither (with static walls
//    their total is the moved free surface's flux; movement minus the three is the complex's change of its
//    simplices: gaps that close or open, flips), and `closedGaps`: the sum of the simplices that appeared with
//    every corner a free-surface point of the last step (surfaces that met, air they enclosed: volume without
//    mass). Then, for the paper's method, `asked askedAtSurface askedAtWalls deficit`: the sums since the start
//    of what the correction asked (Σ e_i V_i with e_i the clamped (ρ̂_i - ρ)/ρ of Eq. 25) and of the parts asked
//    of free-surface and water-line rows and of wall rows (whose rows in the Poisson solve hold q = 0 or a
//    Neumann condition instead: correction / asked is the share delivered), and this step's deficit Σ m̂/ρ - Σ V
//    over the fluid before its correction (what the masses say is missing; 0 without representative masses). Last,
//    `correctionOfSimplices`: the sum of the part of correction that the step's simplices account for at the
//    displaced points (correction minus it is what building the complex again on them changed). The
//    solver measures these only when this function object is listed, at the cost of one more Delaunay complex per
//    corrected step.
//
// Notes: units SI (m, m³, kg, s). Bad input throws InputError with file:line (unknown type listing the
// valid ones, an axis not of the dimension, a location with the wrong number of components, a field
// the cloud does not have — the last at the first execute, when the cloud is known).
#pragma once

#include "cloud/Cloud.hpp"
#include "linearSolvers/Communicator.hpp"
#include "core/Case.hpp"
#include "core/Selector.hpp"
#include "gfdm/StencilSettings.hpp"
#include "masses/RegionMasses.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace conflux {

template <int D> class NeighbourSearch;
template <int D> class Boundaries;
template <int D> struct RigidState;

/// A body of constant/geometry whose frame a function object's region or locations move with.
struct BodyFrame {
    std::string body;
    SourceLocation where; ///< the `frame` entry
};

/// How one time step changed the volume of the fluid complex (volumeBudget), phase by phase [m³; m² in 2D].
struct VolumeChanges {
    double volume = 0;     ///< after the step (after the correction's displacement)
    double movement = 0;   ///< the points' move, keepInsideWalls and the new h
    double management = 0; ///< merges, near-wall deletions and added points
    double correction = 0; ///< the volume correction's displacement
    /// The part of movement that the last complex's simplices account for at the moved points, by whether they
    /// have a free-surface corner, else a wall corner, else neither (the rest of movement: simplices that become
    /// or stop being admissible, and flips)
    double movementAtSurface = 0, movementAtWalls = 0, movementInside = 0;
    /// of the complex's own part of movement: the simplices that appeared with every corner a free-surface point
    /// of the last step (gaps that closed, air enclosed)
    double closedGaps = 0;
    /// What the step's correction asked, Σ e_i V_i (Eq. 25, clamped; either method), and the parts of it asked of
    /// free-surface and water-line rows and of wall rows (the Poisson solve's rows there hold q = 0 or a Neumann
    /// condition, not the ask)
    double asked = 0, askedAtSurface = 0, askedAtWalls = 0;
    double deficit = 0; ///< Σ m̂/ρ - Σ V over the fluid before the correction (representative masses; else 0)
    /// The part of correction that the complex's own simplices account for at the displaced points (the rest of
    /// correction: the complex built again on them, its simplices that become or stop being admissible, and flips)
    double correctionOfSimplices = 0;
};

/// What a function object sees after a completed time step.
template <int D> struct FlowFields {
    const Cloud<D>& cloud;            ///< all points; named fields "velocity" (vector), "pressure", "volume"
    const std::vector<char>& inFluid; ///< 1: in the fluid this step (fluid and wetted wall points); 0: dry walls
    double time;
    double deltaT;
    std::int64_t timeIndex;
    double rho; ///< constant/transportProperties [kg/m³]
    /// 1 for isolated points (spray, METHOD §6.5), which `extent` leaves out; null: none are isolated
    const std::vector<char>* isolated = nullptr;
    /// The representative masses m̂ [kg] (field "mass"), or null when the case does not carry them
    const std::vector<double>* mass = nullptr;
    Vec<D> g = Vec<D>::Zero(); ///< constant/g [m/s²]
    /// The step's volume changes, or null when the solver was not asked to measure them
    const VolumeChanges* volumeChanges = nullptr;
    /// The walls and bodies, placed at `time` (null: no bodies; then no `frame` can be found)
    const Boundaries<D>* boundaries = nullptr;
    /// What entered (injectors) and left since the start of this run: the exact volumes [m³] and the masses given
    /// to or taken with the points [kg]
    double volumeIn = 0, volumeOut = 0, massIn = 0, massOut = 0;
    /// A decomposed run (FlowSolver.hpp): the ranks, whose sums and extremes the objects take; the cloud's first
    /// `owned` points are this rank's (inFluid is 0 at the others). Null: the serial run.
    const Communicator* comm = nullptr;
    std::size_t owned = 0;
    /// A decomposed run: inFluid at the halo points too (as this rank sees them; the owners' own near this rank's
    /// points), for stencils that reach across a cut (probes). Null: the serial run (inFluid).
    const std::vector<char>* inFluidWithHalo = nullptr;
};

/// The optional `frame NAME;` of a function object's dictionary.
std::optional<BodyFrame> frameOf(const Dictionary& d);
/// The `locations` of probes and interfaceHeight (InputError at the entry when the list is empty).
template <int D> std::vector<Vec<D>> locationsOf(const Dictionary& d);
/// Where the frame's body is now (InputError at the `frame` entry, naming the bodies, when there is none such).
template <int D> const RigidState<D>& placementOf(const BodyFrame& frame, const FlowFields<D>& fields);

/// What every function object is built with besides its dictionary.
struct FunctionObjectSetup {
    std::string name;     ///< the entry's name in `functions` (names the output folder and file)
    const Case* theCase;  ///< the case (postProcessing/ and system/gfdmSchemes)
    double startTime;     ///< names the output folder
    double initialVolume; ///< the fluid volume at the start of the run [m³]
    /// A decomposed run: the ranks (rank 0 writes the files; some objects are not available); null: serial
    const Communicator* comm = nullptr;
};

template <int D> class FunctionObject {
public:
    virtual ~FunctionObject();
    FunctionObject(const FunctionObject&) = delete;
    FunctionObject& operator=(const FunctionObject&) = delete;

    const std::string& name() const { return name_; }
    /// postProcessing/<name>/<t0>/<name>.dat
    const std::filesystem::path& file() const { return file_; }
    virtual void execute(const FlowFields<D>& fields) = 0;

protected:
    explicit FunctionObject(const FunctionObjectSetup& setup);
    /// The columns (after `time`) and extra comment lines; set before the first writeRow.
    void setHeader(std::vector<std::string> columns, std::vector<std::string> comments = {});
    bool hasHeader() const { return !columns_.empty(); }
    /// One row: time, then the values; creates the file (and its header) on the first call.
    void writeRow(double time, const std::vector<double>& values);

private:
    std::string name_;
    bool writes_ = true; ///< rank 0 of a decomposed run, or the serial run
    std::filesystem::path file_;
    std::vector<std::string> columns_, comments_;
    std::ofstream out_;
};

/// The run-time selection table of function objects (family `functionObject`).
template <int D> const Selector<FunctionObject<D>, const FunctionObjectSetup&>& functionObjectSelector();

template <int D> class Conservation : public FunctionObject<D> {
public:
    /// volumeExpected: the option, or nullopt for setup.initialVolume (RuntimeError when not positive).
    Conservation(const FunctionObjectSetup& setup, std::optional<double> volumeExpected);
    void execute(const FlowFields<D>& fields) override;

    // The values of the last execute (0 before the first).
    std::size_t points() const { return points_; }
    double volume() const { return volume_; }
    /// At the last execute (with what entered and left since the start), or the start's before the first.
    double volumeExpected() const { return expected_; }
    double volumeError() const { return volumeError_; }
    double mass() const { return mass_; }
    double massExpected() const { return massExpected_; }
    double massError() const { return massError_; }

private:
    double volumeExpected_; ///< at the start of the run
    double expected_;       ///< at the last execute
    bool headerSet_ = false;
    std::size_t points_ = 0;
    double volume_ = 0, volumeError_ = 0, mass_ = 0, massExpected_ = 0, massError_ = 0;
};

template <int D> class Extent : public FunctionObject<D> {
public:
    /// axis 0, 1 (2) = x, y (z); largest: direction max.
    Extent(const FunctionObjectSetup& setup, std::unique_ptr<Shape<D>> region, int axis, bool largest,
           std::optional<BodyFrame> frame = std::nullopt);
    ~Extent() override;
    void execute(const FlowFields<D>& fields) override;

    double value() const { return value_; }
    std::size_t count() const { return count_; }

private:
    std::unique_ptr<Shape<D>> region_;
    int axis_;
    bool largest_;
    std::optional<BodyFrame> frame_;
    double value_ = 0;
    std::size_t count_ = 0;
};

template <int D> class Energy : public FunctionObject<D> {
public:
    explicit Energy(const FunctionObjectSetup& setup);
    void execute(const FlowFields<D>& fields) override;

    double kinetic() const { return kinetic_; }
    double potential() const { return potential_; }

private:
    double kinetic_ = 0, potential_ = 0;
};

template <int D> class Ledger : public FunctionObject<D> {
public:
    explicit Ledger(const FunctionObjectSetup& setup);
    void execute(const FlowFields<D>& fields) override;
};

template <int D> class VolumeBudget : public FunctionObject<D> {
public:
    explicit VolumeBudget(const FunctionObjectSetup& setup);
    void execute(const FlowFields<D>& fields) override;

    /// The sums since the start of the run (volume: the last step's).
    const VolumeChanges& sums() const { return sums_; }

private:
    VolumeChanges sums_;
    bool started_ = false;
};

template <int D> class RegionMass : public FunctionObject<D> {
public:
    RegionMass(const FunctionObjectSetup& setup, RegionMasses<D> regions);
    void execute(const FlowFields<D>& fields) override;

    const RegionMassTally& tally() const { return tally_; }
    double closureError() const { return closureError_; }

private:
    RegionMasses<D> regions_;
    std::optional<MassLedger> ledger_;
    double booked_ = 0, bookedOut_ = 0; ///< the run's inflow and outflow already added to ledger_
    RegionMassTally tally_;
    double closureError_ = 0;
};

template <int D> class Probes : public FunctionObject<D> {
public:
    /// fieldsWhere: the `fields` entry, for the InputError about a field the cloud does not have.
    Probes(const FunctionObjectSetup& setup, std::vector<Vec<D>> locations, std::vector<std::string> fields,
           SourceLocation fieldsWhere, StencilSettings settings, std::optional<BodyFrame> frame = std::nullopt);
    ~Probes() override;
    void execute(const FlowFields<D>& fields) override;

    const std::vector<Vec<D>>& locations() const { return locations_; }
    /// The values of the last execute in the order of the columns (without time).
    const std::vector<double>& values() const { return values_; }
    /// The columns (without time): p_0 p_1 ... Ux_0 Uy_0 ...; empty before the first execute.
    const std::vector<std::string>& columns() const { return columnNames_; }

private:
    void resolveFields(const Cloud<D>& cloud); // the header, at the first execute

    std::vector<Vec<D>> locations_;
    std::optional<BodyFrame> frame_;
    std::vector<std::string> fields_;
    std::vector<bool> isVector_;
    SourceLocation fieldsWhere_;
    StencilSettings settings_;
    std::vector<Vec<D>> fluidPositions_;  // the points in the fluid, indexed by search_
    std::vector<std::size_t> fluidIndex_; // their indices in the cloud
    std::unique_ptr<NeighbourSearch<D>> search_;
    std::vector<std::string> columnNames_;
    std::vector<double> values_;
};

/// The controlDict `functions`, plus `conservation`, always on.
template <int D> class FunctionObjects {
public:
    /// functions may be null (no `functions` in controlDict). initialVolume: the fluid volume at the
    /// first time of the run, or the stored expected volume on a restart [m³].
    /// comm: a decomposed run's ranks (rank 0 writes; every object sums or reduces over them); null: the serial
    /// run.
    FunctionObjects(const Case& theCase, const Dictionary* functions, double startTime, double initialVolume,
                    const Communicator* comm = nullptr);
    ~FunctionObjects();

    /// Execute all, in order (conservation first unless listed).
    void execute(const FlowFields<D>& fields);
    std::size_t size() const { return objects_.size(); }
    /// The function object of that name, or nullptr.
    const FunctionObject<D>* find(const std::string& name) const;
    /// The volume and mass balance (the default one, or the first listed of type conservation).
    const Conservation<D>& conservation() const { return *conservation_; }
    /// Whether a listed function object needs the solver's volume changes (FlowSolver::measureVolumeChanges).
    bool needVolumeChanges() const;

private:
    std::vector<std::unique_ptr<FunctionObject<D>>> objects_;
    const Conservation<D>* conservation_ = nullptr;
};

extern template class FunctionObject<2>;
extern template class FunctionObject<3>;
extern template class Conservation<2>;
extern template class Conservation<3>;
extern template class Extent<2>;
extern template class Extent<3>;
extern template class Energy<2>;
extern template class Energy<3>;
extern template class Ledger<2>;
extern template class Ledger<3>;
extern template class VolumeBudget<2>;
extern template class VolumeBudget<3>;
extern template class RegionMass<2>;
extern template class RegionMass<3>;
extern template class Probes<2>;
extern template class Probes<3>;
extern template class FunctionObjects<2>;
extern template class FunctionObjects<3>;
extern template const Selector<FunctionObject<2>, const FunctionObjectSetup&>& functionObjectSelector<2>();
extern template const Selector<FunctionObject<3>, const FunctionObjectSetup&>& functionObjectSelector<3>();

} // namespace conflux
