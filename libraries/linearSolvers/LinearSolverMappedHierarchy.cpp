// SPDX-License-Identifier: GPL-3.0-or-later
// LinearSolver's re-used AMG hierarchy for a matrix whose rows are another set than the hierarchy's (the row keys
// of LinearSolver::setMatrix): the preconditioner's V-cycle through the row map (applyAmg), the current matrix in
// the hierarchy's rows with its couplings to other ranks' rows (mapOntoHierarchy), the new rows' own equations.
// The state is LinearSolverHypre.hpp's LinearSolver::Hypre; when to re-use is LinearSolver.cpp's (load).
#include "linearSolvers/LinearSolverHypre.hpp"

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

namespace conflux {

namespace {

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

} // namespace

HYPRE_Int hypreDetail::applyAmg(HYPRE_Solver data, HYPRE_ParCSRMatrix current, HYPRE_ParVector b, HYPRE_ParVector x) {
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

} // namespace conflux
