// SPDX-License-Identifier: GPL-3.0-or-later
// FluidComplex: the admissible Delaunay complex of the fluid (METHOD.md §6.2, §7.6, §9.2): one CGAL
// Delaunay triangulation per step of the fluid points and the wall points near them, the simplices
// small enough to be fluid, the faces where the fluid ends, and what follows from them: which wall
// points are wetted (active), which fluid points are on the free surface, their outward normals,
// and which points are isolated (spray).
//
// Usage:
//     FluidComplex<2> complex;
//     complex.build(cloud, 0.75);                      // alpha_FS: admissible circumradius / h
//     classifyFreeSurface(cloud, complex);             // kinds interior/freeSurface, normals
//     ... point management removes, moves and adds a few points ...
//     complex.update(cloud, newIndex, 0.75, 0.75);     // the complex of the changed cloud, cheaper than build
//     for (const Simplex<2>& t : complex.simplices()) volume += t.size;
//     for (const OpenFace<2>& f : complex.openFaces()) if (!f.onWall) ... // the free surface
//
// Definitions:
// - A fluid point is any point whose kind is interior or freeSurface (the kinds are recomputed by
//   classifyFreeSurface, so the kind on input only separates fluid from wall, and, with a closing
//   alpha, marks the last step's free surface). Inflow and outflow points count as fluid for the
//   triangulation; wall points are the candidates for activation.
// - The triangulation holds every fluid point and every wall point within 2 alpha_FS h of a fluid
//   point (dry walls far away cost nothing).
// - A Delaunay simplex T is admissible iff circumradius(T) <= alpha_FS h_T (h_T the mean h of its
//   corners) and size(T) > 1e-12 h_T^D; with a closing alpha (build's third argument), a simplex that
//   bridges a gap of the last step (every corner of kind freeSurface on input, the simplex beyond each
//   corner along its normal on input) needs circumradius(T) <= closingAlpha h_T.
// - A wall point is active (wetted) iff it is a corner of an admissible simplex that has at least one
//   fluid corner, or of an admissible all-wall simplex face-connected through admissible all-wall
//   simplices to one (the corner point of a tank is often a corner of all-wall simplices only).
//   simplices() are the admissible simplices with at least one fluid corner, plus the admissible
//   all-wall simplices whose corners are all active (a wetted corner of the tank).
// - An open face is a face (edge in 2D, triangle in 3D) of exactly one simplex of simplices().
//   onWall: all its corners are wall points (the wetted wall itself, not void), or the simplex across it would
//   be admissible but for a thin wall through it (the fluid meets the thin wall there). The other open
//   faces are the free surface.
// - A fluid point is isolated iff it is a corner of no simplex; it is a free-surface point iff it is
//   isolated or a corner of an open face that is not onWall. Its outward normal is the normalised
//   sum of size * normal over those faces (zero for isolated points: they keep their old normal; also
//   zero when the faces cancel, a sheet one simplex thick). Of coincident points CGAL keeps one; the
//   others are in no simplex, hence isolated.
// - An active wall point is on the contact line iff it is a corner of an open face that is not
//   onWall (the fluid ends there; the pressure has its free-surface value, p = 0).
//
// Indices are cloud indices (uint32). Sizes are areas (2D) / volumes (3D) of simplices and lengths /
// areas of faces, in the units of the positions. build() copies what it needs; the cloud may change
// afterwards (the complex then describes the old cloud). It keeps its Delaunay triangulation, so that
// update() can bring it to the cloud after point management without triangulating anew.
#pragma once

#include "cloud/Cloud.hpp"
#include "geometry/WallCrossing.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace conflux {

template <int D>
struct Simplex {
    std::array<std::uint32_t, D + 1> vertices; ///< cloud indices
    double size = 0;                           ///< area (2D) / volume (3D), > 0
    double circumradius = 0;
    Vec<D> circumcentre = Vec<D>::Zero();
    double h = 0; ///< mean h of the corners
};

template <int D>
struct OpenFace {
    std::array<std::uint32_t, D> vertices; ///< cloud indices
    std::uint32_t simplex = 0;             ///< index into simplices() of the one simplex it bounds
    Vec<D> normal = Vec<D>::Zero();        ///< unit, pointing away from that simplex (out of the fluid)
    double size = 0;                       ///< length (2D) / area (3D)
    Vec<D> centre = Vec<D>::Zero();        ///< midpoint (2D) / circumcentre of the triangle (3D)
    double circumradius = 0;               ///< half the length (2D) / circumradius of the triangle (3D)
    bool onWall = false;                   ///< every corner is a wall point
};

template <int D>
class FluidComplex {
public:
    /// Triangulate and classify as described above. alphaFS > 0 (RuntimeError otherwise).
    void build(const Cloud<D>& cloud, double alphaFS);
    /// The same, but a simplex that bridges a gap of the last step is admissible only up to
    /// min(alphaFS, closingAlphaFS) h_T: every corner is of kind freeSurface on input (the last
    /// classification) and the simplex's centroid lies beyond each corner along the corner's normal on
    /// input. Two free surfaces then merge, and a pocket of air they enclose turns into fluid, only once
    /// they are this close.
    void build(const Cloud<D>& cloud, double alphaFS, double closingAlphaFS);
    /// build(cloud, alphaFS, closingAlphaFS) after point management changed the cloud this complex was
    /// last built on: newIndex[i] is the index in `cloud` of the old point i (-1: removed), with
    /// newIndex.size() == size(); every other point of `cloud` is new, and a kept point may have moved.
    /// Instead of triangulating anew, the last Delaunay triangulation loses the vertices of removed and
    /// moved points (and of wall points that are no longer candidates) and gains the new and moved ones.
    /// In 3D that is the same triangulation (CGAL's symbolic perturbation makes it unique), so the complex
    /// is build's up to the order of its simplices and faces. In 2D a configuration of cocircular points
    /// has several Delaunay triangulations, and which one CGAL keeps depends on the insertion order, so
    /// there the complex may take the other diagonal than build's would.
    /// Falls back to build() when there is no triangulation to update (a copy keeps none) or when more
    /// than an eighth of the points changed. RuntimeError if newIndex has the wrong size or an index
    /// beyond the cloud.
    void update(const Cloud<D>& cloud, const std::vector<std::int64_t>& newIndex, double alphaFS,
                double closingAlphaFS);

    /// Wall points with hidden[i] != 0 are no candidates for activation in the next builds (a wall covered by
    /// another one that moves over it; empty: none). update() carries the flags to the changed cloud.
    void hideWallPoints(std::vector<char> hidden) { hidden_ = std::move(hidden); }
    /// Thin walls (open surfaces, METHOD.md §2.2): a simplex with an edge through one is not admissible, so the
    /// fluid on one side of a plate neither wets nor bridges to the points on the other. Empty: none.
    void setWallCrossing(WallCrossing<D> crossing) { crossing_ = std::move(crossing); }
    /// The flags of hideWallPoints, as update() carried them to the cloud of the last update.
    const std::vector<char>& hiddenWallPoints() const { return hidden_; }

    std::size_t size() const { return fluid_.size(); } ///< number of cloud points at the last build
    double alphaFS() const { return alphaFS_; }

    const std::vector<Simplex<D>>& simplices() const { return simplices_; }
    const std::vector<OpenFace<D>>& openFaces() const { return openFaces_; }

    /// The simplices (indices into simplices()) that point i is a corner of: CSR, offsets size()+1.
    const std::vector<std::size_t>& fanOffsets() const { return fanOffsets_; }
    const std::vector<std::uint32_t>& fans() const { return fans_; }

    bool isFluid(std::size_t i) const { return fluid_[i] != 0; }
    bool isActiveWall(std::size_t i) const { return activeWall_[i] != 0; }
    bool isIsolated(std::size_t i) const { return isolated_[i] != 0; }
    bool isFreeSurface(std::size_t i) const { return freeSurface_[i] != 0; }
    bool isContactLine(std::size_t i) const { return contactLine_[i] != 0; }
    /// Outward unit normal of a free-surface point (zero for isolated and non-surface points).
    const Vec<D>& surfaceNormal(std::size_t i) const { return surfaceNormals_[i]; }

    /// Σ size over simplices(): the volume of the fluid the cloud represents.
    double volume() const;

private:
    /// The CGAL triangulation of the last build, kept for update(). A copy of the complex does not take it.
    struct Triangulation;
    struct KeptTriangulation {
        KeptTriangulation();
        KeptTriangulation(const KeptTriangulation&);
        KeptTriangulation(KeptTriangulation&&) noexcept;
        KeptTriangulation& operator=(const KeptTriangulation&);
        KeptTriangulation& operator=(KeptTriangulation&&) noexcept;
        ~KeptTriangulation();
        std::unique_ptr<Triangulation> tri;
    };
    /// The fluid points and the candidate wall points of `cloud`; sets fluid_.
    std::vector<std::uint32_t> selectMembers(const Cloud<D>& cloud, double alphaFS);
    /// Thin walls: find the twins (twin_) and keep one of each pair in `members`.
    void pairTwins(const Cloud<D>& cloud, std::vector<std::uint32_t>& members);
    /// Thin walls: a corner standing for a twin pair becomes the twin on the simplex's side.
    void chooseTwins(std::array<std::uint32_t, D + 1>& corners, const std::vector<Vec<D>>& x) const;
    /// Everything after the triangulation: admissible simplices, open faces, fans, flags and normals.
    void classify(const Cloud<D>& cloud, double alphaFS, double closingAlphaFS);

    KeptTriangulation kept_;
    double alphaFS_ = 0.75;
    std::vector<Simplex<D>> simplices_;
    std::vector<OpenFace<D>> openFaces_;
    std::vector<std::size_t> fanOffsets_{0};
    std::vector<std::uint32_t> fans_;
    std::vector<char> fluid_, activeWall_, isolated_, freeSurface_, contactLine_;
    std::vector<char> hidden_; ///< hideWallPoints, indexed as the cloud of the next build
    WallCrossing<D> crossing_;
    std::vector<std::int32_t> twin_; ///< thin walls: the other point of a twin pair (-1: none); empty: no thin walls
    std::vector<Vec<D>> surfaceNormals_;
};

/// Set the kinds of the fluid points (interior or freeSurface; inflow/outflow points keep theirs)
/// and the normals of the free-surface points from `complex` (built on this cloud; RuntimeError if the
/// sizes differ). Isolated points become freeSurface and keep the normal they had (so do surface
/// points whose normal is zero). Interior points get a zero normal. Wall points are left unchanged.
template <int D>
void classifyFreeSurface(Cloud<D>& cloud, const FluidComplex<D>& complex);

extern template class FluidComplex<2>;
extern template class FluidComplex<3>;
extern template void classifyFreeSurface<2>(Cloud<2>&, const FluidComplex<2>&);
extern template void classifyFreeSurface<3>(Cloud<3>&, const FluidComplex<3>&);

} // namespace conflux
