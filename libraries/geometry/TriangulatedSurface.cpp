// SPDX-License-Identifier: GPL-3.0-or-later
// TriangulatedSurface: an STL surface as a 3D shape, its boundary pieces, and the `type stl` dictionary.
#include "geometry/SurfaceData.hpp"

#include <algorithm>
#include <cmath>

namespace conflux {

namespace {

using namespace detail;

/// A smooth patch of the selection (between feature edges), with its own tree.
class TrianglePatch final : public SurfacePatch {
public:
    TrianglePatch(std::shared_ptr<const SurfaceData> data, int patch, double sign) : data_(std::move(data)), sign_(sign) {
        std::vector<FaceIndex> faces;
        double best = -1;
        for (int f : data_->patchFaces[patch]) {
            faces.push_back(FaceIndex(static_cast<Mesh::size_type>(f)));
            const auto& v = data_->faces[f];
            const double a = 0.5 * (data_->points[v[1]] - data_->points[v[0]]).cross(data_->points[v[2]] - data_->points[v[0]]).norm();
            area_ += a;
            if (a > best) {
                best = a;
                seed_ = (data_->points[v[0]] + data_->points[v[1]] + data_->points[v[2]]) / 3.0;
            }
        }
        tree_.insert(faces.begin(), faces.end(), data_->mesh);
        tree_.build();
        tree_.accelerate_distance_queries();
    }
    Vec<3> project(const Vec<3>& x) const override { return toVec(tree_.closest_point(toPoint(x))); }
    Vec<3> normal(const Vec<3>& x) const override {
        const auto hit = tree_.closest_point_and_primitive(toPoint(x));
        return sign_ * data_->normalOn(static_cast<int>(hit.second.idx()), toVec(hit.first));
    }
    Vec<3> seed() const override { return seed_; }
    double area() const override { return area_; }

private:
    std::shared_ptr<const SurfaceData> data_;
    double sign_;
    Tree tree_;
    Vec<3> seed_ = Vec<3>::Zero();
    double area_ = 0;
};

/// A feature line as a curve parametrised by arc length.
BoundaryCurve<3> polylineCurve(const std::vector<Vec<3>>& points, bool closed) {
    auto cumulative = std::make_shared<std::vector<double>>(points.size(), 0.0);
    for (std::size_t k = 1; k < points.size(); ++k) (*cumulative)[k] = (*cumulative)[k - 1] + (points[k] - points[k - 1]).norm();
    auto pts = std::make_shared<std::vector<Vec<3>>>(points);
    BoundaryCurve<3> c;
    c.point = [pts, cumulative](double t) -> Vec<3> {
        const std::vector<double>& s = *cumulative;
        const double target = std::clamp(t, 0.0, 1.0) * s.back();
        const std::size_t k = std::clamp<std::size_t>(std::upper_bound(s.begin(), s.end(), target) - s.begin(), 1, s.size() - 1);
        const double len = s[k] - s[k - 1];
        const double w = len > 0 ? (target - s[k - 1]) / len : 0.0;
        return (*pts)[k - 1] + w * ((*pts)[k] - (*pts)[k - 1]);
    };
    c.closed = closed;
    return c;
}

} // namespace

// ---- TriangulatedSurface --------------------------------------------------------------------------------

TriangulatedSurface::TriangulatedSurface(const SurfaceOptions& options) : data_(detail::loadSurface(options)) {}
TriangulatedSurface::~TriangulatedSurface() = default;

double TriangulatedSurface::signedDistance(const Vec<3>& x) const {
    const double d = std::sqrt(data_->tree->squared_distance(toPoint(x)));
    if (!data_->side) return d;
    return (*data_->side)(toPoint(x)) == CGAL::ON_BOUNDED_SIDE ? -d : d;
}

double TriangulatedSurface::signedDistanceBound(const Vec<3>& x) const {
    const SurfaceData& s = *data_;
    // Beyond the selected triangles' box: at least as far as the box (outside, unless `regions` took a part of a
    // closed surface whose inside reaches beyond it).
    const Vec<3> beyond = (s.box.min - x).cwiseMax(x - s.box.max).cwiseMax(0.0);
    const double boxDistance = beyond.norm();
    if (boxDistance > 0) return s.side && (*s.side)(toPoint(x)) == CGAL::ON_BOUNDED_SIDE ? -boxDistance : boxDistance;
    const auto& g = s.grid;
    const Eigen::Array3d q = ((x - g.origin).array() / g.cell.array()).floor();
    if ((q >= 0).all() && (q < g.n.cast<double>()).all()) {
        const Eigen::Array3i c = q.cast<int>();
        const double d = g.d[(static_cast<std::size_t>(c[0]) * g.n[1] + c[1]) * g.n[2] + c[2]];
        const double bound = std::abs(d) - (x - (g.origin + (g.cell.array() * (q + 0.5)).matrix())).norm();
        // The distance is 1-Lipschitz: x is on the node's side and at least `bound` from the surface.
        if (bound > 0) return d < 0 ? -bound : bound;
    }
    return signedDistance(x);
}

Vec<3> TriangulatedSurface::closestPoint(const Vec<3>& x) const {
    return data_->closest(x).first;
}

Vec<3> TriangulatedSurface::normal(const Vec<3>& x) const {
    const auto [q, f] = data_->closest(x);
    return data_->normalOn(f, q);
}

Mat<3> TriangulatedSurface::curvature(const Vec<3>& x) const {
    return data_->faceCurvature[data_->closest(x).second];
}

AxisBox<3> TriangulatedSurface::bounds() const {
    return data_->box;
}

void TriangulatedSurface::boundaryPieces(const AxisBox<3>&, bool flipped, BoundaryPieces<3>& out) const {
    for (const Vec<3>& c : data_->corners) out.corners.push_back(c);
    for (std::size_t l = 0; l < data_->lines.size(); ++l) out.curves.push_back(polylineCurve(data_->lines[l], data_->lineClosed[l]));
    for (std::size_t p = 0; p < data_->patchFaces.size(); ++p)
        out.patches.push_back(std::make_shared<TrianglePatch>(data_, static_cast<int>(p), flipped ? -1.0 : 1.0));
}

bool TriangulatedSurface::open() const {
    return !data_->summary.closed;
}

std::string TriangulatedSurface::openReason() const {
    return data_->openReason();
}

bool TriangulatedSurface::separates(const Vec<3>& a, const Vec<3>& b) const {
    if (a == b) return false;
    return data_->tree->do_intersect(Kernel::Segment_3(toPoint(a), toPoint(b)));
}

const SurfaceSummary& TriangulatedSurface::summary() const {
    return data_->summary;
}

// ---- the dictionary --------------------------------------------------------------------------------------

const Keys& stlKeys() {
    static const Keys keys = [] {
        Keys k("stl", "a triangulated surface from an STL file (ASCII or binary); in 2D its section by the plane z = sliceAt");
        k.string("file", "the STL file: absolute, or relative to the case's constant/triSurface").required();
        k.scalar("scale", "factor applied to the file's coordinates first (0.001: a file in millimetres)").defaultValue("1").positive();
        Keys rotate("rotate", "a rotation about the origin, applied after scale");
        rotate.vector("axis", "the rotation axis (normalised; not zero)").required().size(3);
        rotate.scalar("angle", "the angle, right-handed about the axis [degrees]").required();
        k.dict("rotate", "rotate the surface { axis (0 0 1); angle 90; }", rotate).optional();
        k.vector("translate", "a translation applied last [m]").defaultValue("(0 0 0)").size(3);
        k.wordList("regions", "the solids of the file to use (its `solid NAME` entries); all when absent").optional();
        k.scalar("featureAngle", "edges whose triangles' normals differ by more than this are sharp (kept by point generation) [degrees]")
            .defaultValue("15")
            .min(0)
            .max(180);
        k.scalar("sliceAt", "2D cases: the surface is cut by the plane z = sliceAt [m]").defaultValue("0");
        return k;
    }();
    return keys;
}

SurfaceOptions surfaceOptions(const Dictionary& d) {
    SurfaceOptions o;
    o.where = d.whereOf("file");
    std::filesystem::path file = d.get<std::string>("file");
    if (file.is_relative()) {
        // <case>/system/pointCloudDict -> <case>/constant/triSurface/<file>
        const std::filesystem::path dictFile = d.whereOf("file").file;
        file = dictFile.parent_path().parent_path() / "constant" / "triSurface" / file;
    }
    o.file = file;
    o.scale = d.get<double>("scale");
    if (d.has("rotate")) {
        const Dictionary& r = d.subDict("rotate");
        o.rotationAxis = r.getVector("axis", 3);
        if (o.rotationAxis.norm() == 0) throw InputError(r.whereOf("axis"), "axis", "a non-zero rotation axis", "(0 0 0)");
        o.rotationAngle = r.get<double>("angle");
    }
    o.translation = d.getVector("translate", 3);
    if (d.has("regions")) o.regions = d.get<std::vector<std::string>>("regions");
    o.featureAngle = d.get<double>("featureAngle");
    o.sliceAt = d.get<double>("sliceAt");
    return o;
}

} // namespace conflux
