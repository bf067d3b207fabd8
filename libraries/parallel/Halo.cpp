// SPDX-License-Identifier: GPL-3.0-or-later
// Halo: bounding boxes by allgather, points by alltoallv, updates along the same lists.
#include "parallel/Halo.hpp"

#include "core/Error.hpp"
#include "parallel/PointExchange.hpp"

#include <cstring>
#include <limits>

namespace conflux {

namespace {

// The squared distance from x to the box [lo, hi] (0 inside).
template <int D> double squaredDistance(const Vec<D>& x, const double* lo, const double* hi) {
    double s = 0;
    for (int d = 0; d < D; ++d) {
        const double gap = std::max({lo[d] - x[d], x[d] - hi[d], 0.0});
        s += gap * gap;
    }
    return s;
}

} // namespace

template <int D> Halo<D> Halo<D>::append(Cloud<D>& cloud, double width, const Communicator& comm) {
    if (!(width >= 0)) throw RuntimeError("Halo: the width must be >= 0");
    Halo<D> halo;
    halo.comm_ = comm;
    halo.owned_ = cloud.size();
    const int n = comm.size();

    // Each rank's box: lo (D), hi (D), and whether it has points at all.
    std::vector<double> box(2 * D + 1, 0.0);
    if (!cloud.empty()) {
        Vec<D> lo = cloud.positions()[0], hi = lo;
        for (const Vec<D>& x : cloud.positions()) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        for (int d = 0; d < D; ++d) {
            box[d] = lo[d];
            box[D + d] = hi[d];
        }
        box[2 * D] = 1;
    }
    const std::vector<std::vector<double>> boxes = gatherAll(box, comm);

    halo.sendTo_.assign(n, {});
    const double w2 = width * width;
    for (int r = 0; r < n; ++r) {
        if (r == comm.rank() || boxes[r][2 * D] == 0) continue;
        for (std::size_t i = 0; i < halo.owned_; ++i)
            if (squaredDistance<D>(cloud.positions()[i], &boxes[r][0], &boxes[r][D]) <= w2) halo.sendTo_[r].push_back(i);
    }
    // How many each rank sends here: the owners of the halo points, in arrival order (by rank).
    std::vector<std::vector<char>> counts(n);
    for (int r = 0; r < n; ++r) {
        const std::int64_t k = static_cast<std::int64_t>(halo.sendTo_[r].size());
        counts[r].resize(sizeof k);
        std::memcpy(counts[r].data(), &k, sizeof k);
    }
    const std::vector<std::vector<char>> arriving = exchangeBytes(counts, comm);
    receivePoints(cloud, halo.sendTo_, comm);
    halo.size_ = cloud.size() - halo.owned_;
    for (int r = 0; r < n; ++r) {
        std::int64_t k = 0;
        std::memcpy(&k, arriving[r].data(), sizeof k);
        halo.owners_.insert(halo.owners_.end(), static_cast<std::size_t>(k), r);
    }
    if (halo.owners_.size() != halo.size_) throw RuntimeError("Halo: the halo's points and their owners disagree");
    return halo;
}

template <int D> template <typename T> void Halo<D>::updateItems(std::vector<T>& values) const {
    if (values.size() < owned_ + size_) throw RuntimeError("Halo::update: an array shorter than owned + halo points");
    const int n = comm_.size();
    std::vector<std::vector<char>> packed(n);
    for (int r = 0; r < n; ++r) {
        packed[r].resize(sendTo_[r].size() * sizeof(T));
        char* p = packed[r].data();
        for (std::size_t i : sendTo_[r]) {
            std::memcpy(p, &values[i], sizeof(T));
            p += sizeof(T);
        }
    }
    const std::vector<std::vector<char>> arrived = exchangeBytes(packed, comm_);
    std::size_t k = owned_;
    for (int r = 0; r < n; ++r)
        for (std::size_t b = 0; b < arrived[r].size(); b += sizeof(T)) std::memcpy(&values[k++], &arrived[r][b], sizeof(T));
    if (k != owned_ + size_) throw RuntimeError("Halo::update: the owners sent another number of values");
}

template <int D> void Halo<D>::update(std::vector<double>& values) const { updateItems(values); }
template <int D> void Halo<D>::update(std::vector<std::int32_t>& values) const { updateItems(values); }
template <int D> void Halo<D>::update(std::vector<std::int64_t>& values) const { updateItems(values); }

template <int D> void Halo<D>::addToOwners(std::vector<double>& values) const {
    if (values.size() < owned_ + size_) throw RuntimeError("Halo::addToOwners: an array shorter than owned + halo points");
    const int n = comm_.size();
    // The halo points from rank r arrived as one block, in the order of r's list for this rank.
    std::vector<std::vector<char>> packed(n);
    std::size_t k = owned_;
    for (int r = 0; r < n; ++r) {
        std::size_t count = 0;
        while (k + count < owned_ + size_ && owners_[k + count - owned_] == r) ++count;
        packed[r].resize(count * sizeof(double));
        std::memcpy(packed[r].data(), &values[k], count * sizeof(double));
        for (std::size_t i = k; i < k + count; ++i) values[i] = 0;
        k += count;
    }
    const std::vector<std::vector<char>> arrived = exchangeBytes(packed, comm_);
    for (int r = 0; r < n; ++r) {
        if (arrived[r].size() != sendTo_[r].size() * sizeof(double))
            throw RuntimeError("Halo::addToOwners: rank " + std::to_string(r) + " sent another number of values");
        for (std::size_t j = 0; j < sendTo_[r].size(); ++j) {
            double v = 0;
            std::memcpy(&v, &arrived[r][j * sizeof(double)], sizeof v);
            values[sendTo_[r][j]] += v;
        }
    }
}

template <int D> void Halo<D>::update(std::vector<Vec<D>>& values) const {
    std::vector<double> scratch;
    if (values.size() < owned_ + size_) throw RuntimeError("Halo::update: an array shorter than owned + halo points");
    for (int d = 0; d < D; ++d) {
        scratch.resize(owned_ + size_);
        for (std::size_t i = 0; i < owned_ + size_; ++i) scratch[i] = values[i][d];
        updateItems(scratch);
        for (std::size_t i = owned_; i < owned_ + size_; ++i) values[i][d] = scratch[i];
    }
}

template <int D> void Halo<D>::remove(Cloud<D>& cloud) const {
    std::vector<bool> flags(cloud.size(), false);
    for (std::size_t i = owned_; i < owned_ + size_ && i < cloud.size(); ++i) flags[i] = true;
    cloud.remove(flags);
}

template class Halo<2>;
template class Halo<3>;

} // namespace conflux
