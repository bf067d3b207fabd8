// SPDX-License-Identifier: GPL-3.0-or-later
// DistributedRows: own rows numbered rank by rank, halo rows numbered by their owners.
#include "parallel/DistributedRows.hpp"

#include "core/Error.hpp"

namespace conflux {

template <int D>
DistributedRows numberRows(const Halo<D>& halo, const std::vector<std::size_t>& pointOfRow, const Communicator& comm) {
    DistributedRows rows;
    const std::size_t points = halo.owned() + halo.size();
    for (std::size_t k = 0; k < pointOfRow.size(); ++k)
        if (pointOfRow[k] < halo.owned()) rows.ownedLocalRows_.push_back(k);
    const auto own = static_cast<std::int64_t>(rows.ownedLocalRows_.size());
    rows.firstRow_ = comm.exclusiveSum(own);
    rows.globalRows_ = comm.sum(own);
    // Per point: its global row, -1 without one; the owners' numbers reach the halo.
    std::vector<std::int64_t> rowOfPoint(points, -1);
    for (std::size_t r = 0; r < rows.ownedLocalRows_.size(); ++r)
        rowOfPoint[pointOfRow[rows.ownedLocalRows_[r]]] = rows.firstRow_ + static_cast<std::int64_t>(r);
    halo.update(rowOfPoint);
    rows.globalOfLocalRow_.resize(pointOfRow.size());
    for (std::size_t k = 0; k < pointOfRow.size(); ++k) {
        if (pointOfRow[k] >= points) throw RuntimeError("numberRows: a row's point beyond the own and halo points");
        rows.globalOfLocalRow_[k] = rowOfPoint[pointOfRow[k]];
    }
    return rows;
}

CsrMatrix DistributedRows::ownedRows(const CsrMatrix& local) const {
    if (static_cast<std::size_t>(local.rows()) != globalOfLocalRow_.size())
        throw RuntimeError("DistributedRows::ownedRows: the matrix has another number of rows than were numbered");
    CsrMatrix A(globalRows_, firstRow_, rows());
    std::vector<LocalIndex> sizes(ownedLocalRows_.size());
    for (std::size_t r = 0; r < ownedLocalRows_.size(); ++r)
        sizes[r] = static_cast<LocalIndex>(local.row(static_cast<LocalIndex>(ownedLocalRows_[r])).columns.size());
    A.setRowSizes(sizes);
    for (std::size_t r = 0; r < ownedLocalRows_.size(); ++r) {
        const CsrMatrix::ConstRow from = local.row(static_cast<LocalIndex>(ownedLocalRows_[r]));
        const CsrMatrix::Row to = A.row(static_cast<LocalIndex>(r));
        for (std::size_t j = 0; j < from.columns.size(); ++j) {
            const GlobalIndex g = globalOfLocalRow_.at(static_cast<std::size_t>(from.columns[j]));
            if (g < 0)
                throw RuntimeError("a row of an own point reaches a point without a row on any rank (local row " +
                                   std::to_string(from.columns[j]) + "): the halo is narrower than the stencils' support");
            to.columns[j] = g;
            to.values[j] = from.values[j];
        }
    }
    return A;
}

std::vector<double> DistributedRows::ownedEntries(const std::vector<double>& local) const {
    std::vector<double> own(ownedLocalRows_.size());
    for (std::size_t r = 0; r < ownedLocalRows_.size(); ++r) own[r] = local.at(ownedLocalRows_[r]);
    return own;
}

void DistributedRows::scatter(const std::vector<double>& owned, std::vector<double>& local) const {
    if (owned.size() != ownedLocalRows_.size()) throw RuntimeError("DistributedRows::scatter: not one value per own row");
    for (std::size_t r = 0; r < ownedLocalRows_.size(); ++r) local.at(ownedLocalRows_[r]) = owned[r];
}

template DistributedRows numberRows<2>(const Halo<2>&, const std::vector<std::size_t>&, const Communicator&);
template DistributedRows numberRows<3>(const Halo<3>&, const std::vector<std::size_t>&, const Communicator&);

} // namespace conflux
