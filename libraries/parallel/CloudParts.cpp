// SPDX-License-Identifier: GPL-3.0-or-later
// CloudParts: split a cloud by subdomain, merge subdomain clouds by global id.
#include "parallel/CloudParts.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <tuple>

namespace conflux {

namespace {

std::string names(const std::vector<std::string>& words) {
    std::string s;
    for (const std::string& w : words) s += (s.empty() ? "" : " ") + w;
    return s.empty() ? "none" : s;
}

template <int D> std::vector<std::string> scalarNames(const Cloud<D>& c) {
    std::vector<std::string> n;
    for (const auto& [name, values] : c.scalarFields()) n.push_back(name);
    return n;
}

template <int D> std::vector<std::string> vectorNames(const Cloud<D>& c) {
    std::vector<std::string> n;
    for (const auto& [name, values] : c.vectorFields()) n.push_back(name);
    return n;
}

} // namespace

template <int D> Cloud<D> emptyLike(const Cloud<D>& like) {
    Cloud<D> c;
    c.wallPatches() = like.wallPatches();
    for (const auto& [name, values] : like.scalarFields()) c.scalarField(name);
    for (const auto& [name, values] : like.vectorFields()) c.vectorField(name);
    c.continueIdsFrom(like.nextId());
    return c;
}

template <int D> void appendPoint(Cloud<D>& to, const Cloud<D>& from, std::size_t i) {
    const std::size_t k = to.add(from.positions()[i], from.kinds()[i], from.normals()[i], from.h()[i], from.ids()[i],
                                 from.patch()[i]);
    for (const auto& [name, values] : from.scalarFields()) to.scalarField(name)[k] = values[i];
    for (const auto& [name, values] : from.vectorFields()) to.vectorField(name)[k] = values[i];
}

template <int D> std::vector<Cloud<D>> splitCloud(const Cloud<D>& cloud, const std::vector<int>& part, int parts) {
    if (part.size() != cloud.size()) throw RuntimeError("splitCloud: one subdomain per point expected");
    std::vector<std::size_t> count(static_cast<std::size_t>(parts), 0);
    for (int p : part) {
        if (p < 0 || p >= parts) throw RuntimeError("splitCloud: subdomain " + std::to_string(p) + " out of range");
        ++count[static_cast<std::size_t>(p)];
    }
    std::vector<Cloud<D>> pieces;
    for (int p = 0; p < parts; ++p) {
        pieces.push_back(emptyLike(cloud));
        pieces.back().reserve(count[static_cast<std::size_t>(p)]);
    }
    for (std::size_t i = 0; i < cloud.size(); ++i) appendPoint(pieces[static_cast<std::size_t>(part[i])], cloud, i);
    return pieces;
}

template <int D>
Cloud<D> mergeClouds(const std::vector<Cloud<D>>& pieces, const std::vector<std::filesystem::path>& files) {
    if (pieces.empty()) throw RuntimeError("mergeClouds: no pieces");
    const Cloud<D>& first = pieces.front();
    std::size_t total = 0;
    std::int64_t nextId = 0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
        const Cloud<D>& c = pieces[k];
        const SourceLocation where{files.at(k).string(), 0};
        if (scalarNames(c) != scalarNames(first) || vectorNames(c) != vectorNames(first))
            throw InputError(where, "PointData",
                             "the point fields of " + files.front().string() + " (scalars: " +
                                 names(scalarNames(first)) + "; vectors: " + names(vectorNames(first)) + ")",
                             "scalars: " + names(scalarNames(c)) + "; vectors: " + names(vectorNames(c)));
        if (c.wallPatches() != first.wallPatches())
            throw InputError(where, "wallPatches", "the wall patches of " + files.front().string() + " (" +
                                                       names(first.wallPatches()) + ")",
                             names(c.wallPatches()));
        total += c.size();
        nextId = std::max(nextId, c.nextId());
    }
    // (id, piece, index): sorted by id, a repeated id sits next to its twin.
    std::vector<std::tuple<std::int64_t, std::size_t, std::size_t>> order;
    order.reserve(total);
    for (std::size_t k = 0; k < pieces.size(); ++k)
        for (std::size_t i = 0; i < pieces[k].size(); ++i) order.emplace_back(pieces[k].ids()[i], k, i);
    std::sort(order.begin(), order.end());
    for (std::size_t n = 1; n < order.size(); ++n)
        if (std::get<0>(order[n]) == std::get<0>(order[n - 1])) {
            const auto& a = order[n - 1];
            const auto& b = order[n];
            throw InputError(SourceLocation{files[std::get<1>(b)].string(), 0}, "id",
                             "global ids held by one subdomain only",
                             "id " + std::to_string(std::get<0>(b)) + " also in " + files[std::get<1>(a)].string());
        }
    Cloud<D> whole = emptyLike(first);
    whole.continueIdsFrom(nextId);
    whole.reserve(total);
    for (const auto& [id, k, i] : order) appendPoint(whole, pieces[k], i);
    return whole;
}

template std::vector<Cloud<2>> splitCloud<2>(const Cloud<2>&, const std::vector<int>&, int);
template std::vector<Cloud<3>> splitCloud<3>(const Cloud<3>&, const std::vector<int>&, int);
template Cloud<2> mergeClouds<2>(const std::vector<Cloud<2>>&, const std::vector<std::filesystem::path>&);
template Cloud<3> mergeClouds<3>(const std::vector<Cloud<3>>&, const std::vector<std::filesystem::path>&);
template void appendPoint<2>(Cloud<2>&, const Cloud<2>&, std::size_t);
template void appendPoint<3>(Cloud<3>&, const Cloud<3>&, std::size_t);
template Cloud<2> emptyLike<2>(const Cloud<2>&);
template Cloud<3> emptyLike<3>(const Cloud<3>&);

} // namespace conflux
