// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/DelaunayDualVolume.hpp"

namespace conflux {

template <int D>
void DelaunayDualVolume<D>::compute(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                    std::vector<double>& volumes) const {
    this->checkSizes(cloud, complex, volumes);
    const auto& simplices = complex.simplices();
    const auto& offsets = complex.fanOffsets();
    const auto& fans = complex.fans();
    constexpr double share = 1.0 / (D + 1);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (this->inNoSimplex(complex, i, volumes)) continue;
        double v = 0;
        for (std::size_t k = offsets[i]; k < offsets[i + 1]; ++k)
            v += simplices[fans[k]].size;
        volumes[i] = share * v;
    }
}

template class DelaunayDualVolume<2>;
template class DelaunayDualVolume<3>;

} // namespace conflux
