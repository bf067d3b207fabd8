// SPDX-License-Identifier: GPL-3.0-or-later
// Halo: bounding boxes by allgather, points by alltoallv, updates along the same lists.
#include "parallel/Halo.hpp"

#include "core/Error.hpp"
#include "gfdm/NeighbourSearch.hpp"
#include "parallel/PointExchange.hpp"

#include <algorithm>
#include <cmath>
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

// The cells of side width / 2 (on a lattice from the lowest corner of the points: of every rank's with a
// communicator) that hold a point, grown by two cells each way, as sorted keys: a point within `width` of one of
// the points lies in one of them (holds), and a point in one of them lies within about 1.5 width of one (per
// axis). Not `usable` when the lattice would need more than 2^20 cells along a side (a width far below the
// extent: then the caller takes every point).
template <int D> struct OccupiedCells {
    bool usable = false;
    double side = 0;
    Vec<D> origin = Vec<D>::Zero();
    std::vector<std::int64_t> keys;

    static constexpr std::int64_t bitsPerAxis = 20;
    static constexpr std::int64_t axisCells = std::int64_t{1} << bitsPerAxis;

    /// The cell coordinates of x, from 2 up (room for the growth).
    Eigen::Matrix<std::int64_t, D, 1> cellOf(const Vec<D>& x) const {
        Eigen::Matrix<std::int64_t, D, 1> c;
        for (int d = 0; d < D; ++d) c[d] = static_cast<std::int64_t>(std::floor((x[d] - origin[d]) / side)) + 2;
        return c;
    }
    static std::int64_t pack(const Eigen::Matrix<std::int64_t, D, 1>& c) {
        std::int64_t key = 0;
        for (int d = 0; d < D; ++d) key = (key << bitsPerAxis) | c[d];
        return key;
    }
    std::int64_t keyOf(const Vec<D>& x) const { return pack(cellOf(x)); } // x within the lattice's points
    /// Whether x lies in one of the cells (any x).
    bool holds(const Vec<D>& x) const {
        const Eigen::Matrix<std::int64_t, D, 1> c = cellOf(x);
        for (int d = 0; d < D; ++d)
            if (c[d] < 0 || c[d] >= axisCells) return false;
        return std::binary_search(keys.begin(), keys.end(), pack(c));
    }

    /// The lattice from the lowest corner of every rank's points (collective).
    OccupiedCells(const std::vector<Vec<D>>& x, double width, const Communicator& comm) {
        if (!(width > 0)) return;
        Vec<D> lo, hi;
        bounds(x, lo, hi);
        for (int d = 0; d < D; ++d) lo[d] = comm.min(lo[d]), hi[d] = comm.max(hi[d]);
        fill(x, width, lo, hi);
    }
    /// The lattice of these points alone (no communication).
    OccupiedCells(const std::vector<Vec<D>>& x, double width) {
        if (!(width > 0) || x.empty()) return;
        Vec<D> lo, hi;
        bounds(x, lo, hi);
        fill(x, width, lo, hi);
    }

private:
    static void bounds(const std::vector<Vec<D>>& x, Vec<D>& lo, Vec<D>& hi) {
        lo = Vec<D>::Constant(std::numeric_limits<double>::max()), hi = -lo;
        for (const Vec<D>& p : x) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    void fill(const std::vector<Vec<D>>& x, double width, const Vec<D>& lo, const Vec<D>& hi) {
        side = 0.5 * width;
        origin = lo;
        double cells = 0;
        for (int d = 0; d < D; ++d) cells = std::max(cells, (hi[d] - lo[d]) / side + 5);
        usable = cells < static_cast<double>(axisCells);
        if (!usable) return;
        // The cells with a point, then each grown by two cells: on a dense map of the lattice when it is small (the
        // cells in lexicographic order are the keys in order: no sort), else as sorted keys.
        Eigen::Matrix<std::int64_t, D, 1> dims;
        double total = 1;
        for (int d = 0; d < D; ++d) {
            dims[d] = static_cast<std::int64_t>(std::floor((hi[d] - lo[d]) / side)) + 5;
            total *= static_cast<double>(dims[d]);
        }
        if (total <= std::max(1e6, 8.0 * static_cast<double>(x.size()))) {
            fillDense(x, dims);
            return;
        }
        std::vector<std::int64_t> seen;
        for (const Vec<D>& p : x) seen.push_back(keyOf(p));
        std::sort(seen.begin(), seen.end());
        seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
        constexpr std::int64_t mask = axisCells - 1;
        for (std::int64_t key : seen) {
            Eigen::Matrix<std::int64_t, D, 1> cell;
            for (int d = D - 1; d >= 0; --d, key >>= bitsPerAxis) cell[d] = key & mask;
            forEachShift([&](const Eigen::Matrix<std::int64_t, D, 1>& shift) { keys.push_back(pack(cell + shift)); });
        }
        std::sort(keys.begin(), keys.end());
        keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    }
    /// f(shift) for every shift in [-2, 2]^D.
    template <class F> static void forEachShift(F&& f) {
        Eigen::Matrix<std::int64_t, D, 1> shift = Eigen::Matrix<std::int64_t, D, 1>::Constant(-2);
        for (;;) {
            f(shift);
            int d = 0;
            while (d < D && shift[d] == 2) shift[d++] = -2;
            if (d == D) break;
            ++shift[d];
        }
    }
    void fillDense(const std::vector<Vec<D>>& x, const Eigen::Matrix<std::int64_t, D, 1>& dims) {
        auto index = [&](const Eigen::Matrix<std::int64_t, D, 1>& c) {
            std::int64_t k = 0;
            for (int d = 0; d < D; ++d) k = k * dims[d] + c[d];
            return static_cast<std::size_t>(k);
        };
        std::size_t cells = 1;
        for (int d = 0; d < D; ++d) cells *= static_cast<std::size_t>(dims[d]);
        std::vector<char> seen(cells, 0), grown(cells, 0);
        std::vector<Eigen::Matrix<std::int64_t, D, 1>> occupied;
        for (const Vec<D>& p : x) {
            const Eigen::Matrix<std::int64_t, D, 1> c = cellOf(p); // from 2 to dims - 3: the growth stays inside
            char& s = seen[index(c)];
            if (!s) occupied.push_back(c);
            s = 1;
        }
        for (const Eigen::Matrix<std::int64_t, D, 1>& c : occupied)
            forEachShift([&](const Eigen::Matrix<std::int64_t, D, 1>& shift) { grown[index(c + shift)] = 1; });
        Eigen::Matrix<std::int64_t, D, 1> c = Eigen::Matrix<std::int64_t, D, 1>::Zero();
        for (std::size_t k = 0; k < cells; ++k) {
            if (grown[k]) keys.push_back(pack(c));
            int d = D - 1;
            while (d >= 0 && ++c[d] == dims[d]) c[d--] = 0;
        }
    }
};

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

    // Each rank's occupied cells, to every other rank: a box is loose around a subdomain whose walls reach far
    // (an RIB cut across a tank: the box of the upper part takes the whole height), the cells are not.
    const OccupiedCells<D> mine(cloud.positions(), width, comm);
    std::vector<std::vector<char>> cellsOut(n);
    if (mine.usable)
        for (int r = 0; r < n; ++r) {
            if (r == comm.rank()) continue;
            cellsOut[r].resize(mine.keys.size() * sizeof(std::int64_t));
            std::memcpy(cellsOut[r].data(), mine.keys.data(), cellsOut[r].size());
        }
    const std::vector<std::vector<char>> cellsIn = exchangeBytes(cellsOut, comm);

    halo.sendTo_.assign(n, {});
    const double w2 = width * width;
    std::vector<std::int64_t> theirs;
    for (int r = 0; r < n; ++r) {
        if (r == comm.rank() || boxes[r][2 * D] == 0) continue;
        theirs.resize(cellsIn[r].size() / sizeof(std::int64_t));
        if (!theirs.empty()) std::memcpy(theirs.data(), cellsIn[r].data(), cellsIn[r].size());
        for (std::size_t i = 0; i < halo.owned_; ++i) {
            const Vec<D>& x = cloud.positions()[i];
            if (squaredDistance<D>(x, &boxes[r][0], &boxes[r][D]) > w2) continue;
            if (mine.usable && !std::binary_search(theirs.begin(), theirs.end(), mine.keyOf(x))) continue;
            halo.sendTo_[r].push_back(i);
        }
    }
    halo.keepNearest(cloud, width);
    // The kept points, with every column; their owners in arrival order (by rank).
    receivePoints(cloud, halo.sendTo_, comm);
    halo.size_ = cloud.size() - halo.owned_;
    if (halo.owners_.size() != halo.size_) throw RuntimeError("Halo: the halo's points and their owners disagree");
    return halo;
}

// The cells' points lie up to about 1.5 width away: their positions go first, the receiver keeps those within
// `width` of one of its points (a fifth of the 2D peer case's candidates are not: every phase would work on them
// for nothing), and only those are sent whole. Sets owners_ (the kept points' owners, by rank).
template <int D> void Halo<D>::keepNearest(const Cloud<D>& cloud, double width) {
    const int n = comm_.size();
    std::vector<std::vector<char>> positions(n);
    for (int r = 0; r < n; ++r) {
        positions[r].resize(sendTo_[r].size() * sizeof(Vec<D>));
        char* p = positions[r].data();
        for (std::size_t i : sendTo_[r]) {
            std::memcpy(p, cloud.positions()[i].data(), sizeof(Vec<D>));
            p += sizeof(Vec<D>);
        }
    }
    const std::vector<std::vector<char>> candidates = exchangeBytes(positions, comm_);
    // An own point within `width` of another rank's point lies in that rank's cells and near its box: it is one of
    // those this rank sends it, the band along the cuts (a tenth of the own points in the 2D peer case).
    std::vector<std::size_t> band;
    for (const std::vector<std::size_t>& list : sendTo_) band.insert(band.end(), list.begin(), list.end());
    std::sort(band.begin(), band.end());
    band.erase(std::unique(band.begin(), band.end()), band.end());
    std::vector<Vec<D>> own(band.size());
    for (std::size_t k = 0; k < band.size(); ++k) own[k] = cloud.positions()[band[k]];
    const NeighbourSearch<D> search(own);
    std::vector<std::vector<char>> keep(n);
    owners_.clear();
    for (int r = 0; r < n; ++r) {
        const std::size_t count = candidates[r].size() / sizeof(Vec<D>);
        keep[r].resize(count);
        for (std::size_t j = 0; j < count; ++j) {
            Vec<D> x;
            std::memcpy(x.data(), candidates[r].data() + j * sizeof(Vec<D>), sizeof(Vec<D>));
            // An approximate search first (within 1.5 times the nearest's distance): exact only where it cannot tell.
            const double d = search.nearestDistance(x, 0.5);
            keep[r][j] = d <= width || (d <= 1.5 * width && search.nearestDistance(x) <= width) ? 1 : 0;
            if (keep[r][j]) owners_.push_back(r);
        }
    }
    const std::vector<std::vector<char>> kept = exchangeBytes(keep, comm_);
    for (int r = 0; r < n; ++r) {
        if (kept[r].size() != sendTo_[r].size())
            throw RuntimeError("Halo: rank " + std::to_string(r) + " answered for another number of points");
        std::vector<std::size_t> list;
        for (std::size_t j = 0; j < sendTo_[r].size(); ++j)
            if (kept[r][j]) list.push_back(sendTo_[r][j]);
        sendTo_[r] = std::move(list);
    }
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

template <int D> std::vector<char> Halo<D>::near(const Cloud<D>& cloud, double width) const {
    std::vector<char> flags(cloud.size(), 0);
    const std::size_t own = std::min(owned_, cloud.size());
    std::fill(flags.begin(), flags.begin() + static_cast<std::ptrdiff_t>(own), 1);
    if (!(width > 0) || own == 0) return flags;
    const std::vector<Vec<D>> ownPoints(cloud.positions().begin(), cloud.positions().begin() + static_cast<std::ptrdiff_t>(own));
    const OccupiedCells<D> cells(ownPoints, width);
    for (std::size_t i = own; i < cloud.size(); ++i) flags[i] = !cells.usable || cells.holds(cloud.positions()[i]) ? 1 : 0;
    return flags;
}

template <int D> void Halo<D>::remove(Cloud<D>& cloud) const {
    std::vector<bool> flags(cloud.size(), false);
    for (std::size_t i = owned_; i < owned_ + size_ && i < cloud.size(); ++i) flags[i] = true;
    cloud.remove(flags);
}

template class Halo<2>;
template class Halo<3>;

} // namespace conflux
