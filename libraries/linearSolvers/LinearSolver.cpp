// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/LinearSolver.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "linearSolvers/CallCheck.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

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

namespace {

struct KrylovFunctions {
    const char* prefix; // for messages: prefix + "Setup" names the hypre call
    HYPRE_Int (*create)(MPI_Comm, HYPRE_Solver*);
    HYPRE_Int (*destroy)(HYPRE_Solver);
    HYPRE_Int (*setTol)(HYPRE_Solver, HYPRE_Real);
    HYPRE_Int (*setAbsoluteTol)(HYPRE_Solver, HYPRE_Real);
    HYPRE_Int (*setMaxIter)(HYPRE_Solver, HYPRE_Int);
    HYPRE_Int (*setPrecond)(HYPRE_Solver, HYPRE_PtrToParSolverFcn, HYPRE_PtrToParSolverFcn, HYPRE_Solver);
    HYPRE_PtrToParSolverFcn setup;
    HYPRE_PtrToParSolverFcn solve;
    HYPRE_Int (*numIterations)(HYPRE_Solver, HYPRE_Int*);
    /// The solver's own options beyond the common ones (GMRES restart, PCG norm).
    void (*configure)(HYPRE_Solver, const LinearSolverSettings&);
};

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

// Destructors must not throw: a failed destroy is reported through the same check, then logged.
void checkQuietly(int code, std::string_view call) {
    try {
        checkHypre(code, call);
    } catch (const RuntimeError& e) {
        Log::warning(e.what());
    }
}

// A solver that outlives the MpiSession (a static, say) cannot free its hypre objects any more: MPI
// would abort the process. They are left to the operating system instead.
bool canFree() {
    int finalised = 0;
    return MPI_Finalized(&finalised) == MPI_SUCCESS && !finalised;
}

// ---------------------------------------------------------------------------------------------
// Owning handles of hypre objects.

double* localData(HYPRE_ParVector v) {
    return hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(v)));
}

class Matrix {
public:
    Matrix(MPI_Comm comm, HYPRE_BigInt first, HYPRE_BigInt last) {
        checkHypre(HYPRE_IJMatrixCreate(comm, first, last, first, last, &ij_), "HYPRE_IJMatrixCreate");
        checkHypre(HYPRE_IJMatrixSetObjectType(ij_, HYPRE_PARCSR), "HYPRE_IJMatrixSetObjectType");
    }
    ~Matrix() {
        if (canFree()) checkQuietly(HYPRE_IJMatrixDestroy(ij_), "HYPRE_IJMatrixDestroy");
    }
    Matrix(const Matrix&) = delete;
    Matrix& operator=(const Matrix&) = delete;

    HYPRE_IJMatrix ij() const { return ij_; }
    HYPRE_ParCSRMatrix parcsr() const { return par_; }
    void fetch() {
        void* object = nullptr;
        checkHypre(HYPRE_IJMatrixGetObject(ij_, &object), "HYPRE_IJMatrixGetObject");
        par_ = static_cast<HYPRE_ParCSRMatrix>(object);
    }

private:
    HYPRE_IJMatrix ij_ = nullptr;
    HYPRE_ParCSRMatrix par_ = nullptr;
};

class Vector {
public:
    Vector(MPI_Comm comm, HYPRE_BigInt first, HYPRE_BigInt last) {
        checkHypre(HYPRE_IJVectorCreate(comm, first, last, &ij_), "HYPRE_IJVectorCreate");
        checkHypre(HYPRE_IJVectorSetObjectType(ij_, HYPRE_PARCSR), "HYPRE_IJVectorSetObjectType");
        checkHypre(HYPRE_IJVectorInitialize(ij_), "HYPRE_IJVectorInitialize");
        checkHypre(HYPRE_IJVectorAssemble(ij_), "HYPRE_IJVectorAssemble");
        void* object = nullptr;
        checkHypre(HYPRE_IJVectorGetObject(ij_, &object), "HYPRE_IJVectorGetObject");
        par_ = static_cast<HYPRE_ParVector>(object);
    }
    ~Vector() {
        if (canFree()) checkQuietly(HYPRE_IJVectorDestroy(ij_), "HYPRE_IJVectorDestroy");
    }
    Vector(const Vector&) = delete;
    Vector& operator=(const Vector&) = delete;

    HYPRE_ParVector par() const { return par_; }
    /// This rank's entries, written directly: the IJ interface would copy them through index lists.
    double* data() const { return localData(par_); }

private:
    HYPRE_IJVector ij_ = nullptr;
    HYPRE_ParVector par_ = nullptr;
};

// The current matrix's rows that a re-used hierarchy has no row for (points new since it was built), with
// their couplings to this rank's other rows, for the preconditioner to solve each of them for itself.
struct NewRows {
    std::vector<LocalIndex> rows; // current row indices
    std::vector<double> inverseDiagonal;
    std::vector<LocalIndex> offsets{0}; // per new row: its off-diagonal entries in this rank's columns
    std::vector<LocalIndex> columns;
    std::vector<double> values;
    // ... and in other ranks' columns (indices into the current matrix's off-diagonal columns), whose corrections
    // arrive through the current matrix's communication package when exchange is set (on every rank alike).
    std::vector<LocalIndex> otherOffsets{0};
    std::vector<LocalIndex> otherColumns;
    std::vector<double> otherValues;
    bool exchange = false;
    mutable std::vector<double> sent, received; // scratch of the exchange
};

// The AMG preconditioner: one V-cycle of the hierarchy, its finest level smoothed with the current
// matrix's values (`matrix`) and its coarse levels those of the matrix it was built from. With a re-used
// (stale) hierarchy this is a fixed, consistent preconditioner for the new matrix. The smoother must read
// its weights from the matrix it is applied with (the hybrid Gauss-Seidel ones, jacobi): the l1 variant keeps
// the setup matrix's row norms, which diverges once the values change much (a scaled matrix), and is
// refused with reuseSetup > 1. (Why not the setup matrix's own values: mapOntoHierarchy.)
// When the current rows are another set than the hierarchy's (referenceRowOf set), the residual goes
// through the row map: z = Pᵀ AMG(Â) P r on the rows the hierarchy knows, Â the current matrix in the
// hierarchy's rows (mapOntoHierarchy). A new row i then gets the value
// its own equation asks given its neighbours' corrections, z_i = (r_i − Σ_j a_ij z_j) / a_ii (a forward and
// a backward Gauss-Seidel sweep over the new rows only, for clusters of new points). Plain Jacobi there,
// z_i = r_i / a_ii, leaves a hole in the smooth part of the correction at every new point: one outlier of
// the preconditioned spectrum per point, and GMRES needed 232 iterations instead of 8 with 0.5 % of the
// rows new (benchmarkAmgReuse, 2e4 points) and failed from 1 %.
struct AmgPreconditioner {
    HYPRE_Solver amg = nullptr;
    HYPRE_ParCSRMatrix matrix = nullptr;
    // The row map (nullptr: the current rows are the hierarchy's): for each current row the hierarchy's
    // row or RowMap::none, the new rows' equations, and two vectors on the hierarchy's rows for the moved
    // residual and correction.
    const LocalIndex* referenceRowOf = nullptr;
    const NewRows* newRows = nullptr;
    LocalIndex rows = 0, hierarchyRows = 0;
    HYPRE_ParVector hierarchyResidual = nullptr, hierarchyCorrection = nullptr;
};

// The current correction z at the other ranks' rows this rank's rows couple to (the current matrix's off-diagonal
// columns), through its communication package: a matrix-vector product's exchange (collective).
void receiveOtherRanksValues(HYPRE_ParCSRMatrix current, const double* z, const NewRows& n) {
    auto* A = reinterpret_cast<hypre_ParCSRMatrix*>(current);
    if (!hypre_ParCSRMatrixCommPkg(A)) checkHypre(hypre_MatvecCommPkgCreate(A), "hypre_MatvecCommPkgCreate");
    hypre_ParCSRCommPkg* pkg = hypre_ParCSRMatrixCommPkg(A);
    const HYPRE_Int sends = hypre_ParCSRCommPkgNumSends(pkg);
    const HYPRE_Int count = hypre_ParCSRCommPkgSendMapStart(pkg, sends);
    n.sent.resize(static_cast<std::size_t>(count));
    for (HYPRE_Int k = 0; k < count; ++k) n.sent[static_cast<std::size_t>(k)] = z[hypre_ParCSRCommPkgSendMapElmt(pkg, k)];
    n.received.resize(static_cast<std::size_t>(hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(A))));
    hypre_ParCSRCommHandle* handle = hypre_ParCSRCommHandleCreate(1, pkg, n.sent.data(), n.received.data());
    hypre_ParCSRCommHandleDestroy(handle);
}

HYPRE_Int applyAmg(HYPRE_Solver data, HYPRE_ParCSRMatrix current, HYPRE_ParVector b, HYPRE_ParVector x) {
    const auto* p = reinterpret_cast<const AmgPreconditioner*>(data);
    if (!p->referenceRowOf) return HYPRE_BoomerAMGSolve(p->amg, p->matrix, b, x);
    // Every rank maps its own rows; a new row's equation takes its neighbours' corrections on other ranks too
    // (exchange: a row that came from another rank, whose neighbours across the cut are that rank's).
    const double* r = localData(b);
    double* z = localData(x);
    double* moved = localData(p->hierarchyResidual);
    std::fill(moved, moved + p->hierarchyRows, 0.0); // the hierarchy's rows without a current one stay 0
    double* start = localData(p->hierarchyCorrection);
    std::fill(start, start + p->hierarchyRows, 0.0); // the V-cycle's initial guess
    for (LocalIndex i = 0; i < p->rows; ++i)
        if (const LocalIndex j = p->referenceRowOf[i]; j != RowMap::none) moved[j] = r[i];
    const HYPRE_Int code = HYPRE_BoomerAMGSolve(p->amg, p->matrix, p->hierarchyResidual, p->hierarchyCorrection);
    const double* correction = localData(p->hierarchyCorrection);
    for (LocalIndex i = 0; i < p->rows; ++i) {
        const LocalIndex j = p->referenceRowOf[i];
        z[i] = j != RowMap::none ? correction[j] : 0.0;
    }
    const NewRows& n = *p->newRows;
    if (n.exchange) receiveOtherRanksValues(current, z, n);
    const auto solveRow = [&](std::size_t k) {
        double sum = r[n.rows[k]];
        for (auto e = static_cast<std::size_t>(n.offsets[k]); e < static_cast<std::size_t>(n.offsets[k + 1]); ++e)
            sum -= n.values[e] * z[n.columns[e]];
        if (n.exchange)
            for (auto e = static_cast<std::size_t>(n.otherOffsets[k]); e < static_cast<std::size_t>(n.otherOffsets[k + 1]); ++e)
                sum -= n.otherValues[e] * n.received[static_cast<std::size_t>(n.otherColumns[e])];
        z[n.rows[k]] = sum * n.inverseDiagonal[k];
    };
    for (std::size_t k = 0; k < n.rows.size(); ++k)
        solveRow(k);
    for (std::size_t k = n.rows.size(); k-- > 0;)
        solveRow(k);
    return code;
}

double norm(const Vector& v) {
    HYPRE_Real product = 0;
    checkHypre(HYPRE_ParVectorInnerProd(v.par(), v.par(), &product), "HYPRE_ParVectorInnerProd");
    return std::sqrt(product);
}

} // namespace


// ---------------------------------------------------------------------------------------------
// The hypre side

struct LinearSolver::Hypre {
    MPI_Comm comm = MPI_COMM_NULL;
    // The row partition the vectors and the Krylov solver were made for.
    GlobalIndex globalRows = -1, firstRow = -1;
    LocalIndex rows = -1;
    std::unique_ptr<Vector> b, x, r;
    std::shared_ptr<Matrix> matrix;
    // The matrix the AMG hierarchy was built from, kept alive while the hierarchy is: hypre's finest level
    // points at it between solves (each application hands it the matrix to smooth, applyAmg).
    std::shared_ptr<Matrix> amgMatrix;
    // A re-used hierarchy's finest level when the current rows are another set: the current matrix's rows
    // renumbered as the hierarchy's (mapOntoHierarchy), written straight into hypre's arrays, which are
    // kept while the hierarchy is (mappedCapacity nonzeros).
    hypre_ParCSRMatrix* mappedMatrix = nullptr;
    std::size_t mappedCapacity = 0;
    std::vector<LocalIndex> currentRowOf;
    AmgPreconditioner preconditioner;
    // The hierarchy's rows: their partition, their keys (hierarchyKeyed: it was built from a keyed matrix)
    // matched against the current matrix's, the two vectors the mapped V-cycle works on, and the current
    // matrix's rows that are new to it.
    GlobalIndex hierarchyGlobalRows = -1, hierarchyFirstRow = -1;
    LocalIndex hierarchyRows = -1;
    bool hierarchyKeyed = false;
    RowMap rowMap;
    std::unique_ptr<Vector> hierarchyResidual, hierarchyCorrection;
    NewRows newRows;
    std::vector<LocalIndex> identityRows;
    HYPRE_Solver krylov = nullptr;
    HYPRE_Solver amg = nullptr;
    const KrylovFunctions* functions = nullptr;

    // The pattern of `matrix` and, for each of its nonzeros in CsrMatrix order, where hypre keeps it:
    // slot >= 0 in the diagonal block's data, ~slot in the off-diagonal block's.
    std::vector<LocalIndex> patternOffsets;
    std::vector<GlobalIndex> patternColumns;
    std::vector<HYPRE_Int> slot;
    // Assembly scratch, kept to avoid reallocating every time step.
    std::vector<HYPRE_Int> diagSizes, offdSizes, rowSizes, marker;
    std::vector<HYPRE_BigInt> rowIndices, columns;

    ~Hypre() {
        destroyKrylov();
        destroyAmg();
    }
    void destroyKrylov() {
        if (krylov && canFree()) checkQuietly(functions->destroy(krylov), std::string(functions->prefix) + "Destroy");
        krylov = nullptr;
    }
    void destroyAmg() {
        if (amg && canFree()) checkQuietly(HYPRE_BoomerAMGDestroy(amg), "HYPRE_BoomerAMGDestroy");
        amg = nullptr;
        amgMatrix.reset();
        if (mappedMatrix && canFree()) checkQuietly(hypre_ParCSRMatrixDestroy(mappedMatrix), "hypre_ParCSRMatrixDestroy");
        mappedMatrix = nullptr, mappedCapacity = 0;
        preconditioner = {};
        hierarchyKeyed = false;
    }

    bool samePartition(const CsrMatrix& A) const {
        return A.globalRows() == globalRows && A.firstRow() == firstRow && A.rows() == rows;
    }
    bool hierarchyPartitionIs(const CsrMatrix& A) const {
        return A.globalRows() == hierarchyGlobalRows && A.firstRow() == hierarchyFirstRow && A.rows() == hierarchyRows;
    }
    bool samePattern(const CsrMatrix& A) const {
        if (!matrix || !samePartition(A)) return false;
        const auto offsets = A.rowOffsets();
        const auto cols = A.columns();
        return offsets.size() == patternOffsets.size() && cols.size() == patternColumns.size() &&
               std::memcmp(offsets.data(), patternOffsets.data(), offsets.size_bytes()) == 0 &&
               std::memcmp(cols.data(), patternColumns.data(), cols.size_bytes()) == 0;
    }

    // The AMG hierarchy, if any, survives: with row keys it may precondition the new rows (applyAmg).
    void newPartition(const CsrMatrix& A) {
        destroyKrylov();
        matrix.reset();
        b.reset(), x.reset(), r.reset();
        const auto first = static_cast<HYPRE_BigInt>(A.firstRow());
        const auto last = static_cast<HYPRE_BigInt>(A.firstRow() + A.rows() - 1);
        b = std::make_unique<Vector>(comm, first, last);
        x = std::make_unique<Vector>(comm, first, last);
        r = std::make_unique<Vector>(comm, first, last);
        globalRows = A.globalRows(), firstRow = A.firstRow(), rows = A.rows();
    }

    void assemble(const CsrMatrix& A);
    void mapOntoHierarchy(const CsrMatrix& A, std::span<const LocalIndex> referenceRowOf);
    void mapOtherRanksColumns(const CsrMatrix& A, std::span<const LocalIndex> referenceRowOf);
    void setOffDiagonalBlock(std::size_t rows);
    // The current matrix's columns on other ranks (sorted) and their hierarchy rows (-1: new to it), from their
    // owners; the mapped matrix's couplings to other ranks' hierarchy rows, by row (offdRowOf) before setOffd.
    std::vector<GlobalIndex> otherColumns, otherColumnsInHierarchy;
    std::vector<LocalIndex> offdRowStart;
    std::vector<GlobalIndex> offdColumn;
    std::vector<double> offdValue;
    void mapSlots(const CsrMatrix& A);
    void updateValues(const CsrMatrix& A);
    void createAmg(const LinearSolverSettings& s);
    void setUpAmg(const CsrMatrix& A, std::optional<std::span<const RowKey>> rowKeys, const LinearSolverSettings& s);
    void precondition(const CsrMatrix& A, bool throughRowMap);
};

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

// Point the preconditioner at the current matrix's rows: straight through when they are the hierarchy's,
// else through the row map (which match() has filled for A), with A's inverse diagonal for its new rows.
// Either way the finest level is smoothed with the current matrix's values.
void LinearSolver::Hypre::precondition(const CsrMatrix& A, bool throughRowMap) {
    preconditioner = {amg, matrix->parcsr()};
    if (!throughRowMap) return;
    const auto n = static_cast<std::size_t>(A.rows());
    std::span<const LocalIndex> referenceRowOf = rowMap.referenceRowsOfCurrent();
    if (rowMap.identical()) { // the same rows on another partition
        identityRows.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            identityRows[i] = static_cast<LocalIndex>(i);
        referenceRowOf = identityRows;
    }
    // The new rows' equations, from A (which the caller may refill after setMatrix).
    const auto offsets = A.rowOffsets();
    const auto cols = A.columns();
    const auto values = A.values();
    const GlobalIndex first = A.firstRow(), end = A.firstRow() + A.rows();
    newRows.rows.clear(), newRows.inverseDiagonal.clear(), newRows.columns.clear(), newRows.values.clear();
    newRows.offsets.assign(1, 0);
    newRows.otherOffsets.assign(1, 0), newRows.otherColumns.clear(), newRows.otherValues.clear();
    const hypre_ParCSRMatrix* current = reinterpret_cast<const hypre_ParCSRMatrix*>(matrix->parcsr());
    const HYPRE_BigInt* otherColumn = hypre_ParCSRMatrixColMapOffd(current);
    const HYPRE_Int otherColumnCount = hypre_CSRMatrixNumCols(hypre_ParCSRMatrixOffd(current));
    for (std::size_t i = 0; i < n; ++i) {
        if (referenceRowOf[i] != RowMap::none) continue;
        double diagonal = 0;
        for (auto k = static_cast<std::size_t>(offsets[i]); k < static_cast<std::size_t>(offsets[i + 1]); ++k) {
            if (cols[k] == first + GlobalIndex(i)) {
                diagonal = values[k];
            } else if (values[k] == 0) {
                continue;
            } else if (cols[k] >= first && cols[k] < end) {
                newRows.columns.push_back(static_cast<LocalIndex>(cols[k] - first));
                newRows.values.push_back(values[k]);
            } else {
                const HYPRE_BigInt* at = std::lower_bound(otherColumn, otherColumn + otherColumnCount, static_cast<HYPRE_BigInt>(cols[k]));
                if (at == otherColumn + otherColumnCount || *at != cols[k]) continue;
                newRows.otherColumns.push_back(static_cast<LocalIndex>(at - otherColumn));
                newRows.otherValues.push_back(values[k]);
            }
        }
        newRows.rows.push_back(static_cast<LocalIndex>(i));
        newRows.inverseDiagonal.push_back(diagonal != 0 ? 1 / diagonal : 0.0);
        newRows.offsets.push_back(static_cast<LocalIndex>(newRows.columns.size()));
        newRows.otherOffsets.push_back(static_cast<LocalIndex>(newRows.otherColumns.size()));
    }
    int exchange = newRows.otherColumns.empty() ? 0 : 1;
    checkMpi(MPI_Allreduce(MPI_IN_PLACE, &exchange, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce");
    newRows.exchange = exchange != 0;
    mapOntoHierarchy(A, referenceRowOf);
    preconditioner.matrix = reinterpret_cast<HYPRE_ParCSRMatrix>(mappedMatrix);
    preconditioner.referenceRowOf = referenceRowOf.data();
    preconditioner.newRows = &newRows;
    preconditioner.rows = A.rows();
    preconditioner.hierarchyRows = hierarchyRows;
    preconditioner.hierarchyResidual = hierarchyResidual->par();
    preconditioner.hierarchyCorrection = hierarchyCorrection->par();
}

// The current matrix in the hierarchy's rows, for its finest level: row j is the current row with j's key,
// its couplings to rows the hierarchy has, renumbered (those to other ranks' rows through their owners' maps,
// mapOtherRanksColumns); a hierarchy row without a current one is decoupled (its residual is 0). Left out are
// the couplings to new rows (the preconditioner solves those rows after the V-cycle; a row that changed rank is
// new on its new rank). Leaving out the couplings to other ranks' rows too (each rank's block alone) took the
// decomposed dam break's hydrostatic solves from 10 GMRES iterations to 31. Adding
// the dropped couplings to the diagonal instead (keeping a Laplacian's row sums) was worse in the dam break:
// 15.0/10.1/12.4 iterations against 12.2/9.6/9.9. Its new rows are mostly free-surface points (p = 0 rows),
// whose correction is 0, which dropping honours and lumping turns into a Neumann condition.
// Smoothing the values the hierarchy was built from instead cost the dam break's re-used steps up to twice
// the iterations of a fresh one once points move 0.2 h per step (the peer case at 2e4 points to t = 0.3 s:
// 16.6/13.1/13.9 iterations per projection/hydrostatic/correction solve against 12.3/9.6/10.0 now).
void LinearSolver::Hypre::mapOntoHierarchy(const CsrMatrix& A, std::span<const LocalIndex> referenceRowOf) {
    const auto n = static_cast<std::size_t>(A.rows());
    const auto rows = static_cast<std::size_t>(hierarchyRows);
    const auto offsets = A.rowOffsets();
    const auto cols = A.columns();
    const auto values = A.values();
    const GlobalIndex first = A.firstRow(), end = A.firstRow() + A.rows();
    currentRowOf.assign(rows, RowMap::none);
    for (std::size_t i = 0; i < n; ++i)
        if (referenceRowOf[i] != RowMap::none) currentRowOf[static_cast<std::size_t>(referenceRowOf[i])] = LocalIndex(i);
    // A's nonzeros bound the mapped ones (plus one per decoupled row). An IJ assembly of a fresh matrix every
    // time cost 2-3 % of the 3D dam break at 9e4 points, much of it in page faults.
    const std::size_t bound = values.size() + rows;
    // Renewed on every rank together (its communication package, setOffDiagonalBlock, is made collectively): one
    // rank's outgrown capacity renews every rank's matrix. Decided by one rank alone (when the package was made
    // here), a decomposed dam break on 4 ranks waited for ever.
    int renew = !mappedMatrix || bound > mappedCapacity ? 1 : 0;
    checkMpi(MPI_Allreduce(MPI_IN_PLACE, &renew, 1, MPI_INT, MPI_MAX, comm), "MPI_Allreduce");
    if (renew) {
        if (mappedMatrix) checkHypre(hypre_ParCSRMatrixDestroy(mappedMatrix), "hypre_ParCSRMatrixDestroy");
        mappedCapacity = bound + bound / 8;
        HYPRE_BigInt starts[2] = {static_cast<HYPRE_BigInt>(hierarchyFirstRow),
                                  static_cast<HYPRE_BigInt>(hierarchyFirstRow + hierarchyRows)};
        mappedMatrix = hypre_ParCSRMatrixCreate(comm, static_cast<HYPRE_BigInt>(hierarchyGlobalRows),
                                                static_cast<HYPRE_BigInt>(hierarchyGlobalRows), starts, starts, 0,
                                                static_cast<HYPRE_Int>(mappedCapacity), 0);
        checkHypre(hypre_ParCSRMatrixInitialize(mappedMatrix), "hypre_ParCSRMatrixInitialize");
    }
    mapOtherRanksColumns(A, referenceRowOf);
    offdRowStart.assign(1, 0), offdColumn.clear(), offdValue.clear();
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(mappedMatrix);
    HYPRE_Int* rowStart = hypre_CSRMatrixI(diag);
    HYPRE_Int* column = hypre_CSRMatrixJ(diag);
    double* value = hypre_CSRMatrixData(diag);
    HYPRE_Int e = 0;
    for (std::size_t j = 0; j < rows; ++j) {
        rowStart[j] = e;
        // hypre keeps each row's diagonal first (its smoothers read it there).
        column[e] = static_cast<HYPRE_Int>(j), value[e] = 1.0;
        const LocalIndex i = currentRowOf[j];
        ++e;
        if (i == RowMap::none) {
            offdRowStart.push_back(static_cast<LocalIndex>(offdColumn.size()));
            continue;
        }
        for (auto k = static_cast<std::size_t>(offsets[i]); k < static_cast<std::size_t>(offsets[i + 1]); ++k) {
            if (cols[k] < first || cols[k] >= end) {
                const auto at = std::lower_bound(otherColumns.begin(), otherColumns.end(), cols[k]);
                const GlobalIndex m = otherColumnsInHierarchy[static_cast<std::size_t>(at - otherColumns.begin())];
                if (m >= 0) offdColumn.push_back(m), offdValue.push_back(values[k]);
                continue;
            }
            if (cols[k] == first + GlobalIndex(i)) {
                value[rowStart[j]] = values[k];
                continue;
            }
            const LocalIndex m = referenceRowOf[static_cast<std::size_t>(cols[k] - first)];
            if (m != RowMap::none) column[e] = m, value[e] = values[k], ++e;
        }
        offdRowStart.push_back(static_cast<LocalIndex>(offdColumn.size()));
    }
    rowStart[rows] = e;
    hypre_CSRMatrixNumNonzeros(diag) = e;
    setOffDiagonalBlock(rows);
    hypre_ParCSRMatrixNumNonzeros(mappedMatrix) = e + static_cast<HYPRE_Int>(offdColumn.size());
}

// For each column of A on another rank, the global hierarchy row of the same key: asked of the rank that owns it
// (it knows its rows' map), -1 for a row new to the hierarchy. Collective (every rank maps its matrix together).
void LinearSolver::Hypre::mapOtherRanksColumns(const CsrMatrix& A, std::span<const LocalIndex> referenceRowOf) {
    otherColumns.clear(), otherColumnsInHierarchy.clear();
    int ranks = 1;
    checkMpi(MPI_Comm_size(comm, &ranks), "MPI_Comm_size");
    if (ranks == 1) return;
    const GlobalIndex first = A.firstRow(), end = A.firstRow() + A.rows();
    for (const GlobalIndex c : A.columns())
        if (c < first || c >= end) otherColumns.push_back(c);
    std::sort(otherColumns.begin(), otherColumns.end());
    otherColumns.erase(std::unique(otherColumns.begin(), otherColumns.end()), otherColumns.end());
    std::vector<std::int64_t> starts(static_cast<std::size_t>(ranks) + 1);
    const std::int64_t mine = first;
    checkMpi(MPI_Allgather(&mine, 1, MPI_INT64_T, starts.data(), 1, MPI_INT64_T, comm), "MPI_Allgather");
    starts[static_cast<std::size_t>(ranks)] = A.globalRows();
    // The columns are sorted, so grouped by owner in rank order (a rank without rows owns none).
    std::vector<int> sendCounts(static_cast<std::size_t>(ranks), 0), receiveCounts(sendCounts.size());
    std::vector<std::int64_t> asks(otherColumns.size());
    std::size_t q = 0;
    for (std::size_t k = 0; k < otherColumns.size(); ++k) {
        while (otherColumns[k] >= starts[q + 1]) ++q;
        ++sendCounts[q];
        asks[k] = otherColumns[k] - starts[q];
    }
    checkMpi(MPI_Alltoall(sendCounts.data(), 1, MPI_INT, receiveCounts.data(), 1, MPI_INT, comm), "MPI_Alltoall");
    std::vector<int> sendAt(sendCounts.size(), 0), receiveAt(sendCounts.size(), 0);
    for (std::size_t r = 1; r < sendCounts.size(); ++r) {
        sendAt[r] = sendAt[r - 1] + sendCounts[r - 1];
        receiveAt[r] = receiveAt[r - 1] + receiveCounts[r - 1];
    }
    std::vector<std::int64_t> asked(static_cast<std::size_t>(receiveAt.back() + receiveCounts.back()));
    checkMpi(MPI_Alltoallv(asks.data(), sendCounts.data(), sendAt.data(), MPI_INT64_T, asked.data(),
                           receiveCounts.data(), receiveAt.data(), MPI_INT64_T, comm),
             "MPI_Alltoallv");
    for (std::int64_t& a : asked) {
        const LocalIndex j = a >= 0 && a < A.rows() ? referenceRowOf[static_cast<std::size_t>(a)] : RowMap::none;
        a = j == RowMap::none ? -1 : hierarchyFirstRow + j;
    }
    otherColumnsInHierarchy.resize(otherColumns.size());
    checkMpi(MPI_Alltoallv(asked.data(), receiveCounts.data(), receiveAt.data(), MPI_INT64_T,
                           otherColumnsInHierarchy.data(), sendCounts.data(), sendAt.data(), MPI_INT64_T, comm),
             "MPI_Alltoallv");
}

// The mapped matrix's block of couplings to other ranks' hierarchy rows (offdRowStart, offdColumn, offdValue) in
// hypre's form: columns numbered by the sorted global rows they couple to, and a new communication package for
// the smoother's exchanges (collective).
void LinearSolver::Hypre::setOffDiagonalBlock(std::size_t rows) {
    std::vector<GlobalIndex> columnMap = offdColumn;
    std::sort(columnMap.begin(), columnMap.end());
    columnMap.erase(std::unique(columnMap.begin(), columnMap.end()), columnMap.end());
    hypre_CSRMatrix* old = hypre_ParCSRMatrixOffd(mappedMatrix);
    if (old) hypre_CSRMatrixDestroy(old);
    hypre_CSRMatrix* offd = hypre_CSRMatrixCreate(static_cast<HYPRE_Int>(rows), static_cast<HYPRE_Int>(columnMap.size()),
                                                  static_cast<HYPRE_Int>(offdColumn.size()));
    // Where the diagonal block lives (hypre's default location; a ParCSR matrix's blocks must agree).
    checkHypre(hypre_CSRMatrixInitialize_v2(offd, 0, hypre_CSRMatrixMemoryLocation(hypre_ParCSRMatrixDiag(mappedMatrix))),
               "hypre_CSRMatrixInitialize");
    HYPRE_Int* rowStart = hypre_CSRMatrixI(offd);
    HYPRE_Int* column = hypre_CSRMatrixJ(offd);
    double* value = hypre_CSRMatrixData(offd);
    for (std::size_t j = 0; j <= rows; ++j) rowStart[j] = offdRowStart[j];
    for (std::size_t e = 0; e < offdColumn.size(); ++e) {
        column[e] = static_cast<HYPRE_Int>(std::lower_bound(columnMap.begin(), columnMap.end(), offdColumn[e]) - columnMap.begin());
        value[e] = offdValue[e];
    }
    hypre_ParCSRMatrixOffd(mappedMatrix) = offd;
    hypre_TFree(hypre_ParCSRMatrixColMapOffd(mappedMatrix), HYPRE_MEMORY_HOST);
    HYPRE_BigInt* map = hypre_CTAlloc(HYPRE_BigInt, columnMap.size(), HYPRE_MEMORY_HOST);
    for (std::size_t c = 0; c < columnMap.size(); ++c) map[c] = static_cast<HYPRE_BigInt>(columnMap[c]);
    hypre_ParCSRMatrixColMapOffd(mappedMatrix) = map;
    if (hypre_ParCSRMatrixCommPkg(mappedMatrix)) hypre_MatvecCommPkgDestroy(hypre_ParCSRMatrixCommPkg(mappedMatrix));
    hypre_ParCSRMatrixCommPkg(mappedMatrix) = nullptr;
    checkHypre(hypre_MatvecCommPkgCreate(mappedMatrix), "hypre_MatvecCommPkgCreate");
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
