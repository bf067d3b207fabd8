// SPDX-License-Identifier: GPL-3.0-or-later
// Point generation: boundary first, then the advancing-front interior fill (METHOD.md §8).
#include "cloud/PointGenerator.hpp"

#include "cloud/NodeIndex.hpp"
#include "geometry/Primitives.hpp"
#include "geometry/WallCrossing.hpp"
#include "core/Log.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

namespace conflux {

namespace {

constexpr double zeta = 1.0 - 1e-10; // proximity tolerance of the advancing front (Medusa's default)

template <int D>
std::string format(const Vec<D>& x) {
    std::ostringstream os;
    os << "(";
    for (int k = 0; k < D; ++k) os << (k ? " " : "") << x[k];
    os << ")";
    return os.str();
}

/// Unit directions of the advancing-front candidates around a point (METHOD.md §8.2): n points on a
/// randomly rotated circle in 2D; in 3D ⌊n/2⌋ latitudes with ⌈n sin φ⌉ points each.
template <int D>
void candidateDirections(std::mt19937_64& rng, int n, std::vector<Vec<D>>& out) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double pi = std::numbers::pi;
    out.clear();
    if constexpr (D == 2) {
        const double phi0 = 2 * pi * unit(rng);
        for (int k = 0; k < n; ++k) {
            const double phi = phi0 + 2 * pi * k / n;
            out.push_back(Vec<2>(std::cos(phi), std::sin(phi)));
        }
    } else {
        const double phi0 = pi * unit(rng);
        for (int i = 0; i < n / 2; ++i) {
            const double phi = std::fmod(phi0 + i * 2 * pi / n, pi);
            const int m = std::max(1, static_cast<int>(std::ceil(n * std::sin(phi))));
            const double theta0 = 2 * pi * unit(rng);
            for (int k = 0; k < m; ++k) {
                const double theta = theta0 + 2 * pi * k / m;
                out.push_back(Vec<3>(std::sin(phi) * std::cos(theta), std::sin(phi) * std::sin(theta), std::cos(phi)));
            }
        }
    }
}

/// Two unit tangents orthogonal to the unit normal n.
void tangents(const Vec<3>& n, Vec<3>& t1, Vec<3>& t2) {
    const Vec<3> a = std::abs(n.x()) < 0.9 ? Vec<3>::UnitX() : Vec<3>::UnitY();
    t1 = n.cross(a).normalized();
    t2 = n.cross(t1);
}

template <int D>
class Generator {
public:
    explicit Generator(const PointCloudSpec<D>& spec)
        : spec_(spec), rng_(spec.seed), wallRng_(spec.seed ^ 0x9e3779b97f4a7c15ull), index_(cloud_.positions()) {
        std::vector<std::shared_ptr<const Shape<D>>> thin;
        for (const auto& w : spec.walls)
            if (w.twoSided) thin.push_back(w.shape);
        thin_ = WallCrossing<D>(thin);
    }

    Cloud<D> run() {
        if (!spec_.fluid) return wallsOnly();
        const AxisBox<D> bounds = spec_.fluid->bounds();
        if (bounds.empty() || !bounds.finite())
            throw InputError(spec_.fluidWhere, "fluid", "a bounded, non-empty fluid region",
                             bounds.empty() ? "an empty region" : "an unbounded region");
        startWalls(bounds);
        fluidJunctions_.merge = 1e3 * onTolerance_;
        fluidBegin_ = cloud_.size();

        AxisBox<D> within = bounds;
        within.min.array() -= 0.01 * scale_;
        within.max.array() += 0.01 * scale_;
        BoundaryPieces<D> pieces;
        spec_.fluid->boundaryPieces(within, false, pieces);

        auto addFluidJunction = [this](const Vec<D>& x) { return addBoundaryPoint(x, Vec<D>::Zero()); };
        for (const Vec<D>& c : pieces.corners)
            if (onBoundary(c) && !onTwoSided(c)) addJunction(fluidJunctions_, c, Vec<D>::Zero(), -1, addFluidJunction);
        for (std::size_t k = 0; k < pieces.curves.size(); ++k) discretiseCurve(pieces.curves[k], static_cast<int>(k));
        if constexpr (D == 3) {
            resolveNormals3D(fluidBegin_, pieces, 1.0, fluidJunctions_.merge, *spec_.fluid);
            for (const auto& patch : pieces.patches) fillPatch(*patch);
        } else {
            resolveJunctionNormals2D(fluidJunctions_, 1.0, *spec_.fluid);
        }
        if (cloud_.size() == fluidBegin_ && plate_.empty())
            throw InputError(spec_.fluidWhere, "fluid", "a non-empty fluid region", "a region with no boundary");
        dryBegin_ = cloud_.size();
        discretiseDryWalls(bounds);
        dryEnd_ = cloud_.size();
        fillInterior();
        if (cloud_.count(PointKind::interior) == 0 && cloud_.size() - (dryEnd_ - dryBegin_) < 3)
            throw InputError(spec_.fluidWhere, "fluid", "a fluid region larger than the point spacing",
                             "a region no point fits in");
        checkWalls();
        splitThinWalls();
        sortAlongMortonCurve();
        return std::move(cloud_);
    }

private:
    /// No fluid region (its fluid enters through injectors): every wall's points, all dry.
    Cloud<D> wallsOnly() {
        AxisBox<D> bounds; // empty
        for (const auto& w : spec_.walls) {
            const AxisBox<D> b = w.shape->bounds();
            if (b.finite() && !b.empty()) bounds = bounds.unite(b);
        }
        if (bounds.empty())
            throw InputError(spec_.fluidWhere, "walls", "a bounded wall when the case has no fluid region", "only unbounded walls");
        startWalls(bounds);
        fluidBegin_ = dryBegin_ = cloud_.size();
        discretiseDryWalls(bounds);
        dryEnd_ = cloud_.size();
        splitThinWalls();
        sortAlongMortonCurve();
        return std::move(cloud_);
    }

    /// The scales and tolerances of a generation within `bounds`, the wall patches, and the thin walls' points
    /// first: the fluid's boundary points give way to them (tooClose).
    void startWalls(const AxisBox<D>& bounds) {
        scale_ = (bounds.max - bounds.min).maxCoeff();
        onTolerance_ = 1e-9 * std::max(scale_, 1e-300);
        wallTolerance_ = 1e-6 * spec_.spacingRatio * spec_.spacing.minimum();
        for (const auto& w : spec_.walls) cloud_.wallPatches().push_back(w.name);
        for (std::size_t w = 0; w < spec_.walls.size(); ++w)
            if (spec_.walls[w].twoSided) {
                const std::size_t begin = cloud_.size();
                discretiseDryWall(static_cast<int>(w), dryClip(bounds), true);
                plate_.resize(cloud_.size(), 0);
                std::fill(plate_.begin() + static_cast<std::ptrdiff_t>(begin), plate_.end(), 1);
            }
    }

    /// Corners and the ends of boundary runs of one pass (the fluid's boundary, or one wall's dry part).
    struct Junctions {
        std::vector<std::size_t> index;
        std::vector<Vec<D>> normalSum;
        std::vector<std::vector<int>> curves;
        double merge = 0; ///< a run end this close to a junction is that junction
    };

    /// A run [a, b] of a curve's parameter where the class is cls.
    struct Run {
        double a, b;
        int cls;
    };

    double spacing(const Vec<D>& x) const { return spec_.spacingRatio * spec_.spacing(x); }
    bool onBoundary(const Vec<D>& x) const { return spec_.fluid && nearer(*spec_.fluid, x, onTolerance_); }
    bool onWall(int w, const Vec<D>& x) const { return nearer(*spec_.walls[w].shape, x, wallTolerance_); }
    /// |signedDistance| <= tolerance, asking for the exact distance only where the cheap bound does not decide.
    static bool nearer(const Shape<D>& shape, const Vec<D>& x, double tolerance) {
        return std::abs(shape.signedDistanceBound(x)) <= tolerance && std::abs(shape.signedDistance(x)) <= tolerance;
    }

    /// The wall a boundary point lies on, or -1 (free surface).
    int wallOf(const Vec<D>& x) const {
        for (std::size_t w = 0; w < spec_.walls.size(); ++w)
            if (!spec_.walls[w].twoSided && onWall(static_cast<int>(w), x)) return static_cast<int>(w);
        return -1;
    }

    /// On a thin wall: the fluid's pass leaves it to the wall's own points.
    bool onTwoSided(const Vec<D>& x) const {
        for (std::size_t w = 0; w < spec_.walls.size(); ++w)
            if (spec_.walls[w].twoSided && onWall(static_cast<int>(w), x)) return true;
        return false;
    }

    bool tooClose(const Vec<D>& x, double radius) const { return index_.anyWithin(x, radius); }

    std::size_t addPoint(const Vec<D>& x, PointKind kind, const Vec<D>& normal, int patch) {
        const std::size_t i = cloud_.add(x, kind, normal, spec_.spacing(x), cloud_.nextId(), patch);
        index_.added();
        return i;
    }

    std::size_t addBoundaryPoint(const Vec<D>& x, const Vec<D>& normal) {
        const int wall = wallOf(x);
        return addPoint(x, wall >= 0 ? PointKind::wall : PointKind::freeSurface, normal, wall);
    }

    /// Corners and the ends of boundary runs: one point however many pieces meet there; the normal is
    /// the normalised sum of the meeting pieces' normals (resolved once all pieces are in).
    /// `curve` identifies the piece, so that a curve meeting a junction twice (two runs of different
    /// class ending there) adds its normal once. A junction where another point already stands (an
    /// acute corner's neighbour, or for a dry wall the fluid's point) adds nothing; `add(x)` adds the
    /// point and returns its index.
    template <class Add>
    void addJunction(Junctions& junctions, const Vec<D>& x, const Vec<D>& normal, int curve, Add&& add) {
        for (std::size_t j = 0; j < junctions.index.size(); ++j) {
            if ((cloud_.positions()[junctions.index[j]] - x).norm() <= junctions.merge) {
                auto& seen = junctions.curves[j];
                if (curve >= 0 && std::find(seen.begin(), seen.end(), curve) == seen.end()) {
                    seen.push_back(curve);
                    junctions.normalSum[j] += normal;
                }
                return;
            }
        }
        if (tooClose(x, zeta * spacing(x))) return;
        junctions.index.push_back(add(x));
        junctions.normalSum.push_back(curve >= 0 ? normal : Vec<D>::Zero());
        junctions.curves.push_back(curve >= 0 ? std::vector<int>{curve} : std::vector<int>{});
    }

    /// 2D junction normals: the normalised sum, else sign times the shape's normal.
    void resolveJunctionNormals2D(const Junctions& junctions, double sign, const Shape<D>& shape) {
        for (std::size_t j = 0; j < junctions.index.size(); ++j) {
            const Vec<D> n = junctions.normalSum[j];
            const Vec<D>& x = cloud_.positions()[junctions.index[j]];
            cloud_.normals()[junctions.index[j]] =
                n.norm() > 1e-12 ? Vec<D>(n.normalized()) : Vec<D>(sign * shape.normal(x));
        }
    }

    /// In 3D, the curve points and corners from `begin` on take the normalised sum of the normals of
    /// the patches they lie on, times sign (else sign times the shape's normal).
    void resolveNormals3D(std::size_t begin, const BoundaryPieces<D>& pieces, double sign, double tolerance,
                          const Shape<D>& shape) {
        for (std::size_t i = begin; i < cloud_.size(); ++i) {
            const Vec<D>& x = cloud_.positions()[i];
            Vec<D> sum = Vec<D>::Zero();
            for (const auto& patch : pieces.patches)
                if ((patch->project(x) - x).norm() <= tolerance) sum += patch->normal(x);
            cloud_.normals()[i] = sign * (sum.norm() > 1e-12 ? Vec<D>(sum.normalized()) : shape.normal(x));
        }
    }

    /// Class of a curve point: -2 off the fluid boundary, -1 free surface, w ≥ 0 on wall w.
    int classOf(const Vec<D>& x) const { return onBoundary(x) && !onTwoSided(x) ? wallOf(x) : -2; }

    /// Split a curve into runs of one class (on the fluid boundary, on one wall or free surface), then
    /// place points on each run at equal shares of ∫ds/Δx, so no spacing is below Δx.
    void discretiseCurve(const BoundaryCurve<D>& curve, int id) {
        bool loop = false;
        const std::vector<Run> runs = runsOf(curve, [this](const Vec<D>& x) { return classOf(x); }, loop);
        auto end = [&](const Vec<D>& x, const Vec<D>& n) {
            addJunction(fluidJunctions_, x, n, id,
                        [this](const Vec<D>& y) { return addBoundaryPoint(y, Vec<D>::Zero()); });
        };
        auto inner = [this](const Vec<D>& x, const Vec<D>& n) { addBoundaryPoint(x, n); };
        for (const Run& r : runs) placeOnRun(curve, r.a, r.b, loop, end, inner);
    }

    /// The runs [a, b] of equal class of a curve (classify(x) = -2: in no run), with their ends found by
    /// bisection between unequal samples. loop: the curve is closed and one run covers it all.
    template <class Classify>
    std::vector<Run> runsOf(const BoundaryCurve<D>& curve, Classify&& classify, bool& loop) const {
        const int samples = curveSamples(curve);
        std::vector<double> t(samples + 1);
        std::vector<int> cls(samples + 1);
        for (int k = 0; k <= samples; ++k) {
            t[k] = static_cast<double>(k) / samples;
            cls[k] = classify(curve.point(t[k]));
        }
        std::vector<Run> runs;
        int k = 0;
        while (k <= samples) {
            if (cls[k] == -2) { ++k; continue; }
            const int c = cls[k];
            double a = k == 0 ? 0.0 : bisect(curve, t[k - 1], t[k], c, classify);
            int e = k;
            while (e + 1 <= samples && cls[e + 1] == c) ++e;
            double b = e == samples ? 1.0 : bisect(curve, t[e + 1], t[e], c, classify);
            runs.push_back({a, b, c});
            k = e + 1;
        }
        loop = curve.closed && runs.size() == 1 && runs[0].a == 0.0 && runs[0].b == 1.0;
        // A closed curve whose first and last runs have the same class: they are one run across t = 0.
        if (curve.closed && runs.size() > 1 && runs.front().a == 0.0 && runs.back().b == 1.0 &&
            runs.front().cls == runs.back().cls) {
            runs.front().a = runs.back().a - 1.0; // parameters beyond [0, 1] wrap around
            runs.pop_back();
        }
        return runs;
    }

    int curveSamples(const BoundaryCurve<D>& curve) const {
        double length = 0;
        Vec<D> prev = curve.point(0);
        for (int k = 1; k <= 256; ++k) {
            const Vec<D> x = curve.point(k / 256.0);
            length += (x - prev).norm();
            prev = x;
        }
        const double dx = spec_.spacingRatio * spec_.spacing.minimum();
        return static_cast<int>(std::clamp(16.0 * length / dx, 256.0, 4e6));
    }

    /// The parameter between tOut (class ≠ c) and tIn (class c) where the class changes.
    template <class Classify>
    double bisect(const BoundaryCurve<D>& curve, double tOut, double tIn, int c, Classify&& classify) const {
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (tOut + tIn);
            (classify(curve.point(mid)) == c ? tIn : tOut) = mid;
        }
        return tIn;
    }

    static Vec<D> at(const BoundaryCurve<D>& curve, double t) { return curve.point(t < 0 ? t + 1 : (t > 1 ? t - 1 : t)); }

    /// Points on the run [a, b] at equal shares of ∫ds/Δx: the ends through end(x, normal) (not for a
    /// loop), the others through inner(x, normal) unless a point stands within ζΔx.
    template <class End, class Inner>
    void placeOnRun(const BoundaryCurve<D>& curve, double a, double b, bool loop, End&& end, Inner&& inner) {
        // Cumulative ∫ds/Δx along the run, on a fine parameter table.
        const int m = std::max(64, static_cast<int>(curveSamples(curve) * (b - a)));
        std::vector<double> t(m + 1), integral(m + 1, 0.0);
        Vec<D> prev = at(curve, a);
        t[0] = a;
        for (int k = 1; k <= m; ++k) {
            t[k] = a + (b - a) * k / m;
            const Vec<D> x = at(curve, t[k]);
            integral[k] = integral[k - 1] + (x - prev).norm() / spacing(0.5 * (x + prev));
            prev = x;
        }
        const double total = integral[m];
        const int segments = loop ? std::max(3, static_cast<int>(std::floor(total + 1e-9)))
                                  : std::max(1, static_cast<int>(std::floor(total + 1e-9)));
        auto parameterAt = [&](double target) {
            const auto it = std::lower_bound(integral.begin(), integral.end(), target);
            const std::size_t k = std::clamp<std::size_t>(it - integral.begin(), 1, m);
            const double w = (target - integral[k - 1]) / std::max(integral[k] - integral[k - 1], 1e-300);
            return t[k - 1] + w * (t[k] - t[k - 1]);
        };
        if (!loop) {
            end(at(curve, a), normalOn(curve, a));
            end(at(curve, b), normalOn(curve, b));
        }
        for (int s = loop ? 0 : 1; s < segments; ++s) {
            const double tp = parameterAt(total * s / segments);
            const Vec<D> x = at(curve, tp);
            if (tooClose(x, zeta * spacing(x))) continue;
            inner(x, normalOn(curve, tp));
        }
    }

    static Vec<D> normalOn(const BoundaryCurve<D>& curve, double t) {
        if (!curve.normal) return Vec<D>::Zero();
        return curve.normal(t < 0 ? t + 1 : (t > 1 ? t - 1 : t));
    }

    /// Cloud indices of the points on a patch (projection within `tolerance`).
    std::vector<std::size_t> pointsOn(const SurfacePatch& patch, double tolerance) const {
        std::vector<std::size_t> on;
        if constexpr (D == 3) {
            for (std::size_t i = 0; i < cloud_.size(); ++i)
                if ((patch.project(cloud_.positions()[i]) - cloud_.positions()[i]).norm() <= tolerance) on.push_back(i);
        }
        (void)patch;
        (void)tolerance;
        return on;
    }

    /// Advancing front on one smooth surface patch (3D), seeded by the points already on it.
    void fillPatch(const SurfacePatch& patch) {
        std::vector<std::size_t> front = pointsOn(patch, 1e3 * onTolerance_);
        auto accept = [this](const Vec<D>& q) { return onBoundary(q) && !onTwoSided(q); };
        if (front.empty()) {
            const auto seed = seedOn(patch, spec_.fluid->bounds(), rng_, accept);
            if (!seed) return;
            front.push_back(addBoundaryPoint(*seed, patch.normal(*seed)));
        }
        advanceOnPatch(patch, front, rng_, accept,
                       [this, &patch](const Vec<D>& q) { return addBoundaryPoint(q, patch.normal(q)); });
    }

    /// The surface front of Duh, Kosec & Slak on a patch (METHOD.md §8.3): every front point proposes
    /// `candidates` points one spacing away along the patch; a candidate is added (add(q) returns its
    /// index, which joins the front) when accept(q) holds and no point is within ζΔx.
    template <class Accept, class Add>
    void advanceOnPatch(const SurfacePatch& patch, std::vector<std::size_t>& front, std::mt19937_64& rng,
                        Accept&& accept, Add&& add) {
        if constexpr (D == 3) {
            std::uniform_real_distribution<double> angle(0.0, 2 * std::numbers::pi);
            for (std::size_t f = 0; f < front.size(); ++f) {
                const Vec<3> p = cloud_.positions()[front[f]];
                const double r = spacing(p);
                Vec<3> t1, t2;
                tangents(patch.normal(p), t1, t2);
                const double phi0 = angle(rng);
                for (int k = 0; k < spec_.candidates; ++k) {
                    const double phi = phi0 + 2 * std::numbers::pi * k / spec_.candidates;
                    const Vec<3> u = std::cos(phi) * t1 + std::sin(phi) * t2;
                    // Step along the tangent so that the chord to the projected point is r: on a curved
                    // patch the projection shortens it, and the spacing guarantee is about chords.
                    double step = r;
                    Vec<3> q = patch.project(p + step * u);
                    for (int it = 0; it < 30; ++it) {
                        const double chord = (q - p).norm();
                        // Clamped onto the patch rim (not a new direction), or converged well inside ζ.
                        if (chord < 0.5 * r || std::abs(chord - r) <= 1e-13 * r) break;
                        step *= r / chord;
                        q = patch.project(p + step * u);
                    }
                    if ((q - p).norm() < 0.5 * r || !accept(q) || tooClose(q, zeta * r)) continue;
                    front.push_back(add(q));
                }
            }
        }
        (void)patch;
        (void)front;
        (void)rng;
        (void)accept;
        (void)add;
    }

    /// A point of the patch where accept() holds, free of other points (for patches without edges):
    /// the patch's seed, else projections of random points of `box`.
    template <class Accept>
    std::optional<Vec<D>> seedOn(const SurfacePatch& patch, const AxisBox<D>& box, std::mt19937_64& rng,
                                 Accept&& accept) {
        if constexpr (D == 3) {
            const Vec<3> s = patch.seed();
            if (accept(s) && !tooClose(s, zeta * spacing(s))) return s;
            std::uniform_real_distribution<double> unit(0.0, 1.0);
            for (int attempt = 0; attempt < 1000; ++attempt) {
                Vec<3> x;
                for (int k = 0; k < 3; ++k) x[k] = box.min[k] + unit(rng) * (box.max[k] - box.min[k]);
                const Vec<3> q = patch.project(x);
                if (accept(q) && !tooClose(q, zeta * spacing(q))) return q;
            }
        }
        (void)patch;
        (void)box;
        (void)rng;
        (void)accept;
        return std::nullopt;
    }

    /// Class of a point of wall w's pieces: 0 dry (on the wall, outside the fluid), -1 wet (on the
    /// wall and the fluid boundary: the fluid's pass placed its points), -2 neither. "On the wall" is
    /// tighter here than for wallOf, so that the ends of runs found by bisection (corners of CSG walls)
    /// are as close to the true corners as the fluid's are.
    int dryClassOf(int w, const Vec<D>& x) const {
        if (!nearer(*spec_.walls[w].shape, x, dryTolerance_)) return -2;
        if (!spec_.fluid) return 0;
        double d = spec_.fluid->signedDistanceBound(x);
        if (std::abs(d) <= onTolerance_) d = spec_.fluid->signedDistance(x);
        return d > onTolerance_ ? 0 : (d >= -onTolerance_ ? -1 : -2);
    }

    /// The dry rest of every `wallPoints whole` wall (METHOD.md §7.6, §8.3). Unbounded walls are
    /// clipped to the box of the fluid and the bounded walls, enlarged by 3 h.
    void discretiseDryWalls(const AxisBox<D>& fluidBounds) {
        const AxisBox<D> clip = dryClip(fluidBounds);
        for (std::size_t w = 0; w < spec_.walls.size(); ++w)
            if (spec_.walls[w].points == WallPoints::whole && !spec_.walls[w].twoSided)
                discretiseDryWall(static_cast<int>(w), clip, false);
    }

    AxisBox<D> dryClip(const AxisBox<D>& fluidBounds) const {
        AxisBox<D> clip = fluidBounds;
        for (const auto& wall : spec_.walls) {
            const AxisBox<D> b = wall.shape->bounds();
            if (b.finite() && !b.empty()) clip = clip.unite(b);
        }
        clip.min.array() -= 3 * spec_.spacing.maximum();
        clip.max.array() += 3 * spec_.spacing.maximum();
        return clip;
    }

    /// Wall w's corners, then its curves' dry runs, then (3D) the dry parts of its patches, all as
    /// wall points of patch w with normals pointing out of the fluid side. everything: the whole surface (a thin
    /// wall, whose normals are then its own orientation's; splitThinWalls makes the two sides of them).
    void discretiseDryWall(int w, const AxisBox<D>& clip, bool everything) {
        const WallSurface<D>& wall = spec_.walls[w];
        AxisBox<D> within = wall.shape->bounds();
        if (within.finite() && !within.empty()) {
            const double pad = 0.01 * (within.max - within.min).maxCoeff();
            within.min.array() -= pad;
            within.max.array() += pad;
        } else {
            within = clip;
        }
        BoundaryPieces<D> pieces;
        wall.shape->boundaryPieces(within, false, pieces);
        const double sign = wall.fluidInside || everything ? 1.0 : -1.0; // out of the fluid side
        Junctions junctions;
        dryTolerance_ = std::min(wallTolerance_, 1e-9 * (within.max - within.min).maxCoeff());
        junctions.merge = 1e-6 * (within.max - within.min).maxCoeff();
        const std::size_t begin = cloud_.size();
        auto addJunctionPoint = [this, w](const Vec<D>& x) { return addPoint(x, PointKind::wall, Vec<D>::Zero(), w); };
        auto classify = [this, w, everything](const Vec<D>& x) {
            if (!everything) return dryClassOf(w, x);
            return nearer(*spec_.walls[w].shape, x, dryTolerance_) ? 0 : -2;
        };

        for (const Vec<D>& c : pieces.corners)
            if (classify(c) != -2) addJunction(junctions, c, Vec<D>::Zero(), -1, addJunctionPoint);
        for (std::size_t k = 0; k < pieces.curves.size(); ++k) {
            const BoundaryCurve<D>& curve = pieces.curves[k];
            bool loop = false;
            const std::vector<Run> runs = runsOf(curve, classify, loop);
            auto end = [&](const Vec<D>& x, const Vec<D>& n) {
                addJunction(junctions, x, sign * n, static_cast<int>(k), addJunctionPoint);
            };
            auto inner = [&](const Vec<D>& x, const Vec<D>& n) { addPoint(x, PointKind::wall, sign * n, w); };
            for (const Run& r : runs)
                if (r.cls == 0) placeOnRun(curve, r.a, r.b, loop, end, inner);
        }
        if constexpr (D == 3) {
            resolveNormals3D(begin, pieces, sign, junctions.merge, *wall.shape);
            auto accept = [&](const Vec<D>& q) { return classify(q) == 0; };
            for (const auto& patch : pieces.patches) {
                std::vector<std::size_t> front = pointsOn(*patch, junctions.merge);
                auto add = [&](const Vec<D>& q) { return addPoint(q, PointKind::wall, sign * patch->normal(q), w); };
                if (front.empty()) {
                    const auto seed = seedOn(*patch, within, wallRng_, accept);
                    if (!seed) continue;
                    front.push_back(add(*seed));
                }
                advanceOnPatch(*patch, front, wallRng_, accept, add);
            }
        } else {
            resolveJunctionNormals2D(junctions, sign, *wall.shape);
        }
    }

    /// Closer than d to the fluid's boundary. Interior points keep half a spacing from it: in 3D the gaps
    /// between boundary points let candidates in at 0.17 Δx from a wall, where the solver's point
    /// management deletes them and their stencils are near-singular. (In 2D no candidate comes that close.)
    bool nearFluidBoundary(const Vec<D>& x, double d) const {
        if (std::abs(spec_.fluid->signedDistanceBound(x)) >= d) return false; // a lower bound
        return (x - spec_.fluid->closestPoint(x)).norm() < d;
    }

    /// The advancing front into the fluid, seeded by every point on the fluid boundary (METHOD.md §8.1);
    /// dry wall points only keep candidates at a distance.
    void fillInterior() {
        std::vector<Vec<D>> directions;
        std::vector<Vec<D>> parents;
        for (std::size_t cur = 0; cur < cloud_.size(); ++cur) {
            const Vec<D> p = cloud_.positions()[cur];
            const double r = spacing(p);
            parents.clear();
            if (cur < plate_.size() && plate_[cur]) {
                // A thin wall's point expands into the fluid on each side it has fluid, from just off that side.
                const Vec<D> m = cloud_.normals()[cur];
                for (double side : {1.0, -1.0})
                    if (spec_.fluid->inside(p + side * 1e-6 * r * m)) parents.push_back(p + side * 1e-6 * r * m);
            } else if (!(cur >= dryBegin_ && cur < dryEnd_ && !onBoundary(p))) {
                parents.push_back(p);
            }
            for (const Vec<D>& from : parents) {
                candidateDirections<D>(rng_, spec_.candidates, directions);
                for (const Vec<D>& u : directions) {
                    const Vec<D> c = p + r * u;
                    if (!spec_.fluid->inside(c) || tooClose(c, zeta * r) || nearFluidBoundary(c, 0.5 * r)) continue;
                    if (!thin_.empty() && (thin_.distance(c) < 0.5 * r || thin_.crosses(from, c))) continue;
                    addPoint(c, PointKind::interior, Vec<D>::Zero(), -1);
                }
            }
        }
    }

    /// Each point of a thin wall becomes two, 1e-3 Δx off either side, each with the normal from its side into
    /// the wall (out of the fluid there).
    void splitThinWalls() {
        const std::size_t n = plate_.size();
        for (std::size_t i = 0; i < n; ++i) {
            if (!plate_[i]) continue;
            const Vec<D> p = cloud_.positions()[i];
            const Vec<D> m = cloud_.normals()[i];
            // Where the thin wall stands on another wall (a plate on the floor) its points are corners of that
            // wall too: their normals are the sums of the two, as at a tank's corner.
            Vec<D> other = Vec<D>::Zero();
            for (const WallSurface<D>& w : spec_.walls)
                if (!w.twoSided && nearer(*w.shape, p, wallTolerance_))
                    other += (w.fluidInside ? 1.0 : -1.0) * w.shape->normal(p);
            auto corner = [&](const Vec<D>& side) { return other.isZero() ? side : Vec<D>((side + other).normalized()); };
            const double offset = 1e-3 * spacing(p);
            cloud_.positions()[i] = p + offset * m;
            cloud_.normals()[i] = corner(-m);
            addPoint(p - offset * m, PointKind::wall, corner(m), cloud_.patch()[i]);
        }
    }

    /// The fluid must be on the fluid side of every wall: inside containers, outside solid bodies
    /// (checked on the fluid's points; dry wall points may lie beyond other walls).
    void checkWalls() const {
        for (const auto& wall : spec_.walls) {
            if (wall.twoSided) continue;
            for (std::size_t i = 0; i < cloud_.size(); ++i) {
                if ((i >= dryBegin_ && i < dryEnd_) || (i < plate_.size() && plate_[i])) continue;
                const Vec<D>& x = cloud_.positions()[i];
                // The bound's sign is exact: only a point on the wrong side needs the distance itself.
                const double b = wall.shape->signedDistanceBound(x);
                if (wall.fluidInside ? b <= 0 : b >= 0) continue;
                const double d = wall.shape->signedDistance(x);
                if (wall.fluidInside ? d > wallTolerance_ : d < -wallTolerance_)
                    throw InputError(wall.where, "walls", "a fluid region " + std::string(wall.fluidInside ? "inside" : "outside") +
                                         " wall '" + wall.name + "'",
                                     "fluid at " + format<D>(x) + ", " + std::to_string(std::abs(d)) + " " +
                                         (wall.fluidInside ? "outside" : "inside") + " it");
            }
        }
    }

    /// Sort along a Morton (Z-order) curve and number the points in that order.
    void sortAlongMortonCurve() {
        const std::size_t n = cloud_.size();
        Vec<D> lo = cloud_.positions()[0], hi = lo;
        for (const Vec<D>& x : cloud_.positions()) { lo = lo.cwiseMin(x); hi = hi.cwiseMax(x); }
        const int bits = D == 2 ? 31 : 21;
        const double cells = std::ldexp(1.0, bits) - 1;
        const double extent = std::max((hi - lo).maxCoeff(), 1e-300);
        std::vector<std::pair<std::uint64_t, std::size_t>> keys(n);
        for (std::size_t i = 0; i < n; ++i) {
            std::uint64_t key = 0;
            const Vec<D> q = (cloud_.positions()[i] - lo) / extent * cells;
            for (int b = bits - 1; b >= 0; --b)
                for (int k = 0; k < D; ++k) key = (key << 1) | ((static_cast<std::uint64_t>(q[k]) >> b) & 1u);
            keys[i] = {key, i};
        }
        std::sort(keys.begin(), keys.end());
        std::vector<std::size_t> order(n);
        for (std::size_t i = 0; i < n; ++i) order[i] = keys[i].second;
        cloud_.reorder(order);
        for (std::size_t i = 0; i < n; ++i) cloud_.ids()[i] = static_cast<std::int64_t>(i);
    }

    const PointCloudSpec<D>& spec_;
    std::mt19937_64 rng_;     ///< the fluid's boundary and interior
    std::mt19937_64 wallRng_; ///< the dry walls (so that they leave the fluid's random sequence alone)
    Cloud<D> cloud_;
    NodeIndex<D> index_;
    Junctions fluidJunctions_;
    WallCrossing<D> thin_;                  ///< the thin walls, which the interior fill does not cross
    std::vector<char> plate_;               ///< per point: on a thin wall (before splitThinWalls)
    std::size_t fluidBegin_ = 0;            ///< the fluid's boundary points start here (after the thin walls')
    std::size_t dryBegin_ = 0, dryEnd_ = 0; ///< the dry wall points are [dryBegin_, dryEnd_)
    double scale_ = 1, onTolerance_ = 0, wallTolerance_ = 0;
    double dryTolerance_ = 0; ///< "on the wall" for the dry pass of the current wall
};

} // namespace

namespace {

/// The fluid region without the solid bodies (fluidSide outside) it overlaps, each overlap announced with its
/// volume (a paddle or a wheel dipping into the water: the water is what is around it). Overlaps are found on
/// a grid of the point spacing over the fluid's bounds; one that small is left to checkWalls.
template <int D>
PointCloudSpec<D> withoutOverlappedBodies(const PointCloudSpec<D>& spec) {
    if (!spec.fluid) return spec;
    const AxisBox<D> bounds = spec.fluid->bounds();
    if (bounds.empty() || !bounds.finite()) return spec; // run() reports it
    PointCloudSpec<D> out = spec;
    const double step = spec.spacingRatio * spec.spacing.minimum();
    Eigen::Array<long, D, 1> cells;
    for (int k = 0; k < D; ++k)
        cells[k] = std::max(1L, static_cast<long>(std::ceil((bounds.max[k] - bounds.min[k]) / step)));
    if (cells.template cast<double>().prod() > 1e8) return spec; // too fine a grid to afford: checkWalls decides
    for (const WallSurface<D>& wall : spec.walls) {
        if (wall.fluidInside || wall.twoSided) continue;
        long overlap = 0;
        Eigen::Array<long, D, 1> index = Eigen::Array<long, D, 1>::Zero();
        for (;;) {
            Vec<D> x;
            for (int k = 0; k < D; ++k)
                x[k] = bounds.min[k] + (static_cast<double>(index[k]) + 0.5) * (bounds.max[k] - bounds.min[k]) / cells[k];
            if (spec.fluid->inside(x) && wall.shape->inside(x)) ++overlap;
            int k = 0;
            while (k < D && ++index[k] == cells[k]) index[k++] = 0;
            if (k == D) break;
        }
        if (overlap == 0) continue;
        const double cell = ((bounds.max - bounds.min).array() / cells.template cast<double>()).prod();
        std::ostringstream os;
        os << wall.where.str() << ": the fluid region overlaps solid body '" << wall.name << "' (about "
           << static_cast<double>(overlap) * cell << (D == 2 ? " m^2" : " m^3")
           << "): the fluid is taken as the region outside it";
        Log::warning(os.str());
        out.fluid = std::make_shared<Difference<D>>(
            std::vector<typename Csg<D>::Operand>{out.fluid, wall.shape});
    }
    return out;
}

} // namespace

template <int D>
Cloud<D> generatePointCloud(const PointCloudSpec<D>& spec) {
    // A spacing far too fine for the region (h 1e-5 in the dam break: 5e8 points) grew memory by 15 MB/s with no
    // word: estimate first.
    const double estimate = estimatedFluidPoints(spec);
    if (estimate > spec.maxPoints) {
        std::ostringstream got;
        got.precision(2);
        got << "about " << estimate << " fluid points (the fluid's volume over (spacingRatio h)^" << D
            << "); raise maxPoints in pointCloudDict to generate them anyway";
        throw InputError(spec.spacingWhere, "spacing", "a spacing that asks for at most maxPoints = " +
                                                           std::to_string(static_cast<long long>(spec.maxPoints)) + " points",
                         got.str());
    }
    const PointCloudSpec<D> clipped = withoutOverlappedBodies(spec);
    return Generator<D>(clipped).run();
}

template Cloud<2> generatePointCloud<2>(const PointCloudSpec<2>&);
template Cloud<3> generatePointCloud<3>(const PointCloudSpec<3>&);

} // namespace conflux
