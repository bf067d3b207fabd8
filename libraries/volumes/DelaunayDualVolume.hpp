// SPDX-License-Identifier: GPL-3.0-or-later
// DelaunayDualVolume: the Delaunay-dual ("simplex share") volume of METHOD.md §9.2,
//     V_i = 1/(D+1) Σ_{T in complex.simplices(), i a corner of T} |T| ,
// so Σ_i V_i is the volume of the admissible complex (the fluid the cloud represents) exactly.
//
// Usage (the `volume` sub-dictionary):
//     volume { type delaunayDual; }
//
//     DelaunayDualVolume<2> def;
//     def.compute(cloud, complex, volumes);
//
// Notes: no keys. Points in no simplex keep their previous volume (isolated fluid points, §6.5);
// wall points that are not active get 0 (active wall points are always in some simplex). O(N).
#pragma once

#include "volumes/VolumeDefinition.hpp"

namespace conflux {

template <int D> class DelaunayDualVolume final : public VolumeDefinition<D> {
public:
    static constexpr const char* typeName = "delaunayDual";

    const char* name() const override { return typeName; }
    void compute(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::vector<double>& volumes) const override;
};

extern template class DelaunayDualVolume<2>;
extern template class DelaunayDualVolume<3>;

} // namespace conflux
