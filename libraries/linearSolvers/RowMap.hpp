// SPDX-License-Identifier: GPL-3.0-or-later
// RowMap: which rows of a matrix are which rows of an earlier one, matched by stable row keys (the caller's
// names for the unknowns, e.g. a point's id and the kind of its row). LinearSolver uses it to precondition
// a matrix with the AMG hierarchy of an earlier matrix whose rows were another set of points.
//
// Usage (configures nothing; the keys come from the caller of LinearSolver::setMatrix(A, rowKeys)):
//     RowMap map;
//     map.setReference(hierarchyKeys);        // the earlier matrix's rows, in row order
//     map.match(currentKeys);                 // the current matrix's rows, in row order
//     LocalIndex j = map.referenceRow(i);     // current row i is reference row j, or RowMap::none
//     map.newRows(), map.vanishedRows()       // current rows without a reference row, and the reverse
//
// Notes: keys must be unique within each set (RuntimeError naming the repeated key and its rows);
// setReference sorts a copy once (O(n log n)), match looks every key up (O(n log n)) unless the keys are
// the reference's in the same order, which it checks first (O(n), identical() then holds). One rank's
// rows only: on several ranks each maps its own, and a point that moved to another rank counts as new on
// the one and vanished on the other.
#pragma once

#include "linearSolvers/CsrMatrix.hpp"

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace conflux {

/// The stable key of a matrix row: two rows with the same key are the same unknown with the same kind of row.
using RowKey = std::uint64_t;

class RowMap {
public:
    static constexpr LocalIndex none = -1;

    /// The rows of the earlier matrix; forgets the last match.
    void setReference(std::span<const RowKey> keys);
    /// Match the current rows against the reference.
    void match(std::span<const RowKey> keys);

    LocalIndex referenceRows() const { return static_cast<LocalIndex>(referenceKeys_.size()); }
    LocalIndex rows() const { return rows_; }
    /// The reference row of current row i, or none (a row new since the reference).
    LocalIndex referenceRow(LocalIndex i) const {
        return identical_ ? i : referenceRowOf_[static_cast<std::size_t>(i)];
    }
    /// Every current row's reference row (empty when identical()).
    std::span<const LocalIndex> referenceRowsOfCurrent() const { return referenceRowOf_; }
    /// The current keys are the reference keys in the same order.
    bool identical() const { return identical_; }
    LocalIndex newRows() const { return newRows_; }
    /// Reference rows that no current row matched.
    LocalIndex vanishedRows() const { return vanishedRows_; }

private:
    std::vector<RowKey> referenceKeys_;                          // in row order
    std::vector<std::pair<RowKey, LocalIndex>> sortedReference_; // by key, for the look-up
    std::vector<LocalIndex> referenceRowOf_;
    std::vector<char> referenceMatched_; // scratch of match()
    LocalIndex rows_ = 0, newRows_ = 0, vanishedRows_ = 0;
    bool identical_ = false;
};

} // namespace conflux
