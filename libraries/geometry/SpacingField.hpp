// SPDX-License-Identifier: GPL-3.0-or-later
// SpacingField: the smoothing length h(x, t): a uniform value plus refinement zones, taken as the minimum;
// a zone's h is a constant or a table in time (adaptive refinement and coarsening).
//
// Usage:
//     spacing
//     {
//         h       0.01;                 // h outside every zone [m]
//         refinementZones
//         (
//             { shape { type sphere; centre (0.5 0.5); radius 0.1; } h 0.005; transition 0.05; }
//             // h in time: (time h) pairs, linear between them, held at the end values beyond
//             { shape { type box; min (0.2 0.2); max (0.4 0.4); } hTable ((0 0.01) (1 0.005) (2 0.01)); transition 0.05; }
//             // moving with body `car` of constant/geometry (the shape where the car is at t = 0)
//             { shape { type box; min (1 0); max (5 0.6); } h 0.05; transition 0.2; frame car; }
//         );
//     }
//     SpacingField<2> h = SpacingField<2>::fromDict(dict.subDict("spacing"));   // the field at t = 0
//     double hx = h(x);
//     SpacingField<2> now = h.at(t);                                                 // the field at time t
//     now = now.placed(placementOf, bodyNames);                                      // its zones where their bodies are
//
// Notes: inside a zone h is the zone's h; over `transition` outside it h blends smoothly (C1 smoothstep
// of the distance to the zone) back to the base value. h(x) is the minimum of the base value and every
// zone's blended value, so a zone refines only (a table value above the base h leaves the base). A zone
// has either `h` or `hTable`; the table's times increase strictly. fromDict returns the field at t = 0
// (what pointCloudGenerate discretises); at(t) re-evaluates every table at t and keeps the tables, so a
// field at one time can be moved to another. A zone with `frame BODY;` rides with that body (adaptive refinement
// near a moving part): placed() puts it where the body is (the placement of its walls; at t = 0 the zone as
// written), and an unknown body is an InputError at the zone's `frame` entry. Point generation wants |grad h| <~ 0.3: fromDict warns
// when a zone's transition is steeper (1.5 (h_base - h_zone) / transition > 0.3, h_zone the smallest
// value of its table).
#pragma once

#include "core/Error.hpp"
#include "geometry/RigidMotion.hpp"
#include "geometry/Shape.hpp"

#include <functional>
#include <string>

#include <utility>
#include <vector>

namespace conflux {

template <int D>
class SpacingField {
public:
    /// (time, h) pairs with strictly increasing times.
    using Table = std::vector<std::pair<double, double>>;

    struct Zone {
        // A constructor rather than a default member initialiser for hTable: GCC 12 crashes (internal
        // compiler error in nothrow_spec_p) on the latter in a class template's nested aggregate.
        Zone(std::shared_ptr<const Shape<D>> shape, double h, double transition, Table hTable = {}, std::string frame = {},
             SourceLocation frameAt = {})
            : shape(std::move(shape)), h(h), transition(transition), hTable(std::move(hTable)), frame(std::move(frame)),
              frameAt(std::move(frameAt)), placement() {}
        std::shared_ptr<const Shape<D>> shape;
        double h; ///< the zone's h at the field's time
        double transition;
        Table hTable; ///< h in time; empty: h is constant
        std::string frame;      ///< the body it moves with (empty: fixed in space)
        SourceLocation frameAt; ///< where `frame` was given
        RigidState<D> placement; ///< where the body is (identity: as written)
    };

    explicit SpacingField(double h, std::vector<Zone> zones = {});

    /// Keys of the `spacing` dictionary (for checking and -printDict).
    static const Keys& keys();
    static SpacingField fromDict(const Dictionary& dict);

    double operator()(const Vec<D>& x) const;
    /// The field at time t: every zone with a table takes its value at t.
    SpacingField at(double t) const;
    /// Whether some zone's h changes in time.
    bool timeVarying() const;
    /// Whether some zone moves with a body.
    bool moving() const;
    /// The field with each moving zone where its body is: placementOf(body), the body's placement now (null for a
    /// body it does not know: an InputError at the zone's `frame` entry naming bodyNames).
    SpacingField placed(const std::function<const RigidState<D>*(const std::string&)>& placementOf,
                        const std::vector<std::string>& bodyNames) const;
    /// The table's value at t: linear between entries, the end values beyond them.
    static double interpolate(const Table& table, double t);
    double base() const { return h_; }
    /// The smallest h anywhere (base and zones) at the field's time.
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
