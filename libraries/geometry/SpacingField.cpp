#include "geometry/SpacingField.hpp"

#include "core/Log.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace conflux {

namespace {

/// The C1 smoothstep 3t^2 - 2t^3 on [0, 1], 1 beyond.
double smoothstep(double t) {
    if (t >= 1) return 1;
    return t * t * (3 - 2 * t);
}

/// The steepest |grad h| point generation copes with.
constexpr double maxSlope = 0.3;

} // namespace

template <int D> SpacingField<D>::SpacingField(double h, std::vector<Zone> zones) : h_(h), zones_(std::move(zones)) {
    if (!(h > 0) || !std::isfinite(h)) throw std::invalid_argument("a finite h > 0");
    for (const Zone& z : zones_) {
        if (!z.shape) throw std::invalid_argument("a refinement zone with a shape");
        if (!(z.h > 0) || !std::isfinite(z.h)) throw std::invalid_argument("a finite zone h > 0");
        if (!(z.transition >= 0) || !std::isfinite(z.transition))
            throw std::invalid_argument("a finite zone transition >= 0");
    }
}

template <int D> const Keys& SpacingField<D>::keys() {
    // Both are function-local statics: `spacing` refers to `zone` by address.
    static const Keys zone = [] {
        Keys k("refinementZone", "a region of finer spacing");
        k.selected("shape", "the region, { type ...; } (see -printDict shape)", shapeSelector<D>()).required();
        k.scalar("h", "smoothing length inside the region [m]").required().positive();
        k.scalar("transition", "distance outside the region over which h blends back to the base value [m]; 0: sharp")
            .defaultValue("0")
            .min(0);
        return k;
    }();
    static const Keys spacing = [] {
        Keys k("spacing", "the smoothing length h(x): a base value and refinement zones (the minimum applies)");
        k.scalar("h", "smoothing length outside every refinement zone [m]").required().positive();
        k.dictList("refinementZones", "regions of finer spacing, each { shape {...}; h ...; transition ...; }", zone)
            .optional();
        return k;
    }();
    return spacing;
}

template <int D> SpacingField<D> SpacingField<D>::fromDict(const Dictionary& dict) {
    const Dictionary d = keys().check(dict, CheckContext{.dimension = D});
    const double h = d.get<double>("h");
    std::vector<Zone> zones;
    if (d.has("refinementZones"))
        for (const Dictionary* z : d.dictList("refinementZones")) {
            Zone zone{makeShape<D>(z->subDict("shape")), z->get<double>("h"), z->get<double>("transition")};
            // The blend's steepest slope is 1.5 (h - h_zone) / transition, at mid-transition.
            const double gentle = 1.5 * (h - zone.h) / maxSlope;
            std::ostringstream message;
            message << z->where().str() << ": refinement zone with h " << zone.h << " and transition "
                    << zone.transition;
            if (zone.h >= h) {
                message << ": h is not below the base h " << h << ", so the zone has no effect";
                Log::warning(message.str());
            } else if (zone.transition < gentle) {
                if (zone.transition == 0)
                    message << ": h jumps from " << h << " to " << zone.h << " at the zone's boundary";
                else
                    message << ": h changes with slope up to " << 1.5 * (h - zone.h) / zone.transition;
                message << "; point generation wants |grad h| <= " << maxSlope << ", i.e. transition >= " << gentle;
                Log::warning(message.str());
            }
            zones.push_back(std::move(zone));
        }
    return SpacingField(h, std::move(zones));
}

template <int D> double SpacingField<D>::operator()(const Vec<D>& x) const {
    double h = h_;
    for (const Zone& z : zones_) {
        const double outside = std::max(0.0, z.shape->signedDistance(x));
        // A sharp zone (transition 0) is the zone's h on and inside its boundary, the base beyond.
        const double t = z.transition > 0 ? outside / z.transition : (outside > 0 ? 1.0 : 0.0);
        h = std::min(h, z.h + (h_ - z.h) * smoothstep(t));
    }
    return h;
}

template <int D> double SpacingField<D>::minimum() const {
    double h = h_;
    for (const Zone& z : zones_)
        h = std::min(h, z.h);
    return h;
}

template <int D> double SpacingField<D>::maximum() const {
    // Zones only refine, and away from every bounded zone h is the base value.
    return h_;
}

template class SpacingField<2>;
template class SpacingField<3>;

} // namespace conflux
