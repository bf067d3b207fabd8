// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/FlowSettings.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <sstream>

namespace conflux {

const char* toString(Movement movement) {
    switch (movement) {
    case Movement::secondOrder:
        return "secondOrder";
    case Movement::firstOrder:
        return "firstOrder";
    case Movement::frozen:
        return "frozen";
    }
    return "?";
}

namespace {

const Keys& managementKeys() {
    static const Keys keys = [] {
        Keys k = pointManagementKeys();
        k.boolean("enabled", "merge close points and fill holes every step (METHOD §7)").defaultValue("yes");
        return k;
    }();
    return keys;
}

} // namespace

const Keys& gfdmSolutionKeys() {
    static const Keys keys = [] {
        Keys surface("freeSurface", "Free-surface detection on the Delaunay complex (METHOD §6.2)");
        // It must exceed rMax (holes are filled before they look like void) and the largest empty ball of a
        // healthy cloud (0.39 h at spacing 0.37 h).
        // 0.6 rather than 0.75: with 0.75 the complex bridges gaps of the splash and of thin sheets, and
        // the 2D dam break failed with one seed in two (tests/benchmark/damBreakStudy).
        surface.scalar("alpha", "admissible simplex circumradius / h").defaultValue("0.6").min(0.3).max(2);
        // MESHFREE's option of not admitting simplices whose corners were all free-surface points in the last
        // step (METHOD §6.1), limited to the simplices that lie beyond those points' normals (in the gap):
        // restricting them all eroded the dam break's film and splash layer by layer. 0.45 = rMax: a gap
        // closed this late is no hole to fill. tests/benchmark/damBreakStudy (20 corrected and 10 standard
        // runs) against alpha (off), with surface-keeping merges: the largest energy left at 3 s 1.7 and
        // 0.7 % against 92 % (one corrected run broke) and 4.6 % (standard runs gained 25-45 % of volume
        // from enclosed air); the 3D dam break is the same to the printed digits (it ends at the impact).
        surface.scalar("closingAlpha", "admissible circumradius / h of a simplex bridging a gap of the last step (its "
                                       "corners all free-surface points, it beyond their normals): two surfaces merge, "
                                       "and air they enclose becomes fluid, only this close (alpha: off)")
            .defaultValue("0.45")
            .positive()
            .max(2);

        Keys k("gfdmSolution", "Solution settings of meshfreeFoam (system/gfdmSolution)");
        k.word("movement", "point movement: secondOrder (M2, METHOD §5), firstOrder (M1) or frozen (Eulerian points)")
            .defaultValue("secondOrder")
            .oneOf({"secondOrder", "firstOrder", "frozen"});
        k.scalar("divergenceFeedback", "beta: the last step's GFDM divergence added to the projection (METHOD §4.4)")
            .defaultValue("0")
            .min(0)
            .max(1);
        k.scalar("correctionLimit",
                 "cap on a point's corrected speed: this many times the largest predicted speed in its support "
                 "(0: off; a safeguard against one-sided pressure gradients at walls and front tips)")
            .defaultValue("2")
            .min(0);
        k.dict("freeSurface", "free-surface detection", surface).defaultValue("{}");
        k.dict("pointManagement", "merging and hole filling", managementKeys()).defaultValue("{}");
        k.anyDict("volume", "the point volume definition { type ...; } (libraries/volumes)")
            .defaultValue("{ type delaunayDual; }");
        Keys correction("volumeCorrection", "The volume correction of the paper's §6 (METHOD §10.3)");
        correction.boolean("enabled", "restore the volume the representative masses say the fluid should have")
            .defaultValue("no");
        correction.scalar("gamma", "largest relative volume change asked of a point per step (Eq. 25)")
            .defaultValue("0.01")
            .positive()
            .max(0.5);
        correction.word("method", "displacement: move the points after the flow step (Eq. 26-27; velocity and "
                                  "pressure untouched); pressure: add the artificial divergence to the projection; "
                                  "geometric: move the points after the flow step by the least displacement that "
                                  "changes each fluid point's share of the fluid complex by what it asks")
            .defaultValue("displacement")
            .oneOf({"displacement", "pressure", "geometric"});
        correction.scalar("maxDisplacement", "a step whose artificial displacement would move a point further than "
                                             "this many h is skipped (a near-null mode of the pressure matrix; method "
                                             "geometric first leaves out the asks of the points around it)")
            .defaultValue("0.5")
            .positive();
        correction.scalar("surfaceDisplacement", "method displacement: the free-surface points also move along their "
                                                 "normals by this share of the volume they ask (their rows hold q = 0, "
                                                 "so the solve does not deliver it; 0: off, as the paper; not with "
                                                 "boundaryAsks wallsAndSurface, which hands those asks to the interior)")
            .defaultValue("0")
            .min(0)
            .max(2);
        correction.word("boundaryAsks", "method displacement: the volume asked of wall rows (Neumann) and free-surface "
                                        "rows (q = 0), which the solve cannot deliver: dropped (the paper), or handed "
                                        "to the interior rows of their supports (walls, wallsAndSurface); method "
                                        "geometric: the wall points' asks dropped, or handed to the fluid corners of "
                                        "their simplices (walls; the free-surface points move themselves)")
            .defaultValue("dropped")
            .oneOf({"dropped", "walls", "wallsAndSurface"});
        correction.scalar("tolerance", "relative residual of the artificial-pressure solve (method displacement; "
                                       "geometric: of its least-norm system): "
                                       "a point is asked at most gamma of its volume per step, so the volume needs "
                                       "only a few digits of it")
            .defaultValue("1e-4")
            .min(0, false)
            .max(0.1);
        k.dict("representativeMass", "representative masses (libraries/masses)", representativeMassKeys())
            .defaultValue("{}");
        k.dict("volumeCorrection", "volume correction", correction).defaultValue("{}");
        k.anyDict("walls", "one entry per wall patch of the cloud: NAME { type slip|noSlip|movingWall; } "
                           "(-printDict wall)")
            .required();
        k.dict("pressure", "linear solver of the hydrostatic and dynamic pressure", linearSolverKeys()).required();
        k.dict("velocity", "linear solver of the implicit viscous predictor", linearSolverKeys())
            .defaultValue("{ solver bicgstab; preconditioner jacobi; tolerance 1e-10; }");
        return k;
    }();
    return keys;
}

const Keys& transportPropertiesKeys() {
    static const Keys keys = [] {
        Keys k("transportProperties", "Fluid properties (constant/transportProperties)");
        k.scalar("rho", "density [kg/m^3]").required().positive();
        k.scalar("nu", "kinematic viscosity [m^2/s]").required().min(0);
        return k;
    }();
    return keys;
}

const Keys& gravityKeys() {
    static const Keys keys = [] {
        Keys k("g", "Gravitational acceleration (constant/g)");
        k.vector("value", "g [m/s^2], as many components as the case has dimensions").required().dimensioned();
        return k;
    }();
    return keys;
}

template <int D>
FlowSettings<D> readFlowSettings(const Case& theCase, const std::vector<std::string>& wallPatches) {
    FlowSettings<D> s;
    const CheckContext context{D};

    const Dictionary written = theCase.readSystem("gfdmSolution");
    const Dictionary solution = gfdmSolutionKeys().check(written, context);
    const std::string movement = solution.get<std::string>("movement");
    s.movement = movement == "secondOrder" ? Movement::secondOrder
                 : movement == "firstOrder" ? Movement::firstOrder
                                            : Movement::frozen;
    s.divergenceFeedback = solution.get<double>("divergenceFeedback");
    s.correctionLimit = solution.get<double>("correctionLimit");
    const Dictionary& surface = solution.subDict("freeSurface");
    s.alphaFS = surface.get<double>("alpha");
    const double closingAlpha = surface.get<double>("closingAlpha");
    const bool closingWritten = written.has("freeSurface") && written.subDict("freeSurface").has("closingAlpha");
    if (closingWritten && closingAlpha > s.alphaFS)
        throw InputError(surface.whereOf("closingAlpha"), "closingAlpha",
                         "a value up to freeSurface/alpha (" + std::to_string(s.alphaFS) + "; alpha: off)",
                         std::to_string(closingAlpha));
    s.closingAlphaFS = std::min(closingAlpha, s.alphaFS); // the default, with a smaller alpha: off
    const Dictionary& management = solution.subDict("pointManagement");
    s.managePoints = management.get<bool>("enabled");
    Dictionary managementOnly = management;
    managementOnly.remove("enabled");
    s.management = readPointManagementSettings(managementOnly);
    if (s.management.rMax >= s.alphaFS)
        throw InputError(management.whereOf("rMax"), "rMax", "a value below freeSurface/alpha (" +
                                                                 std::to_string(s.alphaFS) + "): holes are filled before they look like void",
                         std::to_string(s.management.rMax));
    s.volume = solution.subDict("volume");
    // ρ̂ = m̂/V is then ρ by definition: the correction would see no error and the masses would only be
    // measured back. The definition answers "what volume do the masses stand for" (volumeCheck).
    if (s.volume.template get<std::string>("type") == "massOverDensity")
        throw InputError(s.volume.whereOf("type"), "type",
                         "a geometric volume definition for the solver (delaunayDual, localVoronoi, globalVoronoi, "
                         "sphere): massOverDensity makes the representative density equal rho by construction, "
                         "so it is for post-processing (volumeCheck -definition massOverDensity)");
    s.masses = readMassSettings(solution.subDict("representativeMass"));
    const Dictionary& correction = solution.subDict("volumeCorrection");
    s.correction.enabled = correction.get<bool>("enabled");
    s.correction.gamma = correction.get<double>("gamma");
    s.correction.maxDisplacement = correction.get<double>("maxDisplacement");
    s.correction.tolerance = correction.get<double>("tolerance");
    s.correction.surfaceDisplacement = correction.get<double>("surfaceDisplacement");
    const std::string asks = correction.get<std::string>("boundaryAsks");
    using Asks = VolumeCorrectionSettings::BoundaryAsks;
    s.correction.boundaryAsks = asks == "walls" ? Asks::walls : asks == "wallsAndSurface" ? Asks::wallsAndSurface : Asks::dropped;
    // wallsAndSurface hands the surface rows' asks to the interior rows before surfaceDisplacement reads them, so the
    // two together would move no surface point (measured on tutorials/waterCrossing: the same run as without it).
    if (s.correction.surfaceDisplacement > 0 && s.correction.boundaryAsks == Asks::wallsAndSurface)
        throw InputError(correction.whereOf("surfaceDisplacement"), "surfaceDisplacement",
                         "0 with boundaryAsks wallsAndSurface (which gives the free-surface rows' asks to the interior "
                         "rows, so no surface point would move): boundaryAsks walls to move the surface points by what "
                         "they ask",
                         [&] { std::ostringstream o; o << s.correction.surfaceDisplacement; return o.str(); }());
    const std::string method = correction.get<std::string>("method");
    s.correction.method = method == "pressure"    ? CorrectionMethod::pressure
                          : method == "geometric" ? CorrectionMethod::geometric
                                                  : CorrectionMethod::displacement;
    // What only the GFDM displacement reads: refused with another method rather than silently ignored.
    if (s.correction.method == CorrectionMethod::geometric) {
        if (s.correction.surfaceDisplacement > 0)
            throw InputError(correction.whereOf("surfaceDisplacement"), "surfaceDisplacement",
                             "0 with method geometric (its free-surface points move by what they ask already)",
                             [&] { std::ostringstream o; o << s.correction.surfaceDisplacement; return o.str(); }());
        if (s.correction.boundaryAsks == Asks::wallsAndSurface)
            throw InputError(correction.whereOf("boundaryAsks"), "boundaryAsks",
                             "dropped or walls with method geometric (its free-surface points move by what they ask "
                             "already)",
                             "wallsAndSurface");
    }
    if (s.correction.enabled && !s.masses.enabled)
        throw InputError(correction.whereOf("enabled"), "enabled",
                         "representativeMass { enabled yes; } as well: the correction restores the volume the "
                         "representative masses carry",
                         "volumeCorrection enabled without representative masses");
    s.pressure = readLinearSolverSettings(solution.subDict("pressure"));
    s.velocity = readLinearSolverSettings(solution.subDict("velocity"));

    const Dictionary& walls = solution.subDict("walls");
    for (const std::string& name : walls.keys())
        if (std::find(wallPatches.begin(), wallPatches.end(), name) == wallPatches.end())
            throw InputError(walls.whereOf(name), name,
                             "a wall patch of the cloud (" + (wallPatches.empty() ? std::string("none") : joinWords(wallPatches)) + ")",
                             "'" + name + "'");
    for (const std::string& patch : wallPatches) {
        if (!walls.has(patch))
            throw InputError(walls.where(), patch, "an entry '" + patch + " { type slip; }' for this wall patch of the cloud",
                             "nothing");
        if (!walls.isDict(patch))
            throw InputError(walls.whereOf(patch), patch, "a sub-dictionary { type slip|noSlip|movingWall; }", "a value");
        const Dictionary& wall = walls.subDict(patch);
        s.wallConditions.push_back(wallConditionSelector<D>().create(wall, context));
        s.wallConditionsAt.push_back(wall.whereOf("type"));
    }

    const Dictionary transport = transportPropertiesKeys().check(theCase.readConstant("transportProperties"), context);
    s.rho = transport.get<double>("rho");
    s.nu = transport.get<double>("nu");

    const Dictionary gravity = gravityKeys().check(theCase.readConstant("g"), context);
    const Eigen::VectorXd g = gravity.getVector("value", D);
    for (int k = 0; k < D; ++k) s.g[k] = g[k];
    return s;
}

template FlowSettings<2> readFlowSettings<2>(const Case&, const std::vector<std::string>&);
template FlowSettings<3> readFlowSettings<3>(const Case&, const std::vector<std::string>&);

} // namespace conflux
