// SPDX-License-Identifier: GPL-3.0-or-later
// InterfaceHeight: the free surface's height above given locations, from the tangent planes of the free-surface
// points near each vertical line (see the header).
#include "flow/InterfaceHeight.hpp"

#include "core/Error.hpp"
#include "flow/Boundaries.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace conflux {

namespace {

/// A point counts as the top surface only where its normal is within 60 degrees of up: on a steeper surface its
/// tangent plane meets the line far from the point, and the underside of a sheet faces down.
constexpr double minUpwardCosine = 0.5;

std::string coordinates(const Eigen::VectorXd& x) {
    std::ostringstream s;
    s << '(';
    for (Eigen::Index c = 0; c < x.size(); ++c)
        s << (c ? " " : "") << x[c];
    s << ')';
    return s.str();
}

std::string number(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

} // namespace

template <int D> Keys interfaceHeightKeys() {
    Keys k("interfaceHeight", "the free surface's height above locations, from the tangent planes of the free-surface "
                              "points near the vertical line through each");
    k.vectorList("locations", "points on the lines along which the surface is found [m]").required().dimensioned();
    k.vector("direction", "up: the heights are coordinates along it (absent: -g/|g|)").optional().dimensioned();
    k.scalar("radius", "free-surface points within radius h of a line give its height").defaultValue("1").positive();
    k.word("frame", "a body of constant/geometry: the locations and direction (given where it is at t = 0) move "
                    "with it, and the height is measured in its frame")
        .optional();
    return k;
}

template <int D>
std::unique_ptr<FunctionObject<D>> makeInterfaceHeight(const Dictionary& d, const CheckContext&,
                                                       const FunctionObjectSetup& setup) {
    std::vector<Vec<D>> locations = locationsOf<D>(d);
    std::optional<Vec<D>> up;
    if (d.has("direction")) {
        const Eigen::VectorXd v = d.getVector("direction", D);
        if (!(v.norm() > 0))
            throw InputError(d.whereOf("direction"), "direction", "a vector of non-zero length", coordinates(v));
        up = Vec<D>(v / v.norm());
    }
    return std::make_unique<InterfaceHeight<D>>(setup, std::move(locations), up, d.get<double>("radius"),
                                                d.whereOf("type"), frameOf(d));
}

template <int D>
InterfaceHeight<D>::InterfaceHeight(const FunctionObjectSetup& setup, std::vector<Vec<D>> locations,
                                    std::optional<Vec<D>> up, double radius, SourceLocation where,
                                    std::optional<BodyFrame> frame)
    : FunctionObject<D>(setup), locations_(std::move(locations)), up_(std::move(up)), radius_(radius),
      where_(std::move(where)), frame_(std::move(frame)), heights_(locations_.size()), counts_(locations_.size()) {
    std::vector<std::string> columns, comments;
    for (std::size_t k = 0; k < locations_.size(); ++k)
        columns.push_back("height_" + std::to_string(k));
    for (std::size_t k = 0; k < locations_.size(); ++k)
        columns.push_back("count_" + std::to_string(k));
    for (std::size_t k = 0; k < locations_.size(); ++k)
        comments.push_back("location " + std::to_string(k) + ": " + coordinates(locations_[k]));
    comments.push_back("height: the free surface's coordinate along " +
                       (up_ ? "direction " + coordinates(*up_) : std::string("-g/|g|")) +
                       " on the line through the location; count: the free-surface points that gave it (nan: none "
                       "within " + number(radius_) + " h)");
    if (frame_) comments.push_back("locations, direction and heights in the frame of body " + frame_->body +
                                   " (where it is at t = 0), moving with it");
    this->setHeader(columns, comments);
}

template <int D> void InterfaceHeight<D>::execute(const FlowFields<D>& f) {
    const RigidState<D>* frame = frame_ ? &placementOf(*frame_, f) : nullptr;
    // up in the frame the heights are measured in: `direction` is given in it; gravity is the laboratory's.
    Vec<D> up;
    if (up_)
        up = *up_;
    else if (f.g.norm() > 0)
        up = frame ? Vec<D>(-(frame->R.transpose() * f.g) / f.g.norm()) : Vec<D>(-f.g / f.g.norm());
    else
        throw InputError(where_, "direction", "a direction for interfaceHeight '" + this->name() +
                                                  "' (constant/g is zero: there is no up)");
    const auto& kinds = f.cloud.kinds();
    const auto& x = f.cloud.positions();
    const auto& normals = f.cloud.normals();
    const auto& h = f.cloud.h();

    // The free-surface points that face up, in the frame the heights are measured in.
    std::vector<Vec<D>> where, normal;
    std::vector<double> spacing;
    for (std::size_t i = 0; i < f.cloud.size(); ++i) {
        if (!f.inFluid[i] || kinds[i] != PointKind::freeSurface) continue;
        if (f.isolated && (*f.isolated)[i]) continue;
        const Vec<D> n = frame ? Vec<D>(frame->R.transpose() * normals[i]) : normals[i];
        if (!(n.norm() > 0) || n.dot(up) < minUpwardCosine * n.norm()) continue;
        where.push_back(frame ? frame->origin(x[i]) : x[i]);
        normal.push_back(n);
        spacing.push_back(h[i]);
    }

    // A decomposed run: each rank its own surface points (inFluid is 0 at the halo); the top surface over all ranks,
    // then the sums over all ranks (the serial result, summed in another order).
    std::vector<double> values;
    for (std::size_t k = 0; k < locations_.size(); ++k) {
        const Vec<D>& p = locations_[k];
        std::vector<double> s, w;
        double highest = -std::numeric_limits<double>::infinity();
        std::vector<double> reach;
        for (std::size_t j = 0; j < where.size(); ++j) {
            const Vec<D> offset = where[j] - p;
            const double distance = (offset - offset.dot(up) * up).norm(); // from the line
            const double r = radius_ * spacing[j];
            if (distance >= r) continue;
            const double q = 1 - (distance / r) * (distance / r);
            s.push_back(up.dot(p) + normal[j].dot(offset) / normal[j].dot(up));
            w.push_back(q * q);
            reach.push_back(spacing[j]);
            highest = std::max(highest, s.back());
        }
        if (f.comm) highest = f.comm->max(highest);
        double sum = 0, weights = 0;
        std::size_t count = 0;
        for (std::size_t m = 0; m < s.size(); ++m) {
            if (s[m] < highest - reach[m]) continue; // a surface below the top one
            sum += w[m] * s[m];
            weights += w[m];
            ++count;
        }
        if (f.comm) {
            sum = f.comm->sum(sum);
            weights = f.comm->sum(weights);
            count = static_cast<std::size_t>(f.comm->sum(static_cast<std::int64_t>(count)));
        }
        heights_[k] = count ? sum / weights : std::numeric_limits<double>::quiet_NaN();
        counts_[k] = count;
    }
    values.insert(values.end(), heights_.begin(), heights_.end());
    for (std::size_t c : counts_)
        values.push_back(static_cast<double>(c));
    this->writeRow(f.time, values);
}

template Keys interfaceHeightKeys<2>();
template Keys interfaceHeightKeys<3>();
template std::unique_ptr<FunctionObject<2>> makeInterfaceHeight<2>(const Dictionary&, const CheckContext&,
                                                                   const FunctionObjectSetup&);
template std::unique_ptr<FunctionObject<3>> makeInterfaceHeight<3>(const Dictionary&, const CheckContext&,
                                                                   const FunctionObjectSetup&);
template class InterfaceHeight<2>;
template class InterfaceHeight<3>;

} // namespace conflux
