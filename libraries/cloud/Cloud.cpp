// SPDX-License-Identifier: GPL-3.0-or-later
// Cloud: the column operations that must keep every column and named field in step.
#include "cloud/Cloud.hpp"

#include "core/Error.hpp"

#include <algorithm>
#include <stdexcept>

namespace conflux {

const char* toString(PointKind kind) {
    switch (kind) {
    case PointKind::interior:
        return "interior";
    case PointKind::freeSurface:
        return "freeSurface";
    case PointKind::wall:
        return "wall";
    case PointKind::inflow:
        return "inflow";
    case PointKind::outflow:
        return "outflow";
    }
    // An enum class with a fixed underlying type can hold any int32; say so rather than crash.
    return "invalid";
}

namespace {

// The columns are public (solvers update positions in place), so their sizes are checked wherever a
// column-wide operation relies on them.
template <int D> bool columnsInStep(const Cloud<D>& c) {
    const std::size_t n = c.size();
    bool ok = c.kinds().size() == n && c.normals().size() == n && c.h().size() == n && c.ids().size() == n &&
              c.patch().size() == n;
    for (const auto& [name, field] : c.scalarFields())
        ok = ok && field.size() == n;
    for (const auto& [name, field] : c.vectorFields())
        ok = ok && field.size() == n;
    return ok;
}

// Keeps the entries whose flag is false, in order, in place.
// The points before the first flagged one stay where they are (a halo's removal, at the end: no copy at all).
template <class T> void compact(std::vector<T>& column, const std::vector<bool>& flags, std::size_t firstFlagged) {
    std::size_t kept = firstFlagged;
    for (std::size_t i = firstFlagged; i < column.size(); ++i) {
        if (!flags[i]) column[kept++] = column[i];
    }
    column.resize(kept);
}

template <class T> void permute(std::vector<T>& column, const std::vector<std::size_t>& order) {
    std::vector<T> permuted;
    permuted.reserve(order.size());
    for (std::size_t k : order)
        permuted.push_back(column[k]);
    column.swap(permuted);
}

[[maybe_unused]] bool isPermutation(const std::vector<std::size_t>& order) {
    std::vector<bool> seen(order.size(), false);
    for (std::size_t k : order) {
        if (k >= order.size() || seen[k]) return false;
        seen[k] = true;
    }
    return true;
}

} // namespace

template <int D> std::size_t Cloud<D>::add(const Vector& x, PointKind kind, const Vector& normal, double h) {
    return add(x, kind, normal, h, nextId_, -1);
}

template <int D>
std::size_t Cloud<D>::add(const Vector& x, PointKind kind, const Vector& normal, double h, std::int64_t id,
                          std::int32_t patch) {
    CONFLUX_ASSERT(columnsInStep(*this));
    positions_.push_back(x);
    kinds_.push_back(kind);
    normals_.push_back(normal);
    h_.push_back(h);
    ids_.push_back(id);
    patch_.push_back(patch);
    for (auto& [name, field] : scalars_)
        field.push_back(0.0);
    for (auto& [name, field] : vectors_)
        field.push_back(Vector::Zero());
    nextId_ = std::max(nextId_, id + 1);
    return positions_.size() - 1;
}

template <int D> void Cloud<D>::remove(const std::vector<bool>& flags) {
    CONFLUX_ASSERT(flags.size() == size());
    CONFLUX_ASSERT(columnsInStep(*this));
    const std::size_t first = static_cast<std::size_t>(std::find(flags.begin(), flags.end(), true) - flags.begin());
    if (first == flags.size()) return;
    compact(positions_, flags, first);
    compact(kinds_, flags, first);
    compact(normals_, flags, first);
    compact(h_, flags, first);
    compact(ids_, flags, first);
    compact(patch_, flags, first);
    for (auto& [name, field] : scalars_)
        compact(field, flags, first);
    for (auto& [name, field] : vectors_)
        compact(field, flags, first);
}

template <int D> void Cloud<D>::reorder(const std::vector<std::size_t>& order) {
    CONFLUX_ASSERT(order.size() == size());
    CONFLUX_ASSERT(isPermutation(order));
    CONFLUX_ASSERT(columnsInStep(*this));
    permute(positions_, order);
    permute(kinds_, order);
    permute(normals_, order);
    permute(h_, order);
    permute(ids_, order);
    permute(patch_, order);
    for (auto& [name, field] : scalars_)
        permute(field, order);
    for (auto& [name, field] : vectors_)
        permute(field, order);
}

template <int D> void Cloud<D>::reserve(std::size_t n) {
    positions_.reserve(n);
    kinds_.reserve(n);
    normals_.reserve(n);
    h_.reserve(n);
    ids_.reserve(n);
    patch_.reserve(n);
    for (auto& [name, field] : scalars_)
        field.reserve(n);
    for (auto& [name, field] : vectors_)
        field.reserve(n);
}

template <int D> void Cloud<D>::clear() {
    positions_.clear();
    kinds_.clear();
    normals_.clear();
    h_.clear();
    ids_.clear();
    patch_.clear();
    for (auto& [name, field] : scalars_)
        field.clear();
    for (auto& [name, field] : vectors_)
        field.clear();
}

template <int D> std::vector<double>& Cloud<D>::scalarField(const std::string& name) {
    auto it = scalars_.find(name);
    if (it == scalars_.end()) it = scalars_.emplace(name, std::vector<double>(size(), 0.0)).first;
    return it->second;
}

template <int D> const std::vector<double>& Cloud<D>::scalarField(const std::string& name) const {
    auto it = scalars_.find(name);
    if (it == scalars_.end()) throw std::out_of_range("the cloud has no scalar field '" + name + "'");
    return it->second;
}

template <int D> std::vector<typename Cloud<D>::Vector>& Cloud<D>::vectorField(const std::string& name) {
    auto it = vectors_.find(name);
    if (it == vectors_.end()) it = vectors_.emplace(name, std::vector<Vector>(size(), Vector::Zero())).first;
    return it->second;
}

template <int D> const std::vector<typename Cloud<D>::Vector>& Cloud<D>::vectorField(const std::string& name) const {
    auto it = vectors_.find(name);
    if (it == vectors_.end()) throw std::out_of_range("the cloud has no vector field '" + name + "'");
    return it->second;
}

template <int D> std::size_t Cloud<D>::count(PointKind kind) const {
    return static_cast<std::size_t>(std::count(kinds_.begin(), kinds_.end(), kind));
}

template class Cloud<2>;
template class Cloud<3>;

} // namespace conflux
