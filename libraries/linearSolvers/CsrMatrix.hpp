// SPDX-License-Identifier: GPL-3.0-or-later
// CsrMatrix: the rows of a sparse matrix that this rank owns, in plain compressed-sparse-row form with
// global column indices. The GFDM operators fill it directly from their stencils (row i = Σ_j c_ij φ_j);
// LinearSolver (hypre) and DirectSolver (Eigen) read it.
//
// Usage (configures nothing; a linear system is set up in code):
//     CsrMatrix A(globalRows, firstRow, rows);          // this rank owns rows [firstRow, firstRow + rows)
//     A.setRowSizes(sizes);                             // every row's length at once (e.g. stencil sizes)
//     for (LocalIndex i = 0; i < A.rows(); ++i) {       // rows in any order, also from several threads
//         CsrMatrix::Row r = A.row(i);
//         for (int k = 0; k < sizes[i]; ++k) { r.columns[k] = globalIndexOf(neighbour[k]); r.values[k] = c[k]; }
//     }
//   or, when row lengths are only known row by row:
//     A.clear(); A.reserve(rows * 20);
//     CsrMatrix::Row r = A.appendRow(5); ...            // rows in order: local row 0, 1, 2, ...
//
// Notes: columns are global indices (GlobalIndex, 64-bit) into the whole distributed vector, rows are
// numbered locally from 0 (local row i is global row firstRow + i). Every row must contain its diagonal
// entry and no column twice (the solvers rely on both; validate() checks them). clear() and
// setRowSizes() keep the allocated capacity, so refilling a matrix of similar size every time step does
// not allocate. Local sizes are limited to 2^31 - 1 rows and nonzeros per rank (hypre's own limit).
#pragma once

#include <Eigen/SparseCore>

#include <cstdint>
#include <span>
#include <vector>

namespace conflux {

using GlobalIndex = std::int64_t; ///< a row or column of the whole (all ranks) matrix or vector
using LocalIndex = std::int32_t;  ///< a row or nonzero of this rank's part

class CsrMatrix {
public:
    /// One row being filled: `columns` and `values` have the row's length.
    struct Row {
        std::span<GlobalIndex> columns;
        std::span<double> values;
    };
    struct ConstRow {
        std::span<const GlobalIndex> columns;
        std::span<const double> values;
    };

    CsrMatrix() = default;
    /// A serial n x n matrix: all rows on this rank.
    explicit CsrMatrix(GlobalIndex n);
    /// This rank's rows [firstRow, firstRow + rows) of a square globalRows x globalRows matrix.
    CsrMatrix(GlobalIndex globalRows, GlobalIndex firstRow, LocalIndex rows);

    /// Start again as a serial n x n matrix (or this rank's rows [firstRow, firstRow + rows)) with no row
    /// filled, keeping the storage: a system assembled afresh every time step then reuses its memory.
    void reset(GlobalIndex n);
    void reset(GlobalIndex globalRows, GlobalIndex firstRow, LocalIndex rows);

    GlobalIndex globalRows() const { return globalRows_; }
    GlobalIndex firstRow() const { return firstRow_; }
    LocalIndex rows() const { return rows_; }
    /// Rows filled so far (appendRow), or rows() after setRowSizes.
    LocalIndex filledRows() const { return filled_; }
    bool complete() const { return filled_ == rows_; }
    /// Whether the matrix holds every row (a serial matrix, or one rank).
    bool isSerial() const { return firstRow_ == 0 && rows_ == globalRows_; }
    LocalIndex nonzeros() const { return rowOffsets_[static_cast<std::size_t>(filled_)]; }

    /// Give every row its length at once (sizes.size() == rows()); contents are then filled through
    /// row(i) in any order. Keeps capacity; the previous contents are lost.
    void setRowSizes(std::span<const LocalIndex> sizes);
    Row row(LocalIndex i);
    ConstRow row(LocalIndex i) const;

    /// Forget all rows but keep the capacity, ready for appendRow.
    void clear();
    /// Capacity for this many nonzeros in total.
    void reserve(std::size_t nonzeros);
    /// Append the next local row with `size` entries, to be filled through the returned spans.
    Row appendRow(LocalIndex size);
    /// Append the next local row as a copy (columns.size() == values.size()).
    void appendRow(std::span<const GlobalIndex> columns, std::span<const double> values);

    /// rowOffsets()[i] .. rowOffsets()[i + 1] index row i's entries in columns() and values().
    std::span<const LocalIndex> rowOffsets() const { return {rowOffsets_.data(), static_cast<std::size_t>(filled_) + 1}; }
    std::span<const GlobalIndex> columns() const { return {columns_.data(), static_cast<std::size_t>(nonzeros())}; }
    std::span<const double> values() const { return {values_.data(), static_cast<std::size_t>(nonzeros())}; }
    std::span<double> values() { return {values_.data(), static_cast<std::size_t>(nonzeros())}; }

    /// Throws RuntimeError naming the first defect: an unfilled row, a column outside [0, globalRows),
    /// a column repeated within a row, or a row without its diagonal entry. O(nonzeros · row length).
    void validate() const;

    /// y = A x for this rank's rows, with x indexed by global column (the whole vector; for serial
    /// use and tests). y.size() == rows().
    void multiply(std::span<const double> x, std::span<double> y) const;
    /// The whole matrix as an Eigen sparse matrix (serial only: RuntimeError unless isSerial()).
    Eigen::SparseMatrix<double, Eigen::RowMajor> toEigen() const;

private:
    GlobalIndex globalRows_ = 0;
    GlobalIndex firstRow_ = 0;
    LocalIndex rows_ = 0;
    LocalIndex filled_ = 0;
    std::vector<LocalIndex> rowOffsets_{0};
    std::vector<GlobalIndex> columns_;
    std::vector<double> values_;
};

} // namespace conflux
