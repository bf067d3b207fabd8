// SPDX-License-Identifier: GPL-3.0-or-later
// What the volume tests share: every definition by its dictionary, totals, and a lattice tank (a
// regular grid of points, where the exact cell of every point is known).
#pragma once

#include "../cloud/FluidComplexTestSupport.hpp"

#include "volumes/VolumeDefinition.hpp"

#include <numeric>
#include <string>

namespace conflux::test {

/// The `volume` sub-dictionary of each definition, as a case would write it.
inline const std::vector<std::pair<std::string, std::string>>& volumeDictionaries() {
    static const std::vector<std::pair<std::string, std::string>> all{
        {"delaunayDual", "volume { type delaunayDual; }"},
        {"localVoronoi", "volume { type localVoronoi; }"},
        {"globalVoronoi", "volume { type globalVoronoi; }"},
        {"sphere", "volume { type sphere; }"},
        {"massOverDensity", "volume { type massOverDensity; rho 1000; }"},
    };
    return all;
}

constexpr double testRho = 1000; ///< the rho of volumeDictionaries()

template <int D> std::unique_ptr<VolumeDefinition<D>> volumeDefinition(const std::string& type) {
    for (const auto& [name, text] : volumeDictionaries())
        if (name == type) return makeVolumeDefinition<D>(Dictionary::readString(text, "fvSolution").subDict("volume"));
    throw std::invalid_argument("no test dictionary for volume type " + type);
}

/// Representative masses as the solver initialises them (m = rho V, V the Delaunay-dual volume).
template <int D> void initialiseMasses(Cloud<D>& c, const FluidComplex<D>& complex) {
    std::vector<double> v(c.size(), 0.0);
    volumeDefinition<D>("delaunayDual")->compute(c, complex, v);
    std::vector<double>& m = c.scalarField("mass");
    for (std::size_t i = 0; i < c.size(); ++i)
        m[i] = testRho * v[i];
}

inline double sum(const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0);
}

/// Water of depth 0.7 in the unit tank on a regular grid of spacing dx (1/dx and 0.7/dx integers):
/// wall points with the walls' outward normals on the bottom and the sides (corners take the side
/// wall's normal), free-surface points with normal +e_D on top, h = dx / spacingRatio. The exact
/// Voronoi cell of a point in the fluid is the grid cell dx^D, halved on a face, quartered on an edge.
template <int D> Cloud<D> latticeTank(double dx) {
    Cloud<D> c;
    c.wallPatches() = {"tank"};
    const int nx = static_cast<int>(std::lround(1 / dx)), nz = static_cast<int>(std::lround(0.7 / dx));
    std::array<int, 3> n{nx, D == 3 ? nx : nz, nz};
    std::array<int, 3> k{0, 0, 0};
    const int layers = D == 3 ? n[2] : 1;
    for (k[2] = 0; k[2] <= (D == 3 ? layers : 0); ++k[2])
        for (k[1] = 0; k[1] <= n[1]; ++k[1])
            for (k[0] = 0; k[0] <= n[0]; ++k[0]) {
                Vec<D> x, normal = Vec<D>::Zero();
                for (int a = 0; a < D; ++a)
                    x[a] = k[a] * dx;
                PointKind kind = PointKind::interior;
                for (int a = D - 2; a >= 0; --a) // the side walls first: they own the corners
                    if (k[a] == 0 || k[a] == n[a]) {
                        kind = PointKind::wall;
                        normal[a] = k[a] == 0 ? -1 : 1;
                        break;
                    }
                if (kind == PointKind::interior && k[D - 1] == 0) {
                    kind = PointKind::wall;
                    normal[D - 1] = -1;
                } else if (kind == PointKind::interior && k[D - 1] == n[D - 1]) {
                    kind = PointKind::freeSurface;
                    normal[D - 1] = 1;
                }
                if (kind == PointKind::wall)
                    c.add(x, kind, normal, dx / spacingRatio, c.nextId(), 0);
                else
                    c.add(x, kind, normal, dx / spacingRatio);
            }
    return c;
}

/// How many of the D grid coordinates of lattice point x lie on a face of the tank.
template <int D> int facesOfLatticePoint(const Vec<D>& x) {
    int faces = 0;
    for (int a = 0; a < D; ++a) {
        const double top = a == D - 1 ? 0.7 : 1.0;
        faces += std::abs(x[a]) < 1e-9 || std::abs(x[a] - top) < 1e-9;
    }
    return faces;
}

} // namespace conflux::test
