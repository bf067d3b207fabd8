// SPDX-License-Identifier: GPL-3.0-or-later
// VolumeDefinition: the local volumes V_i of the points (METHOD.md §9), selected at run time from
// the `volume` family: delaunayDual (the default, §9.2), localVoronoi (the clipped local Voronoi cell
// of §9.3), globalVoronoi (one tessellation cut to the complex), sphere (a ball of the local
// spacing) and massOverDensity (m̂_i / ρ). Each has its own header with its keys and notes.
//
// Usage (the `volume` sub-dictionary; -printDict volume lists the types and their keys):
//     volume { type delaunayDual; }
//     volume { type sphere; diameterFrom spacing; spacingRatio 0.37; }
//     volume { type massOverDensity; rho 1000; }
//
//     std::unique_ptr<VolumeDefinition<2>> def = makeVolumeDefinition<2>(dict.subDict("volume"));
//     FluidComplex<2> complex;  complex.build(cloud, 0.75);
//     std::vector<double>& V = cloud.scalarField("volume");   // previous volumes, 0 for new points
//     def->compute(cloud, complex, V);                         // now the new ones
//
// Notes: volumes are areas (2D) / volumes (3D) in the units of the positions. compute() takes the
// previous volumes and overwrites them: isolated points (complex.isIsolated) and fluid points in no
// simplex keep their previous value (METHOD §6.5, the volume frozen at its last well-defined
// value); inactive wall points get 0. The complex must have been built on this cloud
// (RuntimeError otherwise, and when volumes.size() != cloud.size()).
#pragma once

#include "cloud/FluidComplex.hpp"
#include "core/Selector.hpp"

#include <memory>
#include <vector>

namespace conflux {

template <int D> class VolumeDefinition {
public:
    virtual ~VolumeDefinition();

    /// The type name in the dictionaries ("delaunayDual").
    virtual const char* name() const = 0;

    /// volumes.size() == cloud.size() on input: the previous volumes (0 for new points); on output
    /// the new ones. Isolated points (complex.isIsolated) and points in no simplex keep their
    /// previous value (METHOD §6.5); inactive wall points get 0.
    virtual void compute(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::vector<double>& volumes) const = 0;

protected:
    /// The checks every definition makes first (sizes of cloud, complex and volumes agree).
    static void checkSizes(const Cloud<D>& cloud, const FluidComplex<D>& complex, const std::vector<double>& volumes);

    /// The rule every definition shares for a point in no simplex of the complex: an isolated fluid
    /// point keeps its last well-defined volume (§6.5), a dry (inactive) wall point has none (0).
    /// True when point i is such a point (its volume is then set); false when it is in the complex.
    static bool inNoSimplex(const FluidComplex<D>& complex, std::size_t i, std::vector<double>& volumes) {
        if (complex.fanOffsets()[i + 1] > complex.fanOffsets()[i]) return false;
        if (!complex.isFluid(i)) volumes[i] = 0;
        return true;
    }
};

/// The `volume` family: every volume definition with its declared keys and factory.
template <int D> const Selector<VolumeDefinition<D>>& volumeSelector();

/// The definition a `volume` sub-dictionary selects (InputError listing the valid types when `type`
/// is missing or unknown, or a key is wrong).
template <int D> std::unique_ptr<VolumeDefinition<D>> makeVolumeDefinition(const Dictionary& dict);

extern template class VolumeDefinition<2>;
extern template class VolumeDefinition<3>;
extern template const Selector<VolumeDefinition<2>>& volumeSelector<2>();
extern template const Selector<VolumeDefinition<3>>& volumeSelector<3>();
extern template std::unique_ptr<VolumeDefinition<2>> makeVolumeDefinition<2>(const Dictionary&);
extern template std::unique_ptr<VolumeDefinition<3>> makeVolumeDefinition<3>(const Dictionary&);

} // namespace conflux
