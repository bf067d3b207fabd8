// SPDX-License-Identifier: GPL-3.0-or-later
// DistributedRows: a linear system of the points that have a row, assembled on a rank's own and halo points
// by the serial code, cut down to the rank's own rows with global column numbers for hypre.
//
// Usage (pointOfRow[k]: the local point of local row k, as ActiveSystem's toFull):
//     const DistributedRows rows = numberRows(halo, pointOfRow, world);    // collective
//     CsrMatrix A = rows.ownedRows(localMatrix);       // local rows of own points, columns renumbered
//     std::vector<double> b = rows.ownedEntries(localRhs), x = rows.ownedEntries(localGuess);
//     solver.setMatrix(A); solver.solve(b, x);
//     rows.scatter(x, localSolution);  halo.update(...)                  // own entries back; halo from owners
//
// Notes: the global rows are every rank's own points with a row, rank by rank, each rank's in its local row
// order; a halo point's number comes from its owner (-1 where the owner gives it no row). The rows of halo
// points are dropped (their owners assemble them); a column of a point without a global row is a RuntimeError
// (a stencil that reached beyond the halo, or a point the ranks disagree on: the halo is too narrow).
#pragma once

#include "linearSolvers/CsrMatrix.hpp"
#include "parallel/Halo.hpp"

#include <vector>

namespace conflux {

class DistributedRows {
public:
    GlobalIndex globalRows() const { return globalRows_; }
    GlobalIndex firstRow() const { return firstRow_; }
    /// The rank's own rows.
    LocalIndex rows() const { return static_cast<LocalIndex>(ownedLocalRows_.size()); }
    /// The global row of local row k (own or halo point), or -1 for the rows of halo points the owner has none of.
    GlobalIndex globalRowOf(std::size_t k) const { return globalOfLocalRow_[k]; }

    /// The rows of own points of a matrix assembled over all local rows (columns: local row numbers).
    CsrMatrix ownedRows(const CsrMatrix& local) const;
    /// The entries of own rows of a vector over all local rows.
    std::vector<double> ownedEntries(const std::vector<double>& local) const;
    /// Own rows' values (rows() long) into a vector over all local rows (halo rows untouched).
    void scatter(const std::vector<double>& owned, std::vector<double>& local) const;

    template <int D>
    friend DistributedRows numberRows(const Halo<D>& halo, const std::vector<std::size_t>& pointOfRow,
                                      const Communicator& comm);

private:
    GlobalIndex globalRows_ = 0, firstRow_ = 0;
    std::vector<std::size_t> ownedLocalRows_;  ///< the local rows of own points, in order
    std::vector<GlobalIndex> globalOfLocalRow_; ///< per local row
};

/// Number the rows of the points pointOfRow (increasing local point indices; own points are those below
/// halo.owned()) across the ranks (collective).
template <int D>
DistributedRows numberRows(const Halo<D>& halo, const std::vector<std::size_t>& pointOfRow, const Communicator& comm);

extern template DistributedRows numberRows<2>(const Halo<2>&, const std::vector<std::size_t>&, const Communicator&);
extern template DistributedRows numberRows<3>(const Halo<3>&, const std::vector<std::size_t>&, const Communicator&);

} // namespace conflux
