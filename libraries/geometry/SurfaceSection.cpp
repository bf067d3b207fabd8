// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceSection: the section of an STL surface by a plane z = const, a 2D shape.
#include "geometry/SurfaceData.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>

namespace conflux {

using detail::SurfaceData;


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

SurfaceSection::SurfaceSection(const SurfaceOptions& options) : data_(detail::loadSurface(options)), featureAngle_(options.featureAngle) {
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
    return data_->openReason();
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

} // namespace conflux
