// SPDX-License-Identifier: GPL-3.0-or-later
// LinearSolver: hypre's Krylov solvers (GMRES, BiCGSTAB, PCG) and BoomerAMG for the distributed sparse
// systems of the GFDM solver (pressure, viscosity), configured by one sub-dictionary of gfdmSolution.
//
// Usage (system/gfdmSolution; every key but `solver` has the default shown):
//     pressure
//     {
//         solver          gmres;          // gmres | bicgstab | pcg | boomerAMG (AMG cycles alone)
//         preconditioner  boomerAMG;      // boomerAMG | jacobi | none (ignored by solver boomerAMG)
//         tolerance       1e-8;           // ‖b − A x‖ / ‖b‖ to reach (> 0)
//         absTolerance    0;              // or ‖b − A x‖ ≤ absTolerance (0: off)
//         maxIter         300;
//         gmresRestart    100;            // Krylov vectors kept before a restart (memory: 100 vectors of the system)
//         coarsening      HMIS;           // CLJP | RugeStuben | Falgout | PMIS | HMIS
//         interpolation   extendedI;      // classical | direct | extendedI
//         relaxation      hybridSymmetricGaussSeidel; // | hybridGaussSeidel | jacobi | l1HybridSymmetricGaussSeidel
//         strongThreshold 0.25;           // AMG strength threshold θ (0.5 is often better in 3D)
//         pMaxElements    4;              // interpolation truncation: entries per row (0: no limit)
//         aggressiveLevels 0;             // levels coarsened aggressively, from the finest (the tutorials: 1)
//         reuseSetup      1;              // rebuild the AMG hierarchy every k-th setMatrix
//         maxNewRowShare  0.02;           // ... or when more of the rows than this are new (keyed rows)
//         maxIterationGrowth 1.5;         // ... or once a re-used one took > 1.5 x fresh + 2 iterations (0: off)
//         directFallback  yes;            // a failed solve is retried by sparse LU (one rank; if the caller offers it)
//     }
//
//     LinearSolver solver(gfdmSolution.subDict("pressure"));     // checked: InputError with file:line
//     solver.setMatrix(A);                                       // a CsrMatrix (this rank's rows)
//     SolveResult r = solver.solve(b, p);                        // p: previous pressure in, new out
//     solver.setMatrix(A, rowKeys);                              // rows named by stable keys (see below)
//     solver.setVariantMatrix(A2, rowKeys2);                     // a second system of the same step
//
// Notes: the matrix is copied into hypre, so A may be refilled right after setMatrix. When the next matrix
// has the same rows and columns (only the values changed), its values are written in place into hypre's
// matrix (no re-assembly); a changed pattern is assembled afresh (preallocated, all rows in one call). With
// reuseSetup k > 1 the AMG hierarchy is rebuilt only on every k-th setMatrix (and whenever the rows change
// beyond what it can serve, below); in between, the Krylov method preconditions the new matrix with the
// stale hierarchy: its coarse levels as built, its finest level smoothed with the new matrix's values (so
// the smoother must read its weights from the matrix: not the l1 one, refused with reuseSetup > 1). In the
// dam break, with points moving 0.2 h per step, a hierarchy 3 steps old then costs about one iteration more
// than a fresh one (performance-notes B6 had measured the old values' V-cycle: an iteration or two at 0.1 h
// per rebuild, twice the iterations at 0.2 h per step). Without row
// keys, a matrix with another number or partition of rows always gets a fresh hierarchy, and one with the
// same rows is taken to have the same unknowns in the same order. With row keys (setMatrix(A, rowKeys): one
// stable key per row of this rank, such as a point's id and the kind of its row; see RowMap) the rows may be
// another set than the hierarchy's: the residual of each row whose key the hierarchy's matrix had is moved
// to that row (the hierarchy's rows without a current key get 0), one V-cycle runs with the current matrix
// renumbered as the hierarchy's rows (its couplings to new rows and, on several ranks, to other ranks' rows
// left out), and the result is moved back; a row with a new key then gets what its own equation asks given its
// neighbours' values (a local Gauss-Seidel solve; plain r / diagonal took several times the iterations). The
// hierarchy is then rebuilt on schedule (reuseSetup), when more than maxNewRowShare of the current rows (all
// ranks) are new or of the hierarchy's rows have no current row, on requestSetup(), and once it has aged
// (maxIterationGrowth g > 0): the first solve after each setMatrix is watched; with a fresh hierarchy its
// iterations n0 become the reference, and when one with the re-used hierarchy takes more than g n0 + 2 (the
// slack keeps 2 -> 4 from counting), the next setMatrix rebuilds. Only that first solve counts: it is the same
// kind of system from one setMatrix to the next (meshfreeFoam: the hydrostatic one), while a variant
// matrix's solves and later solves of the same matrix have other right-hand sides and starts and never get
// a fresh hierarchy of their own to compare with; a solve that took no iterations (b = 0, an exact start)
// tells nothing. setVariantMatrix(A, rowKeys) is for a second matrix of the same step (the projection's
// after the hydrostatic one): with reuseSetup > 1 it is preconditioned by the current hierarchy the same way
// and does not count towards reuseSetup (nor rebuilds for growth); with reuseSetup 1 it gets its own. The
// Krylov method always iterates on the matrix given.
// Solver boomerAMG cycles on the new matrix itself, with the stale coarse levels and smoother weights: reuse
// suits it only for small changes, and only with the same rows (any other row set rebuilds). The convergence
// test is on the true residual ‖b − A x‖/‖b‖ of the returned x, recomputed after hypre stops. setupsDone()
// counts AMG hierarchies built (it stays 0 with jacobi or none). Every rank must make the same calls (they
// are collective; each rank maps its own rows, the rebuild decision is taken for all). Needs an MpiSession
// that outlives the solver.
#pragma once

#include "core/Keys.hpp"
#include "linearSolvers/Communicator.hpp"
#include "linearSolvers/RowMap.hpp"
#include "linearSolvers/SparseSolver.hpp"

#include <memory>
#include <optional>
#include <span>

namespace conflux {

enum class SolverType { gmres, bicgstab, pcg, boomerAMG };
enum class PreconditionerType { boomerAMG, jacobi, none };
/// The values are hypre's own codes (HYPRE_BoomerAMGSetCoarsenType).
enum class AmgCoarsening { CLJP = 0, RugeStuben = 3, Falgout = 6, PMIS = 8, HMIS = 10 };
/// The values are hypre's own codes (HYPRE_BoomerAMGSetInterpType).
enum class AmgInterpolation { classical = 0, direct = 3, extendedI = 6 };
/// The values are hypre's own codes (HYPRE_BoomerAMGSetRelaxType). hybridGaussSeidel is a forward sweep down
/// the V-cycle and a backward one up it (hypre's 3, then 4 on the up cycle: a symmetric cycle, so PCG may use
/// it); hybridSymmetricGaussSeidel sweeps both ways on each side.
enum class AmgRelaxation {
    jacobi = 0,
    hybridGaussSeidel = 3,
    hybridSymmetricGaussSeidel = 6,
    l1HybridSymmetricGaussSeidel = 8
};

const char* toString(SolverType type);
const char* toString(PreconditionerType type);
const char* toString(AmgCoarsening type);
const char* toString(AmgInterpolation type);
const char* toString(AmgRelaxation type);

struct LinearSolverSettings {
    SolverType solver = SolverType::gmres;
    PreconditionerType preconditioner = PreconditionerType::boomerAMG;
    double tolerance = 1e-8;
    double absTolerance = 0;
    int maxIter = 300;
    /// 100, not hypre's 30: restarted every 30 iterations, GMRES stalled on the 3D pressure systems (3D still
    /// water, 2e4 points: 140-270 iterations or 300 and the LU, 624 µs per point-step over 5 steps; with 100:
    /// 70-100 iterations, no LU, 116 µs). 2D systems converge within 30 iterations, so nothing changes there.
    int gmresRestart = 100;
    AmgCoarsening coarsening = AmgCoarsening::HMIS;
    AmgInterpolation interpolation = AmgInterpolation::extendedI;
    AmgRelaxation relaxation = AmgRelaxation::hybridSymmetricGaussSeidel;
    double strongThreshold = 0.25;
    int pMaxElements = 4;
    /// levels coarsened aggressively (hypre's AggNumLevels, with its multipass interpolation there): a cheaper
    /// setup and V-cycle for an iteration more with GMRES; PCG can stall with it
    int aggressiveLevels = 0;
    int reuseSetup = 1;
    double maxNewRowShare = 0.02;
    double maxIterationGrowth = 1.5;
    bool directFallback = true; ///< read by callers that offer the LU retry (LinearSolver itself does not)

    /// Whether a BoomerAMG hierarchy is built (as the solver or as its preconditioner).
    bool usesAmg() const { return solver == SolverType::boomerAMG || preconditioner == PreconditionerType::boomerAMG; }
};

/// The declared keys of one linear-solver sub-dictionary (for checking and -printDict).
const Keys& linearSolverKeys();
/// Check d against linearSolverKeys() (InputError with file:line and keyword) and read it.
LinearSolverSettings readLinearSolverSettings(const Dictionary& d);

/// Wall time (seconds) of the phases of the last setMatrix and the last solve.
struct SolverTimings {
    double assembly = 0; ///< copying A into hypre (fresh assembly or in-place value update)
    double setup = 0;    ///< the AMG setup (0 when the hierarchy was reused) and the Krylov set-up
    double solve = 0;    ///< the iterations, including the final true-residual check
};

class LinearSolver : public SparseSolver {
public:
    /// Settings from a dictionary such as `pressure { ... }` (checked, defaults logged).
    explicit LinearSolver(const Dictionary& settings, const Communicator& comm = Communicator::world());
    explicit LinearSolver(const LinearSolverSettings& settings, const Communicator& comm = Communicator::world());
    ~LinearSolver() override;
    LinearSolver(const LinearSolver&) = delete;
    LinearSolver& operator=(const LinearSolver&) = delete;

    /// Copy A into hypre and prepare the preconditioner. A must be complete, each row must hold its
    /// diagonal and no column twice (RuntimeError naming the row otherwise); collective.
    void setMatrix(const CsrMatrix& A) override;
    /// The same, with a stable key for each of this rank's rows (rowKeys.size() == A.rows(), unique), so
    /// that a hierarchy built for another set of rows can precondition A (see the notes above).
    void setMatrix(const CsrMatrix& A, std::span<const RowKey> rowKeys);
    /// A second matrix of the same step (keyed as above): with reuseSetup > 1 preconditioned by the current
    /// hierarchy, not counted towards reuseSetup; with reuseSetup 1 it gets a fresh one, like setMatrix.
    void setVariantMatrix(const CsrMatrix& A, std::span<const RowKey> rowKeys);
    SolveResult trySolve(std::span<const double> b, std::span<double> x) override;
    /// The same to a relative tolerance of this solve's own (e.g. a system whose solution is needed only to a
    /// few digits: the volume correction's); the settings' tolerance applies again to the next trySolve(b, x).
    SolveResult trySolve(std::span<const double> b, std::span<double> x, double tolerance);
    std::string description() const override;

    const LinearSolverSettings& settings() const { return settings_; }
    /// Make the next setMatrix or setVariantMatrix build a fresh AMG hierarchy whatever reuseSetup and
    /// the row keys say (e.g. after a solve preconditioned by a re-used one failed to converge).
    void requestSetup() { setupRequested_ = true; }
    /// Whether the next setMatrix builds a fresh AMG hierarchy whatever its rows (none yet, requested, reuseSetup
    /// matrices since the last, or aged; the rows may still make it rebuild). The same on every rank.
    bool setupDue() const;
    /// Whether the current matrix is preconditioned by a hierarchy built from an earlier matrix (so a
    /// failed solve may succeed with a fresh one).
    bool usesReusedHierarchy() const { return reusedHierarchy_; }
    /// The share of the current matrix's rows (all ranks) that its hierarchy has no row for (0 when the
    /// hierarchy was built from it or has the same rows).
    double newRowShare() const { return newRowShare_; }
    /// AMG hierarchies built so far (BoomerAMG setups).
    int setupsDone() const { return setupsDone_; }
    /// Of these, the ones built because a solve with the re-used hierarchy took too many iterations.
    int setupsAfterIterationGrowth() const { return growthSetups_; }
    /// Matrices preconditioned by a hierarchy of another row set, through the row keys, so far.
    int mappedMatrices() const { return mappedMatrices_; }
    /// Fresh hypre assemblies (new pattern) and in-place value updates (same pattern) so far.
    int matrixAssemblies() const { return assemblies_; }
    int valueUpdates() const { return valueUpdates_; }
    const SolverTimings& lastTimings() const { return timings_; }

private:
    struct Hypre; // the hypre objects, kept out of this header
    /// Whether a matrix counts towards reuseSetup (setMatrix) or belongs to the last one's step (setVariantMatrix).
    enum class Schedule { counted, sameStep };
    void load(const CsrMatrix& A, std::optional<std::span<const RowKey>> rowKeys, Schedule schedule);
    bool hierarchyDue(Schedule schedule) const;
    bool tooManyNewRows(const CsrMatrix& A);
    void watchIterations(int iterations);

    /// The first solve after a counted setMatrix, watched for maxIterationGrowth.
    struct IterationWatch {
        enum class Next { none, fresh, reused } next = Next::none; ///< the hierarchy the next solve uses, if watched
        int freshIterations = 0; ///< of the last watched solve with a fresh hierarchy (0: none yet)
        bool grown = false;      ///< a watched solve with the re-used hierarchy took too many: rebuild next
    };

    LinearSolverSettings settings_;
    Communicator comm_;
    std::unique_ptr<Hypre> hypre_;
    int setupsDone_ = 0;
    int mappedMatrices_ = 0;
    int assemblies_ = 0;
    int valueUpdates_ = 0;
    int matricesSinceSetup_ = 0;
    int growthSetups_ = 0;
    IterationWatch watch_;
    bool setupRequested_ = false;
    bool reusedHierarchy_ = false;
    double newRowShare_ = 0;
    SolverTimings timings_;
};

} // namespace conflux
