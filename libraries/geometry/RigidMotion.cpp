// SPDX-License-Identifier: GPL-3.0-or-later
#include "geometry/RigidMotion.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace conflux {

template <int D> RigidState<D> compose(const RigidState<D>& p, const RigidState<D>& c) {
    RigidState<D> s;
    s.R = p.R * c.R;
    s.dR = p.dR * c.R + p.R * c.dR;
    s.ddR = p.ddR * c.R + 2 * p.dR * c.dR + p.R * c.ddR;
    s.c = p.R * c.c + p.c;
    s.dc = p.dR * c.c + p.R * c.dc + p.dc;
    s.ddc = p.ddR * c.c + 2 * p.dR * c.dc + p.R * c.ddc + p.ddc;
    return s;
}

template <int D> RigidStep<D> stepBetween(const RigidState<D>& from, const RigidState<D>& to) {
    // x = R0 x0 + c0 and y = R1 x0 + c1, so y = R1 R0^T (x - c0) + c1.
    RigidStep<D> step;
    step.rotation = to.R * from.R.transpose();
    step.translation = to.c - step.rotation * from.c;
    return step;
}

namespace {

constexpr double degree = std::numbers::pi / 180;

/// The cross-product matrix K of the unit rotation axis (K v = axis x v; in 2D the out-of-plane axis).
template <int D> Mat<D> crossMatrix(const Vec<3>& axis) {
    if constexpr (D == 2) {
        (void)axis;
        Mat<2> k;
        k << 0, -1, 1, 0;
        return k;
    } else {
        Mat<3> k;
        k << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
        return k;
    }
}

template <int D> Mat<D> rotationMatrix(const Vec<3>& axis, double angle) {
    if constexpr (D == 2) {
        (void)axis;
        return Eigen::Rotation2Dd(angle).toRotationMatrix();
    } else {
        return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    }
}

/// A rotation by angle(t) about `origin` and `axis`: R(theta), dR = theta' K R, ddR = (theta'' K + theta'^2 K^2) R,
/// and c = o - R o (the origin stays).
template <int D>
RigidState<D> rotationAbout(const Vec<D>& origin, const Vec<3>& axis, double angle, double rate, double rateChange) {
    const Mat<D> k = crossMatrix<D>(axis);
    RigidState<D> s;
    s.R = rotationMatrix<D>(axis, angle);
    s.dR = rate * k * s.R;
    s.ddR = (rateChange * k + rate * rate * k * k) * s.R;
    s.c = origin - s.R * origin;
    s.dc = -s.dR * origin;
    s.ddc = -s.ddR * origin;
    return s;
}

/// A cubic spline through the rows of a table (t, y_0 .. y_{m-1}) with not-a-knot ends; outside the table the
/// value of the nearest end with zero derivatives (clamp), or an InputError at the table (error).
class SplineTable {
public:
    SplineTable(std::vector<double> t, std::vector<Eigen::VectorXd> y, bool clamp, SourceLocation where)
        : t_(std::move(t)), y_(std::move(y)), clamp_(clamp), where_(std::move(where)) {
        const std::size_t n = t_.size();
        const int m = static_cast<int>(y_.front().size());
        moments_.assign(n, Eigen::VectorXd::Zero(m)); // second derivatives at the rows
        if (n == 3) {                                 // one parabola through the three rows
            const double h0 = t_[1] - t_[0], h1 = t_[2] - t_[1];
            const Eigen::VectorXd second = 2 * ((y_[2] - y_[1]) / h1 - (y_[1] - y_[0]) / h0) / (h0 + h1);
            for (auto& moment : moments_)
                moment = second;
        } else if (n >= 4) {
            solveMoments();
        }
    }

    /// Value, first and second derivative at time s.
    void evaluate(double s, Eigen::VectorXd& value, Eigen::VectorXd& rate, Eigen::VectorXd& rateChange) const {
        const std::size_t n = t_.size();
        const int m = static_cast<int>(y_.front().size());
        if (n == 1 || s < t_.front() || s > t_.back()) {
            if (!clamp_ && n > 1) {
                std::ostringstream got;
                got << "time " << s << " s, outside the table's " << t_.front() << " .. " << t_.back() << " s";
                throw InputError(where_, "table", "rows covering the whole run (or outOfBounds clamp)", got.str());
            }
            value = s < t_.front() ? y_.front() : y_.back();
            rate = rateChange = Eigen::VectorXd::Zero(m);
            return;
        }
        std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), s) - t_.begin()) - 1;
        if (i >= n - 1) i = n - 2;
        interior(i, s, value, rate, rateChange);
    }

private:
    void interior(std::size_t i, double s, Eigen::VectorXd& value, Eigen::VectorXd& rate,
                  Eigen::VectorXd& rateChange) const {
        const double h = t_[i + 1] - t_[i], a = t_[i + 1] - s, b = s - t_[i];
        const Eigen::VectorXd& m0 = moments_[i];
        const Eigen::VectorXd& m1 = moments_[i + 1];
        value = m0 * (a * a * a) / (6 * h) + m1 * (b * b * b) / (6 * h) + (y_[i] / h - m0 * h / 6) * a +
                (y_[i + 1] / h - m1 * h / 6) * b;
        rate =
            -m0 * (a * a) / (2 * h) + m1 * (b * b) / (2 * h) - (y_[i] / h - m0 * h / 6) + (y_[i + 1] / h - m1 * h / 6);
        rateChange = m0 * (a / h) + m1 * (b / h);
    }

    /// The continuity of the second derivative at the inner rows, and of the third at the second and the
    /// last-but-one row (not-a-knot): n equations for the n second derivatives, one solve per component.
    void solveMoments() {
        const std::size_t n = t_.size();
        const int m = static_cast<int>(y_.front().size());
        std::vector<double> h(n - 1);
        for (std::size_t i = 0; i + 1 < n; ++i)
            h[i] = t_[i + 1] - t_[i];
        std::vector<Eigen::Triplet<double>> entries;
        const auto at = [&](std::size_t r, std::size_t c, double v) {
            entries.emplace_back(static_cast<int>(r), static_cast<int>(c), v);
        };
        at(0, 0, h[1]), at(0, 1, -(h[0] + h[1])), at(0, 2, h[0]);
        for (std::size_t i = 1; i + 1 < n; ++i)
            at(i, i - 1, h[i - 1]), at(i, i, 2 * (h[i - 1] + h[i])), at(i, i + 1, h[i]);
        at(n - 1, n - 3, h[n - 2]), at(n - 1, n - 2, -(h[n - 3] + h[n - 2])), at(n - 1, n - 1, h[n - 3]);
        Eigen::SparseMatrix<double> a(static_cast<int>(n), static_cast<int>(n));
        a.setFromTriplets(entries.begin(), entries.end());
        Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
        lu.compute(a);
        for (int c = 0; c < m; ++c) {
            Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<int>(n));
            for (std::size_t i = 1; i + 1 < n; ++i)
                rhs[static_cast<int>(i)] =
                    6 * ((y_[i + 1][c] - y_[i][c]) / h[i] - (y_[i][c] - y_[i - 1][c]) / h[i - 1]);
            const Eigen::VectorXd moments = lu.solve(rhs);
            for (std::size_t i = 0; i < n; ++i)
                moments_[i][c] = moments[static_cast<int>(i)];
        }
    }

    std::vector<double> t_;
    std::vector<Eigen::VectorXd> y_;
    std::vector<Eigen::VectorXd> moments_;
    bool clamp_;
    SourceLocation where_;
};

template <int D> class ConstantAcceleration final : public RigidMotion<D> {
public:
    ConstantAcceleration(const Vec<D>& velocity, const Vec<D>& acceleration) : u_(velocity), a_(acceleration) {}
    RigidState<D> state(double t) const override {
        RigidState<D> s;
        s.c = u_ * t + 0.5 * a_ * t * t;
        s.dc = u_ + a_ * t;
        s.ddc = a_;
        return s;
    }

private:
    Vec<D> u_, a_;
};

template <int D> class OscillatingLinear final : public RigidMotion<D> {
public:
    OscillatingLinear(const Vec<D>& amplitude, double omega) : amplitude_(amplitude), omega_(omega) {}
    RigidState<D> state(double t) const override {
        RigidState<D> s;
        s.c = amplitude_ * std::sin(omega_ * t);
        s.dc = amplitude_ * omega_ * std::cos(omega_ * t);
        s.ddc = -amplitude_ * omega_ * omega_ * std::sin(omega_ * t);
        return s;
    }

private:
    Vec<D> amplitude_;
    double omega_;
};

template <int D> class Rotating final : public RigidMotion<D> {
public:
    Rotating(const Vec<D>& origin, const Vec<3>& axis, double omega) : origin_(origin), axis_(axis), omega_(omega) {}
    RigidState<D> state(double t) const override { return rotationAbout<D>(origin_, axis_, omega_ * t, omega_, 0); }

private:
    Vec<D> origin_;
    Vec<3> axis_;
    double omega_;
};

template <int D> class OscillatingRotating final : public RigidMotion<D> {
public:
    OscillatingRotating(const Vec<D>& origin, const Vec<3>& axis, double amplitude, double omega)
        : origin_(origin), axis_(axis), amplitude_(amplitude), omega_(omega) {}
    RigidState<D> state(double t) const override {
        const double w = omega_, a = amplitude_;
        return rotationAbout<D>(origin_, axis_, a * std::sin(w * t), a * w * std::cos(w * t),
                                -a * w * w * std::sin(w * t));
    }

private:
    Vec<D> origin_;
    Vec<3> axis_;
    double amplitude_, omega_;
};

template <int D> class TabulatedLinear final : public RigidMotion<D> {
public:
    explicit TabulatedLinear(SplineTable table) : table_(std::move(table)) {
        Eigen::VectorXd rate, change;
        table_.evaluate(0, zero_, rate, change);
    }
    RigidState<D> state(double t) const override {
        Eigen::VectorXd value, rate, change;
        table_.evaluate(t, value, rate, change);
        RigidState<D> s;
        s.c = value - zero_;
        s.dc = rate;
        s.ddc = change;
        return s;
    }

private:
    SplineTable table_;
    Eigen::VectorXd zero_; ///< the table at t = 0: the placement of pointCloudDict
};

template <int D> class TabulatedRotating final : public RigidMotion<D> {
public:
    TabulatedRotating(const Vec<D>& origin, const Vec<3>& axis, SplineTable table)
        : origin_(origin), axis_(axis), table_(std::move(table)) {
        Eigen::VectorXd rate, change;
        table_.evaluate(0, zero_, rate, change);
    }
    RigidState<D> state(double t) const override {
        Eigen::VectorXd value, rate, change;
        table_.evaluate(t, value, rate, change);
        return rotationAbout<D>(origin_, axis_, degree * (value[0] - zero_[0]), degree * rate[0], degree * change[0]);
    }

private:
    Vec<D> origin_;
    Vec<3> axis_;
    SplineTable table_;
    Eigen::VectorXd zero_;
};

template <int D> Vec<D> vec(const Dictionary& d, const std::string& key) {
    return d.getVector(key, D);
}

/// The unit rotation axis of a 3D motion (InputError at `axis` when it is zero or not finite); 2D: z.
template <int D> Vec<3> axisOf(const Dictionary& d) {
    if constexpr (D == 2) {
        (void)d;
        return Vec<3>::UnitZ();
    } else {
        const Vec<3> a = d.getVector("axis", 3);
        const double length = a.norm();
        if (!(length > 0) || !std::isfinite(length)) {
            std::ostringstream got;
            got << "(" << a.transpose() << ")";
            throw InputError(d.whereOf("axis"), "axis", "a rotation axis of non-zero length", got.str());
        }
        return a / length;
    }
}

/// The rows of `table` (each `columns` numbers: the time, then the values) as a spline; the times must be
/// finite and strictly increasing, the values finite.
SplineTable readTable(const Dictionary& d, int columns) {
    const SourceLocation where = d.whereOf("table");
    const std::vector<Eigen::VectorXd> rows = d.getVectorList("table", columns);
    if (rows.empty()) throw InputError(where, "table", "at least one row (time value...)", "()");
    std::vector<double> t;
    std::vector<Eigen::VectorXd> y;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        std::ostringstream got;
        got << "row " << k + 1 << " (" << rows[k].transpose() << ")";
        if (!rows[k].allFinite()) throw InputError(where, "table", "finite numbers", got.str());
        if (k > 0 && !(rows[k][0] > t.back()))
            throw InputError(where, "table", "rows whose times increase strictly",
                             got.str() + " after time " + std::to_string(t.back()));
        t.push_back(rows[k][0]);
        y.push_back(rows[k].tail(columns - 1));
    }
    return SplineTable(std::move(t), std::move(y), d.get<std::string>("outOfBounds") == "clamp", where);
}

template <int D> void declareRotation(Keys& k) {
    k.vector("origin", "a point on the rotation axis [m]").required().dimensioned();
    if constexpr (D == 3)
        k.vector("axis", "the rotation axis (right hand; normalised on input, not zero); 3D only: in 2D the rotation "
                         "is about the out-of-plane axis")
            .required()
            .size(3);
}

void declareOutOfBounds(Keys& k) {
    k.word("outOfBounds", "beyond the table: clamp (the body rests at the nearest end) or error (the run stops)")
        .defaultValue("clamp")
        .oneOf({"clamp", "error"});
}

template <int D> void addMotions(Selector<RigidMotion<D>>& table) {
    const std::string zero = D == 2 ? "(0 0)" : "(0 0 0)";
    {
        Keys k("linearMotion", "translation at a constant velocity, optionally with a constant acceleration: "
                               "displacement = velocity t + acceleration t^2/2");
        k.vector("velocity", "the velocity at t = 0 [m/s]").required().dimensioned();
        k.vector("acceleration", "a constant acceleration [m/s^2]").defaultValue(zero).dimensioned();
        table.add("linearMotion", k, [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<RigidMotion<D>> {
            return std::make_unique<ConstantAcceleration<D>>(vec<D>(d, "velocity"), vec<D>(d, "acceleration"));
        });
    }
    {
        Keys k("oscillatingLinearMotion", "harmonic translation: displacement = amplitude sin(omega t)");
        k.vector("amplitude", "the largest displacement (half the stroke) [m]").required().dimensioned();
        k.scalar("omega", "the angular frequency [rad/s]").required().min(0);
        table.add("oscillatingLinearMotion", k,
                  [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<RigidMotion<D>> {
                      return std::make_unique<OscillatingLinear<D>>(vec<D>(d, "amplitude"), d.get<double>("omega"));
                  });
    }
    {
        Keys k("rotatingMotion", D == 2 ? "rotation about origin at a constant rate (counter-clockwise for omega > 0)"
                                        : "rotation about an axis through origin at a constant rate");
        declareRotation<D>(k);
        k.scalar("omega", "the angular velocity [rad/s]").required();
        table.add("rotatingMotion", k, [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<RigidMotion<D>> {
            return std::make_unique<Rotating<D>>(vec<D>(d, "origin"), axisOf<D>(d), d.get<double>("omega"));
        });
    }
    {
        Keys k("oscillatingRotatingMotion", "harmonic rotation: angle = amplitude sin(omega t)");
        declareRotation<D>(k);
        k.scalar("amplitude", "the largest angle [degrees]").required();
        k.scalar("omega", "the angular frequency [rad/s]").required().min(0);
        table.add("oscillatingRotatingMotion", k,
                  [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<RigidMotion<D>> {
                      return std::make_unique<OscillatingRotating<D>>(vec<D>(d, "origin"), axisOf<D>(d),
                                                                      degree * d.get<double>("amplitude"),
                                                                      d.get<double>("omega"));
                  });
    }
    {
        Keys k("tabulatedLinearMotion", "translation through a table of displacements in time (cubic spline)");
        k.vectorList("table", std::string("rows (t dx dy") + (D == 3 ? " dz" : "") +
                                  ") with strictly increasing times [s m]; the row values at t = 0 are the "
                                  "placement of pointCloudDict")
            .required()
            .size(D + 1);
        declareOutOfBounds(k);
        table.add("tabulatedLinearMotion", k,
                  [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<RigidMotion<D>> {
                      return std::make_unique<TabulatedLinear<D>>(readTable(d, D + 1));
                  });
    }
    {
        Keys k("tabulatedRotatingMotion", "rotation through a table of angles in time (cubic spline)");
        declareRotation<D>(k);
        k.vectorList("table", "rows (t angle) with strictly increasing times [s degrees]; the angle at t = 0 is "
                              "the placement of pointCloudDict")
            .required()
            .size(2);
        declareOutOfBounds(k);
        table.add("tabulatedRotatingMotion", k,
                  [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<RigidMotion<D>> {
                      return std::make_unique<TabulatedRotating<D>>(vec<D>(d, "origin"), axisOf<D>(d), readTable(d, 2));
                  });
    }
}

} // namespace

template <int D> const Selector<RigidMotion<D>>& motionSelector() {
    static const Selector<RigidMotion<D>> table = [] {
        Selector<RigidMotion<D>> t("motion", D == 2 ? "prescribed rigid motions of a body (2D)"
                                                    : "prescribed rigid motions of a body (3D)");
        addMotions<D>(t);
        return t;
    }();
    return table;
}

template RigidState<2> compose<2>(const RigidState<2>&, const RigidState<2>&);
template RigidState<3> compose<3>(const RigidState<3>&, const RigidState<3>&);
template RigidStep<2> stepBetween<2>(const RigidState<2>&, const RigidState<2>&);
template RigidStep<3> stepBetween<3>(const RigidState<3>&, const RigidState<3>&);
template const Selector<RigidMotion<2>>& motionSelector<2>();
template const Selector<RigidMotion<3>>& motionSelector<3>();

} // namespace conflux
