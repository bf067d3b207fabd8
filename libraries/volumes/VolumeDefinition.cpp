// SPDX-License-Identifier: GPL-3.0-or-later
// The `volume` selection tables: every volume definition with its declared keys and factory.
#include "volumes/VolumeDefinition.hpp"

#include "volumes/DelaunayDualVolume.hpp"
#include "volumes/GlobalVoronoiVolume.hpp"
#include "volumes/LocalVoronoiVolume.hpp"
#include "volumes/MassOverDensityVolume.hpp"
#include "volumes/SphereVolume.hpp"

#include <string>

namespace conflux {

template <int D> VolumeDefinition<D>::~VolumeDefinition() = default;

template <int D>
void VolumeDefinition<D>::checkSizes(const Cloud<D>& cloud, const FluidComplex<D>& complex,
                                     const std::vector<double>& volumes) {
    if (complex.size() != cloud.size() || volumes.size() != cloud.size())
        throw RuntimeError("volume: the cloud has " + std::to_string(cloud.size()) + " points, the complex " +
                           std::to_string(complex.size()) + ", the volumes " + std::to_string(volumes.size()) +
                           " (build the complex on this cloud, size the volumes like it)");
}

template <int D> const Selector<VolumeDefinition<D>>& volumeSelector() {
    static const Selector<VolumeDefinition<D>> table = [] {
        Selector<VolumeDefinition<D>> t("volume", "local point volumes V_i (METHOD.md §9)");
        Keys dual(DelaunayDualVolume<D>::typeName,
                  "Delaunay-dual volume: 1/(d+1) of the admissible simplices at each point (METHOD §9.2)");
        t.add(DelaunayDualVolume<D>::typeName, dual,
              [](const Dictionary&, const CheckContext&) -> std::unique_ptr<VolumeDefinition<D>> {
                  return std::make_unique<DelaunayDualVolume<D>>();
              });
        Keys local(LocalVoronoiVolume<D>::typeName,
                   "Voronoi cell of each point among its support, closed by tangent planes at the boundary "
                   "(the seed's literal definition, METHOD §9.3)");
        t.add(LocalVoronoiVolume<D>::typeName, local,
              [](const Dictionary&, const CheckContext&) -> std::unique_ptr<VolumeDefinition<D>> {
                  return std::make_unique<LocalVoronoiVolume<D>>();
              });
        Keys global(GlobalVoronoiVolume<D>::typeName,
                    "cell of each point in one Voronoi tessellation of all points, cut to the admissible complex");
        t.add(GlobalVoronoiVolume<D>::typeName, global,
              [](const Dictionary&, const CheckContext&) -> std::unique_ptr<VolumeDefinition<D>> {
                  return std::make_unique<GlobalVoronoiVolume<D>>();
              });
        Keys sphere(SphereVolume<D>::typeName, "disk / ball whose diameter is the local spacing (no fluid shape)");
        sphere.word("diameterFrom", "the diameter: spacing (spacingRatio h) or h")
            .defaultValue("spacing")
            .oneOf({"spacing", "h"});
        sphere.scalar("spacingRatio", "point spacing / h (diameterFrom spacing)")
            .defaultValue("0.37")
            .min(0, false)
            .max(1);
        t.add(SphereVolume<D>::typeName, sphere,
              [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<VolumeDefinition<D>> {
                  const auto from = d.get<std::string>("diameterFrom") == "h" ? SphereVolume<D>::Diameter::h
                                                                              : SphereVolume<D>::Diameter::spacing;
                  return std::make_unique<SphereVolume<D>>(from, d.get<double>("spacingRatio"));
              });
        Keys overDensity(MassOverDensityVolume<D>::typeName,
                         "representative mass / density, V_i = m_i / rho (needs the cloud's `mass` field)");
        overDensity.scalar("rho", "density [kg/m^3], as in constant/transportProperties").required().positive();
        t.add(MassOverDensityVolume<D>::typeName, overDensity,
              [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<VolumeDefinition<D>> {
                  return std::make_unique<MassOverDensityVolume<D>>(d.get<double>("rho"));
              });
        return t;
    }();
    return table;
}

template <int D> std::unique_ptr<VolumeDefinition<D>> makeVolumeDefinition(const Dictionary& dict) {
    return volumeSelector<D>().create(dict, CheckContext{.dimension = D});
}

template class VolumeDefinition<2>;
template class VolumeDefinition<3>;
template const Selector<VolumeDefinition<2>>& volumeSelector<2>();
template const Selector<VolumeDefinition<3>>& volumeSelector<3>();
template std::unique_ptr<VolumeDefinition<2>> makeVolumeDefinition<2>(const Dictionary&);
template std::unique_ptr<VolumeDefinition<3>> makeVolumeDefinition<3>(const Dictionary&);

} // namespace conflux
