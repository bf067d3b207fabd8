// SPDX-License-Identifier: GPL-3.0-or-later
#include "volumes/BoundaryAreas.hpp"

#include "core/Error.hpp"

#include <string>

namespace conflux {

template <int D>
std::vector<double> boundaryAreas(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                  const std::function<bool(const OpenFace<D>&)>& counts) {
    if (complex.size() != cloud.size())
        throw RuntimeError("boundaryAreas: the cloud has " + std::to_string(cloud.size()) + " points, the complex " +
                           std::to_string(complex.size()) + " (build the complex on this cloud)");
    std::vector<double> area(cloud.size(), 0.0);
    constexpr double share = 1.0 / D;
    for (const OpenFace<D>& f : complex.openFaces()) {
        if (!counts(f)) continue;
        for (std::uint32_t v : f.vertices)
            area[v] += share * f.size;
    }
    return area;
}

template <int D>
std::vector<double> boundaryAreas(const Cloud<D>& cloud, const FluidComplex<D>& complex, BoundaryFaces faces) {
    return boundaryAreas<D>(cloud, complex, std::function<bool(const OpenFace<D>&)>([faces](const OpenFace<D>& f) {
                                return !((faces == BoundaryFaces::wall && !f.onWall) ||
                                         (faces == BoundaryFaces::open && f.onWall));
                            }));
}

template std::vector<double> boundaryAreas<2>(const Cloud<2>&, const FluidComplex<2>&, BoundaryFaces);
template std::vector<double> boundaryAreas<3>(const Cloud<3>&, const FluidComplex<3>&, BoundaryFaces);
template std::vector<double> boundaryAreas<2>(const Cloud<2>&, const FluidComplex<2>&,
                                              const std::function<bool(const OpenFace<2>&)>&);
template std::vector<double> boundaryAreas<3>(const Cloud<3>&, const FluidComplex<3>&,
                                              const std::function<bool(const OpenFace<3>&)>&);

} // namespace conflux
