// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/SpacingField.hpp"

#include "core/Error.hpp"
#include "core/Keys.hpp"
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

/// A zone's `h` or `hTable` (exactly one): the table, empty for a constant h. The table's times must
/// increase strictly (a repeated time would make h jump; a decreasing one is a typing error).
std::vector<std::pair<double, double>> readTable(const Dictionary& zone) {
    const bool hasH = zone.has("h"), hasTable = zone.has("hTable");
    if (hasH == hasTable)
        throw InputError(hasH ? zone.whereOf("hTable") : zone.where(), hasH ? "hTable" : "h",
                         hasH ? "either h or hTable, not both" : "h (a constant) or hTable (h in time)");
    if (hasH) return {};
    const SourceLocation where = zone.whereOf("hTable");
    const std::vector<Eigen::VectorXd> rows = zone.getVectorList("hTable", 2);
    if (rows.empty()) throw InputError(where, "hTable", "at least one (time h) pair", "()");
    std::vector<std::pair<double, double>> table;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const double t = rows[k][0], h = rows[k][1];
        std::ostringstream got;
        got << "(" << t << " " << h << ") at entry " << k;
        if (!std::isfinite(t)) throw InputError(where, "hTable", "finite times", got.str());
        if (k > 0 && !(t > table.back().first))
            throw InputError(where, "hTable", "strictly increasing times (time h) pairs", got.str());
        if (!(h > 0) || !std::isfinite(h)) throw InputError(where, "hTable", "values h > 0", got.str());
        table.emplace_back(t, h);
    }
    return table;
}

} // namespace

template <int D> SpacingField<D>::SpacingField(double h, std::vector<Zone> zones) : h_(h), zones_(std::move(zones)) {
    if (!(h > 0) || !std::isfinite(h)) throw std::invalid_argument("a finite h > 0");
    for (const Zone& z : zones_) {
        if (!z.shape) throw std::invalid_argument("a refinement zone with a shape");
        if (!(z.h > 0) || !std::isfinite(z.h)) throw std::invalid_argument("a finite zone h > 0");
        if (!(z.transition >= 0) || !std::isfinite(z.transition))
            throw std::invalid_argument("a finite zone transition >= 0");
        for (std::size_t k = 0; k < z.hTable.size(); ++k) {
            const auto [t, hk] = z.hTable[k];
            if (!std::isfinite(t) || (k > 0 && !(t > z.hTable[k - 1].first)))
                throw std::invalid_argument("zone h table times finite and strictly increasing");
            if (!(hk > 0) || !std::isfinite(hk)) throw std::invalid_argument("zone h table values finite and > 0");
        }
    }
}

template <int D> const Keys& SpacingField<D>::keys() {
    // Both are function-local statics: `spacing` refers to `zone` by address.
    static const Keys zone = [] {
        Keys k("refinementZone", "a region of finer spacing");
        k.selected("shape", "the region, { type ...; } (see -printDict shape)", shapeSelector<D>()).required();
        k.scalar("h", "smoothing length inside the region [m] (or hTable)").optional().positive();
        k.vectorList("hTable", "smoothing length inside the region in time, ((t0 h0) (t1 h1) ...) [s m]: linear "
                               "between entries, the end values beyond (or h)")
            .optional()
            .size(2);
        k.scalar("transition", "distance outside the region over which h blends back to the base value [m]; 0: sharp")
            .defaultValue("0")
            .min(0);
        k.word("frame", "a body of constant/geometry the region moves with (the shape where the body is at t = 0); "
                        "without: fixed in space")
            .optional();
        return k;
    }();
    static const Keys spacing = [] {
        Keys k("spacing", "the smoothing length h(x): a base value and refinement zones (the minimum applies)");
        k.scalar("h", "smoothing length outside every refinement zone [m]").required().positive();
        k.dictList("refinementZones",
                   "regions of finer spacing, each { shape {...}; h ...; (or hTable (...);) transition ...; }", zone)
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
            const std::vector<std::pair<double, double>> table = readTable(*z);
            Zone zone{makeShape<D>(z->subDict("shape")), table.empty() ? z->get<double>("h") : interpolate(table, 0),
                      z->get<double>("transition"), table, z->has("frame") ? z->get<std::string>("frame") : std::string(),
                      z->has("frame") ? z->whereOf("frame") : SourceLocation{}};
            // The finest h the zone ever asks for decides the warnings.
            double finest = zone.h;
            for (const auto& [t, hk] : table)
                finest = std::min(finest, hk);
            // The blend's steepest slope is 1.5 (h - h_zone) / transition, at mid-transition.
            const double gentle = 1.5 * (h - finest) / maxSlope;
            std::ostringstream message;
            message << z->where().str() << ": refinement zone with " << (table.empty() ? "h " : "smallest h ")
                    << finest << " and transition " << zone.transition;
            if (finest >= h) {
                message << ": h is not below the base h " << h << ", so the zone has no effect";
                Log::warning(message.str());
            } else if (zone.transition < gentle) {
                if (zone.transition == 0)
                    message << ": h jumps from " << h << " to " << finest << " at the zone's boundary";
                else
                    message << ": h changes with slope up to " << 1.5 * (h - finest) / zone.transition;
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
        const double outside = std::max(0.0, z.shape->signedDistance(z.frame.empty() ? x : z.placement.origin(x)));
        // A sharp zone (transition 0) is the zone's h on and inside its boundary, the base beyond.
        const double t = z.transition > 0 ? outside / z.transition : (outside > 0 ? 1.0 : 0.0);
        h = std::min(h, z.h + (h_ - z.h) * smoothstep(t));
    }
    return h;
}

template <int D> double SpacingField<D>::interpolate(const Table& table, double t) {
    if (table.empty()) throw std::invalid_argument("SpacingField::interpolate: an empty table");
    if (t <= table.front().first) return table.front().second;
    if (t >= table.back().first) return table.back().second;
    const auto next = std::upper_bound(table.begin(), table.end(), t,
                                       [](double value, const std::pair<double, double>& e) { return value < e.first; });
    const auto prev = next - 1;
    const double s = (t - prev->first) / (next->first - prev->first);
    return prev->second + s * (next->second - prev->second);
}

template <int D> SpacingField<D> SpacingField<D>::at(double t) const {
    SpacingField field = *this;
    for (Zone& z : field.zones_)
        if (!z.hTable.empty()) z.h = interpolate(z.hTable, t);
    return field;
}

template <int D> bool SpacingField<D>::moving() const {
    return std::any_of(zones_.begin(), zones_.end(), [](const Zone& z) { return !z.frame.empty(); });
}

template <int D>
SpacingField<D> SpacingField<D>::placed(const std::function<const RigidState<D>*(const std::string&)>& placementOf,
                                        const std::vector<std::string>& bodyNames) const {
    SpacingField field = *this;
    for (Zone& z : field.zones_) {
        if (z.frame.empty()) continue;
        const RigidState<D>* state = placementOf(z.frame);
        if (!state)
            throw InputError(z.frameAt, "frame",
                             "a body of constant/geometry (" + (bodyNames.empty() ? std::string("none") : joinWords(bodyNames)) + ")",
                             "'" + z.frame + "'");
        z.placement = *state;
    }
    return field;
}

template <int D> bool SpacingField<D>::timeVarying() const {
    return std::any_of(zones_.begin(), zones_.end(), [](const Zone& z) { return z.hTable.size() > 1; });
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
