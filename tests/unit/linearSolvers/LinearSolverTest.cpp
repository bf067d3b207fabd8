// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/LinearSolver.hpp"

#include "LinearSolversTestSupport.hpp"
#include "TestMatrices.hpp"
#include "core/Dictionary.hpp"
#include "linearSolvers/CallCheck.hpp"
#include "linearSolvers/DirectSolver.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_utilities.h>
#include <gtest/gtest.h>

#include <tuple>
#include <utility>

using namespace conflux;
using test::exactSolution;
using test::gridOperator;

namespace {

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

Dictionary pressureDict(const std::string& body) {
    return Dictionary::readString("pressure\n{\n" + body + "\n}\n", "system/gfdmSolution").subDict("pressure");
}

LinearSolverSettings settingsFor(SolverType solver, PreconditionerType preconditioner) {
    LinearSolverSettings s;
    s.solver = solver;
    s.preconditioner = preconditioner;
    // Unpreconditioned and Jacobi-preconditioned Krylov methods need many iterations on Poisson.
    s.maxIter = 3000;
    return s;
}

std::vector<double> directSolution(const CsrMatrix& A, const std::vector<double>& b) {
    DirectSolver direct;
    direct.setMatrix(A);
    std::vector<double> x(b.size(), 0.0);
    direct.solve(b, x);
    return x;
}

} // namespace

// ---------------------------------------------------------------------------------------------
// Every solver and preconditioner on the model Poisson problems

using Combination = std::tuple<int, SolverType, PreconditionerType>;

class PoissonCombination : public testing::TestWithParam<Combination> {};

TEST_P(PoissonCombination, ReachesTheKnownSolutionAndReportsTheTrueResidual) {
    const auto [dim, solverType, preconditioner] = GetParam();
    const int n = dim == 2 ? 30 : 10;
    const CsrMatrix A = gridOperator(dim, n);
    const std::vector<double> u = exactSolution(dim, n);
    const std::vector<double> b = test::times(A, u);

    LinearSolver solver(settingsFor(solverType, preconditioner));
    solver.setMatrix(A);
    std::vector<double> x(b.size(), 0.0);
    const SolveResult r = solver.solve(b, x);

    EXPECT_TRUE(r.converged);
    EXPECT_GT(r.iterations, 0);
    EXPECT_LE(r.finalRelativeResidual, 1e-8);
    const double independent = test::relativeResidual(A, b, x);
    EXPECT_NEAR(r.finalRelativeResidual, independent, 1e-6 * independent + 1e-16);
    // ‖e‖ ≤ cond(A) ‖r‖ with cond ≈ 400 (2D, n = 30) or 50 (3D, n = 10), |u| ≤ 1.25.
    EXPECT_LT(test::maxDifference(x, u), 1e-5);
    EXPECT_EQ(solver.setupsDone(), solver.settings().usesAmg() ? 1 : 0);
}

INSTANTIATE_TEST_SUITE_P(LinearSolver, PoissonCombination,
                         testing::Combine(testing::Values(2, 3),
                                          testing::Values(SolverType::gmres, SolverType::bicgstab, SolverType::pcg),
                                          testing::Values(PreconditionerType::boomerAMG, PreconditionerType::jacobi,
                                                          PreconditionerType::none)),
                         [](const testing::TestParamInfo<Combination>& info) {
                             return std::to_string(std::get<0>(info.param)) + "D_" + toString(std::get<1>(info.param)) +
                                    "_" + toString(std::get<2>(info.param));
                         });

TEST(LinearSolver, BoomerAmgAloneSolvesPoissonIn2DAnd3D) {
    for (const int dim : {2, 3}) {
        const int n = dim == 2 ? 40 : 12;
        const CsrMatrix A = gridOperator(dim, n);
        const std::vector<double> u = exactSolution(dim, n);
        const std::vector<double> b = test::times(A, u);
        LinearSolver solver(pressureDict("solver boomerAMG;"));
        solver.setMatrix(A);
        std::vector<double> x(b.size(), 0.0);
        const SolveResult r = solver.solve(b, x);
        EXPECT_LE(r.finalRelativeResidual, 1e-8) << dim << "D";
        EXPECT_LT(r.iterations, 30) << dim << "D";
        EXPECT_NEAR(r.finalRelativeResidual, test::relativeResidual(A, b, x), 1e-6 * r.finalRelativeResidual);
        EXPECT_LT(test::maxDifference(x, u), 1e-5) << dim << "D";
    }
}

TEST(LinearSolver, AgreesWithTheDirectSolver) {
    const CsrMatrix A = gridOperator(2, 25, 3.0);
    std::vector<double> b(static_cast<std::size_t>(A.rows()));
    for (std::size_t i = 0; i < b.size(); ++i)
        b[i] = std::cos(0.37 * double(i)) + 0.5;
    const std::vector<double> reference = directSolution(A, b);

    LinearSolver solver(pressureDict("solver gmres; tolerance 1e-11;"));
    solver.setMatrix(A);
    std::vector<double> x(b.size(), 0.0);
    solver.solve(b, x);
    double scale = 0;
    for (double v : reference)
        scale = std::max(scale, std::abs(v));
    EXPECT_LT(test::maxDifference(x, reference), 1e-8 * scale);
}

TEST(LinearSolver, ConvergesOnNonsymmetricConvectionDiffusionWithGmresAndBicgstab) {
    // Convection 50 on h = 1/41: cell Péclet number 1.2, strongly nonsymmetric upwind rows.
    const CsrMatrix A = gridOperator(2, 40, 50.0);
    const std::vector<double> u = exactSolution(2, 40);
    const std::vector<double> b = test::times(A, u);
    for (const std::string name : {"gmres", "bicgstab"}) {
        LinearSolver solver(pressureDict("solver " + name + ";"));
        solver.setMatrix(A);
        std::vector<double> x(b.size(), 0.0);
        const SolveResult r = solver.solve(b, x);
        EXPECT_LE(r.finalRelativeResidual, 1e-8) << name;
        EXPECT_LT(r.iterations, 40) << name;
        EXPECT_LT(test::maxDifference(x, u), 1e-6) << name;
    }
}

TEST(LinearSolver, WarmStartFromTheExactSolutionTakesAtMostOneIteration) {
    const CsrMatrix A = gridOperator(2, 30, 1.0);
    std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0);
    const std::vector<double> exact = directSolution(A, b);
    for (const std::string name : {"gmres", "bicgstab", "pcg", "boomerAMG"}) {
        LinearSolver solver(pressureDict("solver " + name + ";"));
        solver.setMatrix(A);
        std::vector<double> x = exact;
        const SolveResult r = solver.solve(b, x);
        EXPECT_LE(r.iterations, 1) << name;
        EXPECT_LE(r.finalRelativeResidual, 1e-8) << name;
    }
}

// The volume correction solves its system to 1e-4 with the projection's solver (1e-8): a solve's own
// tolerance stops it earlier, is what `converged` is judged by, and does not stick to the next solve.
TEST(LinearSolver, ASolvesOwnToleranceStopsItEarlierAndDoesNotStick) {
    const CsrMatrix A = gridOperator(2, 40, 1.0);
    const std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0);
    for (const std::string name : {"gmres", "bicgstab", "pcg", "boomerAMG"}) {
        LinearSolver solver(pressureDict("solver " + name + "; tolerance 1e-10;"));
        solver.setMatrix(A);
        std::vector<double> loose(b.size(), 0.0), tight(b.size(), 0.0), again(b.size(), 0.0);
        const SolveResult r1 = solver.trySolve(b, loose, 1e-3);
        const SolveResult r2 = solver.trySolve(b, tight);
        const SolveResult r3 = solver.trySolve(b, again, 1e-3);
        EXPECT_TRUE(r1.converged && r2.converged && r3.converged) << name;
        EXPECT_LE(r1.finalRelativeResidual, 1e-3) << name;
        EXPECT_GT(r1.finalRelativeResidual, 1e-10) << name << ": the loose solve went on to the settings' tolerance";
        EXPECT_LT(r1.iterations, r2.iterations) << name;
        EXPECT_LE(r2.finalRelativeResidual, 1e-10) << name << ": the loose tolerance stuck";
        EXPECT_EQ(r3.iterations, r1.iterations) << name;
    }
    LinearSolver solver(pressureDict("solver gmres;"));
    solver.setMatrix(A);
    std::vector<double> x(b.size(), 0.0);
    for (const double bad : {0.0, -1e-4, 1.0})
        EXPECT_TRUE(contains(messageOf<RuntimeError>([&] { solver.trySolve(b, x, bad); }), "is not in (0, 1)")) << bad;
}

// One level coarsened aggressively (the tutorials' pressure solves): GMRES still reaches the tolerance, in more
// iterations of cheaper cycles (measured: 8 -> 16 in 2D, 9 -> 12 in 3D here; 15.5 -> 16.6 in the dam-break
// surge, whose GFDM systems the plain hierarchy serves less well). The counts differ: the option reaches hypre.
TEST(LinearSolver, AggressiveCoarseningKeepsGmresConverging) {
    for (const int dimension : {2, 3}) {
        const CsrMatrix A = gridOperator(dimension, dimension == 2 ? 60 : 16, 1.0);
        const std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0);
        int iterations[2] = {0, 0};
        for (const int levels : {0, 1}) {
            LinearSolver solver(
                pressureDict("solver gmres; tolerance 1e-10; aggressiveLevels " + std::to_string(levels) + ";"));
            EXPECT_EQ(solver.settings().aggressiveLevels, levels);
            solver.setMatrix(A);
            std::vector<double> x(b.size(), 0.0);
            const SolveResult r = solver.solve(b, x);
            EXPECT_LE(r.finalRelativeResidual, 1e-10) << dimension << "D, " << levels;
            iterations[levels] = r.iterations;
        }
        std::printf("    %dD: %d iterations, %d with one aggressive level\n", dimension, iterations[0], iterations[1]);
        EXPECT_NE(iterations[1], iterations[0]) << dimension << "D: aggressiveLevels did not reach hypre";
        EXPECT_LE(iterations[1], 2 * iterations[0] + 2) << dimension << "D";
    }
    EXPECT_TRUE(contains(
        messageOf<InputError>([] { readLinearSolverSettings(pressureDict("solver gmres; aggressiveLevels -1;")); }),
        "aggressiveLevels"));
}

// The forward-down, backward-up Gauss-Seidel cycle (the pressure solves of tutorials/damBreak3D): half the smoothing
// passes of the symmetric sweeps, and still a symmetric cycle, so PCG converges with it as GMRES does. The
// counts differ from the symmetric sweeps': the option reaches hypre.
TEST(LinearSolver, ForwardBackwardGaussSeidelCycleConvergesWithGmresAndPcg) {
    for (const int dimension : {2, 3}) {
        const CsrMatrix A = gridOperator(dimension, dimension == 2 ? 60 : 16, 0.0);
        const std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0);
        for (const std::string solverName : {"gmres", "pcg"}) {
            int iterations[2] = {0, 0};
            for (const bool forwardBackward : {false, true}) {
                LinearSolver solver(
                    pressureDict("solver " + solverName + "; tolerance 1e-10; relaxation " +
                                 (forwardBackward ? "hybridGaussSeidel" : "hybridSymmetricGaussSeidel") + ";"));
                EXPECT_EQ(solver.settings().relaxation == AmgRelaxation::hybridGaussSeidel, forwardBackward);
                solver.setMatrix(A);
                std::vector<double> x(b.size(), 0.0);
                const SolveResult r = solver.solve(b, x);
                EXPECT_TRUE(r.converged) << dimension << "D " << solverName;
                EXPECT_LE(test::relativeResidual(A, b, x), 1e-9) << dimension << "D " << solverName;
                iterations[forwardBackward] = r.iterations;
            }
            std::printf("    %dD %s: %d iterations with symmetric sweeps, %d forward down and backward up\n", dimension,
                        solverName.c_str(), iterations[0], iterations[1]);
            EXPECT_NE(iterations[1], iterations[0]) << dimension << "D " << solverName;
            EXPECT_LE(iterations[1], 2 * iterations[0] + 2) << dimension << "D " << solverName;
        }
    }
}

TEST(LinearSolver, ReuseSetupRebuildsTheHierarchyOnlyEveryKthMatrix) {
    const std::vector<double> u = exactSolution(2, 30);
    LinearSolver reusing(pressureDict("solver gmres; reuseSetup 3;"));
    LinearSolver fresh(pressureDict("solver gmres;"));
    for (int step = 0; step < 7; ++step) {
        // A matrix that drifts from step to step, as the GFDM Laplacian of a moving cloud does.
        const CsrMatrix A = gridOperator(2, 30, 0.5 * step);
        const std::vector<double> b = test::times(A, u);
        for (LinearSolver* solver : {&reusing, &fresh}) {
            solver->setMatrix(A);
            std::vector<double> x(b.size(), 0.0);
            const SolveResult r = solver->solve(b, x);
            EXPECT_LT(test::maxDifference(x, u), 1e-5) << "step " << step;
            EXPECT_LT(r.iterations, 30) << "step " << step;
        }
        EXPECT_EQ(reusing.setupsDone(), step / 3 + 1) << "step " << step;
        EXPECT_EQ(fresh.setupsDone(), step + 1);
        if (step % 3 != 0) {
            EXPECT_LT(reusing.lastTimings().setup, fresh.lastTimings().setup) << "step " << step;
        }
    }
}

TEST(LinearSolver, ReuseSetupAlsoHoldsForBoomerAmgAlone) {
    LinearSolver solver(pressureDict("solver boomerAMG; reuseSetup 2;"));
    const std::vector<double> u = exactSolution(2, 20);
    for (int step = 0; step < 4; ++step) {
        const CsrMatrix A = gridOperator(2, 20, 0.3 * step);
        const std::vector<double> b = test::times(A, u);
        solver.setMatrix(A);
        std::vector<double> x(b.size(), 0.0);
        solver.solve(b, x);
        EXPECT_LT(test::maxDifference(x, u), 1e-5);
    }
    EXPECT_EQ(solver.setupsDone(), 2);
}

TEST(LinearSolver, UpdatesValuesInPlaceWhenOnlyTheValuesChange) {
    LinearSolver solver(pressureDict("solver bicgstab;"));
    const std::vector<double> u = exactSolution(2, 20);
    const CsrMatrix first = gridOperator(2, 20);
    solver.setMatrix(first);
    const CsrMatrix second = gridOperator(2, 20, 7.0); // same pattern, other values
    solver.setMatrix(second);
    EXPECT_EQ(solver.matrixAssemblies(), 1);
    EXPECT_EQ(solver.valueUpdates(), 1);
    const std::vector<double> b = test::times(second, u);
    std::vector<double> x(b.size(), 0.0);
    const SolveResult r = solver.solve(b, x);
    EXPECT_NEAR(r.finalRelativeResidual, test::relativeResidual(second, b, x), 1e-6 * r.finalRelativeResidual);
    EXPECT_LT(test::maxDifference(x, u), 1e-6);
}

TEST(LinearSolver, AReusedHierarchySmoothsTheCurrentValuesSoEvenAScaledMatrixConverges) {
    // The reused hierarchy's finest level is smoothed with the current matrix (its coarse levels are the
    // old ones), so a matrix scaled by 3 or 0.5 still converges, and every same-pattern matrix is written in
    // place. Measured: 7 iterations fresh, 14 and 10 with the scaled matrices (the coarse corrections are off
    // by the scale; the iteration-growth rebuild is off so that the hierarchy stays).
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 3; maxIterationGrowth 0;"));
    const std::vector<double> u = exactSolution(2, 30);
    int freshIterations = 0;
    for (const double scale : {1.0, 3.0, 0.5}) {
        CsrMatrix A = gridOperator(2, 30, 1.0);
        for (double& v : A.values())
            v *= scale;
        const std::vector<double> b = test::times(A, u);
        solver.setMatrix(A);
        std::vector<double> x(b.size(), 0.0);
        const SolveResult r = solver.solve(b, x);
        if (scale == 1.0) freshIterations = r.iterations;
        EXPECT_LE(r.iterations, 3 * freshIterations) << "scale " << scale;
        EXPECT_LT(test::maxDifference(x, u), 1e-5) << "scale " << scale;
    }
    EXPECT_EQ(solver.setupsDone(), 1);
    EXPECT_EQ(solver.matrixAssemblies(), 1);
    EXPECT_EQ(solver.valueUpdates(), 2);
}

TEST(LinearSolver, RequestedSetupRebuildsTheHierarchyBeforeItIsDue) {
    // reuseSetup 10 would keep the first hierarchy for ten matrices; requestSetup() makes the next
    // setMatrix build a fresh one, and the count restarts from there.
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 10;"));
    const CsrMatrix A = gridOperator(2, 12);
    solver.setMatrix(A);
    solver.setMatrix(A);
    EXPECT_EQ(solver.setupsDone(), 1);
    solver.requestSetup();
    solver.setMatrix(A);
    EXPECT_EQ(solver.setupsDone(), 2);
    solver.setMatrix(A);
    EXPECT_EQ(solver.setupsDone(), 2);
    std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0), x(b.size(), 0.0);
    EXPECT_TRUE(solver.solve(b, x).converged);
}

TEST(LinearSolver, ReassemblesWhenThePatternOrTheSizeChanges) {
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 10;"));
    CsrMatrix A = gridOperator(2, 12);
    solver.setMatrix(A);
    // Same size, one extra entry per row (a wider stencil): a new pattern, the old hierarchy is kept.
    CsrMatrix wider(A.globalRows());
    for (LocalIndex i = 0; i < A.rows(); ++i) {
        const CsrMatrix::ConstRow row = std::as_const(A).row(i);
        std::vector<GlobalIndex> columns(row.columns.begin(), row.columns.end());
        std::vector<double> values(row.values.begin(), row.values.end());
        const GlobalIndex far = (i + 30) % A.globalRows();
        if (std::find(columns.begin(), columns.end(), far) == columns.end())
            columns.push_back(far), values.push_back(-0.01);
        wider.appendRow(columns, values);
    }
    solver.setMatrix(wider);
    EXPECT_EQ(solver.matrixAssemblies(), 2);
    EXPECT_EQ(solver.setupsDone(), 1);
    std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0), x(b.size(), 0.0);
    solver.solve(b, x);
    EXPECT_LT(test::maxDifference(x, directSolution(wider, b)), 1e-6);

    // Another size: a hierarchy of the old size cannot be used, so it is rebuilt despite reuseSetup.
    const CsrMatrix bigger = gridOperator(2, 15);
    solver.setMatrix(bigger);
    EXPECT_EQ(solver.matrixAssemblies(), 3);
    EXPECT_EQ(solver.setupsDone(), 2);
    std::vector<double> b2(static_cast<std::size_t>(bigger.rows()), 1.0), x2(b2.size(), 0.0);
    EXPECT_LE(solver.solve(b2, x2).finalRelativeResidual, 1e-8);
}

TEST(LinearSolver, ZeroRightHandSideGivesZeroSolution) {
    LinearSolver solver(pressureDict("solver gmres;"));
    solver.setMatrix(gridOperator(2, 5));
    std::vector<double> b(25, 0.0), x(25, 3.0);
    const SolveResult r = solver.solve(b, x);
    EXPECT_TRUE(r.converged);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(x, std::vector<double>(25, 0.0));
}

TEST(LinearSolver, ThrowsWithTheResidualAndIterationsWhenItDoesNotConverge) {
    const CsrMatrix A = gridOperator(2, 30);
    const std::vector<double> b(static_cast<std::size_t>(A.rows()), 1.0);
    LinearSolver solver(pressureDict("solver gmres; preconditioner none; tolerance 1e-10; maxIter 3;"));
    solver.setMatrix(A);
    std::vector<double> x(b.size(), 0.0);
    const SolveResult r = solver.trySolve(b, x);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.iterations, 3);
    EXPECT_GT(r.finalRelativeResidual, 1e-10);
    std::fill(x.begin(), x.end(), 0.0);
    const std::string message = messageOf<RuntimeError>([&] { solver.solve(b, x); });
    EXPECT_TRUE(contains(message, "did not converge")) << message;
    EXPECT_TRUE(contains(message, "relative residual")) << message;
    EXPECT_TRUE(contains(message, "after 3 iterations")) << message;
    EXPECT_TRUE(contains(message, "gmres + none")) << message;
}

TEST(LinearSolver, RejectsAMatrixWithoutDiagonalOrWithARepeatedColumn) {
    LinearSolver solver(pressureDict("solver gmres;"));
    CsrMatrix noDiagonal(2);
    noDiagonal.appendRow(std::vector<GlobalIndex>{0, 1}, std::vector<double>{2, 1});
    noDiagonal.appendRow(std::vector<GlobalIndex>{0}, std::vector<double>{1});
    EXPECT_TRUE(contains(messageOf<RuntimeError>([&] { solver.setMatrix(noDiagonal); }), "row 1 has no diagonal"));
    CsrMatrix outside(2);
    outside.appendRow(std::vector<GlobalIndex>{0, 5}, std::vector<double>{2, 1});
    outside.appendRow(std::vector<GlobalIndex>{1}, std::vector<double>{1});
    EXPECT_TRUE(contains(messageOf<RuntimeError>([&] { solver.setMatrix(outside); }), "row 0 has column 5 outside"));
    CsrMatrix incomplete(3);
    EXPECT_TRUE(contains(messageOf<RuntimeError>([&] { solver.setMatrix(incomplete); }), "0 of 3 rows filled"));
}

// ---------------------------------------------------------------------------------------------
// Settings

TEST(LinearSolverSettings, ParsesTheUsageSnippetOfTheHeader) {
    const Dictionary d = Dictionary::readString(R"(
    pressure
    {
        solver          gmres;          // gmres | bicgstab | pcg | boomerAMG (AMG cycles alone)
        preconditioner  boomerAMG;      // boomerAMG | jacobi | none (ignored by solver boomerAMG)
        tolerance       1e-8;           // ‖b − A x‖ / ‖b‖ to reach (> 0)
        absTolerance    0;              // or ‖b − A x‖ ≤ absTolerance (0: off)
        maxIter         300;
        gmresRestart    100;            // Krylov vectors kept before a restart (memory: 100 vectors of the system)
        coarsening      HMIS;           // CLJP | RugeStuben | Falgout | PMIS | HMIS
        interpolation   extendedI;      // classical | direct | extendedI
        relaxation      hybridSymmetricGaussSeidel; // | hybridGaussSeidel | jacobi | l1HybridSymmetricGaussSeidel
        strongThreshold 0.25;           // AMG strength threshold θ (0.5 is often better in 3D)
        pMaxElements    4;              // interpolation truncation: entries per row (0: no limit)
        aggressiveLevels 0;             // levels coarsened aggressively, from the finest (the tutorials: 1)
        reuseSetup      1;              // rebuild the AMG hierarchy every k-th setMatrix
        maxNewRowShare  0.02;           // ... or when more of the rows than this are new (keyed rows)
        maxIterationGrowth 1.5;         // ... or once a re-used one took > 1.5 x fresh + 2 iterations (0: off)
        directFallback  yes;            // a failed solve is retried by sparse LU (one rank; if the caller offers it)
    }
    )",
                                                "system/gfdmSolution");
    const LinearSolverSettings s = readLinearSolverSettings(d.subDict("pressure"));
    const LinearSolverSettings defaults;
    EXPECT_EQ(s.solver, SolverType::gmres);
    EXPECT_EQ(s.preconditioner, defaults.preconditioner);
    EXPECT_EQ(s.tolerance, defaults.tolerance);
    EXPECT_EQ(s.absTolerance, defaults.absTolerance);
    EXPECT_EQ(s.maxIter, defaults.maxIter);
    EXPECT_EQ(s.gmresRestart, defaults.gmresRestart);
    EXPECT_EQ(defaults.gmresRestart, 100);
    EXPECT_EQ(s.coarsening, defaults.coarsening);
    EXPECT_EQ(s.interpolation, defaults.interpolation);
    EXPECT_EQ(s.relaxation, defaults.relaxation);
    EXPECT_EQ(s.strongThreshold, defaults.strongThreshold);
    EXPECT_EQ(s.pMaxElements, defaults.pMaxElements);
    EXPECT_EQ(s.aggressiveLevels, defaults.aggressiveLevels);
    EXPECT_EQ(s.reuseSetup, defaults.reuseSetup);
    EXPECT_EQ(s.maxNewRowShare, defaults.maxNewRowShare);
    EXPECT_EQ(s.maxIterationGrowth, defaults.maxIterationGrowth);
    EXPECT_EQ(s.directFallback, defaults.directFallback);
}

// Every key set to a value other than its default, so that a key the reader ignored would fail here (the
// snippet above writes the defaults).
TEST(LinearSolverSettings, EveryKeyArrivesWhenSetToANonDefaultValue) {
    const LinearSolverSettings s = readLinearSolverSettings(pressureDict(
        "solver bicgstab; preconditioner jacobi; tolerance 1e-6; absTolerance 1e-12; maxIter 77; gmresRestart 35; "
        "coarsening Falgout; interpolation direct; relaxation hybridGaussSeidel; strongThreshold 0.6; "
        "pMaxElements 2; aggressiveLevels 1; reuseSetup 3; maxNewRowShare 0.1; maxIterationGrowth 2.5; "
        "directFallback no;"));
    const LinearSolverSettings d;
    EXPECT_EQ(s.solver, SolverType::bicgstab);
    EXPECT_EQ(s.preconditioner, PreconditionerType::jacobi);
    EXPECT_EQ(s.tolerance, 1e-6);
    EXPECT_EQ(s.absTolerance, 1e-12);
    EXPECT_EQ(s.maxIter, 77);
    EXPECT_EQ(s.gmresRestart, 35);
    EXPECT_EQ(s.coarsening, AmgCoarsening::Falgout);
    EXPECT_EQ(s.interpolation, AmgInterpolation::direct);
    EXPECT_EQ(s.relaxation, AmgRelaxation::hybridGaussSeidel);
    EXPECT_EQ(s.strongThreshold, 0.6);
    EXPECT_EQ(s.pMaxElements, 2);
    EXPECT_EQ(s.aggressiveLevels, 1);
    EXPECT_EQ(s.reuseSetup, 3);
    EXPECT_EQ(s.maxNewRowShare, 0.1);
    EXPECT_EQ(s.maxIterationGrowth, 2.5);
    EXPECT_FALSE(s.directFallback);
    // None of the values above is a default (else an ignored key would pass).
    EXPECT_NE(d.solver, s.solver);
    EXPECT_NE(d.preconditioner, s.preconditioner);
    EXPECT_NE(d.tolerance, s.tolerance);
    EXPECT_NE(d.absTolerance, s.absTolerance);
    EXPECT_NE(d.maxIter, s.maxIter);
    EXPECT_NE(d.gmresRestart, s.gmresRestart);
    EXPECT_NE(d.coarsening, s.coarsening);
    EXPECT_NE(d.interpolation, s.interpolation);
    EXPECT_NE(d.relaxation, s.relaxation);
    EXPECT_NE(d.strongThreshold, s.strongThreshold);
    EXPECT_NE(d.pMaxElements, s.pMaxElements);
    EXPECT_NE(d.aggressiveLevels, s.aggressiveLevels);
    EXPECT_NE(d.reuseSetup, s.reuseSetup);
    EXPECT_NE(d.maxNewRowShare, s.maxNewRowShare);
    EXPECT_NE(d.maxIterationGrowth, s.maxIterationGrowth);
    EXPECT_NE(d.directFallback, s.directFallback);
}

TEST(LinearSolverSettings, OnlySolverIsRequiredAndTheOptionNamesMapToHypreCodes) {
    const LinearSolverSettings s = readLinearSolverSettings(
        pressureDict("solver bicgstab; coarsening PMIS; interpolation classical; relaxation jacobi; reuseSetup 5;"));
    EXPECT_EQ(s.solver, SolverType::bicgstab);
    EXPECT_EQ(s.preconditioner, PreconditionerType::boomerAMG);
    EXPECT_EQ(static_cast<int>(s.coarsening), 8);
    EXPECT_EQ(static_cast<int>(s.interpolation), 0);
    EXPECT_EQ(static_cast<int>(s.relaxation), 0);
    EXPECT_EQ(s.reuseSetup, 5);
    EXPECT_EQ(static_cast<int>(readLinearSolverSettings(pressureDict("solver pcg; coarsening Falgout;")).coarsening),
              6);
    EXPECT_EQ(std::string(toString(AmgCoarsening::RugeStuben)), "RugeStuben");
    EXPECT_EQ(LinearSolver(pressureDict("solver pcg; preconditioner jacobi;")).description(),
              "pcg + jacobi (tolerance 1e-08, maxIter 300)");
}

TEST(LinearSolverSettings, UnknownSolverListsTheValidNamesWithFileLineAndKeyword) {
    const std::string message = messageOf<InputError>([] { LinearSolver s(pressureDict("solver gmress;")); });
    EXPECT_TRUE(contains(message, "system/gfdmSolution:3")) << message;
    EXPECT_TRUE(contains(message, "keyword 'solver'")) << message;
    EXPECT_TRUE(contains(message, "gmres bicgstab pcg boomerAMG")) << message;
    EXPECT_TRUE(contains(message, "'gmress'")) << message;
}

TEST(LinearSolverSettings, UnknownPreconditionerListsTheValidNames) {
    const std::string message =
        messageOf<InputError>([] { readLinearSolverSettings(pressureDict("solver gmres;\npreconditioner ilu;")); });
    EXPECT_TRUE(contains(message, "system/gfdmSolution:4")) << message;
    EXPECT_TRUE(contains(message, "keyword 'preconditioner'")) << message;
    EXPECT_TRUE(contains(message, "boomerAMG jacobi none")) << message;
}

TEST(LinearSolverSettings, NonPositiveToleranceIsRejected) {
    for (const std::string value : {"0", "-1e-8"}) {
        const std::string message = messageOf<InputError>(
            [&] { readLinearSolverSettings(pressureDict("solver gmres; tolerance " + value + ";")); });
        EXPECT_TRUE(contains(message, "system/gfdmSolution:3")) << message;
        EXPECT_TRUE(contains(message, "keyword 'tolerance'")) << message;
        EXPECT_TRUE(contains(message, "a scalar in (0, 1)")) << message;
    }
}

TEST(LinearSolverSettings, MisspeltKeyIsRejectedWithTheNearestName) {
    const std::string message =
        messageOf<InputError>([] { readLinearSolverSettings(pressureDict("solver gmres;\ntolerence 1e-8;")); });
    EXPECT_TRUE(contains(message, "system/gfdmSolution:4")) << message;
    EXPECT_TRUE(contains(message, "keyword 'tolerence'")) << message;
    EXPECT_TRUE(contains(message, "did you mean 'tolerance'")) << message;
}

TEST(LinearSolverSettings, TheL1SmootherWithAReusedHierarchyIsRejectedWithFileLine) {
    // It keeps the row norms of the matrix the hierarchy was built from; a re-used one smooths the current.
    const std::string message = messageOf<InputError>([] {
        readLinearSolverSettings(pressureDict("solver gmres;\n relaxation l1HybridSymmetricGaussSeidel;\n reuseSetup 2;"));
    });
    EXPECT_TRUE(contains(message, "relaxation")) << message;
    EXPECT_TRUE(contains(message, "reuseSetup > 1")) << message;
    EXPECT_TRUE(contains(message, "system/gfdmSolution:4")) << message; // the relaxation line
    EXPECT_NO_THROW(readLinearSolverSettings(pressureDict("solver gmres; relaxation l1HybridSymmetricGaussSeidel;")));
    EXPECT_NO_THROW(readLinearSolverSettings(pressureDict("solver gmres; relaxation jacobi; reuseSetup 2;")));
}

TEST(LinearSolverSettings, MissingSolverAndBadReuseSetupAreRejected) {
    EXPECT_TRUE(contains(messageOf<InputError>([] { readLinearSolverSettings(pressureDict("tolerance 1e-8;")); }),
                         "keyword 'solver'"));
    EXPECT_TRUE(
        contains(messageOf<InputError>([] { readLinearSolverSettings(pressureDict("solver gmres; reuseSetup 0;")); }),
                 "keyword 'reuseSetup'"));
}

TEST(LinearSolverSettings, NegativeOrNonNumericMaxIterationGrowthIsRejectedWithFileLine) {
    for (const std::string value : {"-1", "-0.5", "fast"}) {
        const std::string message = messageOf<InputError>(
            [&] { readLinearSolverSettings(pressureDict("solver gmres;\nmaxIterationGrowth " + value + ";")); });
        EXPECT_TRUE(contains(message, "system/gfdmSolution:4")) << message;
        EXPECT_TRUE(contains(message, "keyword 'maxIterationGrowth'")) << message;
    }
    EXPECT_EQ(readLinearSolverSettings(pressureDict("solver gmres; maxIterationGrowth 0;")).maxIterationGrowth, 0);
    LinearSolverSettings negative;
    negative.maxIterationGrowth = -1;
    EXPECT_THROW(LinearSolver{negative}, RuntimeError);
}

// ---------------------------------------------------------------------------------------------
// The hypre return-code wrapper

TEST(CheckHypre, ReportsTheFailingCallWithHypresDescriptionAndClearsTheFlag) {
    const std::string message = messageOf<RuntimeError>(
        [] { checkHypre(HYPRE_IJMatrixSetObjectType(nullptr, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType"); });
    EXPECT_TRUE(contains(message, "hypre: HYPRE_IJMatrixSetObjectType failed")) << message;
    EXPECT_TRUE(contains(message, "[Error in argument 1]")) << message;
    EXPECT_EQ(HYPRE_GetError(), 0);
}

TEST(CheckHypre, TreatsDidNotConvergeAsNoErrorAndZeroAsSuccess) {
    EXPECT_NO_THROW(checkHypre(0, "HYPRE_Nothing"));
    EXPECT_NO_THROW(checkHypre(HYPRE_ERROR_CONV, "HYPRE_ParCSRGMRESSolve"));
    EXPECT_EQ(HYPRE_GetError(), 0);
    const std::string generic = messageOf<RuntimeError>([] { checkHypre(HYPRE_ERROR_GENERIC, "HYPRE_Something"); });
    EXPECT_TRUE(contains(generic, "[Generic error]")) << generic;
}

// ---------------------------------------------------------------------------------------------
// DirectSolver

TEST(DirectSolver, SolvesTheModelProblemsToRoundOff) {
    for (const int dim : {2, 3}) {
        const int n = dim == 2 ? 20 : 8;
        const CsrMatrix A = gridOperator(dim, n, 2.0);
        const std::vector<double> u = exactSolution(dim, n);
        const std::vector<double> b = test::times(A, u);
        DirectSolver direct;
        direct.setMatrix(A);
        std::vector<double> x(b.size(), 0.0);
        const SolveResult r = direct.solve(b, x);
        EXPECT_EQ(r.iterations, 0);
        EXPECT_LT(r.finalRelativeResidual, 1e-13);
        EXPECT_NEAR(r.finalRelativeResidual, test::relativeResidual(A, b, x), 1e-15);
        EXPECT_LT(test::maxDifference(x, u), 1e-12);
    }
}

TEST(DirectSolver, RejectsASingularMatrix) {
    CsrMatrix A(2);
    A.appendRow(std::vector<GlobalIndex>{0, 1}, std::vector<double>{1, 1});
    A.appendRow(std::vector<GlobalIndex>{0, 1}, std::vector<double>{2, 2});
    DirectSolver direct;
    EXPECT_TRUE(contains(messageOf<RuntimeError>([&] { direct.setMatrix(A); }), "LU factorisation"));
}

// ---------------------------------------------------------------------------------------------
// Distributed rows (run by ctest on 2 ranks as linearSolversParallel; on one rank it is the serial case)

TEST(LinearSolver, DistributedRowsGiveTheKnownSolutionOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const int n = 40;
    const CsrMatrix whole = gridOperator(2, n, 2.0);
    const std::vector<double> u = exactSolution(2, n);
    const GlobalIndex N = whole.globalRows();
    const GlobalIndex first = N * world.rank() / world.size(), end = N * (world.rank() + 1) / world.size();
    LinearSolver solver(pressureDict("solver gmres;"));
    for (const double scale : {1.0, 3.0}) {
        // This rank's rows, the diagonal written last: hypre reorders, the in-place update must follow.
        CsrMatrix A(N, first, LocalIndex(end - first));
        for (GlobalIndex p = first; p < end; ++p) {
            const CsrMatrix::ConstRow row = whole.row(LocalIndex(p));
            std::vector<GlobalIndex> columns(row.columns.begin(), row.columns.end());
            std::vector<double> values(row.values.begin(), row.values.end());
            std::rotate(columns.begin(), columns.begin() + 1, columns.end());
            std::rotate(values.begin(), values.begin() + 1, values.end());
            for (double& v : values)
                v *= scale;
            A.appendRow(columns, values);
        }
        std::vector<double> b(static_cast<std::size_t>(A.rows()));
        A.multiply(u, b);
        solver.setMatrix(A);
        std::vector<double> x(b.size(), 0.0);
        const SolveResult r = solver.solve(b, x);
        double error = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            error = std::max(error, std::abs(x[i] - u[static_cast<std::size_t>(first) + i]));
        EXPECT_LE(r.finalRelativeResidual, 1e-8) << "scale " << scale;
        EXPECT_LT(world.max(error), 1e-6) << "scale " << scale;
    }
    EXPECT_EQ(solver.matrixAssemblies(), 1);
    EXPECT_EQ(solver.valueUpdates(), 1);
    EXPECT_EQ(solver.setupsDone(), 2);
}
