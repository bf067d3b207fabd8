// SPDX-License-Identifier: GPL-3.0-or-later
// Re-using an AMG hierarchy for a matrix whose rows are another set of unknowns (LinearSolver's row keys):
// the model is the 5-point Poisson (or convection-diffusion) operator on a subset of a grid's points, the
// grid index being the row's key, so that points can leave the set and others join it, as in a cloud.
#include "linearSolvers/LinearSolver.hpp"

#include "TestMatrices.hpp"
#include "core/Dictionary.hpp"
#include "core/Error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

using namespace conflux;
using test::exactSolution;
using test::subsetOperator;

namespace {

constexpr int n = 40; // the grid: 1600 points, 1502 of them in a PointSet

Dictionary pressureDict(const std::string& body) {
    return Dictionary::readString("pressure\n{\n" + body + "\n}\n", "system/gfdmSolution").subDict("pressure");
}

// The points of the set: the grid without half of the points (i, j) with i and j multiples of 3 (holes that
// points may leave or join later; no two are neighbours, so every point keeps neighbours), shuffled.
struct PointSet {
    std::vector<GlobalIndex> points, holes;

    explicit PointSet(unsigned seed) : random(seed) {
        std::vector<GlobalIndex> candidates;
        for (GlobalIndex p = 0; p < GlobalIndex(n) * n; ++p)
            (p % n % 3 == 0 && p / n % 3 == 0 ? candidates : points).push_back(p);
        std::shuffle(candidates.begin(), candidates.end(), random);
        holes.assign(candidates.begin(), candidates.begin() + std::ptrdiff_t(candidates.size() / 2));
        points.insert(points.end(), candidates.begin() + std::ptrdiff_t(candidates.size() / 2), candidates.end());
        std::shuffle(points.begin(), points.end(), random);
    }
    /// `leave` of the points that may (i and j multiples of 3) leave the set and `join` holes join it,
    /// appended; the others keep their order.
    PointSet changed(std::size_t leave, std::size_t join) const {
        PointSet next = *this;
        std::shuffle(next.holes.begin(), next.holes.end(), next.random);
        std::vector<GlobalIndex> joining(next.holes.begin(), next.holes.begin() + std::ptrdiff_t(join));
        next.holes.erase(next.holes.begin(), next.holes.begin() + std::ptrdiff_t(join));
        std::vector<std::size_t> mobile;
        for (std::size_t k = 0; k < next.points.size(); ++k)
            if (next.points[k] % n % 3 == 0 && next.points[k] / n % 3 == 0) mobile.push_back(k);
        std::shuffle(mobile.begin(), mobile.end(), next.random);
        std::vector<bool> leaving(next.points.size(), false);
        for (std::size_t k = 0; k < leave; ++k)
            leaving[mobile.at(k)] = true;
        std::vector<GlobalIndex> kept;
        for (std::size_t k = 0; k < next.points.size(); ++k)
            (leaving[k] ? next.holes : kept).push_back(next.points[k]);
        kept.insert(kept.end(), joining.begin(), joining.end());
        next.points = kept;
        return next;
    }
    std::mt19937 random;
};

struct Problem {
    CsrMatrix A;
    std::vector<double> b, u;
    std::vector<RowKey> keys;
};

Problem problem(const std::vector<GlobalIndex>& points, double convection = 0) {
    Problem p{subsetOperator(n, points, convection), {}, {}, {}};
    const std::vector<double> grid = exactSolution(2, n);
    for (GlobalIndex q : points) {
        p.u.push_back(grid[static_cast<std::size_t>(q)]);
        p.keys.push_back(static_cast<RowKey>(q));
    }
    p.b = test::times(p.A, p.u);
    return p;
}

struct Solved {
    SolveResult result;
    std::vector<double> x;
};

Solved solve(LinearSolver& solver, const Problem& p) {
    solver.setMatrix(p.A, p.keys);
    Solved s{{}, std::vector<double>(p.b.size(), 0.0)};
    s.result = solver.trySolve(p.b, s.x);
    return s;
}

Solved solveFresh(const Problem& p) {
    LinearSolver fresh(pressureDict("solver gmres;"));
    return solve(fresh, p);
}

// This rank's rows [first, end) of a problem assembled whole: its share of the matrix, the row keys and b.
struct RankRows {
    CsrMatrix A;
    std::vector<RowKey> keys;
    std::vector<double> b;
};

RankRows rankRows(const Problem& whole, GlobalIndex first, GlobalIndex end) {
    RankRows r{CsrMatrix(whole.A.globalRows(), first, LocalIndex(end - first)), {}, {}};
    for (GlobalIndex p = first; p < end; ++p) {
        const CsrMatrix::ConstRow row = whole.A.row(LocalIndex(p));
        r.A.appendRow(row.columns, row.values);
    }
    r.keys.assign(whole.keys.begin() + std::ptrdiff_t(first), whole.keys.begin() + std::ptrdiff_t(end));
    r.b.assign(whole.b.begin() + std::ptrdiff_t(first), whole.b.begin() + std::ptrdiff_t(end));
    return r;
}

} // namespace

TEST(HierarchyReuse, MappedSolveOverAChangedRowSetReachesTheToleranceAndTheFreshSolution) {
    const PointSet before(1);
    // 1 % of the rows new, 1 % gone (so the rows after the first gone one are shifted as well)
    const PointSet after = before.changed(15, 15);
    LinearSolver reusing(pressureDict("solver gmres; reuseSetup 10;"));
    solve(reusing, problem(before.points));
    const Problem p = problem(after.points);
    const Solved mapped = solve(reusing, p);
    const Solved fresh = solveFresh(p);

    EXPECT_EQ(reusing.setupsDone(), 1);
    EXPECT_EQ(reusing.mappedMatrices(), 1);
    EXPECT_TRUE(reusing.usesReusedHierarchy());
    EXPECT_NEAR(reusing.newRowShare(), 15.0 / 1502, 1e-12);
    ASSERT_TRUE(mapped.result.converged);
    EXPECT_LE(mapped.result.finalRelativeResidual, 1e-8);
    EXPECT_NEAR(mapped.result.finalRelativeResidual, test::relativeResidual(p.A, p.b, mapped.x),
                1e-6 * mapped.result.finalRelativeResidual);
    // Both solved to 1e-8 (cond ≈ 700): the same solution to 1e-5 of its size, and the known one.
    EXPECT_LT(test::maxDifference(mapped.x, fresh.x), 1e-5);
    EXPECT_LT(test::maxDifference(mapped.x, p.u), 1e-5);
    // Measured: 14 against 6 (the neighbours of the points that left or joined have other rows now). With
    // r / diagonal at the new rows (Jacobi) it took 33.
    EXPECT_LE(mapped.result.iterations, 3 * fresh.result.iterations);
}

TEST(HierarchyReuse, APermutationOfTheSameRowsTakesTheIterationsOfTheOriginalOrder) {
    // Preconditioning P A Pᵀ with Pᵀ M P is GMRES on A with M in other coordinates: the same iterations.
    const PointSet set(2);
    const Problem original = problem(set.points);
    std::vector<GlobalIndex> reversed(set.points.rbegin(), set.points.rend());
    LinearSolver reusing(pressureDict("solver gmres; reuseSetup 10;"));
    const Solved first = solve(reusing, original);
    const Solved permuted = solve(reusing, problem(reversed));
    EXPECT_EQ(reusing.setupsDone(), 1);
    EXPECT_EQ(reusing.mappedMatrices(), 1);
    EXPECT_EQ(reusing.newRowShare(), 0);
    EXPECT_TRUE(permuted.result.converged);
    EXPECT_NEAR(permuted.result.iterations, first.result.iterations, 1);
}

TEST(HierarchyReuse, NewRowsKeepTheIterationsNearAFreshHierarchysUpToTheDefaultLimit) {
    // New rows are solved for from their neighbours' corrections; r / diagonal there (Jacobi) leaves a hole in
    // the smooth correction at every new point. Measured with 2 % new and 2 % gone: 19 iterations against a
    // fresh hierarchy's 6 (15 while the V-cycle smoothed the hierarchy's own values, which still had the
    // couplings to the new rows' neighbours that are gone now); with Jacobi 50.
    const PointSet before(3);
    const LinearSolverSettings defaults;
    const auto joining = static_cast<std::size_t>(defaults.maxNewRowShare * 1502);
    const Problem p = problem(before.changed(joining, joining).points);
    LinearSolver reusing(pressureDict("solver gmres; reuseSetup 10;"));
    solve(reusing, problem(before.points));
    const Solved mapped = solve(reusing, p);
    EXPECT_EQ(reusing.setupsDone(), 1);
    EXPECT_TRUE(mapped.result.converged);
    EXPECT_LE(mapped.result.iterations, 4 * solveFresh(p).result.iterations);
}

TEST(HierarchyReuse, AMappedMatrixWhoseCouplingsChangedIsSmoothedWithItsCurrentValues) {
    // As the GFDM Laplacian of a cloud whose points moved: every coupling changed by up to ±40 % (the diagonal
    // keeping the row sum), and a few points left and joined. The re-used hierarchy's finest level smooths
    // the current values. Measured: 13 iterations against a fresh hierarchy's 7; 18 while the V-cycle
    // smoothed the hierarchy's own values.
    const PointSet before(5);
    Problem p = problem(before.changed(5, 5).points);
    std::mt19937 random(7);
    std::uniform_real_distribution<double> factor(0.6, 1.4);
    const auto offsets = p.A.rowOffsets();
    const auto columns = p.A.columns();
    auto values = p.A.values();
    for (LocalIndex i = 0; i < p.A.rows(); ++i) {
        double rowSum = 0, offDiagonalSum = 0; // the row sum is the edge's (Dirichlet) share
        std::size_t diagonal = 0;
        for (auto k = static_cast<std::size_t>(offsets[i]); k < static_cast<std::size_t>(offsets[i + 1]); ++k) {
            rowSum += values[k];
            if (columns[k] == GlobalIndex(i)) {
                diagonal = k;
            } else {
                values[k] *= factor(random);
                offDiagonalSum += values[k];
            }
        }
        values[diagonal] = rowSum - offDiagonalSum;
    }
    p.b = test::times(p.A, p.u);
    LinearSolver reusing(pressureDict("solver gmres; reuseSetup 10;"));
    solve(reusing, problem(before.points));
    const Solved mapped = solve(reusing, p);
    const Solved fresh = solveFresh(p);
    EXPECT_EQ(reusing.setupsDone(), 1);
    EXPECT_EQ(reusing.mappedMatrices(), 1);
    ASSERT_TRUE(mapped.result.converged);
    EXPECT_LT(test::maxDifference(mapped.x, p.u), 1e-5);
    EXPECT_LE(mapped.result.iterations, 2 * fresh.result.iterations + 1);
}

TEST(HierarchyReuse, RebuildsWhenTooLargeAShareOfTheRowsIsNewOrGone) {
    const PointSet before(4);
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 100; maxNewRowShare 0.05;"));
    solve(solver, problem(before.points));
    // 3.7 % new: re-used.
    const PointSet few = before.changed(0, 58);
    EXPECT_TRUE(solve(solver, problem(few.points)).result.converged);
    EXPECT_EQ(solver.setupsDone(), 1);
    EXPECT_NEAR(solver.newRowShare(), 58.0 / 1560, 1e-12);
    // 5.5 % new since the hierarchy was built (the new rows count against the hierarchy, not the last matrix).
    const PointSet more = few.changed(0, 30);
    EXPECT_TRUE(solve(solver, problem(more.points)).result.converged);
    EXPECT_EQ(solver.setupsDone(), 2);
    EXPECT_EQ(solver.newRowShare(), 0);
    EXPECT_FALSE(solver.usesReusedHierarchy());
    // 5.3 % of the hierarchy's rows gone, none new: rebuilt as well.
    const PointSet fewer = more.changed(85, 0);
    EXPECT_TRUE(solve(solver, problem(fewer.points)).result.converged);
    EXPECT_EQ(solver.setupsDone(), 3);
    // 3.7 % gone: re-used.
    EXPECT_TRUE(solve(solver, problem(fewer.changed(55, 0).points)).result.converged);
    EXPECT_EQ(solver.setupsDone(), 3);
    EXPECT_EQ(solver.mappedMatrices(), 2);
}

TEST(HierarchyReuse, ReuseSetupStillRebuildsEveryKthMatrixWhenTheRowsChange) {
    PointSet set(5);
    // The growing convection would rebuild it earlier through maxIterationGrowth (tested on its own below).
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 3; maxIterationGrowth 0;"));
    for (int step = 0; step < 7; ++step) {
        const Solved s = solve(solver, problem(set.points, 0.5 * step));
        EXPECT_TRUE(s.result.converged) << "step " << step;
        EXPECT_EQ(solver.setupsDone(), step / 3 + 1) << "step " << step;
        EXPECT_EQ(solver.usesReusedHierarchy(), step % 3 != 0) << "step " << step;
        set = set.changed(3, 3);
    }
    EXPECT_EQ(solver.mappedMatrices(), 4);
}

TEST(HierarchyReuse, AVariantMatrixOfTheStepSharesTheHierarchyWithoutCountingTowardsReuseSetup) {
    // As the projection after the hydrostatic system: some rows turn Dirichlet (a new kind of row: new keys).
    for (const int reuse : {1, 2}) {
        LinearSolver solver(pressureDict("solver gmres; reuseSetup " + std::to_string(reuse) + ";"));
        PointSet set(6);
        for (int step = 0; step < 6; ++step) {
            const Problem hydrostatic = problem(set.points);
            EXPECT_TRUE(solve(solver, hydrostatic).result.converged);
            Problem projection = hydrostatic;
            CsrMatrix A(projection.A.globalRows());
            for (LocalIndex i = 0; i < projection.A.rows(); ++i) {
                const CsrMatrix::ConstRow row = std::as_const(projection.A).row(i);
                std::vector<double> values(row.values.begin(), row.values.end());
                if (i % 100 == 0) { // Dirichlet: the pattern kept, only the diagonal (first) left
                    std::fill(values.begin(), values.end(), 0.0);
                    values[0] = 1;
                    projection.keys[static_cast<std::size_t>(i)] += 1u << 20;
                }
                A.appendRow(std::vector<GlobalIndex>(row.columns.begin(), row.columns.end()), values);
            }
            projection.A = A;
            projection.b = test::times(projection.A, projection.u);
            solver.setVariantMatrix(projection.A, projection.keys);
            EXPECT_EQ(solver.usesReusedHierarchy(), reuse > 1) << "reuseSetup " << reuse << ", step " << step;
            std::vector<double> x(projection.b.size(), 0.0);
            const SolveResult r = solver.trySolve(projection.b, x);
            EXPECT_TRUE(r.converged) << "reuseSetup " << reuse << ", step " << step;
            EXPECT_LT(test::maxDifference(x, projection.u), 1e-5);
            set = set.changed(2, 2);
        }
        // reuseSetup 1: both systems of every step get their own; 2: one hierarchy every second step.
        EXPECT_EQ(solver.setupsDone(), reuse == 1 ? 12 : 3) << "reuseSetup " << reuse;
    }
}

TEST(HierarchyReuse, AFailedReusedSolveConvergesWithTheRequestedFreshSetup) {
    // The hierarchy of the Poisson operator for a strongly convective one: with few iterations allowed,
    // the re-used hierarchy fails where a fresh one succeeds (what ActiveSystem's retry relies on).
    const PointSet set(7);
    const Problem convective = problem(set.points, 400.0);
    const int freshIterations = solveFresh(convective).result.iterations;
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 10; maxIter " + std::to_string(freshIterations) + ";"));
    solve(solver, problem(set.points));
    const Solved stale = solve(solver, convective);
    EXPECT_TRUE(solver.usesReusedHierarchy());
    EXPECT_FALSE(stale.result.converged);
    solver.requestSetup();
    const Solved retried = solve(solver, convective);
    EXPECT_EQ(solver.setupsDone(), 2);
    EXPECT_FALSE(solver.usesReusedHierarchy());
    EXPECT_TRUE(retried.result.converged);
    EXPECT_LT(test::maxDifference(retried.x, convective.u), 1e-5);
}

// ---------------------------------------------------------------------------------------------
// maxIterationGrowth: the first solve after each setMatrix, held against the last one with a fresh hierarchy

namespace {

// Steps of a cloud that deforms fast: the operator grows more convective each step (the Poisson hierarchy
// serves it worse and worse) while 0.2 % of the points leave and join. Returns, per step, whether the
// step's matrix used a re-used hierarchy and the iterations of its solve.
struct Step {
    bool reused;
    int iterations;
};
std::vector<Step> deformingSteps(LinearSolver& solver, int steps, double convectionPerStep) {
    PointSet set(12);
    std::vector<Step> history;
    for (int step = 0; step < steps; ++step) {
        const Solved s = solve(solver, problem(set.points, convectionPerStep * step));
        EXPECT_TRUE(s.result.converged) << "step " << step;
        history.push_back({solver.usesReusedHierarchy(), s.result.iterations});
        set = set.changed(3, 3);
    }
    return history;
}

} // namespace

TEST(HierarchyReuse, IterationGrowthRebuildsAnAgedHierarchyThatReuseSetupWouldKeep) {
    const int steps = 10;
    const double convection = 8;
    LinearSolver off(pressureDict("solver gmres; reuseSetup 100; maxIterationGrowth 0;"));
    const std::vector<Step> kept = deformingSteps(off, steps, convection);
    EXPECT_EQ(off.setupsDone(), 1);
    EXPECT_EQ(off.setupsAfterIterationGrowth(), 0);
    // Without rebuilds the iterations grow well beyond 1.5 x the fresh ones + 2 (else this test shows nothing).
    ASSERT_GT(kept.back().iterations, 1.5 * kept.front().iterations + 2);

    LinearSolver on(pressureDict("solver gmres; reuseSetup 100; maxIterationGrowth 1.5;"));
    const std::vector<Step> adaptive = deformingSteps(on, steps, convection);
    EXPECT_GE(on.setupsDone(), 2);
    EXPECT_EQ(on.setupsAfterIterationGrowth(), on.setupsDone() - 1);
    // The rule, step by step: a fresh hierarchy exactly after each re-used solve that took more than
    // 1.5 x the last fresh one's iterations + 2, and never otherwise.
    int reference = adaptive.front().iterations;
    for (int step = 1; step < steps; ++step) {
        const Step& last = adaptive[std::size_t(step - 1)];
        const bool grown = last.reused && last.iterations > 1.5 * reference + 2;
        EXPECT_EQ(adaptive[std::size_t(step)].reused, !grown) << "step " << step;
        if (!adaptive[std::size_t(step)].reused) reference = adaptive[std::size_t(step)].iterations;
    }
    // The aged hierarchy cost more iterations than the rebuilt ones.
    int total = 0, totalKept = 0;
    for (int step = 0; step < steps; ++step)
        total += adaptive[std::size_t(step)].iterations, totalKept += kept[std::size_t(step)].iterations;
    EXPECT_LT(total, totalKept);
}

TEST(HierarchyReuse, IterationsWithinTheSlackOrOfAVariantMatrixDoNotRebuild) {
    // The same matrix every step (the iterations stay those of the fresh hierarchy, give or take one): kept for
    // all of reuseSetup even with a growth limit of 1.
    const PointSet set(13);
    const Problem still = problem(set.points);
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 100; maxIterationGrowth 1;"));
    for (int step = 0; step < 5; ++step) {
        EXPECT_TRUE(solve(solver, still).result.converged);
        // A variant matrix of each step, strongly convective: its re-used solve takes far more iterations than
        // the fresh one of the first step, and later solves of a matrix are not watched either.
        const Problem convective = problem(set.points, 400.0);
        solver.setVariantMatrix(convective.A, convective.keys);
        std::vector<double> x(convective.b.size(), 0.0);
        const SolveResult r = solver.trySolve(convective.b, x);
        EXPECT_TRUE(r.converged);
        std::fill(x.begin(), x.end(), 0.0);
        EXPECT_TRUE(solver.trySolve(convective.b, x).converged);
    }
    EXPECT_EQ(solver.setupsDone(), 1);
    EXPECT_EQ(solver.setupsAfterIterationGrowth(), 0);
}

TEST(HierarchyReuse, BoomerAmgAloneRebuildsForAnotherRowSet) {
    // It cycles on the matrix itself, so only the hierarchy's own rows can use the hierarchy.
    const PointSet set(8);
    LinearSolver solver(pressureDict("solver boomerAMG; reuseSetup 10;"));
    EXPECT_TRUE(solve(solver, problem(set.points)).result.converged);
    EXPECT_TRUE(solve(solver, problem(set.points, 0.5)).result.converged);
    EXPECT_EQ(solver.setupsDone(), 1);
    const Solved other = solve(solver, problem(set.changed(1, 1).points));
    EXPECT_TRUE(other.result.converged);
    EXPECT_EQ(solver.setupsDone(), 2);
}

TEST(HierarchyReuse, WithoutRowKeysAnotherSizeStillRebuilds) {
    const PointSet set(9);
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 10;"));
    const Problem first = problem(set.points);
    solver.setMatrix(first.A, first.keys);
    const Problem second = problem(set.changed(0, 5).points);
    solver.setMatrix(second.A); // no keys: the rows cannot be matched
    EXPECT_EQ(solver.setupsDone(), 2);
    EXPECT_EQ(solver.mappedMatrices(), 0);
}

TEST(HierarchyReuse, RejectsAWrongNumberOfRowKeys) {
    const PointSet set(10);
    const Problem p = problem(set.points);
    LinearSolver solver(pressureDict("solver gmres;"));
    const std::vector<RowKey> tooFew(p.keys.begin(), p.keys.end() - 1);
    try {
        solver.setMatrix(p.A, tooFew);
        ADD_FAILURE() << "expected a RuntimeError";
    } catch (const RuntimeError& e) {
        EXPECT_NE(std::string(e.what()).find("1501 row keys for 1502 rows"), std::string::npos) << e.what();
    }
}

// Distributed rows (run by ctest on 2 ranks as linearSolversParallel; on one rank it is the serial case):
// each rank maps its own rows, whose partition changes with the row set; in the last matrix the first rank
// holds every row (the others none, with an empty list of keys: the collective decisions must still match).
TEST(HierarchyReuse, MappedReuseGivesTheKnownSolutionOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const PointSet before(11);
    // The counts below are those of the row rules (the mapped solves' iterations would rebuild through
    // maxIterationGrowth as well).
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 10; maxIterationGrowth 0;"));
    int matrix = 0;
    for (const PointSet& set : {before, before.changed(10, 10), before.changed(20, 5), before.changed(5, 5)}) {
        const Problem whole = problem(set.points);
        const GlobalIndex N = whole.A.globalRows();
        const bool allOnFirst = matrix++ == 3;
        const GlobalIndex first = allOnFirst ? (world.rank() == 0 ? 0 : N) : N * world.rank() / world.size();
        const GlobalIndex end = allOnFirst ? N : N * (world.rank() + 1) / world.size();
        const RankRows mine = rankRows(whole, first, end);
        solver.setMatrix(mine.A, mine.keys);
        const std::vector<double>& b = mine.b;
        std::vector<double> x(b.size(), 0.0);
        const SolveResult r = solver.trySolve(b, x);
        double error = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            error = std::max(error, std::abs(x[i] - whole.u[static_cast<std::size_t>(first) + i]));
        EXPECT_TRUE(r.converged);
        EXPECT_LT(world.max(error), 1e-5);
    }
    // Every rank's rows changed in each matrix. On several ranks the rows that moved to the first rank in the
    // last one are new there (each rank maps its own): far more than maxNewRowShare, so it was rebuilt.
    const bool moved = world.size() > 1;
    EXPECT_EQ(solver.setupsDone(), moved ? 2 : 1);
    EXPECT_EQ(world.min(solver.mappedMatrices()), moved ? 2 : 3);
}

// Points crossing a cut between subdomains: their rows change rank and are new where they arrive. The mapped matrix
// keeps the couplings between ranks (through their owners' row maps) and a new row's equation takes the other
// ranks' corrections. The rows follow the grid, so each rank holds a band of it, and a band of 1.25 % of the rows
// moves across each cut: on 2 ranks 17 GMRES iterations against 7 with a fresh hierarchy (without the couplings
// across ranks 28), on 4 ranks (3 cuts) 25. A moved row is still new to the hierarchy (its row there is on the rank
// it left), so the bound grows with the cuts.
TEST(HierarchyReuse, RowsThatChangeRankKeepTheirCouplingsAcrossRanksOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const auto inGridOrder = [](std::vector<GlobalIndex> points) {
        std::sort(points.begin(), points.end());
        return points;
    };
    const PointSet set(16);
    const Problem before = problem(inGridOrder(set.points));
    const Problem after = problem(inGridOrder(set.changed(3, 3).points));
    const int ranks = world.size(), r = world.rank();
    const auto band = [&](const Problem& p, GlobalIndex shift) {
        const GlobalIndex N = p.A.globalRows();
        const GlobalIndex first = r == 0 ? 0 : N * r / ranks + shift;
        const GlobalIndex end = r == ranks - 1 ? N : N * (r + 1) / ranks + shift;
        return rankRows(p, first, end);
    };
    const std::string settings = "solver gmres; reuseSetup 10; maxIterationGrowth 0; maxNewRowShare 0.1;";
    LinearSolver solver(pressureDict(settings));
    const RankRows first = band(before, 0);
    solver.setMatrix(first.A, first.keys);
    std::vector<double> x(first.b.size(), 0.0);
    EXPECT_TRUE(solver.trySolve(first.b, x).converged);

    const GlobalIndex shift = after.A.globalRows() / 80;
    const RankRows moved = band(after, shift);
    solver.setMatrix(moved.A, moved.keys);
    x.assign(moved.b.size(), 0.0);
    const SolveResult reused = solver.trySolve(moved.b, x);
    EXPECT_TRUE(reused.converged);
    EXPECT_EQ(solver.setupsDone(), 1);
    double error = 0;
    const GlobalIndex start = r == 0 ? 0 : after.A.globalRows() * r / ranks + shift;
    for (std::size_t i = 0; i < x.size(); ++i) error = std::max(error, std::abs(x[i] - after.u[static_cast<std::size_t>(start) + i]));
    EXPECT_LT(world.max(error), 1e-5);

    LinearSolver fresh(pressureDict(settings));
    fresh.setMatrix(moved.A, moved.keys);
    std::vector<double> y(moved.b.size(), 0.0);
    const SolveResult anew = fresh.trySolve(moved.b, y);
    EXPECT_TRUE(anew.converged);
    const double cuts = ranks - 1;
    EXPECT_LE(reused.iterations, (1 + 1.5 * std::max(1.0, cuts)) * anew.iterations + 1)
        << "re-used " << reused.iterations << ", fresh " << anew.iterations;
}

// A rank whose rows grow while the others' shrink outgrows its mapped matrix alone; hypre_MatvecCommPkgCreate is
// collective, so every rank renews it (renewed by that rank only, a decomposed dam break on 4 ranks waited for
// ever in hypre's assumed partition). Rows move from the last rank to the first, a fifth of them each time
// (maxNewRowShare 0.5: the moved rows are new where they arrive, and must not make the solver rebuild).
TEST(HierarchyReuse, ARankOutgrowingItsMappedMatrixRenewsItWithTheOthersOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    const PointSet set(15);
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 100; maxIterationGrowth 0; maxNewRowShare 0.5;"));
    const Problem whole = problem(set.points);
    const GlobalIndex N = whole.A.globalRows();
    const int n = world.size();
    for (int shift = 0; shift < 4; ++shift) {
        // Rank 0 ends at N/n + shift N/(5n) (all of it on one rank), the last rank starts there.
        const GlobalIndex cut = std::min<GlobalIndex>(N, N / n + shift * N / (5 * n));
        GlobalIndex first = world.rank() == 0 ? 0 : cut + (N - cut) * (world.rank() - 1) / std::max(1, n - 1);
        GlobalIndex end = world.rank() == 0 ? cut : cut + (N - cut) * world.rank() / std::max(1, n - 1);
        if (n == 1) first = 0, end = N;
        const RankRows mine = rankRows(whole, first, end);
        solver.setMatrix(mine.A, mine.keys);
        std::vector<double> x(mine.b.size(), 0.0);
        const SolveResult r = solver.trySolve(mine.b, x);
        double error = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            error = std::max(error, std::abs(x[i] - whole.u[static_cast<std::size_t>(first) + i]));
        EXPECT_TRUE(r.converged) << "shift " << shift;
        EXPECT_LT(world.max(error), 1e-5) << "shift " << shift;
    }
    // One hierarchy; on several ranks every later matrix went through the map.
    EXPECT_EQ(solver.setupsDone(), 1);
    EXPECT_EQ(world.min(solver.mappedMatrices()), n > 1 ? 3 : 0);
}

// The growth rule on distributed rows (linearSolversParallel runs it on 2 ranks): the iterations are global,
// and the rebuild decision must be the same on every rank (a rank that set up alone would hang in hypre).
TEST(HierarchyReuse, IterationGrowthRebuildsTogetherOnAnyNumberOfRanks) {
    const Communicator world = Communicator::world();
    LinearSolver solver(pressureDict("solver gmres; reuseSetup 100; maxIterationGrowth 1.5;"));
    PointSet set(14);
    for (int step = 0; step < 8; ++step) {
        const Problem whole = problem(set.points, 40.0 * step);
        const GlobalIndex N = whole.A.globalRows();
        const GlobalIndex first = N * world.rank() / world.size(), end = N * (world.rank() + 1) / world.size();
        const RankRows mine = rankRows(whole, first, end);
        solver.setMatrix(mine.A, mine.keys);
        const std::vector<double>& b = mine.b;
        std::vector<double> x(b.size(), 0.0);
        EXPECT_TRUE(solver.trySolve(b, x).converged) << "step " << step;
        EXPECT_EQ(world.min(solver.setupsDone()), world.max(solver.setupsDone())) << "step " << step;
        set = set.changed(3, 3);
    }
    EXPECT_GE(solver.setupsAfterIterationGrowth(), 1);
}
