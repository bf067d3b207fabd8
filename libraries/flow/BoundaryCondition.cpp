// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/BoundaryCondition.hpp"

#include "core/Error.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace conflux {

namespace {

/// n.v = n.v_wall; the tangential velocity is the fluid's next to the wall (dv_t/dn = 0 to lowest order), so
/// the fluid slides along the wall without stress.
template <int D> class Slip final : public BoundaryCondition<D> {
public:
    const char* type() const override { return "slip"; }
    Vec<D> velocity(double, const Vec<D>& wallVelocity, const Vec<D>& n, const Vec<D>& fluidMean) const override {
        return fluidMean - fluidMean.dot(n) * n + wallVelocity.dot(n) * n;
    }
    bool usesFluidVelocity() const override { return true; }
    bool allowsMotion() const override { return true; }
};

/// v = 0 (OpenFOAM's noSlip: a fixed zero velocity, so only on a static wall).
template <int D> class NoSlip final : public BoundaryCondition<D> {
public:
    const char* type() const override { return "noSlip"; }
    Vec<D> velocity(double, const Vec<D>&, const Vec<D>&, const Vec<D>&) const override { return Vec<D>::Zero(); }
    bool usesFluidVelocity() const override { return false; }
    bool allowsMotion() const override { return false; }
};

/// v = v_wall (OpenFOAM's movingWallVelocity: no slip relative to a wall that moves; noSlip on a static one).
template <int D> class MovingWall final : public BoundaryCondition<D> {
public:
    const char* type() const override { return "movingWall"; }
    Vec<D> velocity(double, const Vec<D>& wallVelocity, const Vec<D>&, const Vec<D>&) const override { return wallVelocity; }
    bool usesFluidVelocity() const override { return false; }
    bool allowsMotion() const override { return true; }
};

/// U(t): a constant, or the rows (t, U) of a table, linear between them and held beyond its ends (a ramp stays at
/// its last value; a spline would overshoot it).
template <int D> class EntryVelocity {
public:
    explicit EntryVelocity(const Vec<D>& constant) : t_{0.0}, u_{constant} {}
    EntryVelocity(std::vector<double> t, std::vector<Vec<D>> u) : t_(std::move(t)), u_(std::move(u)) {}
    Vec<D> at(double t) const {
        if (t <= t_.front()) return u_.front();
        if (t >= t_.back()) return u_.back();
        std::size_t k = 1;
        while (t_[k] < t) ++k;
        const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
        return (1 - w) * u_[k - 1] + w * u_[k];
    }

private:
    std::vector<double> t_;
    std::vector<Vec<D>> u_;
};

template <int D> EntryVelocity<D> readEntryVelocity(const Dictionary& d) {
    const bool constant = d.has("velocity"), table = d.has("table");
    if (constant == table)
        throw InputError(d.whereOf(constant ? "table" : "type"), constant ? "table" : "velocity",
                         "either `velocity (U...)` or `table ((t U...) ...)`, not both", constant ? "both" : "neither");
    if (constant) {
        const Eigen::VectorXd u = d.getVector("velocity", D);
        if (!u.allFinite()) throw InputError(d.whereOf("velocity"), "velocity", "finite components", "a non-finite one");
        return EntryVelocity<D>(Vec<D>(u));
    }
    const SourceLocation where = d.whereOf("table");
    const std::vector<Eigen::VectorXd> rows = d.getVectorList("table", D + 1);
    if (rows.empty()) throw InputError(where, "table", "at least one row (t Ux Uy" + std::string(D == 3 ? " Uz" : "") + ")", "()");
    std::vector<double> t;
    std::vector<Vec<D>> u;
    for (std::size_t k = 0; k < rows.size(); ++k) {
        std::ostringstream got;
        got << "row " << k + 1 << " (" << rows[k].transpose() << ")";
        if (!rows[k].allFinite()) throw InputError(where, "table", "finite numbers", got.str());
        if (k > 0 && !(rows[k][0] > t.back()))
            throw InputError(where, "table", "rows whose times increase strictly", got.str() + " after time " + std::to_string(t.back()));
        t.push_back(rows[k][0]);
        u.push_back(Vec<D>(rows[k].tail(D)));
    }
    return EntryVelocity<D>(std::move(t), std::move(u));
}

/// v = v_wall + U(t) (OpenFOAM's fixedValue or uniformFixedValue with a table): fluid enters with U relative to the
/// wall; OpenBoundaries adds it layer by layer.
template <int D> class Inflow final : public BoundaryCondition<D> {
public:
    explicit Inflow(EntryVelocity<D> u) : u_(std::move(u)) {}
    const char* type() const override { return "inflow"; }
    Vec<D> velocity(double t, const Vec<D>& wallVelocity, const Vec<D>&, const Vec<D>&) const override {
        return wallVelocity + u_.at(t);
    }
    bool usesFluidVelocity() const override { return false; }
    bool allowsMotion() const override { return true; }
    std::optional<Vec<D>> entryVelocity(double t) const override { return u_.at(t); }

private:
    EntryVelocity<D> u_;
};

/// dv/dn = 0 (the fluid next to the patch, normal part included: OpenFOAM's zeroGradient) and p_dyn = 0 (its
/// fixedValue 0 for the pressure): fluid leaves at the rate the flow brings it.
template <int D> class Outflow final : public BoundaryCondition<D> {
public:
    explicit Outflow(bool atmospheric) : atmospheric_(atmospheric) {}
    const char* type() const override { return "outflow"; }
    bool opensToTheAir() const override { return atmospheric_; }
    Vec<D> velocity(double, const Vec<D>&, const Vec<D>&, const Vec<D>& fluidMean) const override { return fluidMean; }
    bool usesFluidVelocity() const override { return true; }
    bool allowsMotion() const override { return true; }
    bool letsFluidOut() const override { return true; }
    bool fixesDynamicPressure() const override { return true; }

private:
    bool atmospheric_;
};

template <class Condition, int D> void add(Selector<BoundaryCondition<D>>& table, const char* type, const char* doc) {
    table.add(type, Keys(type, doc),
              [](const Dictionary&, const CheckContext&) -> std::unique_ptr<BoundaryCondition<D>> {
                  return std::make_unique<Condition>();
              });
}

} // namespace

template <int D> const Selector<BoundaryCondition<D>>& wallConditionSelector() {
    static const Selector<BoundaryCondition<D>> table = [] {
        Selector<BoundaryCondition<D>> t("wall", "the condition of one wall patch (system/gfdmSolution walls)");
        add<Slip<D>, D>(t, "slip", "n.v = n.v_wall and no tangential stress: the fluid slides along the wall");
        add<NoSlip<D>, D>(t, "noSlip", "v = 0: no slip on a static wall (on a moving one: movingWall)");
        add<MovingWall<D>, D>(t, "movingWall", "v = v_wall, the velocity of the wall's body: no slip on a moving wall");
        {
            Keys k("inflow", "fluid enters at v = v_wall + U: its points are added along the inward normal as the fluid "
                             "moves off the patch, layer by layer, and booked in the ledger (OpenBoundaries.hpp)");
            k.vector("velocity", "U, constant [m/s] (or table)").dimensioned();
            k.vectorList("table", "U in time: rows (t Ux Uy [Uz]) [s, m/s], times increasing; linear between rows, "
                                  "held beyond the ends (or velocity)");
            t.add("inflow", k, [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<BoundaryCondition<D>> {
                return std::make_unique<Inflow<D>>(readEntryVelocity<D>(d));
            });
        }
        {
            Keys k("outflow", "fluid leaves: dv/dn = 0 and p_dyn = 0; a point that reaches the patch leaves with its "
                              "mass, booked in the ledger (OpenBoundaries.hpp)");
            k.word("pressure", "zeroGradient: the hydrostatic pressure keeps the wall's Neumann condition (a channel "
                               "that goes on); atmospheric: p = 0 there (a drain, an outfall onto the air)")
                .defaultValue("zeroGradient")
                .oneOf({"zeroGradient", "atmospheric"});
            t.add("outflow", k, [](const Dictionary& d, const CheckContext&) -> std::unique_ptr<BoundaryCondition<D>> {
                return std::make_unique<Outflow<D>>(d.get<std::string>("pressure") == "atmospheric");
            });
        }
        return t;
    }();
    return table;
}

template const Selector<BoundaryCondition<2>>& wallConditionSelector<2>();
template const Selector<BoundaryCondition<3>>& wallConditionSelector<3>();

} // namespace conflux
