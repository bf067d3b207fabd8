// SPDX-License-Identifier: GPL-3.0-or-later
// Tessellations: STL surfaces of known shapes for the tests (box, icosphere, cylinder, plate), outward oriented.
//
// Usage:
//     writeStl(test::boxStl(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)), dir / "box.stl");
//     writeStl(test::sphereStl(Vec<3>::Zero(), 0.5, 3), dir / "sphere.stl");   // 20 * 4^3 triangles
#pragma once

#include "geometry/StlFile.hpp"
#include "geometry/Shape.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

namespace conflux::test {

inline void addTriangle(StlFile& s, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, int region = 0) {
    s.triangles.push_back({a, b, c});
    s.region.push_back(region);
}

/// An axis-aligned box, two triangles a face; with namedFaces each face is its own solid (xMin, xMax, ...).
inline StlFile boxStl(const Vec<3>& lo, const Vec<3>& hi, bool namedFaces = false) {
    StlFile s;
    const char* names[6] = {"xMin", "xMax", "yMin", "yMax", "zMin", "zMax"};
    if (namedFaces)
        for (const char* n : names) s.regions.push_back(n);
    else
        s.regions.push_back("box");
    auto corner = [&](int i, int j, int k) { return Vec<3>(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z()); };
    // Each face as a quad a b c d, counter-clockwise seen from outside.
    const int quads[6][4][3] = {{{0, 0, 0}, {0, 0, 1}, {0, 1, 1}, {0, 1, 0}}, {{1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}},
                                {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {0, 0, 1}}, {{0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}},
                                {{0, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
    for (int f = 0; f < 6; ++f) {
        Vec<3> q[4];
        for (int v = 0; v < 4; ++v) q[v] = corner(quads[f][v][0], quads[f][v][1], quads[f][v][2]);
        const int region = namedFaces ? f : 0;
        addTriangle(s, q[0], q[1], q[2], region);
        addTriangle(s, q[0], q[2], q[3], region);
    }
    return s;
}

/// An icosphere: the icosahedron subdivided `level` times, vertices on the sphere (20 * 4^level triangles).
inline StlFile sphereStl(const Vec<3>& centre, double radius, int level) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<Vec<3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                             {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& x : v) x.normalize();
    std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                         {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                         {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (int l = 0; l < level; ++l) {
        std::map<std::pair<int, int>, int> mid;
        auto midpoint = [&](int a, int b) {
            const auto key = std::make_pair(std::min(a, b), std::max(a, b));
            const auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back((v[a] + v[b]).normalized());
            return mid[key] = static_cast<int>(v.size() - 1);
        };
        std::vector<std::array<int, 3>> g;
        for (const auto& tri : f) {
            const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
            g.push_back({tri[0], a, c});
            g.push_back({tri[1], b, a});
            g.push_back({tri[2], c, b});
            g.push_back({a, b, c});
        }
        f = std::move(g);
    }
    StlFile s;
    s.regions.push_back("sphere");
    for (const auto& tri : f) addTriangle(s, centre + radius * v[tri[0]], centre + radius * v[tri[1]], centre + radius * v[tri[2]]);
    return s;
}

/// A capped cylinder about the z axis from z0 to z1 with n sides (caps fanned from their centres).
inline StlFile cylinderStl(double radius, double z0, double z1, int n) {
    StlFile s;
    s.regions.push_back("cylinder");
    auto rim = [&](int k, double z) {
        const double a = 2 * std::numbers::pi * (k % n) / n;
        return Vec<3>(radius * std::cos(a), radius * std::sin(a), z);
    };
    for (int k = 0; k < n; ++k) {
        const Vec<3> a0 = rim(k, z0), b0 = rim(k + 1, z0), a1 = rim(k, z1), b1 = rim(k + 1, z1);
        addTriangle(s, a0, b0, b1);
        addTriangle(s, a0, b1, a1);
        addTriangle(s, Vec<3>(0, 0, z0), b0, a0);
        addTriangle(s, Vec<3>(0, 0, z1), a1, b1);
    }
    return s;
}

/// An open rectangle origin + a u + b v (a, b in [0, 1]), normal u x v: a plate of zero thickness.
inline StlFile plateStl(const Vec<3>& origin, const Vec<3>& u, const Vec<3>& v) {
    StlFile s;
    s.regions.push_back("plate");
    addTriangle(s, origin, origin + u, origin + u + v);
    addTriangle(s, origin, origin + u + v, origin + v);
    return s;
}

} // namespace conflux::test
