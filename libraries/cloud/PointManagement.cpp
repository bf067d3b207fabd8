// SPDX-License-Identifier: GPL-3.0-or-later
#include "cloud/PointManagement.hpp"

#include "geometry/WallCrossing.hpp"

#include "cloud/NodeIndex.hpp"
#include "core/Error.hpp"

#include <Eigen/LU>

// GCC 12 may see members of nanoflann's tree as used uninitialised after inlining (the bounding box is
// filled by buildIndex before any query reads it); see libraries/cloud/NodeIndex.cpp.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>
#include <utility>

namespace conflux {

// ---------------------------------------------------------------------------------------------------
// Settings
// ---------------------------------------------------------------------------------------------------

const Keys& pointManagementKeys() {
    static const Keys keys = [] {
        Keys k("pointManagement", "Merging, deletion and filling of points while they move (METHOD.md §7)");
        // rMin h must stay below the fresh spacing Δx = 0.37 h, or a fresh cloud is merged (§7.1). METHOD
        // infers 0.2. tutorials/damBreak takes 0.25 (measured there: close pairs near the floor make the
        // pressure systems ill-conditioned as the surge compresses the cloud); the coarse 3D dam break
        // with 0.25 gained 8 times its volume, so the default stays 0.2.
        k.scalar("rMin", "fluid points closer than rMin h are merged")
            .defaultValue("0.2")
            .positive()
            .max(1, false);
        // Apart from rMin: a 3D generator cloud has interior points half a spacing (0.185 h) from the walls,
        // which 0.25 would delete at once; 0.2 is the distance the dam break was stabilised with.
        k.scalar("wallDistance", "fluid points closer than wallDistance h to a wall surface or a wet wall point "
                                 "are deleted (a point pushed through a wall comes back to half of it)")
            .defaultValue("0.2")
            .positive()
            .max(1, false);
        // A fresh cloud's largest empty ball is ~0.39 h; rMax should stay below alphaFS (§6.2) so holes
        // are filled before they are taken for void.
        k.scalar("rMax", "holes (empty balls) of radius above rMax h are filled, and free-surface gaps above 2 rMax h")
            .defaultValue("0.45")
            .positive()
            .max(2);
        return k;
    }();
    return keys;
}

PointManagementSettings readPointManagementSettings(const Dictionary& pointManagement) {
    const Dictionary d = pointManagementKeys().check(pointManagement);
    PointManagementSettings s;
    s.rMin = d.get<double>("rMin");
    s.wallDistance = d.get<double>("wallDistance");
    s.rMax = d.get<double>("rMax");
    if (!(s.rMin < s.rMax)) {
        // Blame the key the user wrote (rMax when both are written or only rMax is).
        const bool blameMax = pointManagement.has("rMax");
        std::ostringstream expected, got;
        if (blameMax) {
            expected << "a scalar > rMin = " << s.rMin;
            got << s.rMax;
        } else {
            expected << "a scalar < rMax = " << s.rMax;
            got << s.rMin;
        }
        const std::string key = blameMax ? "rMax" : "rMin";
        throw InputError(pointManagement.whereOf(key), key, expected.str(), got.str());
    }
    return s;
}

namespace {

// ---------------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------------

bool isFluidKind(PointKind k) {
    return k == PointKind::interior || k == PointKind::freeSurface;
}

template <int D> struct PointsAdaptor {
    const std::vector<Vec<D>>& points;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t k) const { return points[i][k]; }
    template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};

/// A static k-d tree over a vector of positions (kept by reference), with a plain-distance radius query.
template <int D> class Tree {
public:
    explicit Tree(const std::vector<Vec<D>>& points)
        : adaptor_{points}, tree_(D, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}

    /// The indices with |x_j - x| < radius, with their squared distances (unsorted; `out` is reused).
    void within(const Vec<D>& x, double radius, std::vector<std::pair<std::uint32_t, double>>& out) const {
        out.clear();
        if (adaptor_.points.empty()) return;
        tree_.radiusSearch(x.data(), radius * radius, out, nanoflann::SearchParams(32, 0.0f, false));
    }

private:
    using Kd = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor<D>>,
                                                   PointsAdaptor<D>, D, std::uint32_t>;
    PointsAdaptor<D> adaptor_;
    Kd tree_;
};

/// Strictly on the fluid side of every wall.
template <int D> bool onFluidSide(const Vec<D>& x, const std::vector<WallSurface<D>>& walls) {
    for (const WallSurface<D>& w : walls) {
        const double s = w.shape->signedDistanceBound(x); // its sign is exact
        if (w.fluidInside ? !(s < 0) : !(s > 0)) return false;
    }
    return true;
}

/// Whether x lies in the simplex with corner positions p (barycentric coordinates >= -tol).
template <int D> bool insideSimplex(const Vec<D>& x, const std::array<Vec<D>, D + 1>& p) {
    Eigen::Matrix<double, D, D> a;
    for (int k = 0; k < D; ++k)
        a.col(k) = p[k + 1] - p[0];
    const Vec<D> lambda = a.partialPivLu().solve(x - p[0]);
    constexpr double tol = 1e-10;
    return (lambda.array() >= -tol).all() && lambda.sum() <= 1 + tol;
}

template <int D> std::array<Vec<D>, D + 1> cornersOf(const Simplex<D>& t, const std::vector<Vec<D>>& positions) {
    std::array<Vec<D>, D + 1> p;
    for (int k = 0; k <= D; ++k)
        p[k] = positions[t.vertices[k]];
    return p;
}

/// Whether x lies in simplex `s` or in one of the simplices sharing a face with it (found through the
/// fans of the face's first corner).
template <int D>
bool inSimplexOrNeighbour(const Vec<D>& x, std::size_t s, const FluidComplex<D>& complex,
                          const std::vector<Vec<D>>& positions) {
    const auto& simplices = complex.simplices();
    if (insideSimplex<D>(x, cornersOf(simplices[s], positions))) return true;
    const auto& offsets = complex.fanOffsets();
    const auto& fans = complex.fans();
    const auto& v = simplices[s].vertices;
    for (int omit = 0; omit <= D; ++omit) {
        std::array<std::uint32_t, D> face;
        for (int k = 0, m = 0; k <= D; ++k)
            if (k != omit) face[m++] = v[k];
        for (std::size_t f = offsets[face[0]]; f < offsets[face[0] + 1]; ++f) {
            const std::uint32_t other = fans[f];
            if (other == s) continue;
            const auto& w = simplices[other].vertices;
            const bool sharesFace = std::all_of(face.begin() + 1, face.end(), [&](std::uint32_t c) {
                return std::find(w.begin(), w.end(), c) != w.end();
            });
            if (!sharesFace) continue;
            if (insideSimplex<D>(x, cornersOf(simplices[other], positions))) return true;
            break; // a face has at most one other simplex
        }
    }
    return false;
}

/// The gap an open face leaves in the free surface: the centre and radius of the smallest circle that holds
/// its corners. In 2D that is the edge's midpoint and half its length. In 3D it is the triangle's
/// circumcircle only when the triangle is acute; an obtuse one (a flat sliver of the surface, common where
/// the surge stretches it) has a circumcircle much larger than the triangle, centred outside it, so the
/// circumradius flagged slivers as gaps and put their new points outside the fluid. With it, the 3D dam break
/// at h = 0.011 grew its volume by 24 % by t = 0.1 s, the point management adding 28 % (and only 0.04 % with
/// this step switched off); with the smallest circle, the management adds 0.6 %.
template <int D> std::pair<Vec<D>, double> surfaceGap(const OpenFace<D>& f, const std::vector<Vec<D>>& positions) {
    if constexpr (D == 3) {
        for (int k = 0; k < 3; ++k) { // the corner opposite each edge in turn
            const Vec<D>& c = positions[f.vertices[k]];
            const Vec<D>& a = positions[f.vertices[(k + 1) % 3]];
            const Vec<D>& b = positions[f.vertices[(k + 2) % 3]];
            if ((a - c).dot(b - c) <= 0) return {0.5 * (a + b), 0.5 * (a - b).norm()}; // right or obtuse at c
        }
    }
    return {f.centre, f.circumradius};
}

/// One proposed new point.
template <int D> struct Proposal {
    Vec<D> x;
    double radius; ///< circumradius (of the simplex or face): the processing order
    Vec<D> normal;
    std::size_t order; ///< tie-break for a deterministic result
};

} // namespace

// ---------------------------------------------------------------------------------------------------
// 1. Before triangulation: back to the fluid side of the walls (as they are placed now: moving bodies move them).
// ---------------------------------------------------------------------------------------------------

template <int D>
std::size_t keepInsideWalls(Cloud<D>& cloud, const std::vector<WallSurface<D>>& walls, double wallDistance) {
    std::size_t moved = 0;
    auto& x = cloud.positions();
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!isFluidKind(cloud.kinds()[i])) continue;
        const double offset = 0.5 * wallDistance * cloud.h()[i];
        bool changed = false;
        // A point pushed off one face of a corner may land on the other: repeat (≤ D passes needed).
        for (int pass = 0; pass < 4; ++pass) {
            bool any = false;
            for (const WallSurface<D>& w : walls) {
                const double s = w.shape->signedDistanceBound(x[i]); // exact sign, a lower bound on the distance
                const bool wrongSide = w.fluidInside ? !(s < 0) : !(s > 0);
                // signedDistance of CSG shapes is only a lower bound: measure the closest point itself.
                if (!wrongSide && std::abs(s) >= offset) continue;
                const Vec<D> c = w.shape->closestPoint(x[i]);
                if (!wrongSide && (x[i] - c).norm() >= offset) continue;
                const Vec<D> outward = w.shape->normal(c);
                x[i] = c + (w.fluidInside ? -offset : offset) * outward;
                any = changed = true;
            }
            if (!any) break;
        }
        if (changed) ++moved;
    }
    return moved;
}

// ---------------------------------------------------------------------------------------------------
// 2. After the complex is built: merge, near-wall deletion, holes, surface gaps (§7.2-7.3).
// ---------------------------------------------------------------------------------------------------

template <int D>
PointChanges<D> managePoints(Cloud<D>& cloud, const FluidComplex<D>& complex, const std::vector<WallSurface<D>>& walls,
                             const SpacingField<D>& spacing, const PointManagementSettings& settings) {
    const std::size_t n = cloud.size();
    if (complex.size() != n)
        throw RuntimeError("managePoints: the complex was built on " + std::to_string(complex.size()) +
                           " points, the cloud has " + std::to_string(n) + " (rebuild the complex first)");
    const double rMin = settings.rMin, rMax = settings.rMax, rWall = settings.wallDistance;
    PointChanges<D> out;
    out.remove.assign(n, false);

    // The complex describes the cloud as it was at the call; merging moves points, so keep that state.
    const std::vector<Vec<D>> x0 = cloud.positions();
    const std::vector<double> h0 = cloud.h();
    const std::vector<PointKind>& kind = cloud.kinds();

    std::vector<std::uint32_t> fluid; // cloud indices of the fluid points
    std::vector<Vec<D>> fluidX;
    std::vector<std::uint32_t> wet; // cloud indices of the active wall points
    std::vector<Vec<D>> wetX;
    double wetHMax = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (isFluidKind(kind[i])) {
            fluid.push_back(static_cast<std::uint32_t>(i));
            fluidX.push_back(x0[i]);
        } else if (kind[i] == PointKind::wall && complex.isActiveWall(i)) {
            wet.push_back(static_cast<std::uint32_t>(i));
            wetX.push_back(x0[i]);
            wetHMax = std::max(wetHMax, h0[i]);
        }
    }
    const Tree<D> fluidTree(fluidX);
    const Tree<D> wetTree(wetX);
    std::vector<std::pair<std::uint32_t, double>> found;

    // a. Merge (§7.2). Pair (i, j) with d < rMin h_ij, h_ij <= max(h_i, h_j): the query of radius
    //    rMin h from the point with the larger h (ties: the lower id) finds it, and only that one
    //    records it. Ids, not indices, order the pairs and choose the point kept: a decomposed run's ranks hold
    //    a point at other indices, and must take the same decision about it (in one cloud the ids increase with
    //    the index, so it is the same rule).
    const auto& ids = cloud.ids();
    struct Pair {
        double d2;
        std::uint32_t i, j; // cloud indices, ids[i] < ids[j]
    };
    std::vector<Pair> pairs;
    std::vector<std::shared_ptr<const Shape<D>>> thinShapes;
    for (const WallSurface<D>& w : walls)
        if (w.twoSided) thinShapes.push_back(w.shape);
    const WallCrossing<D> thin(thinShapes); // no merge through a plate
    for (std::size_t a = 0; a < fluid.size(); ++a) {
        const std::uint32_t i = fluid[a];
        fluidTree.within(x0[i], rMin * h0[i], found);
        for (const auto& [b, d2] : found) {
            const std::uint32_t j = fluid[b];
            if (j == i) continue;
            if (!(h0[i] > h0[j] || (h0[i] == h0[j] && ids[i] < ids[j]))) continue;
            if (d2 < rMin * rMin * 0.5 * (h0[i] * h0[i] + h0[j] * h0[j]) && (thin.empty() || !thin.crosses(x0[i], x0[j])))
                pairs.push_back({d2, ids[i] < ids[j] ? i : j, ids[i] < ids[j] ? j : i});
        }
    }
    std::sort(pairs.begin(), pairs.end(), [&](const Pair& p, const Pair& q) {
        return p.d2 != q.d2 ? p.d2 < q.d2 : (p.i != q.i ? ids[p.i] < ids[q.i] : ids[p.j] < ids[q.j]);
    });
    std::vector<bool> merged(n, false); // took part in a merge (kept or flagged)
    std::vector<std::string> scalarNames, vectorNames;
    // Extensive fields are not averaged: a mean of two masses would create or destroy mass.
    for (const auto& [name, field] : cloud.scalarFields())
        if (name != "mass" && name != "volume") scalarNames.push_back(name);
    for (const auto& [name, field] : cloud.vectorFields())
        vectorNames.push_back(name);
    for (const Pair& p : pairs) {
        if (merged[p.i] || merged[p.j]) continue;
        merged[p.i] = merged[p.j] = true;
        out.remove[p.j] = true;
        out.merged.push_back(p.i);
        ++out.report.merged;
        // A surface point merged with an interior one stays where it is: the midpoint would lie up to
        // rMin h / 2 inside the fluid and cut a notch into the surface, volume that nothing gives back
        // in the standard method.
        const bool si = kind[p.i] == PointKind::freeSurface, sj = kind[p.j] == PointKind::freeSurface;
        const Vec<D> at = si == sj ? Vec<D>(0.5 * (x0[p.i] + x0[p.j])) : si ? x0[p.i] : x0[p.j];
        cloud.positions()[p.i] = at;
        cloud.h()[p.i] = spacing(at);
        for (const std::string& name : scalarNames) {
            auto& f = cloud.scalarField(name);
            f[p.i] = 0.5 * (f[p.i] + f[p.j]);
        }
        for (const std::string& name : vectorNames) {
            auto& f = cloud.vectorField(name);
            f[p.i] = 0.5 * (f[p.i] + f[p.j]);
        }
        if (si || sj) {
            Vec<D> normal = Vec<D>::Zero();
            if (si) normal += cloud.normals()[p.i];
            if (sj) normal += cloud.normals()[p.j];
            cloud.kinds()[p.i] = PointKind::freeSurface;
            if (normal.norm() > 1e-12) cloud.normals()[p.i] = normal.normalized();
        }
    }

    // b. Fluid points too close to a wetted wall point (§7.6; wall points are fixed). Radius
    //    wallDistance sqrt((h_i² + max h_wall²)/2) >= wallDistance h_ij for every wall point j.
    if (!wet.empty()) {
        for (const std::uint32_t i : fluid) {
            if (out.remove[i]) continue;
            const Vec<D>& xi = cloud.positions()[i];
            const double hi = cloud.h()[i];
            wetTree.within(xi, rWall * std::sqrt(0.5 * (hi * hi + wetHMax * wetHMax)), found);
            for (const auto& [b, d2] : found) {
                const double hj = h0[wet[b]];
                if (d2 < rWall * rWall * 0.5 * (hi * hi + hj * hj)) {
                    out.remove[i] = true;
                    ++out.report.nearWall;
                    break;
                }
            }
        }
    }
    //    And fluid points closer than wallDistance h to a wall surface itself: between two wall points
    //    (0.37 h apart) a point can sit 0.1 h off the wall and still be 0.2 h from both, and such a point
    //    was kicked to several m/s by its near-singular stencil (dam break).
    for (const std::uint32_t i : fluid) {
        if (out.remove[i]) continue;
        const Vec<D>& xi = cloud.positions()[i];
        for (const WallSurface<D>& w : walls) {
            if (std::abs(w.shape->signedDistanceBound(xi)) >= rWall * cloud.h()[i]) continue; // a lower bound
            if ((xi - w.shape->closestPoint(xi)).norm() < rWall * cloud.h()[i]) {
                out.remove[i] = true;
                ++out.report.nearWall;
                break;
            }
        }
    }

    // Shared by c and d: a proposal is accepted when no accepted new point lies within rMax h(x), and
    // (a guard for centroids and obtuse surface faces) no fluid or wet wall point within rMin h(x).
    std::vector<Vec<D>> accepted;
    NodeIndex<D> acceptedIndex(accepted);
    const auto nearExisting = [&](const Vec<D>& x, double radius) {
        fluidTree.within(x, radius, found);
        if (!found.empty()) return true;
        wetTree.within(x, radius, found);
        return !found.empty();
    };
    const auto acceptAll = [&](std::vector<Proposal<D>>& proposals, PointKind newKind, std::size_t& count) {
        std::sort(proposals.begin(), proposals.end(), [](const Proposal<D>& p, const Proposal<D>& q) {
            return p.radius != q.radius ? p.radius > q.radius : p.order < q.order;
        });
        for (const Proposal<D>& p : proposals) {
            const double hx = spacing(p.x);
            if (acceptedIndex.anyWithin(p.x, rMax * hx) || nearExisting(p.x, rMin * hx)) continue;
            accepted.push_back(p.x);
            acceptedIndex.added();
            cloud.add(p.x, newKind, p.normal, hx);
            ++count;
        }
    };

    // c. Interior holes (§7.3): simplices with an open free-surface face are left alone.
    const auto& simplices = complex.simplices();
    const auto& faces = complex.openFaces();
    std::vector<bool> atSurface(simplices.size(), false);
    for (const OpenFace<D>& f : faces)
        if (!f.onWall) atSurface[f.simplex] = true;
    out.firstAdded = n;
    {
        std::vector<Proposal<D>> proposals;
        for (std::size_t s = 0; s < simplices.size(); ++s) {
            const Simplex<D>& t = simplices[s];
            if (atSurface[s] || !(t.circumradius > rMax * t.h)) continue;
            // The wetted wall next to the contact line is sealed by simplices of dry-ish wall points and
            // surface points; filling them would make the fluid creep up the wall step by step.
            int fluidCorners = 0, wallCorners = 0;
            bool surfaceCorner = false;
            for (const std::uint32_t v : t.vertices) {
                fluidCorners += isFluidKind(kind[v]) ? 1 : 0;
                wallCorners += kind[v] == PointKind::wall ? 1 : 0;
                surfaceCorner = surfaceCorner || kind[v] == PointKind::freeSurface || complex.isFreeSurface(v) ||
                                complex.isContactLine(v);
            }
            if (fluidCorners < wallCorners || (wallCorners > 0 && surfaceCorner)) continue;
            Vec<D> x = t.circumcentre;
            if (!inSimplexOrNeighbour(x, s, complex, x0) || !onFluidSide(x, walls)) {
                x = Vec<D>::Zero();
                for (const std::uint32_t v : t.vertices)
                    x += x0[v];
                x /= D + 1;
                if (!onFluidSide(x, walls)) continue;
            }
            proposals.push_back({x, t.circumradius, Vec<D>::Zero(), s});
        }
        acceptAll(proposals, PointKind::interior, out.report.holesFilled);
    }

    // d. Gaps in the free surface (§7.3 step 3).
    {
        std::vector<Proposal<D>> proposals;
        for (std::size_t k = 0; k < faces.size(); ++k) {
            const OpenFace<D>& f = faces[k];
            // Faces with a wall corner are the contact line, not a stretched surface: a point there
            // would climb the (dry) wall.
            if (std::any_of(f.vertices.begin(), f.vertices.end(),
                            [&](std::uint32_t v) { return kind[v] == PointKind::wall; }))
                continue;
            double hf = 0;
            for (const std::uint32_t v : f.vertices)
                hf += h0[v];
            hf /= D;
            const auto [centre, radius] = surfaceGap(f, x0);
            if (!(radius > rMax * hf) || !onFluidSide(centre, walls)) continue;
            proposals.push_back({centre, radius, f.normal, k});
        }
        acceptAll(proposals, PointKind::freeSurface, out.report.surfaceAdded);
    }

    out.remove.resize(cloud.size(), false);
    return out;
}

template std::size_t keepInsideWalls<2>(Cloud<2>&, const std::vector<WallSurface<2>>&, double);
template std::size_t keepInsideWalls<3>(Cloud<3>&, const std::vector<WallSurface<3>>&, double);
template PointChanges<2> managePoints<2>(Cloud<2>&, const FluidComplex<2>&, const std::vector<WallSurface<2>>&,
                                         const SpacingField<2>&, const PointManagementSettings&);
template PointChanges<3> managePoints<3>(Cloud<3>&, const FluidComplex<3>&, const std::vector<WallSurface<3>>&,
                                         const SpacingField<3>&, const PointManagementSettings&);

} // namespace conflux
