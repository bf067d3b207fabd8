// SPDX-License-Identifier: GPL-3.0-or-later
// OwnedSimplices: which simplices of a rank's complex (built on its own and halo points) the rank counts, so that
// a sum over the ranks counts each simplex of the decomposed fluid once: those whose corner of the smallest
// global id is one of the rank's own points (the first `owned` of the cloud).
//
// Usage:
//     const double volume = world.sum(ownedSimplexVolume(cloud, complex, halo.owned()));
#pragma once

#include "cloud/FluidComplex.hpp"

namespace conflux {

/// Σ size over the simplices of `complex` (built on `cloud`) whose smallest-id corner is below `owned`.
template <int D> double ownedSimplexVolume(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::size_t owned) {
    double v = 0;
    for (const Simplex<D>& t : complex.simplices()) {
        std::uint32_t first = t.vertices[0];
        for (std::uint32_t k : t.vertices)
            if (cloud.ids()[k] < cloud.ids()[first]) first = k;
        if (first < owned) v += t.size;
    }
    return v;
}

} // namespace conflux
