// SPDX-License-Identifier: GPL-3.0-or-later
// Cloud: the point cloud, structure of arrays, in 2D or 3D.
//
// Usage:
//     Cloud<2> c;
//     std::size_t i = c.add({0.1, 0.2}, PointKind::wall, {0, -1}, 0.01);   // id assigned in order
//     c.scalarField("pressure")[i] = 1.0;          // named fields are created on first use (zeros)
//     c.vectorField("velocity")[i] = Vec<2>(0, -1);
//     c.wallPatches() = {"tank"};  c.patch()[i] = 0;  // which wall surface a wall point belongs to
//
// Notes: every column has size() entries; add() and remove() keep all columns (core and named fields)
// in step. Normals are outward unit vectors for boundary points (wall, freeSurface, inflow, outflow)
// and zero for interior points. patch is the index into wallPatches() for wall points, -1 otherwise.
// Ids are 64-bit, unique and stable (a removed id is not reused). The dimension is a template
// parameter; applications read it from the case and dispatch once (see readCloudDimension).
#pragma once

#include "geometry/Shape.hpp"

#include <cstdint>
#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace conflux {

/// Point kinds; the integer values are the `kind` array of cloud.vtp.
enum class PointKind : std::int32_t { interior = 0, freeSurface = 1, wall = 2, inflow = 3, outflow = 4 };

/// "interior", "freeSurface", ... as in the dictionaries.
const char* toString(PointKind kind);
/// true for every kind but interior.
inline bool isBoundary(PointKind kind) { return kind != PointKind::interior; }

template <int D>
class Cloud {
public:
    using Vector = Vec<D>;

    std::size_t size() const { return positions_.size(); }
    bool empty() const { return positions_.empty(); }

    /// Append a point with the next free id; named fields get zeros. Returns its index.
    std::size_t add(const Vector& x, PointKind kind, const Vector& normal, double h);
    /// Append a point with a given id (reading files, decomposition).
    std::size_t add(const Vector& x, PointKind kind, const Vector& normal, double h, std::int64_t id, std::int32_t patch);
    /// Remove the points whose flag is true (flags.size() == size()), keeping the order of the rest.
    void remove(const std::vector<bool>& flags);
    /// Reorder all columns: new point k is old point order[k] (a permutation).
    void reorder(const std::vector<std::size_t>& order);
    void reserve(std::size_t n);
    /// Remove every point; named fields (now empty), wallPatches and nextId are kept.
    void clear();

    std::vector<Vector>& positions() { return positions_; }
    const std::vector<Vector>& positions() const { return positions_; }
    std::vector<PointKind>& kinds() { return kinds_; }
    const std::vector<PointKind>& kinds() const { return kinds_; }
    std::vector<Vector>& normals() { return normals_; }
    const std::vector<Vector>& normals() const { return normals_; }
    std::vector<double>& h() { return h_; }
    const std::vector<double>& h() const { return h_; }
    std::vector<std::int64_t>& ids() { return ids_; }
    const std::vector<std::int64_t>& ids() const { return ids_; }
    std::vector<std::int32_t>& patch() { return patch_; }
    const std::vector<std::int32_t>& patch() const { return patch_; }
    std::vector<std::string>& wallPatches() { return wallPatches_; }
    const std::vector<std::string>& wallPatches() const { return wallPatches_; }

    /// A named scalar field, created (zeros) if absent.
    std::vector<double>& scalarField(const std::string& name);
    /// A named scalar field; std::out_of_range naming it if absent.
    const std::vector<double>& scalarField(const std::string& name) const;
    bool hasScalarField(const std::string& name) const { return scalars_.count(name) != 0; }
    std::vector<Vector>& vectorField(const std::string& name);
    const std::vector<Vector>& vectorField(const std::string& name) const;
    bool hasVectorField(const std::string& name) const { return vectors_.count(name) != 0; }
    const std::map<std::string, std::vector<double>>& scalarFields() const { return scalars_; }
    const std::map<std::string, std::vector<Vector>>& vectorFields() const { return vectors_; }

    /// Number of points of one kind.
    std::size_t count(PointKind kind) const;
    /// The next id add() would assign.
    std::int64_t nextId() const { return nextId_; }
    /// Let add() assign ids from `next` on (never below one in use): a restart continues the run's ids, which
    /// may lie beyond the largest id left in its cloud (the points that had it were merged away).
    void continueIdsFrom(std::int64_t next) { nextId_ = std::max(nextId_, next); }

private:
    std::vector<Vector> positions_;
    std::vector<PointKind> kinds_;
    std::vector<Vector> normals_;
    std::vector<double> h_;
    std::vector<std::int64_t> ids_;
    std::vector<std::int32_t> patch_;
    std::vector<std::string> wallPatches_;
    std::map<std::string, std::vector<double>> scalars_;
    std::map<std::string, std::vector<Vector>> vectors_;
    std::int64_t nextId_ = 0;
};

extern template class Cloud<2>;
extern template class Cloud<3>;

} // namespace conflux
