// SPDX-License-Identifier: GPL-3.0-or-later
#include "linearSolvers/CsrMatrix.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace conflux {

namespace {

constexpr GlobalIndex maxLocal = std::numeric_limits<LocalIndex>::max();

std::string rowName(const CsrMatrix& A, LocalIndex i) {
    return "row " + std::to_string(A.firstRow() + i) + " (local " + std::to_string(i) + ")";
}

} // namespace

CsrMatrix::CsrMatrix(GlobalIndex n) { reset(n); }

CsrMatrix::CsrMatrix(GlobalIndex globalRows, GlobalIndex firstRow, LocalIndex rows) {
    reset(globalRows, firstRow, rows);
}

void CsrMatrix::reset(GlobalIndex n) {
    if (n > maxLocal) throw RuntimeError("CsrMatrix: " + std::to_string(n) + " rows exceed 2^31 - 1 on one rank");
    reset(n, 0, static_cast<LocalIndex>(n));
}

void CsrMatrix::reset(GlobalIndex globalRows, GlobalIndex firstRow, LocalIndex rows) {
    if (globalRows < 0 || firstRow < 0 || rows < 0 || firstRow + rows > globalRows)
        throw RuntimeError("CsrMatrix: local rows [" + std::to_string(firstRow) + ", " + std::to_string(firstRow + rows) +
                           ") do not fit in " + std::to_string(globalRows) + " global rows");
    globalRows_ = globalRows, firstRow_ = firstRow, rows_ = rows;
    filled_ = 0;
    rowOffsets_.resize(1);
    rowOffsets_.reserve(static_cast<std::size_t>(rows) + 1);
}

void CsrMatrix::setRowSizes(std::span<const LocalIndex> sizes) {
    if (sizes.size() != static_cast<std::size_t>(rows_))
        throw RuntimeError("CsrMatrix::setRowSizes: " + std::to_string(sizes.size()) + " sizes for " +
                           std::to_string(rows_) + " rows");
    rowOffsets_.resize(static_cast<std::size_t>(rows_) + 1);
    GlobalIndex offset = 0;
    rowOffsets_[0] = 0;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        if (sizes[i] < 0) throw RuntimeError("CsrMatrix::setRowSizes: negative size of " + rowName(*this, LocalIndex(i)));
        offset += sizes[i];
        if (offset > maxLocal) throw RuntimeError("CsrMatrix: more than 2^31 - 1 nonzeros on one rank");
        rowOffsets_[i + 1] = static_cast<LocalIndex>(offset);
    }
    // Grow only: resizing within the old size does not touch memory, so refills are allocation-free.
    if (columns_.size() < static_cast<std::size_t>(offset)) {
        columns_.resize(static_cast<std::size_t>(offset));
        values_.resize(static_cast<std::size_t>(offset));
    }
    filled_ = rows_;
}

CsrMatrix::Row CsrMatrix::row(LocalIndex i) {
    CONFLUX_ASSERT(i >= 0 && i < filled_);
    const auto b = static_cast<std::size_t>(rowOffsets_[static_cast<std::size_t>(i)]);
    const auto n = static_cast<std::size_t>(rowOffsets_[static_cast<std::size_t>(i) + 1]) - b;
    return {{columns_.data() + b, n}, {values_.data() + b, n}};
}

CsrMatrix::ConstRow CsrMatrix::row(LocalIndex i) const {
    CONFLUX_ASSERT(i >= 0 && i < filled_);
    const auto b = static_cast<std::size_t>(rowOffsets_[static_cast<std::size_t>(i)]);
    const auto n = static_cast<std::size_t>(rowOffsets_[static_cast<std::size_t>(i) + 1]) - b;
    return {{columns_.data() + b, n}, {values_.data() + b, n}};
}

void CsrMatrix::clear() {
    rowOffsets_.resize(1);
    filled_ = 0;
}

void CsrMatrix::reserve(std::size_t nonzeros) {
    columns_.reserve(nonzeros);
    values_.reserve(nonzeros);
}

CsrMatrix::Row CsrMatrix::appendRow(LocalIndex size) {
    if (filled_ == rows_) throw RuntimeError("CsrMatrix::appendRow: all " + std::to_string(rows_) + " rows are filled");
    if (size < 0) throw RuntimeError("CsrMatrix::appendRow: negative size of " + rowName(*this, filled_));
    const GlobalIndex begin = nonzeros();
    const GlobalIndex end = begin + size;
    if (end > maxLocal) throw RuntimeError("CsrMatrix: more than 2^31 - 1 nonzeros on one rank");
    if (columns_.size() < static_cast<std::size_t>(end)) {
        // Geometric growth keeps appending amortised O(1) even without reserve().
        const std::size_t grown = std::max(static_cast<std::size_t>(end), 2 * columns_.size());
        columns_.resize(grown);
        values_.resize(grown);
    }
    rowOffsets_.push_back(static_cast<LocalIndex>(end));
    ++filled_;
    return row(filled_ - 1);
}

void CsrMatrix::appendRow(std::span<const GlobalIndex> columns, std::span<const double> values) {
    if (columns.size() != values.size())
        throw RuntimeError("CsrMatrix::appendRow: " + std::to_string(columns.size()) + " columns but " +
                           std::to_string(values.size()) + " values");
    const Row r = appendRow(static_cast<LocalIndex>(columns.size()));
    std::copy(columns.begin(), columns.end(), r.columns.begin());
    std::copy(values.begin(), values.end(), r.values.begin());
}

void CsrMatrix::validate() const {
    if (!complete())
        throw RuntimeError("CsrMatrix: " + std::to_string(filled_) + " of " + std::to_string(rows_) + " rows filled");
    for (LocalIndex i = 0; i < rows_; ++i) {
        const ConstRow r = row(i);
        bool diagonal = false;
        for (std::size_t k = 0; k < r.columns.size(); ++k) {
            const GlobalIndex c = r.columns[k];
            if (c < 0 || c >= globalRows_)
                throw RuntimeError("CsrMatrix: " + rowName(*this, i) + " has column " + std::to_string(c) +
                                   " outside [0, " + std::to_string(globalRows_) + ")");
            if (std::find(r.columns.begin(), r.columns.begin() + static_cast<std::ptrdiff_t>(k), c) !=
                r.columns.begin() + static_cast<std::ptrdiff_t>(k))
                throw RuntimeError("CsrMatrix: " + rowName(*this, i) + " has column " + std::to_string(c) + " twice");
            diagonal = diagonal || c == firstRow_ + i;
        }
        if (!diagonal) throw RuntimeError("CsrMatrix: " + rowName(*this, i) + " has no diagonal entry");
    }
}

void CsrMatrix::multiply(std::span<const double> x, std::span<double> y) const {
    if (x.size() != static_cast<std::size_t>(globalRows_) || y.size() != static_cast<std::size_t>(rows_))
        throw RuntimeError("CsrMatrix::multiply: x has " + std::to_string(x.size()) + " entries (expected " +
                           std::to_string(globalRows_) + "), y " + std::to_string(y.size()) + " (expected " +
                           std::to_string(rows_) + ")");
    if (!complete()) throw RuntimeError("CsrMatrix::multiply: the matrix is not completely filled");
    for (LocalIndex i = 0; i < rows_; ++i) {
        double sum = 0;
        for (LocalIndex k = rowOffsets_[static_cast<std::size_t>(i)]; k < rowOffsets_[static_cast<std::size_t>(i) + 1]; ++k)
            sum += values_[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(columns_[static_cast<std::size_t>(k)])];
        y[static_cast<std::size_t>(i)] = sum;
    }
}

Eigen::SparseMatrix<double, Eigen::RowMajor> CsrMatrix::toEigen() const {
    if (!isSerial())
        throw RuntimeError("CsrMatrix::toEigen: the matrix holds rows [" + std::to_string(firstRow_) + ", " +
                           std::to_string(firstRow_ + rows_) + ") of " + std::to_string(globalRows_) +
                           "; only a serial matrix converts");
    validate();
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<std::size_t>(nonzeros()));
    for (LocalIndex i = 0; i < rows_; ++i) {
        const ConstRow r = row(i);
        for (std::size_t k = 0; k < r.columns.size(); ++k)
            triplets.emplace_back(i, static_cast<int>(r.columns[k]), r.values[k]);
    }
    Eigen::SparseMatrix<double, Eigen::RowMajor> m(rows_, rows_);
    m.setFromTriplets(triplets.begin(), triplets.end());
    return m;
}

} // namespace conflux
