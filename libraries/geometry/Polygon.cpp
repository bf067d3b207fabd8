// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/Patches.hpp"
#include "geometry/Primitives.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace conflux {

namespace {

double cross(const Vec<2>& a, const Vec<2>& b) {
    return a.x() * b.y() - a.y() * b.x();
}

/// c on the closed segment ab, given that it is on the line ab.
bool withinSegment(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c) {
    return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
           c.y() <= std::max(a.y(), b.y());
}

/// Whether the closed segments pq and rs share a point.
bool segmentsMeet(const Vec<2>& p, const Vec<2>& q, const Vec<2>& r, const Vec<2>& s) {
    const double d1 = cross(s - r, p - r), d2 = cross(s - r, q - r);
    const double d3 = cross(q - p, r - p), d4 = cross(q - p, s - p);
    if (((d1 < 0 && d2 > 0) || (d1 > 0 && d2 < 0)) && ((d3 < 0 && d4 > 0) || (d3 > 0 && d4 < 0))) return true;
    return (d1 == 0 && withinSegment(r, s, p)) || (d2 == 0 && withinSegment(r, s, q)) ||
           (d3 == 0 && withinSegment(p, q, r)) || (d4 == 0 && withinSegment(p, q, s));
}

/// The point of segment ab nearest x.
Vec<2> nearestOnSegment(const Vec<2>& a, const Vec<2>& b, const Vec<2>& x) {
    const Vec<2> e = b - a;
    return a + std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0) * e;
}

} // namespace

Polygon::Polygon(std::vector<Vec<2>> points) : points_(std::move(points)) {
    if (points_.size() > 1 && points_.front() == points_.back()) points_.pop_back();
    const std::size_t n = points_.size();
    if (n < 3) throw std::invalid_argument("at least 3 distinct points");
    for (std::size_t i = 0; i < n; ++i) {
        if (!points_[i].allFinite()) throw std::invalid_argument("finite points (point " + std::to_string(i) + ")");
        if (points_[i] == points_[(i + 1) % n])
            throw std::invalid_argument("distinct consecutive points (points " + std::to_string(i) + " and " +
                                        std::to_string((i + 1) % n) + " coincide)");
    }
    bounds_ = {points_[0], points_[0]};
    double twiceArea = 0;
    for (std::size_t i = 0; i < n; ++i) {
        bounds_ = bounds_.unite({points_[i], points_[i]});
        twiceArea += cross(points_[i], points_[(i + 1) % n]);
    }
    const double scale = (bounds_.max - bounds_.min).norm();
    if (!(std::abs(twiceArea) > 1e-12 * scale * scale)) throw std::invalid_argument("a polygon with non-zero area");

    // Edge i runs from point i to point i + 1; indices in messages are those of the input.
    for (std::size_t i = 0; i < n; ++i) {
        const Vec<2>& a = points_[i];
        const Vec<2>& b = points_[(i + 1) % n];
        for (std::size_t j = i + 1; j < n; ++j) {
            const Vec<2>& c = points_[j];
            const Vec<2>& d = points_[(j + 1) % n];
            const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
            // Adjacent edges share a vertex; they break simplicity only by folding back onto each other.
            const bool bad = adjacent ? (cross(b - a, d - c) == 0 && (b - a).dot(d - c) < 0) : segmentsMeet(a, b, c, d);
            if (bad)
                throw std::invalid_argument("a simple polygon (edges " + std::to_string(i) + " and " +
                                            std::to_string(j) + (adjacent ? " fold back)" : " meet)"));
        }
    }
    if (twiceArea < 0) std::reverse(points_.begin(), points_.end());
    area_ = 0.5 * std::abs(twiceArea);
}

Vec<2> Polygon::edgeNormal(std::size_t i) const {
    // Counter-clockwise: the outward normal is the edge direction turned clockwise.
    const Vec<2> e = points_[(i + 1) % points_.size()] - points_[i];
    return Vec<2>(e.y(), -e.x()).normalized();
}

double Polygon::signedDistance(const Vec<2>& x) const {
    const std::size_t n = points_.size();
    double d2 = std::numeric_limits<double>::infinity();
    bool inside = false;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec<2>& a = points_[i];
        const Vec<2>& b = points_[(i + 1) % n];
        d2 = std::min(d2, (x - nearestOnSegment(a, b, x)).squaredNorm());
        // Even-odd rule with a ray towards +x; the half-open test counts a vertex on the ray once.
        if ((a.y() > x.y()) != (b.y() > x.y()) && x.x() < a.x() + (x.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
            inside = !inside;
    }
    return inside ? -std::sqrt(d2) : std::sqrt(d2);
}

std::size_t Polygon::nearestEdge(const Vec<2>& x) const {
    const std::size_t n = points_.size();
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i)
        d[i] = (x - nearestOnSegment(points_[i], points_[(i + 1) % n], x)).norm();
    const double nearest = *std::min_element(d.begin(), d.end());
    // Edges meeting at the nearest vertex tie (up to rounding); as for a box, the edge whose line
    // x is farthest outside of decides, so the normal is the one of the face x "sees".
    const double tie = nearest + 1e-12 * (bounds_.max - bounds_.min).norm();
    std::size_t best = n;
    double bestLine = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
        if (d[i] > tie) continue;
        const double line = (x - points_[i]).dot(edgeNormal(i));
        if (best == n || line > bestLine) {
            best = i;
            bestLine = line;
        }
    }
    return best;
}

Vec<2> Polygon::closestPoint(const Vec<2>& x) const {
    const std::size_t i = nearestEdge(x);
    return nearestOnSegment(points_[i], points_[(i + 1) % points_.size()], x);
}

Vec<2> Polygon::normal(const Vec<2>& x) const {
    return edgeNormal(nearestEdge(x));
}

void Polygon::boundaryPieces(const AxisBox<2>& within, bool flipped, BoundaryPieces<2>& out) const {
    const double sign = flipped ? -1.0 : 1.0;
    const std::size_t n = points_.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (within.contains(points_[i])) out.corners.push_back(points_[i]);
        out.curves.push_back(segment<2>(points_[i], points_[(i + 1) % n], sign * edgeNormal(i)));
    }
}

} // namespace conflux
