// SPDX-License-Identifier: GPL-3.0-or-later
// SphereVolume: V_i is the volume of a disk (2D) / ball (3D) whose diameter is the local point
// spacing, d_i = spacingRatio h_i (or h_i itself): the seed's fallback for points whose cell is not
// defined (§4), here as a whole definition, for comparison and for clouds without a complex worth
// the name. It knows nothing of the fluid's shape, so Σ V_i misses the fluid volume by the packing
// of the cloud (measured in the unit tests: about -37 % in 2D and -63 % in 3D for the generated
// clouds at spacingRatio 0.37; see the ε_V table in tests/unit/volumes).
//
// Usage (the `volume` sub-dictionary):
//     volume { type sphere; diameterFrom spacing; spacingRatio 0.37; }
//
//     SphereVolume<2> def(SphereVolume<2>::Diameter::spacing, 0.37);
//     def.compute(cloud, complex, volumes);
//
// Keys: diameterFrom (spacing | h), default spacing: d_i = spacingRatio h_i, the spacing the point
// generator and the point management keep (METHOD.md §2.1; the cloud stores h, not the spacing);
// h: d_i = h_i. spacingRatio, default 0.37 (the generator's default Δx / h), in (0, 1]; used only
// with diameterFrom spacing.
//
// Notes: V_i = π d_i²/4 (2D), π d_i³/6 (3D). Isolated points keep their previous volume (§6.5) and
// inactive wall points get 0, as for every definition. O(N), no neighbours.
#pragma once

#include "volumes/VolumeDefinition.hpp"

namespace conflux {

template <int D> class SphereVolume final : public VolumeDefinition<D> {
public:
    static constexpr const char* typeName = "sphere";
    enum class Diameter { spacing, h };

    SphereVolume(Diameter from, double spacingRatio);

    const char* name() const override { return typeName; }
    void compute(const Cloud<D>& cloud, const FluidComplex<D>& complex, std::vector<double>& volumes) const override;

    /// The diameter h_i gives.
    double diameter(double h) const { return from_ == Diameter::spacing ? spacingRatio_ * h : h; }

private:
    Diameter from_;
    double spacingRatio_;
};

extern template class SphereVolume<2>;
extern template class SphereVolume<3>;

} // namespace conflux
