// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/Injectors.hpp"

#include "core/Error.hpp"
#include "core/Log.hpp"
#include "flow/FlowFieldNames.hpp"
#include "geometry/Primitives.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

namespace conflux {

using namespace flowFields;

template <int D> double dropVolume(double diameter) {
    const double r = 0.5 * diameter;
    return D == 3 ? 4.0 / 3.0 * std::numbers::pi * r * r * r : std::numbers::pi * r * r;
}

namespace {

template <int D> std::string written(const Vec<D>& x) {
    std::ostringstream os;
    os << "(" << x.transpose() << ")";
    return os.str();
}

/// How far x lies from the wall on its fluid side (negative: on the wrong side).
template <int D> double clearance(const WallSurface<D>& wall, const Vec<D>& x) {
    const double d = wall.shape->signedDistance(x);
    if (wall.twoSided) return std::abs(d);
    return wall.fluidInside ? -d : d;
}

/// Drops of one diameter released at a fixed period at given centres (in turn) or at random in a region.
template <int D> class Drops final : public Injector<D> {
public:
    Drops(const std::string& name, const Dictionary& d) : Injector<D>(name, d.where()) {
        diameter_ = d.get<double>("diameter");
        const bool hasPositions = d.has("positions"), hasRegion = d.has("region");
        if (hasPositions == hasRegion)
            throw InputError(d.where(), hasPositions ? "region" : "positions",
                             "either positions (the centres, taken in turn) or region (drawn at random in it)",
                             hasPositions ? "both" : "neither");
        if (hasPositions) {
            positionsAt_ = d.whereOf("positions");
            for (const Eigen::VectorXd& p : d.getVectorList("positions", D)) positions_.push_back(p.head<D>());
            if (positions_.empty())
                throw InputError(positionsAt_, "positions", "at least one centre", "an empty list");
        } else {
            regionAt_ = d.whereOf("region");
            region_ = makeShape<D>(d.subDict("region"));
            const AxisBox<D> b = region_->bounds();
            if (b.empty() || !b.finite())
                throw InputError(regionAt_, "region", "a bounded, non-empty region", b.empty() ? "an empty one" : "an unbounded one");
        }
        seed_ = static_cast<std::uint64_t>(d.get<long>("seed"));
        const bool hasPeriod = d.has("period"), hasRate = d.has("rate");
        if (hasPeriod == hasRate)
            throw InputError(d.where(), hasPeriod ? "rate" : "period",
                             "either period (s between releases) or rate (drops per second)", hasPeriod ? "both" : "neither");
        period_ = hasPeriod ? d.get<double>("period") : 1.0 / d.get<double>("rate");
        start_ = d.get<double>("start");
        if (d.has("end")) {
            end_ = d.get<double>("end");
            if (end_ < start_)
                throw InputError(d.whereOf("end"), "end", "a time not before start (" + std::to_string(start_) + ")",
                                 std::to_string(end_));
        }
        if (d.has("velocity")) {
            const Eigen::VectorXd v = d.getVector("velocity", D);
            for (int k = 0; k < D; ++k) velocity_[k] = v[k];
        }
        std::ostringstream os;
        os << "Injector " << name << " (" << d.where().str() << "): drops of diameter " << diameter_ << " m every "
           << period_ << " s from t = " << start_;
        if (end_ < std::numeric_limits<double>::infinity()) os << " to " << end_;
        os << ", " << (region_ ? "at random in its region" : std::to_string(positions_.size()) + " centre(s) in turn")
           << ", velocity " << written<D>(velocity_) << " m/s";
        Log::info(os.str());
    }

    double firstRelease() const override { return start_; }
    std::int64_t releasesBefore(double t) const override {
        if (t <= start_) return 0;
        if (t > end_) return static_cast<std::int64_t>(std::floor((end_ - start_) / period_ + 1e-9)) + 1;
        return static_cast<std::int64_t>(std::ceil((t - start_) / period_ - 1e-9));
    }

    void check(const std::vector<WallSurface<D>>& walls, const PointCloudSpec<D>& geometry) const override {
        for (std::size_t k = 0; k < positions_.size(); ++k) {
            const std::string why = wallConflict(positions_[k], walls, geometry);
            if (!why.empty())
                throw InputError(positionsAt_, "positions", "centres at least d/2 + half a point spacing clear of every wall",
                                 "centre " + std::to_string(k) + " " + written<D>(positions_[k]) + ": " + why);
        }
    }

    std::vector<Release> inject(Cloud<D>& cloud, double t, const InjectionContext<D>& context) override {
        std::vector<Release> out;
        while (due(t)) {
            out.push_back(release(cloud, this->released_, context));
            ++this->released_;
        }
        return out;
    }

    // Due: start + k period <= t (to round-off of the time sum), not after end.
    bool due(double t) const override {
        const double slack = 1e-9 * period_;
        const double releaseAt = start_ + static_cast<double>(this->released_) * period_;
        return releaseAt <= t + slack && releaseAt <= end_ + slack;
    }

private:
    /// Why a drop centred at c would touch a wall ("" if it would not).
    std::string wallConflict(const Vec<D>& c, const std::vector<WallSurface<D>>& walls,
                             const PointCloudSpec<D>& geometry) const {
        const double need = 0.5 * diameter_ + 0.5 * geometry.spacingRatio * geometry.spacing(c);
        for (const WallSurface<D>& w : walls) {
            const double d = clearance(w, c);
            if (d < need) {
                std::ostringstream os;
                os << (d < 0 ? "on the wrong side of" : std::to_string(d) + " m from") << " wall '" << w.name << "' ("
                   << w.where.str() << "), less than d/2 + half a spacing = " << need << " m";
                return os.str();
            }
        }
        return {};
    }

    /// The fluid point that a drop centred at c would overlap (closer than d/2 + one spacing), or -1; a decomposed
    /// run looks at the own points and -2 says another rank has one.
    static std::ptrdiff_t overlapped(const Cloud<D>& cloud, const Vec<D>& c, double reach, const InjectionContext<D>& context) {
        std::ptrdiff_t found = -1;
        const std::size_t n = context.comm ? std::min(context.owned, cloud.size()) : cloud.size();
        for (std::size_t i = 0; i < n && found < 0; ++i)
            if (isFluidKind(cloud.kinds()[i]) && (cloud.positions()[i] - c).norm() < reach) found = static_cast<std::ptrdiff_t>(i);
        const bool anywhere = context.comm ? context.comm->max(found >= 0 ? 1 : 0) > 0 : found >= 0; // on every rank
        if (anywhere && found < 0) return -2;
        return found;
    }

    /// Release k's centre: the list in turn, or the k-th draw sequence in the region (the same in a restart).
    Vec<D> centreOf(std::int64_t k, int attempt) const {
        if (!region_) return positions_[static_cast<std::size_t>(k) % positions_.size()];
        std::mt19937_64 rng(seed_ * 0x9e3779b97f4a7c15ull + static_cast<std::uint64_t>(k) * 1000003ull +
                            static_cast<std::uint64_t>(attempt));
        const AxisBox<D> b = region_->bounds();
        auto uniform = [&rng] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
        for (int draw = 0; draw < 10000; ++draw) {
            Vec<D> x;
            for (int a = 0; a < D; ++a) x[a] = b.min[a] + uniform() * (b.max[a] - b.min[a]);
            // A flat region (a box of zero height: drops from a ceiling) has its bounds as its inside.
            if (region_->signedDistance(x) <= 1e-12 * (b.max - b.min).maxCoeff()) return x;
        }
        throw InputError(regionAt_, "region", "a region with room inside its bounds", "no point of 10000 draws inside it");
    }

    Release release(Cloud<D>& cloud, std::int64_t k, const InjectionContext<D>& context) {
        const double r = 0.5 * diameter_;
        Vec<D> c = Vec<D>::Zero();
        std::string why;
        const int attempts = region_ ? 100 : 1;
        for (int attempt = 0; attempt < attempts; ++attempt) {
            c = centreOf(k, attempt);
            why = wallConflict(c, context.walls, context.geometry);
            if (!why.empty()) continue;
            const double reach = r + context.geometry.spacingRatio * context.geometry.spacing(c);
            const std::ptrdiff_t i = overlapped(cloud, c, reach, context);
            if (i == -1) {
                why.clear();
                break;
            }
            std::ostringstream os;
            if (i == -2)
                os << "it would overlap the fluid there (a point of another rank is closer to its centre than d/2 + a "
                   << "point spacing = " << reach << " m)";
            else
                os << "it would overlap the fluid there: point " << i << " (id " << cloud.ids()[static_cast<std::size_t>(i)]
                   << ") at " << written<D>(cloud.positions()[static_cast<std::size_t>(i)]) << " is "
                   << (cloud.positions()[static_cast<std::size_t>(i)] - c).norm() << " m from its centre, less than d/2 + "
                   << "a point spacing = " << reach << " m";
            why = os.str();
        }
        if (!why.empty()) {
            std::ostringstream os;
            os << "injector " << this->name() << " (" << this->where().str() << "): drop " << k << " at t = "
               << start_ + static_cast<double>(k) * period_ << " s, centre " << written<D>(c)
               << (region_ ? " (the last of 100 draws)" : "") << ": " << why
               << "; lower the rate (a longer period) or spread the release positions";
            throw RuntimeError(os.str());
        }
        PointCloudSpec<D> spec;
        spec.fluid = std::make_shared<Sphere<D>>(c, r);
        spec.fluidWhere = this->where();
        spec.spacing = context.geometry.spacing;
        spec.spacingWhere = context.geometry.spacingWhere;
        spec.spacingRatio = context.geometry.spacingRatio;
        spec.candidates = context.geometry.candidates;
        spec.maxPoints = context.geometry.maxPoints;
        spec.seed = seed_ + static_cast<std::uint64_t>(k);
        const Cloud<D> drop = generatePointCloud(spec);
        Release out;
        out.injector = this->name();
        out.index = k;
        out.first = cloud.size();
        out.count = drop.size();
        out.volume = dropVolume<D>(diameter_);
        auto& v = cloud.vectorField(velocityName);
        auto& a = cloud.vectorField(accelerationName);
        for (std::size_t j = 0; j < drop.size(); ++j) {
            const std::size_t i = cloud.add(drop.positions()[j], drop.kinds()[j], drop.normals()[j], drop.h()[j]);
            v[i] = velocity_;
            a[i] = context.g; // free fall until the next flow step
        }
        return out;
    }

    double diameter_ = 0, period_ = 1, start_ = 0, end_ = std::numeric_limits<double>::infinity();
    std::vector<Vec<D>> positions_;
    std::shared_ptr<const Shape<D>> region_;
    SourceLocation positionsAt_, regionAt_;
    std::uint64_t seed_ = 1;
    Vec<D> velocity_ = Vec<D>::Zero();
};

template <int D> Keys dropsKeys() {
    Keys k("drops", "whole drops (spheres; discs in 2D) released at a fixed period, at rest or with a velocity");
    k.scalar("diameter", "the drop diameter [m]").required().positive();
    k.vectorList("positions", "the release centres, taken in turn (or region)").size(D).optional();
    k.selected("region", "release centres drawn at random in this shape (or positions)", shapeSelector<D>()).optional();
    k.integer("seed", "the random draws in the region and the point generator's seed (plus the release number)")
        .defaultValue("1")
        .min(0);
    k.scalar("period", "time between releases [s] (or rate)").positive().optional();
    k.scalar("rate", "releases per second [1/s] (or period)").positive().optional();
    k.scalar("start", "the time of the first release [s]").defaultValue("0");
    k.scalar("end", "no release after this time [s]; absent: to the end of the run").optional();
    k.vector("velocity", "the velocity of a new drop [m/s]; absent: at rest").size(D).optional();
    return k;
}

const Keys& injectionPropertiesKeys() {
    static const Keys keys = [] {
        Keys k("injectionProperties", "Fluid that enters the case (constant/injectionProperties)");
        k.anyDict("injectors", "one entry per injector: NAME { type drops; ... } (-printDict injector)").required();
        return k;
    }();
    return keys;
}

} // namespace

template <int D> const Selector<Injector<D>, const std::string&>& injectorSelector() {
    static const Selector<Injector<D>, const std::string&> table = [] {
        Selector<Injector<D>, const std::string&> t("injector", "fluid entering the case (constant/injectionProperties)");
        t.add("drops", dropsKeys<D>(),
              [](const Dictionary& d, const CheckContext&, const std::string& name) -> std::unique_ptr<Injector<D>> {
                  return std::make_unique<Drops<D>>(name, d);
              });
        return t;
    }();
    return table;
}

template <int D> Injectors<D>::Injectors(const Case& theCase, const PointCloudSpec<D>& geometry) {
    const std::filesystem::path file = theCase.constant("injectionProperties");
    if (!std::filesystem::exists(file)) return;
    file_ = file.string();
    const Dictionary d = injectionPropertiesKeys().check(theCase.readConstant("injectionProperties"), CheckContext{D});
    const Dictionary& list = d.subDict("injectors");
    for (const std::string& name : list.keys()) {
        if (!list.isDict(name))
            throw InputError(list.whereOf(name), name, "a sub-dictionary { type drops; ... }", "a value");
        injectors_.push_back(injectorSelector<D>().create(list.subDict(name), CheckContext{D}, name));
        injectors_.back()->check(geometry.walls, geometry);
    }
    if (injectors_.empty()) Log::warning(file_ + ": no injector in `injectors`: nothing enters");
}

template <int D>
std::vector<Release> Injectors<D>::inject(Cloud<D>& cloud, double t, const InjectionContext<D>& context) {
    std::vector<Release> out;
    for (auto& injector : injectors_)
        for (Release& r : injector->inject(cloud, t, context)) out.push_back(std::move(r));
    return out;
}

template <int D> bool Injectors<D>::due(double t) const {
    for (const auto& injector : injectors_)
        if (injector->due(t)) return true;
    return false;
}

template <int D> double Injectors<D>::firstRelease() const {
    double t = std::numeric_limits<double>::infinity();
    for (const auto& injector : injectors_) t = std::min(t, injector->firstRelease());
    return t;
}

template <int D> std::map<std::string, std::int64_t> Injectors<D>::state() const {
    std::map<std::string, std::int64_t> s;
    for (const auto& injector : injectors_) s[injector->name()] = injector->released();
    return s;
}

template <int D> void Injectors<D>::restore(const Dictionary* injected, double time) {
    for (auto& injector : injectors_) {
        if (injected && injected->has(injector->name())) {
            injector->restore(injected->get<long>(injector->name()));
            continue;
        }
        // New since the time was written: it starts with its first release after the restart time (releasing all
        // it would have released before at once would drop them into each other).
        const std::int64_t skipped = injector->releasesBefore(time);
        injector->restore(skipped);
        if (skipped > 0)
            Log::info("Injector " + injector->name() + " is new in this restart: its first " + std::to_string(skipped) +
                      " releases, before t = " + Case::timeName(time) + ", are skipped");
    }
}

template double dropVolume<2>(double);
template double dropVolume<3>(double);
template const Selector<Injector<2>, const std::string&>& injectorSelector<2>();
template const Selector<Injector<3>, const std::string&>& injectorSelector<3>();
template class Injectors<2>;
template class Injectors<3>;

} // namespace conflux
