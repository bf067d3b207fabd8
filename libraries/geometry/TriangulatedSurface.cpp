// TriangulatedSurface and SurfaceSection: STL files as shapes, through CGAL (AABB tree, Side_of_triangle_mesh,
// Polygon Mesh Processing).
#include "geometry/TriangulatedSurface.hpp"

#include "core/Log.hpp"
#include "geometry/StlFile.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace conflux {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using FaceIndex = Mesh::Face_index;
using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
using SideOf = CGAL::Side_of_triangle_mesh<Mesh, Kernel>;

Point toPoint(const Vec<3>& x) { return {x[0], x[1], x[2]}; }
Vec<3> toVec(const Point& p) { return {p.x(), p.y(), p.z()}; }

std::string str(const Vec<3>& x) {
    std::ostringstream os;
    os << "(" << x[0] << " " << x[1] << " " << x[2] << ")";
    return os.str();
}

/// Barycentric coordinates of q (on or near the plane of a, b, c), clamped to the triangle.
Vec<3> barycentric(const Vec<3>& a, const Vec<3>& b, const Vec<3>& c, const Vec<3>& q) {
    const Vec<3> n = (b - a).cross(c - a);
    const double area2 = n.squaredNorm();
    Vec<3> w((c - b).cross(q - b).dot(n), (a - c).cross(q - c).dot(n), (b - a).cross(q - a).dot(n));
    w /= area2;
    w = w.cwiseMax(0.0);
    const double s = w.sum();
    return s > 0 ? Vec<3>(w / s) : Vec<3>(1.0 / 3, 1.0 / 3, 1.0 / 3);
}

} // namespace

namespace detail {

/// The checked surface: its triangles, topology, features and search structures, shared by the shape, its
/// pieces, and the copies PlacedShape and Csg hold.
struct SurfaceData {
    std::string name; ///< the file, for messages
    std::vector<Vec<3>> points;
    std::vector<std::array<int, 3>> faces; ///< outward oriented (after a flip of an inward closed surface)
    std::vector<int> faceRegion;
    std::vector<std::string> regionNames;
    std::vector<int> faceLine; ///< the facet's line in the file (0: binary)
    std::vector<Vec<3>> faceNormal;
    std::vector<char> selected;
    std::vector<int> facePatch;                     ///< smooth patch of a selected face, -1 otherwise
    std::vector<std::array<Vec<3>, 3>> cornerNormal; ///< per face corner, over the face's smooth patch
    std::vector<Mat<3>> faceCurvature;
    std::vector<std::vector<int>> patchFaces;
    std::vector<Vec<3>> corners;
    std::vector<std::vector<Vec<3>>> lines;
    std::vector<char> lineClosed;
    SurfaceSummary summary;
    AxisBox<3> box;

    /// A coarse grid of exact signed distances at cell centres over the box (grown), for signedDistanceBound.
    struct Grid {
        Vec<3> origin = Vec<3>::Zero(), cell = Vec<3>::Ones();
        Eigen::Array3i n = Eigen::Array3i::Zero();
        std::vector<double> d;
    } grid;

    Mesh mesh; ///< face i is faces[i]
    std::unique_ptr<Tree> tree; ///< over the selected faces
    std::unique_ptr<SideOf> side; ///< closed surfaces only

    /// The closest point and face of the selected triangles.
    std::pair<Vec<3>, int> closest(const Vec<3>& x) const {
        const auto hit = tree->closest_point_and_primitive(toPoint(x));
        return {toVec(hit.first), static_cast<int>(hit.second.idx())};
    }
    /// The interpolated outward normal on face f at q.
    Vec<3> normalOn(int f, const Vec<3>& q) const {
        const auto& v = faces[f];
        const Vec<3> w = barycentric(points[v[0]], points[v[1]], points[v[2]], q);
        const Vec<3> n = w[0] * cornerNormal[f][0] + w[1] * cornerNormal[f][1] + w[2] * cornerNormal[f][2];
        const double l = n.norm();
        return l > 1e-12 ? Vec<3>(n / l) : faceNormal[f];
    }
};

} // namespace detail

namespace {

using detail::SurfaceData;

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

double angleBetween(const Vec<3>& a, const Vec<3>& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
}

/// Read, transform, clean and check the file; build the topology, features, normals and trees.
std::shared_ptr<const SurfaceData> loadSurface(const SurfaceOptions& o) {
    const StlFile stl = readStl(o.file);
    auto data = std::make_shared<SurfaceData>();
    SurfaceData& s = *data;
    s.name = std::string(1, '\'').append(o.file.string()).append(1, '\'');
    s.regionNames = stl.regions;
    SurfaceSummary& sum = s.summary;

    const Mat<3> rotation = Eigen::AngleAxisd(o.rotationAngle * std::numbers::pi / 180, o.rotationAxis.normalized()).toRotationMatrix();
    auto place = [&](const Eigen::Vector3d& x) -> Vec<3> { return rotation * (o.scale * x) + o.translation; };

    // Selected regions must exist.
    std::vector<char> regionSelected(stl.regions.size(), o.regions.empty() ? 1 : 0);
    for (const std::string& r : o.regions) {
        const auto it = std::find(stl.regions.begin(), stl.regions.end(), r);
        if (it == stl.regions.end()) {
            std::string names;
            for (const auto& n : stl.regions) names += (names.empty() ? "" : " ") + n;
            throw InputError(o.where, "regions", "solid names of " + s.name + " (" + names + ")", "'" + r + "'");
        }
        regionSelected[it - stl.regions.begin()] = 1;
    }

    // Weld vertices with equal coordinates; drop degenerate and duplicate triangles.
    std::map<std::array<double, 3>, int> vertexOf;
    std::set<std::array<int, 3>> seen;
    int firstDegenerateLine = -1;
    for (std::size_t t = 0; t < stl.triangles.size(); ++t) {
        std::array<int, 3> v;
        for (int k = 0; k < 3; ++k) {
            const Vec<3> x = place(stl.triangles[t][k]);
            const auto [it, added] = vertexOf.emplace(std::array<double, 3>{x[0], x[1], x[2]}, static_cast<int>(s.points.size()));
            if (added) s.points.push_back(x);
            v[k] = it->second;
        }
        const Vec<3>& a = s.points[v[0]];
        const Vec<3>& b = s.points[v[1]];
        const Vec<3>& c = s.points[v[2]];
        if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || CGAL::collinear(toPoint(a), toPoint(b), toPoint(c))) {
            ++sum.degenerate;
            if (firstDegenerateLine < 0) firstDegenerateLine = stl.where(t).line;
            continue;
        }
        std::array<int, 3> key = v;
        std::sort(key.begin(), key.end());
        if (!seen.insert(key).second) {
            ++sum.duplicate;
            continue;
        }
        s.faces.push_back(v);
        s.faceRegion.push_back(stl.region[t]);
        s.faceLine.push_back(stl.where(t).line);
    }
    if (sum.degenerate || sum.duplicate) {
        std::ostringstream os;
        os << o.file.string() << ": dropped " << sum.degenerate << " degenerate triangle" << (sum.degenerate == 1 ? "" : "s")
           << " (corners on one line" << (firstDegenerateLine > 0 ? ", the first at line " + std::to_string(firstDegenerateLine) : std::string())
           << ") and " << sum.duplicate << " duplicate triangle" << (sum.duplicate == 1 ? "" : "s");
        Log::warning(os.str());
    }
    if (s.faces.empty()) throw InputError::syntax({o.file.string(), 0}, "the STL file has no triangle of non-zero area");

    // Edges: each used by at most two triangles, in opposite directions.
    std::map<std::pair<int, int>, std::vector<std::pair<int, bool>>> edges; // (min, max) -> (face, runs min->max)
    for (std::size_t f = 0; f < s.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) {
            const int a = s.faces[f][k], b = s.faces[f][(k + 1) % 3];
            edges[{std::min(a, b), std::max(a, b)}].push_back({static_cast<int>(f), a < b});
        }
    std::size_t inconsistent = 0;
    int inconsistentFace = -1;
    for (const auto& [edge, uses] : edges) {
        if (uses.size() == 1) ++sum.boundaryEdges;
        if (uses.size() > 2) {
            std::ostringstream os;
            os << "a manifold surface (an edge in at most two triangles), got an edge in " << uses.size()
               << " triangles between " << str(s.points[edge.first]) << " and " << str(s.points[edge.second]);
            throw InputError::syntax({o.file.string(), s.faceLine[uses[0].first]}, "expected " + os.str());
        }
        if (uses.size() == 2 && uses[0].second == uses[1].second) {
            ++inconsistent;
            if (inconsistentFace < 0) inconsistentFace = uses[1].first;
        }
    }
    if (inconsistent) {
        std::ostringstream os;
        os << "expected consistently oriented triangles (neighbours running their common edge in opposite directions), got "
           << inconsistent << " edge" << (inconsistent == 1 ? "" : "s") << " run the same way by both triangles (this triangle is one; "
           << "orient the surface in the CAD tool or with OpenFOAM's surfaceOrient)";
        throw InputError::syntax({o.file.string(), s.faceLine[inconsistentFace]}, os.str());
    }
    sum.closed = sum.boundaryEdges == 0;

    // Outward orientation of a closed surface: a positive enclosed volume.
    auto faceVolume = [&](const std::array<int, 3>& v) { return s.points[v[0]].dot(s.points[v[1]].cross(s.points[v[2]])) / 6; };
    if (sum.closed) {
        double volume = 0;
        for (const auto& v : s.faces) volume += faceVolume(v);
        if (volume < 0) {
            for (auto& v : s.faces) std::swap(v[1], v[2]);
            volume = -volume;
            sum.flipped = true;
        }
        sum.volume = volume;
    }

    s.mesh.reserve(static_cast<Mesh::size_type>(s.points.size()), static_cast<Mesh::size_type>(3 * s.faces.size() / 2 + 3),
                   static_cast<Mesh::size_type>(s.faces.size()));
    for (const Vec<3>& x : s.points) s.mesh.add_vertex(toPoint(x));
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& v = s.faces[f];
        const FaceIndex added = s.mesh.add_face(Mesh::Vertex_index(v[0]), Mesh::Vertex_index(v[1]), Mesh::Vertex_index(v[2]));
        if (added == Mesh::null_face())
            throw InputError::syntax({o.file.string(), s.faceLine[f]},
                                     "expected a manifold surface, got triangles meeting only at a vertex near " + str(s.points[v[0]]));
    }
    sum.selfIntersecting = CGAL::Polygon_mesh_processing::does_self_intersect(s.mesh);
    if (sum.selfIntersecting && sum.closed)
        throw InputError::syntax({o.file.string(), 0}, "expected a closed surface that does not intersect itself (it has no inside otherwise), "
                                                       "got one whose triangles cross (CGAL's does_self_intersect); repair it in the CAD tool");
    if (sum.selfIntersecting) Log::warning(o.file.string() + ": the open surface intersects itself");

    // Face normals and the selection.
    s.faceNormal.resize(s.faces.size());
    s.selected.resize(s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& v = s.faces[f];
        s.faceNormal[f] = (s.points[v[1]] - s.points[v[0]]).cross(s.points[v[2]] - s.points[v[0]]).normalized();
        s.selected[f] = regionSelected[s.faceRegion[f]];
        if (s.selected[f]) {
            ++sum.triangles;
            sum.area += 0.5 * (s.points[v[1]] - s.points[v[0]]).cross(s.points[v[2]] - s.points[v[0]]).norm();
            for (int k = 0; k < 3; ++k) {
                s.box.min = s.box.min.cwiseMin(s.points[v[k]]);
                s.box.max = s.box.max.cwiseMax(s.points[v[k]]);
            }
        }
    }
    if (sum.triangles == 0) throw InputError(o.where, "regions", "regions with triangles", "none");

    // Feature edges of the selection and smooth patches (union-find across the other edges).
    std::vector<int> parent(s.faces.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](int f) {
        while (parent[f] != f) f = parent[f] = parent[parent[f]];
        return f;
    };
    std::map<int, std::vector<int>> featureAt; // vertex -> feature edges (indices into featureEdges)
    std::vector<std::pair<int, int>> featureEdges;
    for (const auto& [edge, uses] : edges) {
        std::vector<int> on;
        for (const auto& u : uses)
            if (s.selected[u.first]) on.push_back(u.first);
        if (on.empty()) continue;
        const bool feature = on.size() == 1 || s.faceRegion[on[0]] != s.faceRegion[on[1]] ||
                             angleBetween(s.faceNormal[on[0]], s.faceNormal[on[1]]) > o.featureAngle;
        if (feature) {
            featureAt[edge.first].push_back(static_cast<int>(featureEdges.size()));
            featureAt[edge.second].push_back(static_cast<int>(featureEdges.size()));
            featureEdges.push_back(edge);
        } else {
            parent[root(on[0])] = root(on[1]);
        }
    }
    sum.featureEdges = featureEdges.size();
    std::map<int, int> patchOfRoot;
    s.facePatch.assign(s.faces.size(), -1);
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (!s.selected[f]) continue;
        const auto [it, added] = patchOfRoot.emplace(root(static_cast<int>(f)), static_cast<int>(s.patchFaces.size()));
        if (added) s.patchFaces.emplace_back();
        s.facePatch[f] = it->second;
        s.patchFaces[it->second].push_back(static_cast<int>(f));
    }
    sum.smoothPatches = s.patchFaces.size();

    // Corner normals: angle-weighted over the faces of the same smooth patch at the vertex.
    std::map<std::pair<int, int>, Vec<3>> vertexNormal; // (vertex, patch)
    auto angleAt = [&](const std::array<int, 3>& v, int k) {
        const Vec<3> a = s.points[v[(k + 1) % 3]] - s.points[v[k]];
        const Vec<3> b = s.points[v[(k + 2) % 3]] - s.points[v[k]];
        return std::atan2(a.cross(b).norm(), a.dot(b));
    };
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (!s.selected[f]) continue;
        for (int k = 0; k < 3; ++k) {
            auto [it, added] = vertexNormal.emplace(std::make_pair(s.faces[f][k], s.facePatch[f]), Vec<3>::Zero());
            it->second += angleAt(s.faces[f], k) * s.faceNormal[f];
        }
    }
    s.cornerNormal.resize(s.faces.size());
    s.faceCurvature.assign(s.faces.size(), Mat<3>::Zero());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (!s.selected[f]) continue;
        const auto& v = s.faces[f];
        for (int k = 0; k < 3; ++k) s.cornerNormal[f][k] = vertexNormal.at({v[k], s.facePatch[f]}).normalized();
        // The derivative of the interpolated normal along the face: sum_k N_k grad(lambda_k)^T, where
        // grad(lambda_k) = n x (edge opposite k) / (2 area); projected on the tangent plane and symmetrised.
        const Vec<3>& n = s.faceNormal[f];
        const double area2 = (s.points[v[1]] - s.points[v[0]]).cross(s.points[v[2]] - s.points[v[0]]).norm();
        Mat<3> g = Mat<3>::Zero();
        for (int k = 0; k < 3; ++k) {
            const Vec<3> opposite = s.points[v[(k + 2) % 3]] - s.points[v[(k + 1) % 3]];
            g += s.cornerNormal[f][k] * (n.cross(opposite) / area2).transpose();
        }
        const Mat<3> p = Mat<3>::Identity() - n * n.transpose();
        const Mat<3> sym = p * g * p;
        s.faceCurvature[f] = 0.5 * (sym + sym.transpose());
        if (s.faceCurvature[f].norm() < 1e-9 / std::max((s.box.max - s.box.min).norm(), 1e-300)) s.faceCurvature[f].setZero();
    }

    // Corners: where feature lines end, meet, or turn sharply; then the lines between them.
    auto otherEnd = [&](int e, int v) { return featureEdges[e].first == v ? featureEdges[e].second : featureEdges[e].first; };
    std::set<int> cornerSet;
    for (const auto& [v, list] : featureAt) {
        if (list.size() != 2) {
            cornerSet.insert(v);
            continue;
        }
        const Vec<3> a = s.points[v] - s.points[otherEnd(list[0], v)];
        const Vec<3> b = s.points[otherEnd(list[1], v)] - s.points[v];
        if (angleBetween(a, b) > o.featureAngle) cornerSet.insert(v);
    }
    for (int v : cornerSet) s.corners.push_back(s.points[v]);
    sum.corners = cornerSet.size();
    std::vector<char> used(featureEdges.size(), 0);
    auto walk = [&](int start, int e) {
        std::vector<Vec<3>> line{s.points[start]};
        int v = start;
        for (;;) {
            used[e] = 1;
            v = otherEnd(e, v);
            line.push_back(s.points[v]);
            if (cornerSet.count(v) || v == start) break;
            const auto& list = featureAt.at(v);
            const int next = list[0] == e ? list[1] : list[0];
            if (used[next]) break;
            e = next;
        }
        s.lineClosed.push_back(v == start && !cornerSet.count(start));
        s.lines.push_back(std::move(line));
    };
    for (int c : cornerSet)
        for (int e : featureAt.at(c))
            if (!used[e]) walk(c, e);
    for (std::size_t e = 0; e < featureEdges.size(); ++e)
        if (!used[e]) walk(featureEdges[e].first, static_cast<int>(e));

    // Search structures, built now so that queries are const and may run in parallel.
    std::vector<FaceIndex> selectedFaces;
    for (std::size_t f = 0; f < s.faces.size(); ++f)
        if (s.selected[f]) selectedFaces.push_back(FaceIndex(static_cast<Mesh::size_type>(f)));
    s.tree = std::make_unique<Tree>(selectedFaces.begin(), selectedFaces.end(), s.mesh);
    s.tree->build();
    s.tree->accelerate_distance_queries();
    if (sum.closed) {
        s.side = std::make_unique<SideOf>(s.mesh);
        (void)(*s.side)(toPoint(s.box.min)); // builds its tree
    }

    // The coarse grid of exact distances (about 2 T^(1/3) cells along the longest side, 8 to 24).
    {
        const Vec<3> extent = (s.box.max - s.box.min).cwiseMax(1e-12 * (s.box.max - s.box.min).norm());
        const double longest = extent.maxCoeff();
        const int cells = std::clamp(static_cast<int>(2 * std::cbrt(static_cast<double>(sum.triangles))), 8, 24);
        const double size = 1.1 * longest / cells;
        SurfaceData::Grid& g = s.grid;
        for (int k = 0; k < 3; ++k) g.n[k] = std::max(1, static_cast<int>(std::ceil(1.1 * extent[k] / size)));
        g.cell = Vec<3>::Constant(size);
        g.origin = 0.5 * (s.box.min + s.box.max) - 0.5 * size * g.n.cast<double>().matrix();
        g.d.resize(static_cast<std::size_t>(g.n.prod()));
        for (int i = 0; i < g.n[0]; ++i)
            for (int j = 0; j < g.n[1]; ++j)
                for (int k = 0; k < g.n[2]; ++k) {
                    const Vec<3> c = g.origin + size * Vec<3>(i + 0.5, j + 0.5, k + 0.5);
                    double d = std::sqrt(s.tree->squared_distance(toPoint(c)));
                    if (s.side && (*s.side)(toPoint(c)) == CGAL::ON_BOUNDED_SIDE) d = -d;
                    g.d[(static_cast<std::size_t>(i) * g.n[1] + j) * g.n[2] + k] = d;
                }
    }

    // Report once per file and process.
    static std::mutex reported;
    static std::set<std::string> files;
    const std::lock_guard<std::mutex> lock(reported);
    if (files.insert(o.file.string()).second) {
        std::ostringstream os;
        os << "stl " << o.file.string() << ": " << sum.triangles << " triangles";
        if (!o.regions.empty() || stl.regions.size() > 1) {
            os << " of regions";
            for (std::size_t r = 0; r < stl.regions.size(); ++r)
                if (regionSelected[r]) os << " " << stl.regions[r];
        }
        if (sum.closed)
            os << ", closed" << (sum.flipped ? " (was oriented inwards: turned outwards)" : ", oriented outwards") << ", volume " << sum.volume;
        else
            os << ", open (" << sum.boundaryEdges << " boundary edges: a two-sided wall)";
        os << ", area " << sum.area << ", bounds " << str(s.box.min) << " " << str(s.box.max) << ", " << sum.featureEdges
           << " feature edges (angle > " << o.featureAngle << " deg) in " << s.lines.size() << " lines, " << sum.corners << " corners, "
           << sum.smoothPatches << " smooth patches";
        Log::info(os.str());
    }
    return data;
}

} // namespace

// ---- TriangulatedSurface --------------------------------------------------------------------------------

TriangulatedSurface::TriangulatedSurface(const SurfaceOptions& options) : data_(loadSurface(options)) {}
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
    if (data_->summary.closed) return {};
    return "stl " + data_->name + " is open: " + std::to_string(data_->summary.boundaryEdges) + " boundary edges";
}

bool TriangulatedSurface::separates(const Vec<3>& a, const Vec<3>& b) const {
    if (a == b) return false;
    return data_->tree->do_intersect(Kernel::Segment_3(toPoint(a), toPoint(b)));
}

const SurfaceSummary& TriangulatedSurface::summary() const {
    return data_->summary;
}

// ---- SurfaceSection -------------------------------------------------------------------------------------

namespace {

Vec<2> nearestOn(const Vec<2>& a, const Vec<2>& b, const Vec<2>& x) {
    const Vec<2> e = b - a;
    const double t = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    return a + t * e;
}

/// A polyline as a 2D curve parametrised by arc length, with each segment's normal.
BoundaryCurve<2> polylineCurve2(const std::vector<Vec<2>>& points, const std::vector<Vec<2>>& normals, bool closed) {
    auto s = std::make_shared<std::vector<double>>(points.size(), 0.0);
    for (std::size_t k = 1; k < points.size(); ++k) (*s)[k] = (*s)[k - 1] + (points[k] - points[k - 1]).norm();
    auto pts = std::make_shared<std::vector<Vec<2>>>(points);
    auto nrm = std::make_shared<std::vector<Vec<2>>>(normals);
    auto locate = [s](double t) {
        const double target = std::clamp(t, 0.0, 1.0) * s->back();
        const std::size_t k = std::clamp<std::size_t>(std::upper_bound(s->begin(), s->end(), target) - s->begin(), 1, s->size() - 1);
        const double len = (*s)[k] - (*s)[k - 1];
        return std::make_pair(k, len > 0 ? (target - (*s)[k - 1]) / len : 0.0);
    };
    BoundaryCurve<2> c;
    c.point = [pts, locate](double t) -> Vec<2> {
        const auto [k, w] = locate(t);
        return (*pts)[k - 1] + w * ((*pts)[k] - (*pts)[k - 1]);
    };
    c.normal = [nrm, locate](double t) -> Vec<2> { return (*nrm)[locate(t).first - 1]; };
    c.closed = closed;
    return c;
}

} // namespace

SurfaceSection::SurfaceSection(const SurfaceOptions& options) : data_(loadSurface(options)), featureAngle_(options.featureAngle) {
    const SurfaceData& s = *data_;
    const double z0 = options.sliceAt;
    // The point where the plane cuts the edge (a, b), computed from the lower index so that both triangles of
    // the edge get the same bits.
    auto cut = [&](int a, int b) -> Vec<2> {
        if (a > b) std::swap(a, b);
        const Vec<3>& p = s.points[a];
        const Vec<3>& q = s.points[b];
        const double w = (z0 - p.z()) / (q.z() - p.z());
        return Vec<2>(p.x() + w * (q.x() - p.x()), p.y() + w * (q.y() - p.y()));
    };
    using EdgeKey = std::pair<int, int>;
    auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
    std::map<EdgeKey, int> startsAt;    // the mesh edge a segment of the selection starts on -> segment
    std::map<EdgeKey, EdgeKey> through; // a triangle the plane touches at a vertex only links its two edges
    std::vector<EdgeKey> endsOn;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& v = s.faces[f];
        // Walking the triangle's edges in order: the segment runs from the edge that goes from above the plane
        // to below it, to the edge that goes from below to above; its right then points out of the surface.
        int down = -1, up = -1;
        for (int k = 0; k < 3; ++k) {
            const bool a = s.points[v[k]].z() >= z0, b = s.points[v[(k + 1) % 3]].z() >= z0;
            if (a && !b) down = k;
            if (!a && b) up = k;
        }
        if (down < 0 || up < 0) continue;
        const EdgeKey from = key(v[down], v[(down + 1) % 3]), to = key(v[up], v[(up + 1) % 3]);
        Segment seg;
        seg.a = cut(v[down], v[(down + 1) % 3]);
        seg.b = cut(v[up], v[(up + 1) % 3]);
        seg.region = s.faceRegion[f];
        const Vec<2> d = seg.b - seg.a;
        if (d.squaredNorm() == 0) { // the plane through a vertex of the triangle and below the rest
            through[from] = to;
            continue;
        }
        seg.normal = Vec<2>(d.y(), -d.x()).normalized();
        wholeSegments_.push_back(seg);
        if (!s.selected[f]) continue;
        startsAt[from] = static_cast<int>(segments_.size());
        endsOn.push_back(to);
        segments_.push_back(seg);
    }
    if (segments_.empty()) {
        std::ostringstream os;
        os << "a surface that the plane z = " << z0 << " of the 2D case cuts (set sliceAt), got " << "'" << options.file.string()
           << "' between z = " << s.box.min.z() << " and " << s.box.max.z();
        throw InputError(options.where, "file", os.str());
    }
    for (std::size_t i = 0; i < segments_.size(); ++i) {
        EdgeKey k = endsOn[i];
        for (std::size_t hops = 0; hops <= through.size() && !startsAt.count(k) && through.count(k); ++hops) k = through.at(k);
        const auto it = startsAt.find(k);
        if (it == startsAt.end()) continue;
        segments_[i].next = it->second;
        segments_[it->second].previous = static_cast<int>(i);
    }
    closed_ = s.summary.closed;
    for (const Segment& seg : segments_) {
        bounds_.min = bounds_.min.cwiseMin(seg.a.cwiseMin(seg.b));
        bounds_.max = bounds_.max.cwiseMax(seg.a.cwiseMax(seg.b));
    }
}

SurfaceSection::~SurfaceSection() = default;

std::size_t SurfaceSection::nearest(const Vec<2>& x) const {
    std::vector<double> d(segments_.size());
    for (std::size_t i = 0; i < segments_.size(); ++i) d[i] = (x - nearestOn(segments_[i].a, segments_[i].b, x)).norm();
    const double best = *std::min_element(d.begin(), d.end());
    // Segments meeting at the nearest vertex tie; as for Polygon, the one whose line x is farthest out of decides.
    const double tie = best + 1e-12 * (bounds_.max - bounds_.min).norm();
    std::size_t pick = 0;
    double line = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < segments_.size(); ++i) {
        if (d[i] > tie) continue;
        const double l = (x - segments_[i].a).dot(segments_[i].normal);
        if (l > line) {
            line = l;
            pick = i;
        }
    }
    return pick;
}

double SurfaceSection::signedDistance(const Vec<2>& x) const {
    double d2 = std::numeric_limits<double>::infinity();
    for (const Segment& s : segments_) d2 = std::min(d2, (x - nearestOn(s.a, s.b, x)).squaredNorm());
    if (!closed_) return std::sqrt(d2);
    bool inside = false;
    for (const Segment& s : wholeSegments_) {
        const Vec<2>& a = s.a;
        const Vec<2>& b = s.b;
        if ((a.y() > x.y()) != (b.y() > x.y()) && x.x() < a.x() + (x.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
            inside = !inside;
    }
    return inside ? -std::sqrt(d2) : std::sqrt(d2);
}

Vec<2> SurfaceSection::closestPoint(const Vec<2>& x) const {
    const Segment& s = segments_[nearest(x)];
    return nearestOn(s.a, s.b, x);
}

Vec<2> SurfaceSection::normal(const Vec<2>& x) const {
    return segments_[nearest(x)].normal;
}

void SurfaceSection::boundaryPieces(const AxisBox<2>&, bool flipped, BoundaryPieces<2>& out) const {
    const double sign = flipped ? -1.0 : 1.0;
    const double turn = featureAngle_ * std::numbers::pi / 180;
    // A corner starts segment i when the chain ends there or turns sharply or changes region.
    auto cornerBefore = [&](std::size_t i) {
        const Segment& s = segments_[i];
        if (s.previous < 0) return true;
        const Segment& p = segments_[s.previous];
        const Vec<2> a = p.b - p.a, b = s.b - s.a;
        return p.region != s.region || std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b)) > turn;
    };
    std::vector<char> done(segments_.size(), 0);
    auto run = [&](std::size_t first) {
        std::vector<Vec<2>> points{segments_[first].a}, normals;
        std::size_t i = first;
        bool loop = false;
        for (;;) {
            done[i] = 1;
            points.push_back(segments_[i].b);
            normals.push_back(sign * segments_[i].normal);
            const int next = segments_[i].next;
            if (next < 0) break;
            if (static_cast<std::size_t>(next) == first) {
                loop = !cornerBefore(first);
                break;
            }
            if (cornerBefore(static_cast<std::size_t>(next)) || done[next]) break;
            i = static_cast<std::size_t>(next);
        }
        if (!loop) {
            out.corners.push_back(points.front());
            if (segments_[i].next < 0) out.corners.push_back(points.back());
        }
        out.curves.push_back(polylineCurve2(points, normals, loop));
    };
    for (std::size_t i = 0; i < segments_.size(); ++i)
        if (!done[i] && cornerBefore(i)) run(i);
    for (std::size_t i = 0; i < segments_.size(); ++i)
        if (!done[i]) run(i); // loops without corners
}

std::string SurfaceSection::openReason() const {
    if (closed_) return {};
    return "stl " + data_->name + " is open: " + std::to_string(data_->summary.boundaryEdges) + " boundary edges";
}

bool SurfaceSection::separates(const Vec<2>& a, const Vec<2>& b) const {
    auto orient = [](const Vec<2>& p, const Vec<2>& q, const Vec<2>& r) {
        const double d = (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
        return (d > 0) - (d < 0);
    };
    const AxisBox<2> box{a.cwiseMin(b), a.cwiseMax(b)};
    for (const Segment& s : segments_) {
        if ((s.a.array() < box.min.array() && s.b.array() < box.min.array()).any() ||
            (s.a.array() > box.max.array() && s.b.array() > box.max.array()).any())
            continue;
        const int o1 = orient(a, b, s.a), o2 = orient(a, b, s.b), o3 = orient(s.a, s.b, a), o4 = orient(s.a, s.b, b);
        if (o1 != o2 && o3 != o4) return true;
        // Collinear overlaps (a segment along the wall) count as crossing: the wall is in the way.
        if (o1 == 0 && o2 == 0 && o3 == 0 && o4 == 0) return true;
    }
    return false;
}

const SurfaceSummary& SurfaceSection::summary() const {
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
