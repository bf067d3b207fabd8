// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/LocalVoronoiVolume.hpp"

#include "gfdm/NeighbourSearch.hpp"
#include "volumes/ConvexCell.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace conflux {

namespace {

/// Where the fluid ends, from the complex's open faces that are not on a wall: per point the normal
/// of those faces (normalised Σ size·normal: the free-surface normal, also at a wall point on the
/// contact line) and the other corners of those faces (CSR; duplicates kept: cutting twice by one
/// plane changes nothing).
template <int D> struct OpenBoundary {
    std::vector<Vec<D>> normal;
    std::vector<std::size_t> offsets;
    std::vector<std::uint32_t> neighbours;

    explicit OpenBoundary(const FluidComplex<D>& complex)
        : normal(complex.size(), Vec<D>::Zero()), offsets(complex.size() + 1, 0) {
        for (const OpenFace<D>& f : complex.openFaces()) {
            if (f.onWall) continue;
            for (std::uint32_t v : f.vertices) {
                offsets[v + 1] += D - 1;
                normal[v] += f.size * f.normal;
            }
        }
        for (Vec<D>& n : normal)
            if (n.squaredNorm() > 0) n.normalize();
        for (std::size_t i = 0; i < complex.size(); ++i)
            offsets[i + 1] += offsets[i];
        neighbours.resize(offsets.back());
        std::vector<std::size_t> fill(offsets.begin(), offsets.end() - 1);
        for (const OpenFace<D>& f : complex.openFaces()) {
            if (f.onWall) continue;
            for (std::uint32_t v : f.vertices)
                for (std::uint32_t w : f.vertices)
                    if (w != v) neighbours[fill[v]++] = w;
        }
    }
};

/// Cut by the tangent half-space {(y - x_j)·n <= 0} of a boundary point j (coordinates relative to
/// x_i, in units of h_i) if x_i itself lies in it: a plane that x_i is outside belongs to another
/// piece of boundary (the far side of a thin plate, a point of the surface above a dry wall point)
/// and would cut i's whole cell away.
template <int D>
void cutByTangent(volumes::ConvexCell<D>& cell, const Vec<D>& n, const Vec<D>& xj, const Vec<D>& xi, double scale) {
    if (n.squaredNorm() == 0) return;
    const double c = n.dot(xj - xi) * scale;
    if (c >= -1e-9) cell.cut(n, c);
}

} // namespace

template <int D>
void LocalVoronoiVolume<D>::compute(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                    std::vector<double>& volumes) const {
    this->checkSizes(cloud, complex, volumes);
    const auto& x = cloud.positions();
    const auto& h = cloud.h();
    const auto& offsets = complex.fanOffsets();
    const OpenBoundary<D> open(complex);
    const auto& wallNormals = cloud.normals();

    const NeighbourSearch<D> search(x);
    const NeighbourLists supports = search.supports(h);
    std::vector<std::pair<double, std::uint32_t>> byDistance;
    volumes::ConvexCell<D> cell;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (this->inNoSimplex(complex, i, volumes)) continue;
        // In units of h_i, so the cell is O(1) whatever the case's scale.
        const double scale = 1 / h[i];
        cell.box(1.0);
        // Closed where the fluid ends, by its own tangent plane and those of its neighbours along the
        // surface (these may cut through a jittered point's own position: that trims its bulge).
        if (open.normal[i].squaredNorm() > 0) cell.cut(open.normal[i], 0.0);
        if (complex.isFluid(i)) {
            for (std::size_t k = open.offsets[i]; k < open.offsets[i + 1]; ++k) {
                const std::uint32_t j = open.neighbours[k];
                if (open.normal[j].squaredNorm() > 0) cell.cut(open.normal[j], open.normal[j].dot(x[j] - x[i]) * scale);
            }
        } else {
            // A wall point: by its wall, and by every wall and free-surface plane near it that it lies in
            // (at an edge or corner of the tank the other walls and the surface need not share a face
            // with it: the complex calls a top triangle of three wall points a wall face).
            if (wallNormals[i].squaredNorm() > 0) cell.cut(wallNormals[i], 0.0);
            for (std::uint32_t j : supports[i]) {
                if (j == i) continue;
                if (complex.isActiveWall(j)) cutByTangent(cell, wallNormals[j], x[j], x[i], scale);
                cutByTangent(cell, open.normal[j], x[j], x[i], scale);
            }
        }
        byDistance.clear();
        for (std::uint32_t j : supports[i]) {
            if (j == i || offsets[j + 1] == offsets[j]) continue; // only points of the complex cut
            byDistance.emplace_back((x[j] - x[i]).squaredNorm() * scale * scale, j);
        }
        std::sort(byDistance.begin(), byDistance.end());
        for (const auto& [r2, j] : byDistance) {
            // A bisector lies at half the distance: beyond twice the farthest vertex it cannot cut.
            if (r2 > 4 * cell.maxRadiusSquared()) break;
            if (r2 == 0) continue; // a coincident point has no bisector (CGAL kept only one of them)
            if (!cell.bisector((x[j] - x[i]) * scale)) break;
        }
        volumes[i] = cell.size() * std::pow(h[i], D);
    }
}

template class LocalVoronoiVolume<2>;
template class LocalVoronoiVolume<3>;

} // namespace conflux
