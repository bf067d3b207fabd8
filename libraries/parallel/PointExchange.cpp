// SPDX-License-Identifier: GPL-3.0-or-later
// PointExchange: MPI_Alltoallv of packed points.
#include "parallel/PointExchange.hpp"

#include "core/Error.hpp"
#include "linearSolvers/CallCheck.hpp"

#include <mpi.h>

#include <cstring>
#include <functional>
#include <limits>
#include <numeric>

namespace conflux {

namespace {

MPI_Comm comm(const Communicator& c) { return MPI_Comm_f2c(c.fortranHandle()); }

template <typename T> void put(std::vector<char>& out, const T& value) {
    const char* p = reinterpret_cast<const char*>(&value);
    out.insert(out.end(), p, p + sizeof(T));
}

template <typename T> T take(const char*& p) {
    T value;
    std::memcpy(&value, p, sizeof(T));
    p += sizeof(T);
    return value;
}

template <int D> void putVector(std::vector<char>& out, const Vec<D>& v) {
    for (int d = 0; d < D; ++d) put(out, v[d]);
}

template <int D> Vec<D> takeVector(const char*& p) {
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = take<double>(p);
    return v;
}

// The field names and wall patches as one string: the ranks must agree on it.
template <int D> std::string layoutOf(const Cloud<D>& cloud) {
    std::string s;
    for (const auto& [name, v] : cloud.scalarFields()) s += "s:" + name + ";";
    for (const auto& [name, v] : cloud.vectorFields()) s += "v:" + name + ";";
    for (const std::string& w : cloud.wallPatches()) s += "w:" + w + ";";
    return s;
}

template <int D> void checkLayout(const Cloud<D>& cloud, const Communicator& c) {
    const std::size_t h = std::hash<std::string>{}(layoutOf(cloud));
    const auto low = static_cast<std::int64_t>(h & 0x7fffffffffffffffULL);
    if (c.min(low) != c.max(low))
        throw RuntimeError("the ranks' clouds differ in their fields or wall patches (" + layoutOf(cloud) +
                           " here): they do not come from one decomposition");
}

} // namespace

std::vector<std::vector<char>> exchangeBytes(const std::vector<std::vector<char>>& to, const Communicator& c) {
    const int n = c.size();
    if (static_cast<int>(to.size()) != n) throw RuntimeError("exchangeBytes: one list per rank expected");
    std::vector<int> sendCounts(n), receiveCounts(n), sendOffsets(n), receiveOffsets(n);
    std::size_t sendTotal = 0;
    for (int r = 0; r < n; ++r) {
        if (to[r].size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
            throw RuntimeError("exchangeBytes: more than 2 GiB for one rank");
        sendCounts[r] = static_cast<int>(to[r].size());
        sendTotal += to[r].size();
    }
    checkMpi(MPI_Alltoall(sendCounts.data(), 1, MPI_INT, receiveCounts.data(), 1, MPI_INT, comm(c)), "MPI_Alltoall");
    std::vector<char> send;
    send.reserve(sendTotal);
    for (int r = 0; r < n; ++r) {
        sendOffsets[r] = static_cast<int>(send.size());
        send.insert(send.end(), to[r].begin(), to[r].end());
    }
    std::size_t receiveTotal = 0;
    for (int r = 0; r < n; ++r) {
        receiveOffsets[r] = static_cast<int>(receiveTotal);
        receiveTotal += static_cast<std::size_t>(receiveCounts[r]);
    }
    if (sendTotal > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
        receiveTotal > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw RuntimeError("exchangeBytes: more than 2 GiB in one exchange");
    std::vector<char> receive(receiveTotal);
    checkMpi(MPI_Alltoallv(send.data(), sendCounts.data(), sendOffsets.data(), MPI_BYTE, receive.data(),
                           receiveCounts.data(), receiveOffsets.data(), MPI_BYTE, comm(c)),
             "MPI_Alltoallv");
    std::vector<std::vector<char>> from(n);
    for (int r = 0; r < n; ++r)
        from[r].assign(receive.begin() + receiveOffsets[r], receive.begin() + receiveOffsets[r] + receiveCounts[r]);
    return from;
}

std::vector<std::vector<double>> gatherAll(const std::vector<double>& mine, const Communicator& c) {
    const int n = c.size();
    const int count = static_cast<int>(mine.size());
    if (c.min(count) != c.max(count)) throw RuntimeError("gatherAll: the ranks' records differ in size");
    std::vector<double> all(static_cast<std::size_t>(count) * n);
    checkMpi(MPI_Allgather(mine.data(), count, MPI_DOUBLE, all.data(), count, MPI_DOUBLE, comm(c)), "MPI_Allgather");
    std::vector<std::vector<double>> byRank(n);
    for (int r = 0; r < n; ++r) byRank[r].assign(all.begin() + r * count, all.begin() + (r + 1) * count);
    return byRank;
}

std::vector<double> gatherValues(const std::vector<double>& mine, const Communicator& c) {
    const int n = c.size();
    if (mine.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
        throw RuntimeError("gatherValues: too many values on one rank");
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(n), offsets(n);
    checkMpi(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm(c)), "MPI_Allgather");
    std::size_t total = 0;
    for (int r = 0; r < n; ++r) {
        offsets[r] = static_cast<int>(total);
        total += static_cast<std::size_t>(counts[r]);
    }
    std::vector<double> all(total);
    checkMpi(MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                            comm(c)),
             "MPI_Allgatherv");
    return all;
}

template <int D>
std::size_t receivePoints(Cloud<D>& cloud, const std::vector<std::vector<std::size_t>>& to, const Communicator& c) {
    checkLayout(cloud, c);
    std::vector<const std::vector<double>*> scalars;
    std::vector<const std::vector<Vec<D>>*> vectors;
    for (const auto& [name, v] : cloud.scalarFields()) scalars.push_back(&v);
    for (const auto& [name, v] : cloud.vectorFields()) vectors.push_back(&v);

    std::vector<std::vector<char>> packed(to.size());
    for (std::size_t r = 0; r < to.size(); ++r)
        for (std::size_t i : to[r]) {
            std::vector<char>& out = packed[r];
            putVector<D>(out, cloud.positions()[i]);
            put(out, cloud.kinds()[i]);
            putVector<D>(out, cloud.normals()[i]);
            put(out, cloud.h()[i]);
            put(out, cloud.ids()[i]);
            put(out, cloud.patch()[i]);
            for (const auto* s : scalars) put(out, (*s)[i]);
            for (const auto* v : vectors) putVector<D>(out, (*v)[i]);
        }
    const std::vector<std::vector<char>> arrived = exchangeBytes(packed, c);

    const std::size_t first = cloud.size();
    std::vector<std::vector<double>*> scalarsOut;
    std::vector<std::vector<Vec<D>>*> vectorsOut;
    for (const auto& [name, v] : cloud.scalarFields()) scalarsOut.push_back(&cloud.scalarField(name));
    for (const auto& [name, v] : cloud.vectorFields()) vectorsOut.push_back(&cloud.vectorField(name));
    for (const std::vector<char>& bytes : arrived) {
        const char* p = bytes.data();
        const char* end = p + bytes.size();
        while (p < end) {
            const Vec<D> x = takeVector<D>(p);
            const auto kind = take<PointKind>(p);
            const Vec<D> normal = takeVector<D>(p);
            const auto h = take<double>(p);
            const auto id = take<std::int64_t>(p);
            const auto patch = take<std::int32_t>(p);
            const std::size_t k = cloud.add(x, kind, normal, h, id, patch);
            for (auto* s : scalarsOut) (*s)[k] = take<double>(p);
            for (auto* v : vectorsOut) (*v)[k] = takeVector<D>(p);
        }
    }
    return first;
}

template std::size_t receivePoints<2>(Cloud<2>&, const std::vector<std::vector<std::size_t>>&, const Communicator&);
template std::size_t receivePoints<3>(Cloud<3>&, const std::vector<std::vector<std::size_t>>&, const Communicator&);

} // namespace conflux
