// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceData: loading and checking an STL surface (see SurfaceData.hpp).
#include "geometry/SurfaceData.hpp"

#include "core/Log.hpp"
#include "geometry/StlFile.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <numeric>
#include <set>
#include <sstream>

namespace conflux::detail {

namespace {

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

double angleBetween(const Vec<3>& a, const Vec<3>& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / std::numbers::pi;
}


} // namespace

Vec<3> SurfaceData::normalOn(int f, const Vec<3>& q) const {
    const auto& v = faces[f];
    const Vec<3> w = barycentric(points[v[0]], points[v[1]], points[v[2]], q);
    const Vec<3> n = w[0] * cornerNormal[f][0] + w[1] * cornerNormal[f][1] + w[2] * cornerNormal[f][2];
    const double l = n.norm();
    return l > 1e-12 ? Vec<3>(n / l) : faceNormal[f];
}

std::string SurfaceData::openReason() const {
    if (summary.closed) return {};
    return "stl " + name + " is open: " + std::to_string(summary.boundaryEdges) + " boundary edges";
}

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


} // namespace conflux::detail
