// SPDX-License-Identifier: GPL-3.0-or-later
// LinearSolver's hypre side, private to libraries/linearSolvers (the one library that sees hypre): the Krylov
// solvers' hypre functions, owning handles of hypre objects, the AMG preconditioner with its row map, and
// LinearSolver::Hypre, what lives between setMatrix calls. LinearSolver.cpp assembles, sets up and solves;
// LinearSolverMappedHierarchy.cpp lets a re-used hierarchy serve a matrix whose rows are another set (the row
// map's V-cycle, the current matrix in the hierarchy's rows with its couplings to other ranks).
#pragma once

#include "linearSolvers/LinearSolver.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "linearSolvers/CallCheck.hpp"

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace conflux::hypreDetail {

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

// Destructors must not throw: a failed destroy is reported through the same check, then logged.
inline void checkQuietly(int code, std::string_view call) {
    try {
        checkHypre(code, call);
    } catch (const RuntimeError& e) {
        Log::warning(e.what());
    }
}

// A solver that outlives the MpiSession (a static, say) cannot free its hypre objects any more: MPI
// would abort the process. They are left to the operating system instead.
inline bool canFree() {
    int finalised = 0;
    return MPI_Finalized(&finalised) == MPI_SUCCESS && !finalised;
}

// ---------------------------------------------------------------------------------------------
// Owning handles of hypre objects.

inline double* localData(HYPRE_ParVector v) {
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

/// The preconditioner hypre's Krylov solvers call (data: an AmgPreconditioner): one V-cycle, through the row map
/// when the current rows are another set than the hierarchy's (LinearSolverMappedHierarchy.cpp).
HYPRE_Int applyAmg(HYPRE_Solver data, HYPRE_ParCSRMatrix current, HYPRE_ParVector b, HYPRE_ParVector x);

} // namespace conflux::hypreDetail

namespace conflux {

using hypreDetail::AmgPreconditioner;
using hypreDetail::applyAmg;
using hypreDetail::canFree;
using hypreDetail::checkQuietly;
using hypreDetail::KrylovFunctions;
using hypreDetail::localData;
using hypreDetail::Matrix;
using hypreDetail::NewRows;
using hypreDetail::Vector;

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

} // namespace conflux
