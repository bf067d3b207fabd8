// SPDX-License-Identifier: GPL-3.0-or-later
// Fluid that enters through inflow patches and leaves through outflow patches (flow/OpenBoundaries.hpp): the
// layers an inflow adds, the points an outflow takes, the ledger that books both, restarts, a moving inflow, and
// the errors for patches that cannot work.
#include "FlowTestSupport.hpp"

#include "flow/Boundaries.hpp"
#include "flow/OpenBoundaries.hpp"

#include <cmath>
#include <map>

using namespace conflux;
using namespace conflux::test;

namespace {

// A stream 0.1 m deep entering a channel 0.6 m long at 1.5 m/s (Froude 1.5: nothing travels upstream, so the
// inflow sets the depth) from a block of water at the inlet, and leaving through the outlet at x = 0.6. The
// floor is a bounded solid, so that the outlet's half-plane is clipped to the scene; the inlet has points only
// where the block touches it (wallPoints wetted): its opening is 0.1 m.
constexpr double length = 0.6, depth = 0.1, speed = 1.5, h = 0.03;

// extraWalls: more walls between the inlet and the outlet.
std::string channel(const std::string& inletExtent = "wallPoints wetted;", const std::string& extraWalls = "") {
    return R"(
dimension 2;
spacing { h 0.03; }
fluid { type box; min (0 0); max (0.15 0.1); }
walls
(
    { name floor;  shape { type box; min (-0.1 -0.1); max (0.7 0); } fluidSide outside; }
    { name inlet;  shape { type halfSpace; point (0 0); normal (-1 0); } fluidSide inside; )" +
           inletExtent + " }\n" + extraWalls + R"(
    { name outlet; shape { type halfSpace; point (0.6 0); normal (1 0); } fluidSide inside; }
);
)";
}

std::string solution(bool masses, const std::string& inlet = "velocity (1.5 0);") {
    const std::string on = masses ? "yes" : "no";
    return "walls { floor { type slip; } inlet { type inflow; " + inlet +
           " } outlet { type outflow; } }\nrepresentativeMass { enabled " + on + "; }\nvolumeCorrection { enabled " +
           on + "; gamma 0.03; }\npressure { solver gmres; preconditioner boomerAMG; tolerance 1e-8; reuseSetup 2; }\n";
}


// The channel with a drain: a small solid box inside the floor, out of the fluid's reach.
std::string channelWithDrain(const std::string& inletExtent) {
    return channel(inletExtent,
                   "    { name drain;  shape { type box; min (0.3 -0.05); max (0.4 -0.02); } fluidSide outside; }\n");
}

/// Starting the case is an InputError whose message holds every one of parts.
void expectInputError(const std::string& scene, const std::string& walls, const std::vector<std::string>& parts) {
    try {
        const TestCase c(scene, control(0.1, 1.0), walls);
        SolverRun<2> run(c);
        ADD_FAILURE() << "no error";
    } catch (const InputError& e) {
        const std::string what = e.what();
        for (const std::string& part : parts) EXPECT_NE(what.find(part), std::string::npos) << what;
    }
}

/// A 2D tank with a wall 'inlet' of the given shape that the body 'inlet' turns about `origin` at 1 rad/s, the inlet
/// an inflow at U = (1, 0): the cloud generated, the boundaries and the open patches built at t = 0.
struct TurningInlet {
    PointCloudSpec<2> spec;
    Cloud<2> cloud;
    std::vector<SourceLocation> at;
    std::unique_ptr<Boundaries<2>> boundaries;
    std::unique_ptr<OpenBoundaries<2>> open;

    TurningInlet(const std::string& inletWall, const std::string& origin) {
        spec = readPointCloudSpec<2>(Dictionary::readString("dimension 2;\nspacing { h 0.03; }\n"
                                                            "fluid { type box; min (0 0); max (0.3 0.3); }\nwalls\n(\n"
                                                            "    { name tank;  shape { type box; min (-0.5 -0.1); max (0.5 0.5); } fluidSide inside; }\n"
                                                            "    " + inletWall + "\n);\n"));
        cloud = generatePointCloud(spec);
        const Dictionary walls = Dictionary::readString("tank { type slip; } inlet { type inflow; velocity (1 0); }");
        std::vector<std::shared_ptr<const BoundaryCondition<2>>> conditions;
        for (const std::string& p : cloud.wallPatches()) {
            conditions.push_back(wallConditionSelector<2>().create(walls.subDict(p), {.dimension = 2}));
            at.push_back(walls.whereOf(p));
        }
        const Dictionary geometry = Dictionary::readString(
            "bodies { inlet { motion { type rotatingMotion; origin " + origin + "; omega 1; } } }");
        boundaries = std::make_unique<Boundaries<2>>(conditions, at, cloud.wallPatches(), spec.walls,
                                                     readBodies<2>(geometry, {"tank", "inlet"}), 0.0);
        open = std::make_unique<OpenBoundaries<2>>(*boundaries, cloud, spec, at);
    }

    /// Turn the inlet to time t and add the layers due over (t - dt, t]: how many, appended from index `first`,
    /// from[k] the inflow point the k-th entered at.
    std::size_t layersAt(double t, double dt, std::vector<std::size_t>& from, std::size_t& first) {
        boundaries->moveWalls(cloud, t);
        std::vector<char> hidden;
        boundaries->hiddenWallPoints(cloud, 0.2, hidden);
        first = cloud.size();
        return open->addLayers(cloud, *boundaries, hidden, t, dt, spec.spacing, spec.spacingRatio, &from);
    }
};

} // namespace

// Every step: the cloud's mass is what it started with plus what entered minus what left, to round-off; what
// entered is the inlet's flux (1.5 m/s through its 0.1 m, as the complex's faces on it measure it); what left is
// the mass of the points that are gone and were at the outlet (counted here from the clouds before and after).
TEST(OpenChannel, TheLedgerClosesEveryStepAndBooksWhatEnteredAndWhatLeft) {
    const TestCase c(channel(), control(0.8, 1.0), solution(true));
    SolverRun<2> run(c);
    const double m0 = totalMass(run.solver().cloud());
    const double wallDistance = run.solver().settings().management.wallDistance;
    double outCounted = 0, outBooked = 0, largestClosure = 0;
    std::size_t left = 0, entered = 0, steps = 0, differing = 0;
    while (run.time().running()) {
        // The fluid points before the step, where the step's move takes them, with their masses.
        const Cloud<2> before = run.solver().cloud();
        const double outBefore = run.solver().ledger().massOut;
        const std::int64_t nextId = before.nextId();
        run.step();
        const Cloud<2>& after = run.solver().cloud();
        const double dt = run.time().deltaT();
        std::map<std::int64_t, std::size_t> present;
        for (std::size_t i = 0; i < after.size(); ++i) present[after.ids()[i]] = i;
        const auto& v = before.vectorField("velocity");
        const auto& a = before.vectorField("acceleration");
        double gone = 0;
        for (std::size_t i = 0; i < before.size(); ++i) {
            if (before.kinds()[i] == PointKind::wall || present.count(before.ids()[i])) continue;
            const Vec<2> x = before.positions()[i] + dt * v[i] + 0.5 * dt * dt * a[i];
            if (x.x() > length - wallDistance * before.h()[i] - 1e-9) {
                gone += before.scalarField("mass")[i];
                ++left;
            }
        }
        outCounted += gone;
        const double booked = run.solver().ledger().massOut - outBefore;
        outBooked += booked;
        ++steps;
        // A point that a merge moved to the midpoint with its partner, close to the outlet, leaves from there
        // (the count above looks at where the move took it): a step or two in a hundred differ by such a point.
        if (std::abs(booked - gone) > 1e-12 * m0) {
            ++differing;
            EXPECT_LT(std::abs(booked - gone), 2 * 1000 * std::pow(0.37 * h, 2)) << "t = " << run.time().time();
        }
        for (std::size_t i = 0; i < after.size(); ++i) entered += after.ids()[i] >= nextId && after.positions()[i].x() < 0.5 * h;
        const FlowLedger& l = run.solver().ledger();
        const double m = totalMass(after);
        largestClosure = std::max(largestClosure, std::abs(m - (m0 + l.massIn - l.massOut)) / m);
        EXPECT_NEAR(l.massIn, 1000 * l.volumeIn, 1e-12 * l.massIn);
    }
    EXPECT_LE(largestClosure, 1e-14); // measured 1.6e-15 (2D), 1.9e-15 (3D), 2.6e-15 (the drain)
    const FlowLedger& l = run.solver().ledger();
    // The flux: U times the opening, as the complex's faces of the opening measure it (0.1 m while it is all wet).
    EXPECT_NEAR(l.volumeIn, speed * depth * 0.8, 1e-3 * speed * depth * 0.8); // measured: to 6 digits
    EXPECT_GT(left, 100u);          // the stream reached the outlet and points left there
    EXPECT_GT(outBooked, 0.1 * l.massIn);
    EXPECT_NEAR(outBooked, outCounted, 0.005 * outBooked);
    EXPECT_LE(differing, steps / 50); // measured: none of 313 steps
    EXPECT_GT(entered, 500u);       // layers of about 6 points every 1.1 spacings of travel
}

// The standard method books rho V for what enters and leaves: the ledger closes on the volume's terms.
TEST(OpenChannel, TheStandardMethodBooksVolumesAtRho) {
    const TestCase c(channel(), control(0.5, 1.0), solution(false));
    SolverRun<2> run(c);
    run.toEnd();
    const FlowLedger& l = run.solver().ledger();
    EXPECT_NEAR(l.volumeIn, speed * depth * 0.5, 1e-3 * speed * depth * 0.5);
    EXPECT_DOUBLE_EQ(l.massIn, 1000 * l.volumeIn);
    EXPECT_GT(l.volumeOut, 0);
    EXPECT_NEAR(l.massOut, 1000 * l.volumeOut, 1e-12 * l.massOut);
}

// New points enter in layers one spacing apart, one per 0.37 h of travel: none closer to the inlet than a spacing,
// at the inlet's points' heights; the inlet's corner with the floor adds none.
TEST(OpenChannel, LayersEnterOneSpacingInFrontOfTheInlet) {
    const TestCase c(channel(), control(0.1, 1.0), solution(false));
    SolverRun<2> run(c);
    const double dx = 0.37 * h;
    std::size_t layers = 0, entered = 0;
    while (run.time().running()) {
        const std::int64_t nextId = run.solver().cloud().nextId();
        run.step();
        const Cloud<2>& cloud = run.solver().cloud();
        std::size_t added = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (cloud.ids()[i] < nextId || cloud.positions()[i].x() > 2 * dx) continue;
            ++added; // the layer's, and any point management added there (a surface gap at the inlet's top)
            // The correction's displacement moves them by a few hundredths of h after they enter.
            EXPECT_GE(cloud.positions()[i].x(), dx - 0.05 * h);
            EXPECT_GT(cloud.positions()[i].y(), 0.5 * dx);
        }
        EXPECT_GE(added, run.solver().report().inflowAdded);
        if (run.solver().report().inflowAdded > 0) {
            ++layers;
            // The inlet's 10 points over 0.1 m, but its floor corner, and those whose new point would land within
            // half a spacing of a point of the start's cloud, irregular near the inlet, that lags behind.
            EXPECT_LE(run.solver().report().inflowAdded, 9u);
            entered += run.solver().report().inflowAdded;
        }
    }
    // 0.1 s at 1.5 m/s: 13.5 spacings of travel.
    EXPECT_EQ(layers, 13u);
    EXPECT_EQ(entered + run.solver().openBoundaries().crowded(), 13u * 9u);
    EXPECT_GE(entered, 13u * 9u * 8 / 10);
}

// A run stopped at a written time continues the layers and the ledger: the restart from 0.2 writes the same cloud
// at 0.3 as the run that went on.
TEST(OpenChannel, ARestartContinuesTheLayersAndTheLedger) {
    const TestCase whole(channel(), control(0.3, 0.1), solution(true));
    {
        SolverRun<2> run(whole);
        run.toEnd();
    }
    TestCase part(channel(), control(0.2, 0.1), solution(true));
    {
        SolverRun<2> run(part);
        run.toEnd();
    }
    part.setControl(control(0.3, 0.1));
    {
        SolverRun<2> run(part);
        run.toEnd();
    }
    const CloudDifference d = difference(readCloud<2>(whole.path() / "0.3" / "cloud.vtp"),
                                         readCloud<2>(part.path() / "0.3" / "cloud.vtp"));
    EXPECT_TRUE(d.sameIds);
    EXPECT_LE(d.position, 1e-12);
    EXPECT_LE(d.mass, 1e-12);
    const Dictionary ta = Dictionary::readFile(whole.path() / "0.3" / "uniform" / "time");
    const Dictionary tb = Dictionary::readFile(part.path() / "0.3" / "uniform" / "time");
    EXPECT_EQ(ta.subDict("inflowTravel").get<double>("inlet"), tb.subDict("inflowTravel").get<double>("inlet"));
    // The ledger's sums restart without their compensation terms: equal to the last bits.
    EXPECT_NEAR(ta.get<double>("massIn"), tb.get<double>("massIn"), 1e-14 * ta.get<double>("massIn"));
    EXPECT_NEAR(ta.get<double>("massOut"), tb.get<double>("massOut"), 1e-14 * ta.get<double>("massIn"));
}

// A velocity table ramps the inflow: linear between its rows, held after the last.
TEST(OpenChannel, AVelocityTableRampsTheInflow) {
    const TestCase c(channel(), control(0.3, 1.0), solution(false, "table ((0 0 0) (0.2 1.5 0));"));
    SolverRun<2> run(c);
    run.toEnd();
    // The ramp lets in half of 0.2 s at full speed, then 0.1 s at full speed.
    EXPECT_NEAR(run.solver().ledger().volumeIn, speed * depth * (0.1 + 0.1), 1e-3 * speed * depth * 0.2);
}

// An inflow that turns with its body injects on the moved patch: each new point lies one spacing (plus the excess
// travel) from the inlet where it is now, in front of the point it entered at, and enters with the body's velocity
// there plus U.
TEST(OpenBoundaries, AMovingInflowInjectsOnThePatchWhereItIsNow) {
    TurningInlet scene("{ name inlet; shape { type halfSpace; point (0 0.15); normal (-1 0); } fluidSide inside; }", "(0 0.15)");
    Cloud<2>& cloud = scene.cloud;
    Boundaries<2>& boundaries = *scene.boundaries;
    const double t = 0.2, dt = 0.015; // 1.35 spacings of travel at U.n_in = cos(0.2)
    std::vector<std::size_t> from;
    std::size_t first = 0;
    const std::size_t added = scene.layersAt(t, dt, from, first);
    ASSERT_GT(added, 5u);
    ASSERT_EQ(from.size(), added);
    const WallSurface<2>& inlet = boundaries.walls()[1];
    const Vec<2> n = inwardNormal(inlet, Vec<2>(0, 0.15));
    EXPECT_NEAR(n.x(), std::cos(0.2), 1e-12);
    EXPECT_NEAR(n.y(), std::sin(0.2), 1e-12);
    const double dx = 0.37 * 0.03, excess = dt * std::cos(0.2) - dx;
    for (std::size_t k = 0; k < added; ++k) {
        const Vec<2>& y = cloud.positions()[first + k];
        const Vec<2>& w = cloud.positions()[from[k]];
        EXPECT_NEAR(-inlet.shape->signedDistance(y), dx + excess, 1e-9);   // from the moved inlet
        EXPECT_NEAR(std::abs(inlet.shape->signedDistance(w)), 0.0, 1e-9);  // its point is on the moved inlet
        EXPECT_LT(((y - w) - (dx + excess) * n).norm(), 1e-9);              // in front of it
        // The condition's velocity there: the body's (omega x r) plus U.
        const Vec<2> r = w - Vec<2>(0, 0.15);
        const Vec<2> expected = Vec<2>(-r.y(), r.x()) + Vec<2>(1, 0);
        const BoundaryCondition<2>& c = boundaries.condition(cloud.patch()[from[k]]);
        EXPECT_LT((c.velocity(t, boundaries.wallVelocity(cloud.patch()[from[k]], w), n, Vec<2>::Zero()) - expected).norm(), 1e-12);
    }
}

// A closed inlet body on a turning body (the inlet disc of tutorials/screwConveyor): only the face whose inward
// normal lies within 60 degrees of U injects, each new point in front of that face where it is now; the back and
// the sides of the body add nothing.
TEST(OpenBoundaries, AClosedInletBodyInjectsThroughTheFaceUFacesOnly) {
    TurningInlet scene("{ name inlet; shape { type box; min (-0.2 0.1); max (-0.15 0.2); } fluidSide outside; }", "(-0.175 0.15)");
    Cloud<2>& cloud = scene.cloud;
    Boundaries<2>& boundaries = *scene.boundaries;
    const Vec<2> centre(-0.175, 0.15);
    const double t = 0.2, dt = 0.015;
    std::vector<std::size_t> from;
    std::size_t first = 0;
    const std::size_t added = scene.layersAt(t, dt, from, first);
    // The +x face (0.1 long, 0.0111 spacing): its points, corners included, 9 to 11 of them.
    EXPECT_GE(added, 8u);
    EXPECT_LE(added, 11u);
    ASSERT_EQ(from.size(), added);
    const WallSurface<2>& inlet = boundaries.walls()[1];
    const Vec<2> n(std::cos(0.2), std::sin(0.2)); // the turned +x face's outward normal
    const double dx = 0.37 * 0.03, excess = dt * std::cos(0.2) - dx;
    for (std::size_t k = 0; k < added; ++k) {
        const Vec<2>& y = cloud.positions()[first + k];
        const Vec<2>& w = cloud.positions()[from[k]];
        EXPECT_NEAR((w - centre).dot(n), 0.025, 1e-9);                   // its point is on the turned +x face
        EXPECT_NEAR(inlet.shape->signedDistance(y), dx + excess, 1e-9);  // in front of that face, where it is now
        EXPECT_LT(((y - w) - (dx + excess) * n).norm(), 1e-9);
    }
}

// Bad input: each an error naming the file and the line, or a stated warning.
TEST(OpenBoundaries, AVelocityTableOutOfOrderIsAnInputErrorAtItsLine) {
    expectInputError(channel(), solution(false, "table ((0 0 0) (0.5 1 0) (0.4 1.5 0));"),
                     {"gfdmSolution:", "increase strictly", "row 3"});
}

TEST(OpenBoundaries, BothOrNeitherOfVelocityAndTableIsAnInputError) {
    for (const std::string inlet : {"velocity (1 0); table ((0 1 0));", ""})
        expectInputError(channel(), solution(false, inlet), {"gfdmSolution:", "either `velocity"});
}

// An inflow whose points would all add their fluid outside the scene (a box inside the floor, where every new
// point lies in the floor): an InputError at the patch's entry.
TEST(OpenBoundaries, AnInflowThatOpensOntoNoFluidIsAnInputError) {
    expectInputError(channelWithDrain(""),
                     "walls { floor { type slip; } inlet { type slip; } drain { type inflow; velocity (0 1); } "
                     "outlet { type outflow; } }\npressure { solver gmres; preconditioner boomerAMG; }\n",
                     {"gfdmSolution:", "drain", "opens onto the fluid region"});
}

// An outflow beyond the floor's end, where no fluid can reach it (every point of it lies inside the floor): a
// warning naming it, and the run goes on.
TEST(OpenBoundaries, AnOutflowNoFluidCanReachIsAWarning) {
    const std::string scene = channelWithDrain("wallPoints wetted;");
    const std::string walls = "walls { floor { type slip; } inlet { type inflow; velocity (1.5 0); } drain { type outflow; } "
                              "outlet { type outflow; } }\npressure { solver gmres; preconditioner boomerAMG; }\n";
    const TestCase c(scene, control(0.01, 1.0), walls);
    testing::internal::CaptureStderr();
    SolverRun<2> run(c);
    const std::string err = testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("outflow patch 'drain'"), std::string::npos) << err;
    EXPECT_NE(err.find("no fluid can reach it"), std::string::npos) << err;
    EXPECT_EQ(err.find("'outlet'"), std::string::npos) << err;
    run.toEnd();
}

// The same in 3D: a stream 0.1 m deep and 0.2 m wide between two slip side walls enters at 1 m/s and leaves 0.4 m
// downstream; the ledger closes every step, layers enter and points leave.
TEST(OpenChannel, InThreeDimensionsTheLedgerClosesToo) {
    const std::string scene = R"(
dimension 3;
spacing { h 0.05; }
fluid { type box; min (0 0 0); max (0.1 0.2 0.1); }
walls
(
    { name floor;  shape { type box; min (-0.1 -0.1 -0.1); max (0.5 0.3 0); } fluidSide outside; }
    { name sides;  shape { type box; min (-0.2 0 -0.2); max (0.6 0.2 0.3); } fluidSide inside; }
    { name inlet;  shape { type halfSpace; point (0 0 0); normal (-1 0 0); } fluidSide inside; wallPoints wetted; }
    { name outlet; shape { type halfSpace; point (0.4 0 0); normal (1 0 0); } fluidSide inside; }
);
)";
    const std::string walls = "walls { floor { type slip; } sides { type slip; } inlet { type inflow; velocity (1 0 0); } "
                              "outlet { type outflow; } }\nrepresentativeMass { enabled yes; }\nvolumeCorrection { enabled "
                              "yes; gamma 0.03; }\npressure { solver gmres; preconditioner boomerAMG; tolerance 1e-8; }\n";
    const TestCase c(scene, control(0.6, 1.0), walls, "rho 1000; nu 1e-6;", "value (0 0 -9.81);");
    SolverRun<3> run(c);
    const double m0 = totalMass(run.solver().cloud());
    std::size_t added = 0, left = 0;
    double largestClosure = 0;
    while (run.time().running()) {
        run.step();
        added += run.solver().report().inflowAdded;
        left += run.solver().report().outflowed;
        const FlowLedger& l = run.solver().ledger();
        const double m = totalMass(run.solver().cloud());
        largestClosure = std::max(largestClosure, std::abs(m - (m0 + l.massIn - l.massOut)) / m);
    }
    EXPECT_LE(largestClosure, 1e-14); // measured 1.6e-15 (2D), 1.9e-15 (3D), 2.6e-15 (the drain)
    EXPECT_GT(added, 200u);
    EXPECT_GT(left, 50u);
    // U times the opening (0.2 x 0.1 m), as the complex's faces on the inlet measure it.
    EXPECT_NEAR(run.solver().ledger().volumeIn, 1.0 * 0.02 * 0.6, 3e-3 * 0.012); // measured 3.5e-4 short
}

// An outflow region: an outflow wall whose shape is a solid (fluidSide outside) takes what reaches it. Water in a
// tank drains through a sink in a floor corner open to the air (pressure atmospheric: p = 0 there drives it out);
// each step the cloud's mass is what it started with less what left.
TEST(OpenBoundaries, WaterDrainsThroughAnOutflowRegion) {
    const std::string scene = R"(
dimension 2;
spacing { h 0.02; }
fluid { type box; min (0 0); max (0.25 0.1); }
walls
(
    { name tank; shape { type box; min (0 0); max (0.3 0.3); } fluidSide inside; }
    { name sink; shape { type box; min (0.25 -0.05); max (0.35 0.02); } fluidSide outside; }
);
)";
    const std::string walls = "walls { tank { type slip; } sink { type outflow; pressure atmospheric; } }\nrepresentativeMass { enabled yes; "
                              "}\nvolumeCorrection { enabled yes; gamma 0.03; }\npressure { solver gmres; preconditioner "
                              "boomerAMG; tolerance 1e-8; }\n";
    const TestCase c(scene, control(0.3, 1.0), walls);
    SolverRun<2> run(c);
    const double m0 = totalMass(run.solver().cloud());
    double largestClosure = 0;
    std::size_t left = 0;
    while (run.time().running()) {
        run.step();
        left += run.solver().report().outflowed;
        const double m = totalMass(run.solver().cloud());
        const FlowLedger& l = run.solver().ledger();
        largestClosure = std::max(largestClosure, std::abs(m - (m0 - l.massOut)) / m0);
        EXPECT_EQ(l.massIn, 0);
    }
    EXPECT_LE(largestClosure, 1e-14); // measured 1.6e-15 (2D), 1.9e-15 (3D), 2.6e-15 (the drain)
    EXPECT_GT(left, 20u); // measured: 119 points, 31 % of the water in 0.3 s
    // What left is gone from the tank: the fluid's volume fell by it (to the volume error of the run).
    const double vOut = run.solver().ledger().volumeOut;
    EXPECT_NEAR(run.functions().conservation().volumeExpected(), run.solver().initialVolume() - vOut, 1e-12);
    EXPECT_NEAR(run.solver().complex().volume(), run.solver().initialVolume() - vOut, 0.02 * run.solver().initialVolume());
}
