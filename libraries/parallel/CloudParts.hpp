// SPDX-License-Identifier: GPL-3.0-or-later
// CloudParts: a cloud split into subdomain clouds, and subdomain clouds merged back into one.
//
// Usage:
//     std::vector<Cloud<D>> pieces = splitCloud(cloud, part, subdomains);   // part[i]: point i's subdomain
//     Cloud<D> whole = mergeClouds(pieces, files);                          // by global id
//
// Notes: a piece keeps every column (core arrays and named fields, even when it holds no point), the wall
// patches and the id counter; its points are in the cloud's order. mergeClouds orders the points by their
// global id, which is the order in which every Conflux program writes a cloud (ids are assigned in
// increasing order and removals keep the order), so merge(split(c)) is c column for column. Pieces that
// disagree (dimension, field names, wall patches) or repeat an id are an InputError naming the files.
#pragma once

#include "cloud/Cloud.hpp"

#include <filesystem>
#include <vector>

namespace conflux {

template <int D> std::vector<Cloud<D>> splitCloud(const Cloud<D>& cloud, const std::vector<int>& part, int parts);

/// files[k]: where pieces[k] came from (for messages).
template <int D>
Cloud<D> mergeClouds(const std::vector<Cloud<D>>& pieces, const std::vector<std::filesystem::path>& files);

/// Append point i of `from` to `to` with its id, patch and every named field of `from` (which `to` must hold).
template <int D> void appendPoint(Cloud<D>& to, const Cloud<D>& from, std::size_t i);

/// An empty cloud with the columns, wall patches and id counter of `like`.
template <int D> Cloud<D> emptyLike(const Cloud<D>& like);

extern template std::vector<Cloud<2>> splitCloud<2>(const Cloud<2>&, const std::vector<int>&, int);
extern template std::vector<Cloud<3>> splitCloud<3>(const Cloud<3>&, const std::vector<int>&, int);
extern template Cloud<2> mergeClouds<2>(const std::vector<Cloud<2>>&, const std::vector<std::filesystem::path>&);
extern template Cloud<3> mergeClouds<3>(const std::vector<Cloud<3>>&, const std::vector<std::filesystem::path>&);
extern template void appendPoint<2>(Cloud<2>&, const Cloud<2>&, std::size_t);
extern template void appendPoint<3>(Cloud<3>&, const Cloud<3>&, std::size_t);
extern template Cloud<2> emptyLike<2>(const Cloud<2>&);
extern template Cloud<3> emptyLike<3>(const Cloud<3>&);

} // namespace conflux
