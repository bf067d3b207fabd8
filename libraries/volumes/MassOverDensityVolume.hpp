// SPDX-License-Identifier: GPL-3.0-or-later
// MassOverDensityVolume: V_i = m̂_i / ρ, the volume the representative mass of point i stands for
// (the seed's Eq. 8 read backwards): the volume that is conserved exactly when the masses are
// (Σ V_i = M̂ / ρ), not a geometric measurement of the cloud.
//
// Usage (the `volume` sub-dictionary):
//     volume { type massOverDensity; rho 1000; }
//
//     MassOverDensityVolume<3> def(1000.0);
//     def.compute(cloud, complex, volumes);
//
// Keys: rho, the density [kg/m^3], required, > 0 (the definition is given only its own
// sub-dictionary; write the same value as constant/transportProperties, e.g. `rho $rho;` after an
// #include of it).
//
// Notes: reads the cloud's scalar field `mass` (the representative masses m̂ [kg] of
// libraries/masses); a cloud without it is a RuntimeError naming the field (the masses must exist
// before their volumes: they are initialised as ρ V_i from a geometric definition). Isolated points
// keep their previous volume (§6.5) and inactive wall points get 0, as for every definition. O(N).
#pragma once

#include "volumes/VolumeDefinition.hpp"

namespace conflux {

template <int D> class MassOverDensityVolume final : public VolumeDefinition<D> {
public:
    static constexpr const char* typeName = "massOverDensity";
    static constexpr const char* massField = "mass";

    explicit MassOverDensityVolume(double rho);

    const char* name() const override { return typeName; }
    void compute(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::vector<double>& volumes) const override;

    double rho() const { return rho_; }

private:
    double rho_;
};

extern template class MassOverDensityVolume<2>;
extern template class MassOverDensityVolume<3>;

} // namespace conflux
