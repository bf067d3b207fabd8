// SPDX-License-Identifier: GPL-3.0-or-later
// A random cloud that every rank builds alike (the same seed): the serial reference of the parallel tests.
#pragma once

#include "cloud/Cloud.hpp"

#include <random>

namespace conflux::test {

/// n points in [0, 2] x [0, 1] (x [0, 1]), every fifth a wall point; fields "p" = id and "v" = (id, -id, ...).
template <int D> Cloud<D> randomCloud(std::size_t n, unsigned seed = 7) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Cloud<D> c;
    c.wallPatches() = {"walls"};
    c.scalarField("p");
    c.vectorField("v");
    for (std::size_t i = 0; i < n; ++i) {
        Vec<D> x;
        for (int d = 0; d < D; ++d) x[d] = u(rng) * (d == 0 ? 2.0 : 1.0);
        const bool wall = i % 5 == 0;
        const std::size_t k = c.add(x, wall ? PointKind::wall : PointKind::interior, Vec<D>::Zero(), 0.05);
        if (wall) c.patch()[k] = 0;
        c.scalarField("p")[k] = static_cast<double>(c.ids()[k]);
        c.vectorField("v")[k] = Vec<D>::Constant(static_cast<double>(c.ids()[k]));
        c.vectorField("v")[k][1] = -static_cast<double>(c.ids()[k]);
    }
    return c;
}

} // namespace conflux::test
