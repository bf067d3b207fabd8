// SPDX-License-Identifier: GPL-3.0-or-later
// LinearSolverSettings: the keys of a linear-solver sub-dictionary, their reading and the names of the choices
// (LinearSolver.hpp declares them; LinearSolver.cpp is the solver itself).
#include "linearSolvers/LinearSolver.hpp"

#include "core/Error.hpp"

#include <string>
#include <vector>

namespace conflux {

namespace {

// ---------------------------------------------------------------------------------------------
// The tables from dictionary names to our enums, which carry hypre's integer codes (see the header); the
// solvers' hypre functions are LinearSolver.cpp's (krylovOf). Keys, readLinearSolverSettings and toString read them.

template <class E> struct Named {
    const char* name;
    E value;
};

const Named<SolverType> solverTable[] = {{"gmres", SolverType::gmres},
                                        {"bicgstab", SolverType::bicgstab},
                                        {"pcg", SolverType::pcg},
                                        {"boomerAMG", SolverType::boomerAMG}};
const Named<PreconditionerType> preconditionerTable[] = {{"boomerAMG", PreconditionerType::boomerAMG},
                                                         {"jacobi", PreconditionerType::jacobi},
                                                         {"none", PreconditionerType::none}};
const Named<AmgCoarsening> coarseningTable[] = {{"CLJP", AmgCoarsening::CLJP},
                                             {"RugeStuben", AmgCoarsening::RugeStuben},
                                             {"Falgout", AmgCoarsening::Falgout},
                                             {"PMIS", AmgCoarsening::PMIS},
                                             {"HMIS", AmgCoarsening::HMIS}};
const Named<AmgInterpolation> interpolationTable[] = {{"classical", AmgInterpolation::classical},
                                                   {"direct", AmgInterpolation::direct},
                                                   {"extendedI", AmgInterpolation::extendedI}};
const Named<AmgRelaxation> relaxationTable[] = {
    {"jacobi", AmgRelaxation::jacobi},
    {"hybridGaussSeidel", AmgRelaxation::hybridGaussSeidel},
    {"hybridSymmetricGaussSeidel", AmgRelaxation::hybridSymmetricGaussSeidel},
    {"l1HybridSymmetricGaussSeidel", AmgRelaxation::l1HybridSymmetricGaussSeidel}};

template <class Table> std::vector<std::string> namesOf(const Table& table) {
    std::vector<std::string> names;
    for (const auto& entry : table)
        names.emplace_back(entry.name);
    return names;
}

template <class Table, class E> const char* nameOf(const Table& table, E value) {
    for (const auto& entry : table)
        if (entry.value == value) return entry.name;
    return "?";
}

// Only called on checked dictionaries, so the name is always in the table.
template <class Table> const auto& entryOf(const Table& table, const std::string& name) {
    for (const auto& entry : table)
        if (name == entry.name) return entry;
    throw RuntimeError("linear solver: no table entry '" + name + "'");
}

} // namespace

const char* toString(SolverType type) {
    return nameOf(solverTable, type);
}
const char* toString(PreconditionerType type) {
    return nameOf(preconditionerTable, type);
}
const char* toString(AmgCoarsening type) {
    return nameOf(coarseningTable, type);
}
const char* toString(AmgInterpolation type) {
    return nameOf(interpolationTable, type);
}
const char* toString(AmgRelaxation type) {
    return nameOf(relaxationTable, type);
}

const Keys& linearSolverKeys() {
    static const Keys keys = [] {
        Keys k("linearSolver", "A hypre linear solver (one sub-dictionary of system/gfdmSolution)");
        k.word("solver", "Krylov method, or boomerAMG for AMG cycles alone").required().oneOf(namesOf(solverTable));
        k.word("preconditioner", "preconditioner of the Krylov method (not used by solver boomerAMG)")
            .defaultValue("boomerAMG")
            .oneOf(namesOf(preconditionerTable));
        // Solver tolerance is itself a source of volume error in the projection (METHOD §4.5).
        k.scalar("tolerance", "relative residual |b - A x| / |b| to reach")
            .defaultValue("1e-8")
            .positive()
            .max(1, false);
        k.scalar("absTolerance", "or stop once |b - A x| <= absTolerance (0: off)").defaultValue("0").min(0);
        k.integer("maxIter", "iterations (or AMG cycles) before the solve counts as failed").defaultValue("300").min(1);
        k.integer("gmresRestart", "Krylov vectors kept by GMRES before it restarts").defaultValue("100").min(1);
        k.word("coarsening", "BoomerAMG coarsening").defaultValue("HMIS").oneOf(namesOf(coarseningTable));
        k.word("interpolation", "BoomerAMG interpolation").defaultValue("extendedI").oneOf(namesOf(interpolationTable));
        // Not l1HybridSymmetricGaussSeidel: it keeps the l1 row norms of the matrix the hierarchy was built
        // from, while a re-used hierarchy smooths the current matrix (applyAmg). On one rank the two are the
        // same smoother (the peer dam break at 2e4 points to t = 0.3 s, a fresh hierarchy every second step:
        // 16.6/13.1/13.9 against 16.5/13.2/13.7 iterations per projection/hydrostatic/correction solve).
        k.word("relaxation", "BoomerAMG smoother (hybridGaussSeidel: forward down the V-cycle, backward up; "
                             "l1HybridSymmetricGaussSeidel only with reuseSetup 1)")
            .defaultValue("hybridSymmetricGaussSeidel")
            .oneOf(namesOf(relaxationTable));
        k.scalar("strongThreshold", "BoomerAMG strength threshold theta")
            .defaultValue("0.25")
            .min(0, false)
            .max(1, false);
        k.integer("pMaxElements", "largest number of interpolation entries per row (0: no limit)")
            .defaultValue("4")
            .min(0);
        // The tutorials' pressure solves use 1 (see tutorials/damBreak/system/gfdmSolution). Not the default:
        // PCG preconditioned so stalls at 6e-8 on the 2D model Poisson problem (LinearSolverTest).
        k.integer("aggressiveLevels", "BoomerAMG levels coarsened aggressively, from the finest (0: none)")
            .defaultValue("0")
            .min(0);
        // Performance-notes B6: a stale hierarchy costs at most an iteration or two while points move
        // by less than ~0.1 h between rebuilds, and the AMG setup is 2-3x the solve. In the dam-break surge
        // (points move up to 0.2 h per step) each step of age added about 3 iterations to the hydrostatic
        // solve (9 with a fresh hierarchy, 38 with one 9 steps old): tutorials/damBreak re-uses it for 2.
        k.integer("reuseSetup", "rebuild the AMG hierarchy on every k-th matrix only (1: always; meshfreeFoam's "
                                "pressure: every k-th step, its projection sharing the step's hierarchy)")
            .defaultValue("1")
            .min(1);
        // benchmarkAmgReuse (GFDM Poisson, 2e4 points, a share of the points replaced, fresh: 8-9 iterations):
        // the re-used hierarchy needs 10, 11, 12, 20 and 30 iterations with 0.5, 1, 2, 5 and 10 % of the rows
        // new. A setup costs as much as 15-20 iterations and a step has three solves on one hierarchy, so the
        // re-use stops paying between 2 and 5 % (at 10 % a single re-used solve costs more than a fresh setup
        // and solve). The dam break brings 0.05-0.2 % new rows per step in the surge, more in the splash; its
        // study (reuseSetup 3, 10 runs) with 0.05 instead of 0.02 halved the set-ups but gained nothing: 4.9
        // against 5.0 us per point-step in the pressure solves, 1.7 against 1.3 in the volume correction.
        k.scalar("maxNewRowShare", "with keyed rows (meshfreeFoam's pressure): rebuild the AMG hierarchy when "
                                   "more than this share of the rows are new since it was built, or of its rows gone")
            .defaultValue("0.02")
            .min(0)
            .max(1);
        // The dam-break surge: a fresh hierarchy takes 9-10 iterations for the hydrostatic system and each step
        // of age adds 3-5, while in still water a hierarchy serves for many steps (its warm-started hydrostatic
        // solve takes no iterations at all, so this never fires there). tests/benchmark/solverCost, the surge to
        // t = 0.04 at h = 0.0021, us per point-step (best of the runs; a shared, noisy machine): reuseSetup 2
        // alone 17.7, 5 alone 14.6; 10 with growth 1.2, 1.5, 2: 14.6, 13.9, 15.5 (0.38, 0.27, 0.17 set-ups per
        // step); 10 and 20 without: 16.2 and 18.8 (one run, in which 5 took 14.6 and 10 with 1.5 13.9).
        k.scalar("maxIterationGrowth", "rebuild the AMG hierarchy at the next matrix once the first solve on a matrix "
                                       "with the re-used one took more than this times the iterations of the last "
                                       "such solve with a fresh one, plus 2 (0: off)")
            .defaultValue("1.5")
            .min(0);
        k.boolean("directFallback", "solve a system the Krylov solver failed on once more by sparse LU (up to 2e5 rows; "
                                    "a decomposed run gathers it on rank 0; where the application offers it: meshfreeFoam's "
                                    "pressure)")
            .defaultValue("yes");
        return k;
    }();
    return keys;
}

LinearSolverSettings readLinearSolverSettings(const Dictionary& dictionary) {
    const Dictionary d = linearSolverKeys().check(dictionary);
    LinearSolverSettings s;
    s.solver = entryOf(solverTable, d.get<std::string>("solver")).value;
    s.preconditioner = entryOf(preconditionerTable, d.get<std::string>("preconditioner")).value;
    s.tolerance = d.get<double>("tolerance");
    s.absTolerance = d.get<double>("absTolerance");
    s.maxIter = d.get<int>("maxIter");
    s.gmresRestart = d.get<int>("gmresRestart");
    s.coarsening = entryOf(coarseningTable, d.get<std::string>("coarsening")).value;
    s.interpolation = entryOf(interpolationTable, d.get<std::string>("interpolation")).value;
    s.relaxation = entryOf(relaxationTable, d.get<std::string>("relaxation")).value;
    s.strongThreshold = d.get<double>("strongThreshold");
    s.pMaxElements = d.get<int>("pMaxElements");
    s.aggressiveLevels = d.get<int>("aggressiveLevels");
    s.reuseSetup = d.get<int>("reuseSetup");
    s.maxNewRowShare = d.get<double>("maxNewRowShare");
    s.maxIterationGrowth = d.get<double>("maxIterationGrowth");
    s.directFallback = d.get<bool>("directFallback");
    if (s.relaxation == AmgRelaxation::l1HybridSymmetricGaussSeidel && s.reuseSetup > 1 && s.usesAmg())
        throw InputError(d.whereOf("relaxation"), "relaxation",
                         "hybridSymmetricGaussSeidel, hybridGaussSeidel or jacobi with reuseSetup > 1 (the l1 "
                         "smoother keeps the row norms of the matrix the hierarchy was built from, a re-used "
                         "hierarchy smooths the current one)",
                         "l1HybridSymmetricGaussSeidel");
    return s;
}

} // namespace conflux
