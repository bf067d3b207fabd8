// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/LinearSolverHypre.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <type_traits>
#include <utility>

namespace conflux {

// The Krylov solvers' hypre functions (KrylovFunctions: LinearSolverHypre.hpp).
namespace {

const KrylovFunctions gmresFunctions{"HYPRE_ParCSRGMRES",
                                     HYPRE_ParCSRGMRESCreate,
                                     HYPRE_ParCSRGMRESDestroy,
                                     HYPRE_ParCSRGMRESSetTol,
                                     HYPRE_ParCSRGMRESSetAbsoluteTol,
                                     HYPRE_ParCSRGMRESSetMaxIter,
                                     HYPRE_ParCSRGMRESSetPrecond,
                                     HYPRE_ParCSRGMRESSetup,
                                     HYPRE_ParCSRGMRESSolve,
                                     HYPRE_ParCSRGMRESGetNumIterations,
                                     [](HYPRE_Solver s, const LinearSolverSettings& settings) {
                                         checkHypre(HYPRE_ParCSRGMRESSetKDim(s, settings.gmresRestart),
                                                    "HYPRE_ParCSRGMRESSetKDim");
                                     }};

const KrylovFunctions bicgstabFunctions{"HYPRE_ParCSRBiCGSTAB",
                                        HYPRE_ParCSRBiCGSTABCreate,
                                        HYPRE_ParCSRBiCGSTABDestroy,
                                        HYPRE_ParCSRBiCGSTABSetTol,
                                        HYPRE_ParCSRBiCGSTABSetAbsoluteTol,
                                        HYPRE_ParCSRBiCGSTABSetMaxIter,
                                        HYPRE_ParCSRBiCGSTABSetPrecond,
                                        HYPRE_ParCSRBiCGSTABSetup,
                                        HYPRE_ParCSRBiCGSTABSolve,
                                        HYPRE_ParCSRBiCGSTABGetNumIterations,
                                        [](HYPRE_Solver, const LinearSolverSettings&) {}};

const KrylovFunctions pcgFunctions{"HYPRE_ParCSRPCG",
                                   HYPRE_ParCSRPCGCreate,
                                   HYPRE_ParCSRPCGDestroy,
                                   HYPRE_ParCSRPCGSetTol,
                                   HYPRE_ParCSRPCGSetAbsoluteTol,
                                   HYPRE_ParCSRPCGSetMaxIter,
                                   HYPRE_ParCSRPCGSetPrecond,
                                   HYPRE_ParCSRPCGSetup,
                                   HYPRE_ParCSRPCGSolve,
                                   HYPRE_ParCSRPCGGetNumIterations,
                                   [](HYPRE_Solver s, const LinearSolverSettings&) {
                                       // The 2-norm makes `tolerance` mean ‖r‖/‖b‖ as for the other solvers (hypre's
                                       // PCG default is the preconditioned C-norm).
                                       checkHypre(HYPRE_ParCSRPCGSetTwoNorm(s, 1), "HYPRE_ParCSRPCGSetTwoNorm");
                                   }};

// The Krylov functions of a solver type (nullptr: BoomerAMG cycles alone). The names are LinearSolverSettings.cpp's.
const KrylovFunctions* krylovOf(SolverType type) {
    switch (type) {
    case SolverType::gmres: return &gmresFunctions;
    case SolverType::bicgstab: return &bicgstabFunctions;
    case SolverType::pcg: return &pcgFunctions;
    case SolverType::boomerAMG: return nullptr;
    }
    throw RuntimeError("linear solver: unknown solver type");
}

std::string scientific(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double norm(const Vector& v) {
    HYPRE_Real product = 0;
    checkHypre(HYPRE_ParVectorInnerProd(v.par(), v.par(), &product), "HYPRE_ParVectorInnerProd");
    return std::sqrt(product);
}

} // namespace

// ---------------------------------------------------------------------------------------------
// The hypre side (LinearSolverHypre.hpp; the row-mapped hierarchy: LinearSolverMappedHierarchy.cpp)

void LinearSolver::Hypre::assemble(const CsrMatrix& A) {
    const auto n = static_cast<std::size_t>(A.rows());
    const auto offsets = A.rowOffsets();
    const auto cols = A.columns();
    const GlobalIndex first = A.firstRow(), end = A.firstRow() + A.rows();
    diagSizes.assign(n, 0);
    offdSizes.assign(n, 0);
    rowSizes.resize(n);
    rowIndices.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (auto k = offsets[i]; k < offsets[i + 1]; ++k) {
            const GlobalIndex c = cols[static_cast<std::size_t>(k)];
            if (c < 0 || c >= A.globalRows())
                throw RuntimeError("LinearSolver: row " + std::to_string(first + GlobalIndex(i)) + " has column " +
                                   std::to_string(c) + " outside [0, " + std::to_string(A.globalRows()) + ")");
            ++(c >= first && c < end ? diagSizes[i] : offdSizes[i]);
        }
        rowSizes[i] = offsets[i + 1] - offsets[i];
        rowIndices[i] = static_cast<HYPRE_BigInt>(first + GlobalIndex(i));
    }

    auto m = std::make_shared<Matrix>(comm, static_cast<HYPRE_BigInt>(first), static_cast<HYPRE_BigInt>(end - 1));
    // Exact per-row sizes of both blocks let hypre write the rows straight into the final ParCSR
    // arrays, without its auxiliary row-by-row structure (performance-notes B4, finding 5).
    checkHypre(HYPRE_IJMatrixSetDiagOffdSizes(m->ij(), diagSizes.data(), offdSizes.data()),
               "HYPRE_IJMatrixSetDiagOffdSizes");
    checkHypre(HYPRE_IJMatrixInitialize(m->ij()), "HYPRE_IJMatrixInitialize");
    const HYPRE_BigInt* hypreColumns = nullptr;
    if constexpr (std::is_same_v<HYPRE_BigInt, GlobalIndex>) {
        // Same type (a 64-bit hypre build): hypre reads our columns directly. The cast only names it.
        hypreColumns = reinterpret_cast<const HYPRE_BigInt*>(cols.data());
    } else {
        columns.assign(cols.begin(), cols.end()); // range checked above
        hypreColumns = columns.data();
    }
    if (n > 0)
        checkHypre(HYPRE_IJMatrixSetValues(m->ij(), static_cast<HYPRE_Int>(n), rowSizes.data(), rowIndices.data(),
                                           hypreColumns, A.values().data()),
                   "HYPRE_IJMatrixSetValues");
    checkHypre(HYPRE_IJMatrixAssemble(m->ij()), "HYPRE_IJMatrixAssemble");
    m->fetch();
    matrix = std::move(m);
    patternOffsets.clear(); // no valid pattern until the slots are mapped
    mapSlots(A);
    patternOffsets.assign(offsets.begin(), offsets.end());
    patternColumns.assign(cols.begin(), cols.end());
}

// Where hypre put each of our nonzeros (it moves the diagonal first and renumbers off-rank columns),
// so that a matrix with the same pattern can later be written straight into hypre's arrays. The same
// pass checks what the solvers rely on: every row has its diagonal and no column twice.
void LinearSolver::Hypre::mapSlots(const CsrMatrix& A) {
    auto* par = reinterpret_cast<hypre_ParCSRMatrix*>(matrix->parcsr());
    const hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(par);
    const hypre_CSRMatrix* offd = hypre_ParCSRMatrixOffd(par);
    const HYPRE_Int* di = hypre_CSRMatrixI(diag);
    const HYPRE_Int* dj = hypre_CSRMatrixJ(diag);
    const HYPRE_Int* oi = hypre_CSRMatrixI(offd);
    const HYPRE_Int* oj = hypre_CSRMatrixJ(offd);
    const HYPRE_BigInt* colMap = hypre_ParCSRMatrixColMapOffd(par);
    const HYPRE_Int offdColumns = hypre_CSRMatrixNumCols(offd);

    const auto offsets = A.rowOffsets();
    const auto cols = A.columns();
    const GlobalIndex first = A.firstRow();
    const auto rows = static_cast<std::size_t>(A.rows());
    slot.resize(cols.size());
    // marker[local column] (diagonal block), then marker[rows + offd column]: the hypre position of
    // that column in the current row, or -1.
    marker.assign(rows + static_cast<std::size_t>(offdColumns), -1);
    auto fail = [&](std::size_t i, const std::string& what) {
        throw RuntimeError("LinearSolver: row " + std::to_string(first + GlobalIndex(i)) + " " + what);
    };
    for (std::size_t i = 0; i < rows; ++i) {
        const HYPRE_Int hypreLength = (di[i + 1] - di[i]) + (oi ? oi[i + 1] - oi[i] : 0);
        if (hypreLength != offsets[i + 1] - offsets[i]) fail(i, "has a column twice");
        for (HYPRE_Int p = di[i]; p < di[i + 1]; ++p)
            marker[static_cast<std::size_t>(dj[p])] = p;
        if (oi)
            for (HYPRE_Int p = oi[i]; p < oi[i + 1]; ++p)
                marker[rows + static_cast<std::size_t>(oj[p])] = p;
        bool diagonal = false;
        for (auto k = static_cast<std::size_t>(offsets[i]); k < static_cast<std::size_t>(offsets[i + 1]); ++k) {
            const GlobalIndex c = cols[k];
            std::size_t m = 0;
            bool inDiag = c >= first && c < first + GlobalIndex(rows);
            if (inDiag) {
                m = static_cast<std::size_t>(c - first);
                diagonal = diagonal || m == i;
            } else {
                const HYPRE_BigInt* at = std::lower_bound(colMap, colMap + offdColumns, static_cast<HYPRE_BigInt>(c));
                if (at == colMap + offdColumns || *at != c) fail(i, "lost column " + std::to_string(c) + " in hypre");
                m = rows + static_cast<std::size_t>(at - colMap);
            }
            if (marker[m] < 0) fail(i, "has column " + std::to_string(c) + " twice");
            slot[k] = inDiag ? marker[m] : ~marker[m];
            marker[m] = -1;
        }
        if (!diagonal) fail(i, "has no diagonal entry");
    }
}

void LinearSolver::Hypre::updateValues(const CsrMatrix& A) {
    auto* par = reinterpret_cast<hypre_ParCSRMatrix*>(matrix->parcsr());
    double* diag = hypre_CSRMatrixData(hypre_ParCSRMatrixDiag(par));
    double* offd = hypre_CSRMatrixData(hypre_ParCSRMatrixOffd(par));
    const auto values = A.values();
    const HYPRE_Int* s = slot.data();
    for (std::size_t k = 0; k < values.size(); ++k)
        (s[k] >= 0 ? diag[s[k]] : offd[~s[k]]) = values[k];
}

void LinearSolver::Hypre::createAmg(const LinearSolverSettings& s) {
    destroyAmg();
    checkHypre(HYPRE_BoomerAMGCreate(&amg), "HYPRE_BoomerAMGCreate");
    checkHypre(HYPRE_BoomerAMGSetPrintLevel(amg, 0), "HYPRE_BoomerAMGSetPrintLevel");
    checkHypre(HYPRE_BoomerAMGSetCoarsenType(amg, static_cast<int>(s.coarsening)), "HYPRE_BoomerAMGSetCoarsenType");
    checkHypre(HYPRE_BoomerAMGSetInterpType(amg, static_cast<int>(s.interpolation)), "HYPRE_BoomerAMGSetInterpType");
    checkHypre(HYPRE_BoomerAMGSetRelaxType(amg, static_cast<int>(s.relaxation)), "HYPRE_BoomerAMGSetRelaxType");
    // Forward down, backward up (hypre's own default order, there with its l1 variants): half the finest-level
    // passes of the symmetric sweeps. In 3D that level is nearly all the cycle (63 nonzeros per row; one
    // aggressive level leaves 2 % of the rows below it) and its passes run at memory speed once the matrix
    // outgrows the cache: see tutorials/damBreak3D/system/gfdmSolution.
    if (s.relaxation == AmgRelaxation::hybridGaussSeidel)
        checkHypre(HYPRE_BoomerAMGSetCycleRelaxType(amg, 4, 2), "HYPRE_BoomerAMGSetCycleRelaxType");
    checkHypre(HYPRE_BoomerAMGSetNumSweeps(amg, 1), "HYPRE_BoomerAMGSetNumSweeps");
    checkHypre(HYPRE_BoomerAMGSetStrongThreshold(amg, s.strongThreshold), "HYPRE_BoomerAMGSetStrongThreshold");
    checkHypre(HYPRE_BoomerAMGSetPMaxElmts(amg, s.pMaxElements), "HYPRE_BoomerAMGSetPMaxElmts");
    checkHypre(HYPRE_BoomerAMGSetAggNumLevels(amg, s.aggressiveLevels), "HYPRE_BoomerAMGSetAggNumLevels");
    // As a preconditioner: exactly one V-cycle per application, no convergence test of its own.
    const bool alone = s.solver == SolverType::boomerAMG;
    checkHypre(HYPRE_BoomerAMGSetTol(amg, alone ? s.tolerance : 0.0), "HYPRE_BoomerAMGSetTol");
    checkHypre(HYPRE_BoomerAMGSetMaxIter(amg, alone ? s.maxIter : 1), "HYPRE_BoomerAMGSetMaxIter");
}

// A fresh hierarchy for the current matrix (A, already in hypre), on vectors of its own: the mapped
// V-cycle runs on them while later matrices have other rows. (Made anew every time, on all ranks alike:
// two vectors cost nothing beside the setup.)
void LinearSolver::Hypre::setUpAmg(const CsrMatrix& A, std::optional<std::span<const RowKey>> rowKeys,
                                   const LinearSolverSettings& s) {
    createAmg(s);
    const auto first = static_cast<HYPRE_BigInt>(A.firstRow());
    const auto last = static_cast<HYPRE_BigInt>(A.firstRow() + A.rows() - 1);
    hierarchyResidual = std::make_unique<Vector>(comm, first, last);
    hierarchyCorrection = std::make_unique<Vector>(comm, first, last);
    hierarchyGlobalRows = A.globalRows(), hierarchyFirstRow = A.firstRow(), hierarchyRows = A.rows();
    checkHypre(HYPRE_BoomerAMGSetup(amg, matrix->parcsr(), hierarchyResidual->par(), hierarchyCorrection->par()),
               "HYPRE_BoomerAMGSetup");
    amgMatrix = matrix;
    hierarchyKeyed = rowKeys.has_value();
    if (hierarchyKeyed) rowMap.setReference(*rowKeys);
    preconditioner = {amg, matrix->parcsr()};
}

// ---------------------------------------------------------------------------------------------
// LinearSolver

LinearSolver::LinearSolver(const Dictionary& settings, const Communicator& comm)
    : LinearSolver(readLinearSolverSettings(settings), comm) {}

LinearSolver::LinearSolver(const LinearSolverSettings& settings, const Communicator& comm)
    : settings_(settings), comm_(comm), hypre_(std::make_unique<Hypre>()) {
    if (!(settings.tolerance > 0) || settings.maxIter < 1 || settings.reuseSetup < 1 || settings.gmresRestart < 1)
        throw RuntimeError("LinearSolver: tolerance, maxIter, gmresRestart and reuseSetup must be positive");
    if (!(settings.maxIterationGrowth >= 0)) throw RuntimeError("LinearSolver: maxIterationGrowth must be >= 0");
    hypre_->comm = MPI_Comm_f2c(comm.fortranHandle());
    hypre_->functions = krylovOf(settings.solver);
}

LinearSolver::~LinearSolver() = default;

std::string LinearSolver::description() const {
    std::string text = toString(settings_.solver);
    if (settings_.solver != SolverType::boomerAMG) text += std::string(" + ") + toString(settings_.preconditioner);
    return text + " (tolerance " + scientific(settings_.tolerance) + ", maxIter " + std::to_string(settings_.maxIter) +
           ")";
}

void LinearSolver::setMatrix(const CsrMatrix& A) {
    load(A, std::nullopt, Schedule::counted);
}

void LinearSolver::setMatrix(const CsrMatrix& A, std::span<const RowKey> rowKeys) {
    load(A, rowKeys, Schedule::counted);
}

void LinearSolver::setVariantMatrix(const CsrMatrix& A, std::span<const RowKey> rowKeys) {
    load(A, rowKeys, Schedule::sameStep);
}

// Whether a fresh hierarchy is due whatever the rows: none yet, asked for, or reuseSetup's turn. A matrix of
// the same step as the last one is the hierarchy's turn only when nothing may be re-used (reuseSetup 1).
bool LinearSolver::setupDue() const {
    if (!settings_.usesAmg()) return false;
    return comm_.max(int(hierarchyDue(Schedule::counted) || watch_.grown)) > 0;
}

bool LinearSolver::hierarchyDue(Schedule schedule) const {
    if (!hypre_->amg || setupRequested_) return true;
    return schedule == Schedule::counted ? matricesSinceSetup_ >= settings_.reuseSetup : settings_.reuseSetup == 1;
}

// The first solve after a counted setMatrix (watch_.next set by load): with a fresh hierarchy it gives the
// reference, with a re-used one it is held against it. The iterations are global (hypre's counts and the
// true-residual test use global norms), so every rank comes to the same verdict; load() still decides for all.
void LinearSolver::watchIterations(int iterations) {
    constexpr int slack = 2; // iterations beyond growth x reference that never count (2 -> 4 is no ageing)
    const IterationWatch::Next next = std::exchange(watch_.next, IterationWatch::Next::none);
    if (iterations == 0) return; // an exact start or b = 0 tells nothing about the hierarchy
    if (next == IterationWatch::Next::fresh) {
        watch_.freshIterations = iterations;
    } else if (next == IterationWatch::Next::reused && watch_.freshIterations > 0) {
        const double limit = settings_.maxIterationGrowth * watch_.freshIterations + slack;
        if (settings_.maxIterationGrowth > 0 && iterations > limit) watch_.grown = true;
    }
}

// Whether the current rows (matched into the row map) differ too much from the hierarchy's; sets newRowShare_.
// Collective: the counts of all ranks decide, so that all rebuild or none.
bool LinearSolver::tooManyNewRows(const CsrMatrix& A) {
    const RowMap& map = hypre_->rowMap;
    const std::int64_t newRows = comm_.sum(std::int64_t(map.newRows()));
    const std::int64_t vanishedRows = comm_.sum(std::int64_t(map.vanishedRows()));
    newRowShare_ = static_cast<double>(newRows) / static_cast<double>(A.globalRows());
    const double vanishedShare = static_cast<double>(vanishedRows) / static_cast<double>(hypre_->hierarchyGlobalRows);
    return newRowShare_ > settings_.maxNewRowShare || vanishedShare > settings_.maxNewRowShare;
}

// rowKeys: std::nullopt when the caller gives none (an empty span is a rank's keys for its zero rows: every
// rank must take the same branches below, since they hold collective calls).
void LinearSolver::load(const CsrMatrix& A, std::optional<std::span<const RowKey>> rowKeys, Schedule schedule) {
    Hypre& h = *hypre_;
    if (!A.complete())
        throw RuntimeError("LinearSolver::setMatrix: " + std::to_string(A.filledRows()) + " of " +
                           std::to_string(A.rows()) + " rows filled");
    if (A.globalRows() < 1) throw RuntimeError("LinearSolver::setMatrix: the matrix has no rows");
    if (A.globalRows() > std::numeric_limits<HYPRE_BigInt>::max())
        throw RuntimeError("LinearSolver::setMatrix: " + std::to_string(A.globalRows()) +
                           " rows exceed this hypre build's index range");
    if (rowKeys && rowKeys->size() != static_cast<std::size_t>(A.rows()))
        throw RuntimeError("LinearSolver::setMatrix: " + std::to_string(rowKeys->size()) + " row keys for " +
                           std::to_string(A.rows()) + " rows");

    auto start = std::chrono::steady_clock::now();
    // Decided for all ranks at once: hierarchies, IJ assembly and vectors are built collectively.
    const bool partitionChanged = comm_.max(int(!h.samePartition(A))) > 0;
    bool rebuild = false, throughRowMap = false;
    newRowShare_ = 0;
    if (settings_.usesAmg()) {
        rebuild = hierarchyDue(schedule);
        // A re-used hierarchy that aged too much (watchIterations) is rebuilt by the next counted matrix only.
        const bool aged = schedule == Schedule::counted && comm_.max(int(watch_.grown)) > 0;
        if (aged && !rebuild) ++growthSetups_;
        rebuild = rebuild || aged;
        if (!rebuild && h.hierarchyKeyed && rowKeys) {
            h.rowMap.match(*rowKeys);
            rebuild = tooManyNewRows(A);
            // The same keys on another partition (other ranks' rows changed) still go through the map: the
            // V-cycle needs vectors of the hierarchy's partition.
            // Decided for all ranks (mapOntoHierarchy is collective): one rank's changed rows put every rank's
            // through the map (a rank whose rows are the hierarchy's maps them onto themselves).
            throughRowMap = comm_.max(int(!h.rowMap.identical() || !h.hierarchyPartitionIs(A))) > 0;
            // BoomerAMG as the solver cycles on A itself, which needs the hierarchy's rows.
            if (!h.functions) rebuild = rebuild || comm_.max(int(throughRowMap)) > 0;
        } else if (!rebuild) {
            // Without keys on both sides, only the same rows (taken as the same unknowns) can share it.
            rebuild = comm_.max(int(!h.hierarchyPartitionIs(A))) > 0;
        }
        if (rebuild) {
            h.destroyAmg();
            newRowShare_ = 0;
            throughRowMap = false;
        }
    }
    const double matching = secondsSince(start);

    start = std::chrono::steady_clock::now();
    if (partitionChanged) h.newPartition(A);
    // In place: a re-used hierarchy smooths the current values, not its own (applyAmg).
    if (comm_.min(int(h.samePattern(A))) > 0) {
        h.updateValues(A);
        ++valueUpdates_;
    } else {
        h.assemble(A);
        ++assemblies_;
    }
    timings_.assembly = secondsSince(start);

    start = std::chrono::steady_clock::now();
    HYPRE_ParCSRMatrix parA = h.matrix->parcsr();
    if (rebuild) {
        h.setUpAmg(A, rowKeys, settings_);
        matricesSinceSetup_ = 0;
        setupRequested_ = false;
        ++setupsDone_;
    } else if (settings_.usesAmg()) {
        h.precondition(A, throughRowMap);
        if (throughRowMap) ++mappedMatrices_;
    }
    reusedHierarchy_ = settings_.usesAmg() && !rebuild;
    if (rebuild) watch_.grown = false;
    using Next = IterationWatch::Next;
    watch_.next =
        schedule == Schedule::counted && settings_.usesAmg() ? (rebuild ? Next::fresh : Next::reused) : Next::none;
    // A hierarchy built for a matrix of the same step has served a matrix too: with reuseSetup 1 the next
    // setMatrix rebuilds.
    if (settings_.usesAmg() && (schedule == Schedule::counted || rebuild)) ++matricesSinceSetup_;
    if (const KrylovFunctions* f = h.functions) {
        const std::string name = f->prefix;
        if (!h.krylov) {
            checkHypre(f->create(h.comm, &h.krylov), (name + "Create").c_str());
            checkHypre(f->setTol(h.krylov, settings_.tolerance), (name + "SetTol").c_str());
            checkHypre(f->setAbsoluteTol(h.krylov, settings_.absTolerance), (name + "SetAbsoluteTol").c_str());
            f->configure(h.krylov, settings_);
            // The hierarchy is set up above, only when due: the Krylov set-up, which calls the
            // preconditioner's, gets one that does nothing (performance-notes §6, item 1).
            switch (settings_.preconditioner) {
            case PreconditionerType::boomerAMG:
                checkHypre(f->setPrecond(h.krylov, applyAmg, HYPRE_ParCSRDiagScaleSetup,
                                         reinterpret_cast<HYPRE_Solver>(&h.preconditioner)),
                           (name + "SetPrecond").c_str());
                break;
            case PreconditionerType::jacobi:
                // Reads the diagonal of the matrix it is applied with, so it is never stale.
                checkHypre(f->setPrecond(h.krylov, HYPRE_ParCSRDiagScale, HYPRE_ParCSRDiagScaleSetup, nullptr),
                           (name + "SetPrecond").c_str());
                break;
            case PreconditionerType::none:
                break;
            }
        }
        checkHypre(f->setup(h.krylov, parA, h.b->par(), h.x->par()), (name + "Setup").c_str());
    }
    timings_.setup = matching + secondsSince(start);
}

SolveResult LinearSolver::trySolve(std::span<const double> b, std::span<double> x) {
    return trySolve(b, x, settings_.tolerance);
}

SolveResult LinearSolver::trySolve(std::span<const double> b, std::span<double> x, double tolerance) {
    if (!(tolerance > 0) || !(tolerance < 1))
        throw RuntimeError("LinearSolver::trySolve: the tolerance " + scientific(tolerance) + " is not in (0, 1)");
    Hypre& h = *hypre_;
    if (!h.matrix) throw RuntimeError("LinearSolver::solve: no matrix (call setMatrix first)");
    const auto n = static_cast<std::size_t>(h.rows);
    if (b.size() != n || x.size() != n)
        throw RuntimeError("LinearSolver::solve: b has " + std::to_string(b.size()) + " and x " +
                           std::to_string(x.size()) + " entries for " + std::to_string(n) + " rows");
    const auto start = std::chrono::steady_clock::now();
    std::copy(b.begin(), b.end(), h.b->data());
    std::copy(x.begin(), x.end(), h.x->data());

    SolveResult result;
    const double bNorm = norm(*h.b);
    if (bNorm == 0) {
        std::fill(x.begin(), x.end(), 0.0);
        result.converged = true;
        watchIterations(0);
        timings_.solve = secondsSince(start);
        return result;
    }
    HYPRE_ParCSRMatrix parA = h.matrix->parcsr();
    const KrylovFunctions* f = h.functions;
    double rNorm = 0;
    // hypre stops on its own (recursively updated) residual; the true one of the returned x decides.
    // If they disagree, the solve continues from x with the iterations left, at most twice.
    for (int attempt = 0; attempt < 3 && result.iterations < settings_.maxIter; ++attempt) {
        const int budget = settings_.maxIter - result.iterations;
        HYPRE_Int iterations = 0;
        if (f) {
            const std::string name = f->prefix;
            checkHypre(f->setMaxIter(h.krylov, budget), (name + "SetMaxIter").c_str());
            checkHypre(f->setTol(h.krylov, tolerance), (name + "SetTol").c_str());
            // A Krylov method breaks down (hypre's generic error: "BiCGSTAB broke down!! divide by near zero") when
            // its residual vanishes exactly, as for a drop in free fall whose uniform velocity the stencils
            // reproduce exactly; the true residual of x below decides, as for a solve that stopped on its own.
            const int code = f->solve(h.krylov, parA, h.b->par(), h.x->par());
            if (code & HYPRE_ERROR_GENERIC)
                HYPRE_ClearAllErrors();
            else
                checkHypre(code, (name + "Solve").c_str());
            checkHypre(f->numIterations(h.krylov, &iterations), (name + "GetNumIterations").c_str());
        } else {
            checkHypre(HYPRE_BoomerAMGSetMaxIter(h.amg, budget), "HYPRE_BoomerAMGSetMaxIter");
            checkHypre(HYPRE_BoomerAMGSetTol(h.amg, tolerance), "HYPRE_BoomerAMGSetTol");
            checkHypre(HYPRE_BoomerAMGSolve(h.amg, parA, h.b->par(), h.x->par()), "HYPRE_BoomerAMGSolve");
            checkHypre(HYPRE_BoomerAMGGetNumIterations(h.amg, &iterations), "HYPRE_BoomerAMGGetNumIterations");
        }
        result.iterations += iterations;
        checkHypre(HYPRE_ParVectorCopy(h.b->par(), h.r->par()), "HYPRE_ParVectorCopy");
        checkHypre(HYPRE_ParCSRMatrixMatvec(-1.0, parA, h.x->par(), 1.0, h.r->par()), "HYPRE_ParCSRMatrixMatvec");
        rNorm = norm(*h.r);
        result.converged = rNorm <= tolerance * bNorm || rNorm <= settings_.absTolerance;
        if (result.converged || iterations == 0) break;
        if (!std::isfinite(rNorm)) { // a breakdown that left no usable x: the start, for the caller's fallbacks
            std::copy(x.begin(), x.end(), h.x->data());
            break;
        }
    }
    result.finalRelativeResidual = rNorm / bNorm;
    watchIterations(result.iterations);
    const double* solution = h.x->data();
    std::copy(solution, solution + n, x.begin());
    timings_.solve = secondsSince(start);
    return result;
}

} // namespace conflux
