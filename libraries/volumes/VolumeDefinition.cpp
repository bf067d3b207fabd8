// The `volume` selection tables: every volume definition with its declared keys and factory.
#include "volumes/VolumeDefinition.hpp"

#include "volumes/DelaunayDualVolume.hpp"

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
