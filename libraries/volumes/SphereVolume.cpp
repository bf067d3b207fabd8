// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/SphereVolume.hpp"

#include "core/Error.hpp"

#include <cmath>
#include <numbers>

namespace conflux {

template <int D>
SphereVolume<D>::SphereVolume(Diameter from, double spacingRatio) : from_(from), spacingRatio_(spacingRatio) {
    if (!(spacingRatio > 0)) throw RuntimeError("volume sphere: spacingRatio must be positive");
}

template <int D>
void SphereVolume<D>::compute(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                              std::vector<double>& volumes) const {
    this->checkSizes(cloud, complex, volumes);
    // The volume of the unit-diameter disk / ball.
    constexpr double unit = D == 2 ? std::numbers::pi / 4 : std::numbers::pi / 6;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (this->inNoSimplex(complex, i, volumes)) continue;
        volumes[i] = unit * std::pow(diameter(cloud.h()[i]), D);
    }
}

template class SphereVolume<2>;
template class SphereVolume<3>;

} // namespace conflux
