// SPDX-License-Identifier: GPL-3.0-or-later
// FunctionObjects: the selection table, the .dat files, and the conservation, extent and probes types.
#include "flow/FunctionObjects.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "flow/Boundaries.hpp"
#include "flow/InterfaceHeight.hpp"
#include "gfdm/Interpolation.hpp"
#include "gfdm/NeighbourSearch.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <sstream>

namespace conflux {

namespace {

const char* const axisNames[] = {"x", "y", "z"};

template <int D> std::vector<std::string> axisWords() {
    return std::vector<std::string>(axisNames, axisNames + D);
}

std::string formatted(double x) {
    if (std::isnan(x)) return "nan"; // never "-nan"
    char text[32];
    std::snprintf(text, sizeof text, "%.9g", x);
    return text;
}

std::string written(const Dictionary& d, const std::string& key) {
    std::string text;
    for (const Token& t : d.entry(key).tokens) {
        if (!text.empty()) text += ' ';
        text += t.str();
    }
    return "'" + text + "'";
}

template <int D> Keys conservationKeys() {
    Keys k("conservation", "volume and mass balance of the fluid (seed Eq. 28, METHOD §10.4); always on");
    k.scalar("volumeExpected", "the exact fluid volume [m³]; absent: the volume at the start of the run")
        .optional()
        .positive();
    return k;
}

template <int D> Keys extentKeys() {
    Keys k("extent", "the largest or smallest coordinate of the fluid points inside a region (a front position)");
    k.selected("region", "where to look (a shape: box, sphere, ...)", shapeSelector<D>()).required();
    k.word("axis", "the coordinate").required().oneOf(axisWords<D>());
    k.word("direction", "the largest (max) or smallest (min) coordinate").defaultValue("max").oneOf({"max", "min"});
    k.word("frame", "a body of constant/geometry: the region moves with it and the coordinate is measured in its "
                    "frame (as placed at t = 0)")
        .optional();
    return k;
}

template <int D> Keys energyKeys() {
    return Keys("energy", "kinetic and potential energy of the fluid (is a dam break nearly at rest?)");
}

template <int D> Keys ledgerKeys() {
    return Keys("ledger", "what entered (drops, inflow patches) and left (outflow patches) since the run's start: "
                          "volumes and masses, cumulative");
}

template <int D> Keys volumeBudgetKeys() {
    return Keys("volumeBudget", "where the fluid's volume goes: its changes by the movement, the point management and "
                                "the volume correction (one more Delaunay complex per corrected step)");
}

template <int D> Keys probesKeys() {
    Keys k("probes", "field values at fixed locations, by GFDM interpolation over the fluid points");
    k.vectorList("locations", "where to sample [m]").required().dimensioned();
    k.wordList("fields", "pressure, velocity, or any scalar or vector field of the cloud").required();
    k.word("frame", "a body of constant/geometry: the locations (given where it is at t = 0) move with it").optional();
    return k;
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeConservation(const Dictionary& d, const CheckContext&,
                                                    const FunctionObjectSetup& setup) {
    std::optional<double> expected;
    if (d.has("volumeExpected")) expected = d.get<double>("volumeExpected");
    return std::make_unique<Conservation<D>>(setup, expected);
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeExtent(const Dictionary& d, const CheckContext&,
                                              const FunctionObjectSetup& setup) {
    const std::string axis = d.get<std::string>("axis");
    const int index = static_cast<int>(std::find(axisNames, axisNames + D, axis) - axisNames);
    return std::make_unique<Extent<D>>(setup, makeShape<D>(d.subDict("region")), index,
                                       d.get<std::string>("direction") == "max", frameOf(d));
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeEnergy(const Dictionary&, const CheckContext&, const FunctionObjectSetup& setup) {
    return std::make_unique<Energy<D>>(setup);
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeLedger(const Dictionary&, const CheckContext&, const FunctionObjectSetup& setup) {
    return std::make_unique<Ledger<D>>(setup);
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeVolumeBudget(const Dictionary&, const CheckContext&,
                                                    const FunctionObjectSetup& setup) {
    return std::make_unique<VolumeBudget<D>>(setup);
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeRegionMass(const Dictionary& d, const CheckContext&,
                                                  const FunctionObjectSetup& setup) {
    return std::make_unique<RegionMass<D>>(setup, RegionMasses<D>::fromRegions(d.subDict("regions")));
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeProbes(const Dictionary& d, const CheckContext&,
                                              const FunctionObjectSetup& setup) {
    std::vector<Vec<D>> locations = locationsOf<D>(d);
    const auto fields = d.get<std::vector<std::string>>("fields");
    if (fields.empty()) throw InputError(d.whereOf("fields"), "fields", "a list of at least one field", "()");
    StencilSettings settings;
    const Case& c = *setup.theCase;
    if (std::filesystem::exists(c.system("gfdmSchemes"))) settings = readStencilSettings(c.readSystem("gfdmSchemes"));
    return std::make_unique<Probes<D>>(setup, std::move(locations), fields, d.whereOf("fields"), settings, frameOf(d));
}

} // namespace

std::optional<BodyFrame> frameOf(const Dictionary& d) {
    if (!d.has("frame")) return std::nullopt;
    return BodyFrame{d.get<std::string>("frame"), d.whereOf("frame")};
}

template <int D>
const RigidState<D>& placementOf(const BodyFrame& frame, const FlowFields<D>& f) {
    const RigidState<D>* state = f.boundaries ? f.boundaries->placement(frame.body) : nullptr;
    if (state) return *state;
    const std::vector<std::string> names = f.boundaries ? f.boundaries->bodyNames() : std::vector<std::string>{};
    throw InputError(frame.where, "frame",
                     "a body of constant/geometry (" + (names.empty() ? std::string("none") : joinWords(names)) + ")",
                     "'" + frame.body + "'");
}

template <int D> std::vector<Vec<D>> locationsOf(const Dictionary& d) {
    std::vector<Vec<D>> locations;
    for (const Eigen::VectorXd& x : d.getVectorList("locations", D))
        locations.push_back(x);
    if (locations.empty())
        throw InputError(d.whereOf("locations"), "locations", "a list of at least one location", "()");
    return locations;
}

template std::vector<Vec<2>> locationsOf<2>(const Dictionary&);
template std::vector<Vec<3>> locationsOf<3>(const Dictionary&);
template const RigidState<2>& placementOf(const BodyFrame&, const FlowFields<2>&);
template const RigidState<3>& placementOf(const BodyFrame&, const FlowFields<3>&);

template <int D> const Selector<FunctionObject<D>, const FunctionObjectSetup&>& functionObjectSelector() {
    static const Selector<FunctionObject<D>, const FunctionObjectSetup&> table = [] {
        Selector<FunctionObject<D>, const FunctionObjectSetup&> t(
            "functionObject", "per-time-step observables written to postProcessing/<name>/<startTime>/<name>.dat "
                              "(entries of controlDict/functions)");
        t.add("conservation", conservationKeys<D>(), makeConservation<D>);
        t.add("extent", extentKeys<D>(), makeExtent<D>);
        t.add("energy", energyKeys<D>(), makeEnergy<D>);
        t.add("ledger", ledgerKeys<D>(), makeLedger<D>);
        t.add("probes", probesKeys<D>(), makeProbes<D>);
        t.add("volumeBudget", volumeBudgetKeys<D>(), makeVolumeBudget<D>);
        t.add("regionMass", RegionMasses<D>::keys(), makeRegionMass<D>);
        t.add("interfaceHeight", interfaceHeightKeys<D>(), makeInterfaceHeight<D>);
        return t;
    }();
    return table;
}

// ---------------------------------------------------------------------------------------------
// FunctionObject: the .dat file

template <int D>
FunctionObject<D>::FunctionObject(const FunctionObjectSetup& setup)
    : name_(setup.name), writes_(!setup.comm || setup.comm->rank() == 0),
      file_(setup.theCase->root() / "postProcessing" / setup.name / Case::timeName(setup.startTime) /
            (setup.name + ".dat")) {}

template <int D> FunctionObject<D>::~FunctionObject() = default;

template <int D>
void FunctionObject<D>::setHeader(std::vector<std::string> columns, std::vector<std::string> comments) {
    columns_ = std::move(columns);
    comments_ = std::move(comments);
}

template <int D> void FunctionObject<D>::writeRow(double time, const std::vector<double>& values) {
    CONFLUX_ASSERT(values.size() == columns_.size());
    if (!writes_) return; // a decomposed run's rank 0 writes
    if (!out_.is_open()) {
        std::error_code ec;
        std::filesystem::create_directories(file_.parent_path(), ec);
        out_.open(file_, std::ios::out | std::ios::trunc);
        if (!out_) throw RuntimeError("function object " + name_ + ": cannot write " + file_.string());
        out_ << "# time";
        for (const std::string& c : columns_)
            out_ << ' ' << c;
        out_ << '\n';
        for (const std::string& c : comments_)
            out_ << "# " << c << '\n';
    }
    std::string row = formatted(time);
    for (double v : values)
        row += ' ' + formatted(v);
    errno = 0;
    out_ << row << '\n' << std::flush;
    // With the system's reason (a file-size limit, a full disk): a run whose monitors stop is stopped.
    if (!out_)
        throw RuntimeError("function object " + name_ + ": writing " + file_.string() + " failed" +
                           (errno != 0 ? std::string(" (") + std::strerror(errno) + ")" : std::string()));
}

// ---------------------------------------------------------------------------------------------
// conservation

template <int D>
Conservation<D>::Conservation(const FunctionObjectSetup& setup, std::optional<double> volumeExpected)
    : FunctionObject<D>(setup), volumeExpected_(volumeExpected.value_or(setup.initialVolume)), expected_(volumeExpected_) {
    if (!(volumeExpected_ > 0) || !std::isfinite(volumeExpected_))
        throw RuntimeError("function object " + setup.name + ": the expected volume " + formatted(volumeExpected_) +
                           " m³ is not positive (no fluid at the start? give volumeExpected)");
}

template <int D> void Conservation<D>::execute(const FlowFields<D>& f) {
    if (!f.cloud.hasScalarField("volume"))
        throw RuntimeError("function object " + this->name() + ": the cloud has no field 'volume'");
    const std::vector<double>& volume = f.cloud.scalarField("volume");
    std::size_t n = 0;
    double sum = 0;
    for (std::size_t i = 0; i < f.cloud.size(); ++i)
        if (f.inFluid[i]) {
            ++n;
            sum += volume[i];
        }
    if (!headerSet_) {
        this->setHeader({"nPoints", "volume", "volumeExpected", "volumeError", "mass", "massExpected", "massError"},
                        {f.mass ? "mass = sum of the representative masses; massExpected = rho*volumeExpected"
                                : "mass = rho*volume (representative masses not enabled)"});
        headerSet_ = true;
    }
    double mass = 0;
    if (f.mass)
        for (std::size_t i = 0; i < f.cloud.size(); ++i)
            if (f.inFluid[i]) mass += (*f.mass)[i];
    if (f.comm) { // inFluid is 0 at the halo: each rank sums its own points
        n = static_cast<std::size_t>(f.comm->sum(static_cast<std::int64_t>(n)));
        sum = f.comm->sum(sum);
        mass = f.comm->sum(mass);
    }
    points_ = n;
    volume_ = sum;
    expected_ = volumeExpected_ + f.volumeIn - f.volumeOut;
    volumeError_ = std::abs(expected_ - volume_) / expected_;
    mass_ = f.mass ? mass : f.rho * volume_;
    massExpected_ = f.rho * expected_;
    massError_ = std::abs(massExpected_ - mass_) / massExpected_;
    this->writeRow(f.time, {static_cast<double>(n), volume_, expected_, volumeError_, mass_, massExpected_, massError_});
}

// ---------------------------------------------------------------------------------------------
// ledger

template <int D> Ledger<D>::Ledger(const FunctionObjectSetup& setup) : FunctionObject<D>(setup) {
    this->setHeader({"volumeIn", "volumeOut", "massIn", "massOut"},
                    {"what entered and left since the run's start [m^3, kg] (per metre in 2D); a rate is the slope"});
}

template <int D> void Ledger<D>::execute(const FlowFields<D>& f) {
    this->writeRow(f.time, {f.volumeIn, f.volumeOut, f.massIn, f.massOut});
}

// ---------------------------------------------------------------------------------------------
// energy

template <int D> Energy<D>::Energy(const FunctionObjectSetup& setup) : FunctionObject<D>(setup) {
    this->setHeader({"kinetic", "potential"}, {"sum of m |v|^2 / 2 and of -m g.x over the fluid points [J] (J/m in 2D); "
                                               "m: representative mass, else rho V"});
}

template <int D> void Energy<D>::execute(const FlowFields<D>& f) {
    const auto& x = f.cloud.positions();
    const auto& v = f.cloud.vectorField("velocity");
    const auto& volume = f.cloud.scalarField("volume");
    kinetic_ = potential_ = 0;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        if (!f.inFluid[i] || f.cloud.kinds()[i] == PointKind::wall) continue;
        const double m = f.mass ? (*f.mass)[i] : f.rho * volume[i];
        kinetic_ += 0.5 * m * v[i].squaredNorm();
        potential_ -= m * f.g.dot(x[i]);
    }
    if (f.comm) {
        kinetic_ = f.comm->sum(kinetic_);
        potential_ = f.comm->sum(potential_);
    }
    this->writeRow(f.time, {kinetic_, potential_});
}

// ---------------------------------------------------------------------------------------------
// volumeBudget

template <int D> VolumeBudget<D>::VolumeBudget(const FunctionObjectSetup& setup) : FunctionObject<D>(setup) {}

template <int D> void VolumeBudget<D>::execute(const FlowFields<D>& f) {
    if (!f.volumeChanges)
        throw RuntimeError("function object " + this->name() + ": the solver does not measure its volume changes "
                           "(FlowSolver::measureVolumeChanges)");
    const VolumeChanges& c = *f.volumeChanges;
    if (!started_) {
        started_ = true;
        const double start = c.volume - c.movement - c.management - c.correction;
        std::ostringstream first;
        first << std::setprecision(9) << start;
        this->setHeader({"volume", "movement", "management", "correction", "movementAtSurface", "movementAtWalls",
                         "movementInside", "closedGaps", "asked", "askedAtSurface", "askedAtWalls", "deficit",
                         "correctionOfSimplices"},
                        {"the fluid complex's volume after each step and the sums since the start of its changes by the "
                         "movement, the point management and the volume correction [m^3] (m^2 in 2D): volume = " +
                         first.str() + " + movement + management + correction",
                         "movementAtSurface, movementAtWalls, movementInside: the sums of the parts of movement the last "
                         "step's simplices (with a free-surface corner, else a wall corner, else neither) account for at the "
                         "moved points; the rest of movement is the complex's change of its simplices; closedGaps: of it, the "
                         "simplices that appeared with every corner a free-surface point of the last step",
                         "asked, askedAtSurface, askedAtWalls: the sums since the start of the volume the correction asked "
                         "(sum of e_i V_i, Eq. 25 clamped) and of its parts asked of free-surface / water-line rows and of "
                         "wall rows; deficit: this step's sum of m/rho - V over the fluid, before its correction; "
                         "correctionOfSimplices: the sum of the part of correction the step's simplices account for at the "
                         "displaced points (the rest: the complex built again on them)"});
    }
    sums_.volume = c.volume;
    sums_.movement += c.movement;
    sums_.management += c.management;
    sums_.correction += c.correction;
    sums_.movementAtSurface += c.movementAtSurface;
    sums_.movementAtWalls += c.movementAtWalls;
    sums_.movementInside += c.movementInside;
    sums_.closedGaps += c.closedGaps;
    sums_.asked += c.asked;
    sums_.askedAtSurface += c.askedAtSurface;
    sums_.askedAtWalls += c.askedAtWalls;
    sums_.deficit = c.deficit;
    sums_.correctionOfSimplices += c.correctionOfSimplices;
    this->writeRow(f.time, {sums_.volume, sums_.movement, sums_.management, sums_.correction, sums_.movementAtSurface,
                            sums_.movementAtWalls, sums_.movementInside, sums_.closedGaps, sums_.asked, sums_.askedAtSurface,
                            sums_.askedAtWalls, sums_.deficit, sums_.correctionOfSimplices});
}

// ---------------------------------------------------------------------------------------------
// regionMass

template <int D>
RegionMass<D>::RegionMass(const FunctionObjectSetup& setup, RegionMasses<D> regions)
    : FunctionObject<D>(setup), regions_(std::move(regions)) {
    std::vector<std::string> columns{"mass", "massLedger", "closureError"};
    for (const MassRegion<D>& r : regions_.regions()) {
        columns.push_back(r.name + "Mass");
        columns.push_back(r.name + "Points");
    }
    this->setHeader(columns, {"representative masses [kg] (kg/m in 2D) of every point and in each region "
                              "(masses/RegionMasses.hpp, as massReport); massLedger = M(t0) + inflow - outflow, "
                              "inflow: the masses the injectors' releases got since t0, outflow: what left"});
}

template <int D> void RegionMass<D>::execute(const FlowFields<D>& f) {
    if (!f.mass)
        throw RuntimeError("function object " + this->name() + " (regionMass): the case carries no representative "
                           "masses; turn them on in system/gfdmSolution: representativeMass { enabled yes; }");
    // A region that moves with a body: where its body is now (an unknown body: InputError at its `frame` entry).
    const std::vector<const RigidState<D>*> placements = regions_.placements(
        [&](const std::string& body) { return f.boundaries ? f.boundaries->placement(body) : nullptr; },
        f.boundaries ? f.boundaries->bodyNames() : std::vector<std::string>{});
    if (f.comm) { // this rank's own points, summed over the ranks
        std::vector<char> own(f.cloud.size(), 0);
        std::fill(own.begin(), own.begin() + static_cast<std::ptrdiff_t>(std::min(f.owned, own.size())), 1);
        tally_ = regions_.measure(f.cloud, *f.mass, &own, &placements);
        tally_.total = f.comm->sum(tally_.total);
        tally_.points = static_cast<std::size_t>(f.comm->sum(static_cast<std::int64_t>(tally_.points)));
        for (double& m : tally_.mass) m = f.comm->sum(m);
        for (std::size_t& c : tally_.count) c = static_cast<std::size_t>(f.comm->sum(static_cast<std::int64_t>(c)));
    } else {
        tally_ = regions_.measure(f.cloud, *f.mass, nullptr, &placements);
    }
    if (!ledger_) {
        ledger_.emplace(tally_.total);
        booked_ = f.massIn;
        bookedOut_ = f.massOut;
    }
    ledger_->add(f.massIn - booked_, f.massOut - bookedOut_);
    booked_ = f.massIn;
    bookedOut_ = f.massOut;
    closureError_ = ledger_->closureError(tally_.total);
    std::vector<double> row{tally_.total, ledger_->expected(), closureError_};
    for (std::size_t k = 0; k < tally_.mass.size(); ++k) {
        row.push_back(tally_.mass[k]);
        row.push_back(static_cast<double>(tally_.count[k]));
    }
    this->writeRow(f.time, row);
}

// ---------------------------------------------------------------------------------------------
// extent

template <int D>
Extent<D>::Extent(const FunctionObjectSetup& setup, std::unique_ptr<Shape<D>> region, int axis, bool largest,
                  std::optional<BodyFrame> frame)
    : FunctionObject<D>(setup), region_(std::move(region)), axis_(axis), largest_(largest), frame_(std::move(frame)) {
    std::vector<std::string> comments{std::string(largest ? "largest " : "smallest ") + axisNames[axis] +
                                      " of the fluid points in the region (count 0: none inside, value = the "
                                      "region's bound)"};
    if (frame_)
        comments.push_back("region and coordinate in the frame of body " + frame_->body +
                           " (where it is at t = 0), moving with it");
    this->setHeader({"value", "count"}, comments);
}

template <int D> Extent<D>::~Extent() = default;

template <int D> void Extent<D>::execute(const FlowFields<D>& f) {
    const auto& kinds = f.cloud.kinds();
    const RigidState<D>* frame = frame_ ? &placementOf(*frame_, f) : nullptr;
    std::size_t count = 0;
    double best = largest_ ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        if (!f.inFluid[i] || (kinds[i] != PointKind::interior && kinds[i] != PointKind::freeSurface)) continue;
        if (f.isolated && (*f.isolated)[i]) continue; // spray ahead of a front is not the front
        const Vec<D> x = frame ? frame->origin(f.cloud.positions()[i]) : f.cloud.positions()[i];
        if (!region_->inside(x)) continue;
        ++count;
        best = largest_ ? std::max(best, x[axis_]) : std::min(best, x[axis_]);
    }
    const auto& x = f.cloud.positions();
    if (f.comm) {
        count = static_cast<std::size_t>(f.comm->sum(static_cast<std::int64_t>(count)));
        best = largest_ ? f.comm->max(best) : f.comm->min(best);
    }
    if (count == 0) {
        // The region's bound on the side the front comes from; for an unbounded region, the cloud's.
        const AxisBox<D> bounds = region_->bounds();
        best = largest_ ? bounds.min[axis_] : bounds.max[axis_];
        if (!std::isfinite(best)) {
            best = largest_ ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
            for (const Vec<D>& p : x)
                best = largest_ ? std::min(best, p[axis_]) : std::max(best, p[axis_]);
            if (f.comm) best = largest_ ? f.comm->min(best) : f.comm->max(best);
            if (!std::isfinite(best)) best = 0; // an empty cloud
        }
    }
    value_ = best;
    count_ = count;
    this->writeRow(f.time, {value_, static_cast<double>(count_)});
}

// ---------------------------------------------------------------------------------------------
// probes

template <int D>
Probes<D>::Probes(const FunctionObjectSetup& setup, std::vector<Vec<D>> locations, std::vector<std::string> fields,
                  SourceLocation fieldsWhere, StencilSettings settings, std::optional<BodyFrame> frame)
    : FunctionObject<D>(setup), locations_(std::move(locations)), frame_(std::move(frame)), fields_(std::move(fields)),
      fieldsWhere_(std::move(fieldsWhere)), settings_(settings) {}

template <int D> Probes<D>::~Probes() = default;

template <int D> void Probes<D>::resolveFields(const Cloud<D>& cloud) {
    std::vector<std::string> available;
    for (const auto& [name, values] : cloud.scalarFields())
        available.push_back(name);
    for (const auto& [name, values] : cloud.vectorFields())
        available.push_back(name);
    for (const std::string& field : fields_) {
        if (cloud.hasScalarField(field)) {
            isVector_.push_back(false);
        } else if (cloud.hasVectorField(field)) {
            isVector_.push_back(true);
        } else if (field == "pressure" || field == "velocity") {
            throw RuntimeError("function object " + this->name() + ": the cloud has no field '" + field + "'");
        } else {
            const std::string suggestion = nearest(field, available);
            throw InputError(fieldsWhere_, "fields",
                             "pressure, velocity or a field of the cloud: " + joinWords(available),
                             "'" + field + "'" + (suggestion.empty() ? "" : "; did you mean '" + suggestion + "'?"));
        }
    }
    for (std::size_t f = 0; f < fields_.size(); ++f) {
        const std::string base = fields_[f] == "pressure" ? "p" : fields_[f] == "velocity" ? "U" : fields_[f];
        for (std::size_t k = 0; k < locations_.size(); ++k) {
            if (!isVector_[f]) {
                columnNames_.push_back(base + "_" + std::to_string(k));
                continue;
            }
            for (int c = 0; c < D; ++c)
                columnNames_.push_back(base + axisNames[c] + "_" + std::to_string(k));
        }
    }
    std::vector<std::string> comments;
    for (std::size_t k = 0; k < locations_.size(); ++k) {
        std::ostringstream s;
        s << "location " << k << ": (";
        for (int c = 0; c < D; ++c)
            s << (c ? " " : "") << formatted(locations_[k][c]);
        s << ')';
        comments.push_back(s.str());
    }
    if (frame_) comments.push_back("locations in the frame of body " + frame_->body + " (where it is at t = 0), moving with it");
    comments.push_back("nan: no stencil at the location (outside the fluid)");
    this->setHeader(columnNames_, comments);
}

template <int D> void Probes<D>::execute(const FlowFields<D>& f) {
    if (!this->hasHeader()) resolveFields(f.cloud);

    // A decomposed run: the stencils take the halo's fluid points too; each location is reported by the rank with
    // the fluid point nearest to it among its own (the lowest such rank on a tie), the others give 0 to the sum.
    const std::vector<char>& inFluid = f.inFluidWithHalo ? *f.inFluidWithHalo : f.inFluid;
    fluidPositions_.clear();
    fluidIndex_.clear();
    double hSum = 0;
    for (std::size_t i = 0; i < f.cloud.size(); ++i)
        if (inFluid[i]) {
            fluidPositions_.push_back(f.cloud.positions()[i]);
            fluidIndex_.push_back(i);
            hSum += f.cloud.h()[i];
        }
    if (!search_)
        search_ = std::make_unique<NeighbourSearch<D>>(fluidPositions_);
    else
        search_->rebuild();
    const double meanH = fluidIndex_.empty() ? 0 : hSum / static_cast<double>(fluidIndex_.size());
    const Interpolation<D> interpolation(*search_, settings_);

    // One stencil per location, applied to every field: value = Σ_k c_k φ[fluidIndex[columns[k]]].
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<std::vector<std::uint32_t>> columns(locations_.size());
    std::vector<std::vector<double>> coefficients(locations_.size());
    std::vector<bool> found(locations_.size(), false);
    std::vector<std::uint32_t> near;
    std::vector<Vec<D>> where = locations_;
    if (frame_) {
        const RigidState<D>& placement = placementOf(*frame_, f);
        for (Vec<D>& x : where) x = placement.place(x);
    }
    for (std::size_t k = 0; k < locations_.size(); ++k) {
        if (fluidIndex_.empty()) continue;
        // h of the nearest fluid point within the mean h, else the mean h.
        double h = meanH;
        search_->within(where[k], meanH, near);
        double closest = std::numeric_limits<double>::infinity();
        for (std::uint32_t j : near) {
            const double r = (fluidPositions_[j] - where[k]).norm();
            if (r < closest) {
                closest = r;
                h = f.cloud.h()[fluidIndex_[j]];
            }
        }
        found[k] = interpolation.stencil(where[k], h, columns[k], coefficients[k]) != StencilStatus::isolated;
    }
    std::vector<bool> reports(locations_.size(), true);
    if (f.comm) {
        for (std::size_t k = 0; k < locations_.size(); ++k) {
            double nearest = std::numeric_limits<double>::infinity();
            for (std::size_t i = 0; i < std::min(f.owned, f.cloud.size()); ++i)
                if (f.inFluid[i]) nearest = std::min(nearest, (f.cloud.positions()[i] - where[k]).squaredNorm());
            const double least = f.comm->min(nearest);
            reports[k] = f.comm->min(nearest == least ? f.comm->rank() : f.comm->size()) == f.comm->rank();
        }
    }

    values_.clear();
    for (std::size_t field = 0; field < fields_.size(); ++field) {
        for (std::size_t k = 0; k < locations_.size(); ++k) {
            if (!isVector_[field]) {
                const std::vector<double>& phi = f.cloud.scalarField(fields_[field]);
                double sum = 0;
                for (std::size_t m = 0; m < columns[k].size(); ++m)
                    sum += coefficients[k][m] * phi[fluidIndex_[columns[k][m]]];
                values_.push_back(!reports[k] ? 0.0 : found[k] ? sum : nan);
                continue;
            }
            const std::vector<Vec<D>>& phi = f.cloud.vectorField(fields_[field]);
            Vec<D> sum = Vec<D>::Zero();
            for (std::size_t m = 0; m < columns[k].size(); ++m)
                sum += coefficients[k][m] * phi[fluidIndex_[columns[k][m]]];
            for (int c = 0; c < D; ++c)
                values_.push_back(!reports[k] ? 0.0 : found[k] ? sum[c] : nan);
        }
    }
    if (f.comm)
        for (double& v : values_) v = f.comm->sum(v);
    this->writeRow(f.time, values_);
}

// ---------------------------------------------------------------------------------------------
// FunctionObjects

template <int D>
FunctionObjects<D>::FunctionObjects(const Case& theCase, const Dictionary* functions, double startTime,
                                    double initialVolume, const Communicator* comm) {
    const auto& table = functionObjectSelector<D>();
    const CheckContext context{.dimension = D};
    auto setup = [&](const std::string& name) {
        return FunctionObjectSetup{name, &theCase, startTime, initialVolume, comm};
    };

    if (functions) {
        for (const std::string& name : functions->keys()) {
            if (!functions->isDict(name))
                throw InputError(functions->whereOf(name), name, "a function object sub-dictionary { type ...; ... }",
                                 written(*functions, name));
            const Dictionary& d = functions->subDict(name);
            objects_.push_back(table.create(d, context, setup(name))); // an unknown type lists the valid ones
            const auto* balance = dynamic_cast<const Conservation<D>*>(objects_.back().get());
            if (name == "conservation" && !balance)
                throw InputError(d.whereOf("type"), "type",
                                 "conservation (the name 'conservation' is kept for the always-on balance)",
                                 written(d, "type"));
            if (balance && !conservation_) conservation_ = balance;
        }
    }
    if (!conservation_) {
        const Dictionary d = Dictionary::readString("type conservation;", "functions/conservation (always on)");
        objects_.insert(objects_.begin(), table.create(d, context, setup("conservation")));
        conservation_ = static_cast<const Conservation<D>*>(objects_.front().get());
    }
    std::string names;
    for (const auto& object : objects_)
        names += (names.empty() ? "" : " ") + object->name();
    Log::info("functions: " + names + " (postProcessing/<name>/" + Case::timeName(startTime) + ")");
}

template <int D> FunctionObjects<D>::~FunctionObjects() = default;

template <int D> void FunctionObjects<D>::execute(const FlowFields<D>& fields) {
    if (fields.inFluid.size() != fields.cloud.size())
        throw RuntimeError("function objects: inFluid has " + std::to_string(fields.inFluid.size()) + " entries for " +
                           std::to_string(fields.cloud.size()) + " points");
    for (const auto& object : objects_)
        object->execute(fields);
}

template <int D> bool FunctionObjects<D>::needVolumeChanges() const {
    for (const auto& object : objects_)
        if (dynamic_cast<const VolumeBudget<D>*>(object.get())) return true;
    return false;
}

template <int D> const FunctionObject<D>* FunctionObjects<D>::find(const std::string& name) const {
    for (const auto& object : objects_)
        if (object->name() == name) return object.get();
    return nullptr;
}

template class FunctionObject<2>;
template class FunctionObject<3>;
template class Conservation<2>;
template class Conservation<3>;
template class Extent<2>;
template class Extent<3>;
template class Ledger<2>;
template class Ledger<3>;
template class Energy<2>;
template class Energy<3>;
template class Probes<2>;
template class Probes<3>;
template class VolumeBudget<2>;
template class VolumeBudget<3>;
template class RegionMass<2>;
template class RegionMass<3>;
template class FunctionObjects<2>;
template class FunctionObjects<3>;
template const Selector<FunctionObject<2>, const FunctionObjectSetup&>& functionObjectSelector<2>();
template const Selector<FunctionObject<3>, const FunctionObjectSetup&>& functionObjectSelector<3>();

} // namespace conflux
