// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/MassOverDensityVolume.hpp"

#include "core/Error.hpp"

#include <string>

namespace conflux {

template <int D> MassOverDensityVolume<D>::MassOverDensityVolume(double rho) : rho_(rho) {
    if (!(rho > 0)) throw RuntimeError("volume massOverDensity: rho must be positive");
}

template <int D>
void MassOverDensityVolume<D>::compute(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                       std::vector<double>& volumes) const {
    this->checkSizes(cloud, complex, volumes);
    if (!cloud.hasScalarField(massField))
        throw RuntimeError(std::string("volume massOverDensity: the cloud has no scalar field `") + massField +
                           "` (the representative masses m̂; turn on representativeMass in system/gfdmSolution, or "
                           "choose a geometric volume type such as delaunayDual)");
    const std::vector<double>& m = cloud.scalarField(massField);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (this->inNoSimplex(complex, i, volumes)) continue;
        volumes[i] = m[i] / rho_;
    }
}

template class MassOverDensityVolume<2>;
template class MassOverDensityVolume<3>;

} // namespace conflux
