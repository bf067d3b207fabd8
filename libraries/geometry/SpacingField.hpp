// SpacingField: the smoothing length h(x): a uniform value plus refinement zones, taken as the minimum.
//
// Usage:
//     spacing
//     {
//         h       0.01;                 // h outside every zone [m]
//         refinementZones
//         (
//             { shape { type sphere; centre (0.5 0.5); radius 0.1; } h 0.005; transition 0.05; }
//         );
//     }
//     SpacingField<2> h = SpacingField<2>::fromDict(dict.subDict("spacing"));
//     double hx = h(x);
//
// Notes: inside a zone h is the zone's h; over `transition` outside it h blends smoothly (C1 smoothstep
// of the distance to the zone) back to the base value. h(x) is the minimum of the base value and every
// zone's blended value, so a zone refines only. Point generation wants |grad h| <~ 0.3: fromDict warns
// when a zone's transition is steeper (1.5 (h_base - h_zone) / transition > 0.3).
#pragma once

#include "geometry/Shape.hpp"

namespace conflux {

template <int D>
class SpacingField {
public:
    struct Zone {
        std::shared_ptr<const Shape<D>> shape;
        double h;
        double transition;
    };

    explicit SpacingField(double h, std::vector<Zone> zones = {});

    /// Keys of the `spacing` dictionary (for checking and -printDict).
    static const Keys& keys();
    static SpacingField fromDict(const Dictionary& dict);

    double operator()(const Vec<D>& x) const;
    double base() const { return h_; }
    /// The smallest h anywhere (base and zones).
    double minimum() const;
    /// The largest h anywhere.
    double maximum() const;
    const std::vector<Zone>& zones() const { return zones_; }

private:
    double h_;
    std::vector<Zone> zones_;
};

extern template class SpacingField<2>;
extern template class SpacingField<3>;

} // namespace conflux
