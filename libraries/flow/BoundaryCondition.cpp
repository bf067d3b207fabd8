// SPDX-License-Identifier: GPL-3.0-or-later
#include "flow/BoundaryCondition.hpp"

namespace conflux {

namespace {

/// n.v = n.v_wall; the tangential velocity is the fluid's next to the wall (dv_t/dn = 0 to lowest order), so
/// the fluid slides along the wall without stress.
template <int D> class Slip final : public BoundaryCondition<D> {
public:
    const char* type() const override { return "slip"; }
    Vec<D> velocity(const Vec<D>& wallVelocity, const Vec<D>& n, const Vec<D>& fluidMean) const override {
        return fluidMean - fluidMean.dot(n) * n + wallVelocity.dot(n) * n;
    }
    bool usesFluidVelocity() const override { return true; }
    bool allowsMotion() const override { return true; }
};

/// v = 0 (OpenFOAM's noSlip: a fixed zero velocity, so only on a static wall).
template <int D> class NoSlip final : public BoundaryCondition<D> {
public:
    const char* type() const override { return "noSlip"; }
    Vec<D> velocity(const Vec<D>&, const Vec<D>&, const Vec<D>&) const override { return Vec<D>::Zero(); }
    bool usesFluidVelocity() const override { return false; }
    bool allowsMotion() const override { return false; }
};

/// v = v_wall (OpenFOAM's movingWallVelocity: no slip relative to a wall that moves; noSlip on a static one).
template <int D> class MovingWall final : public BoundaryCondition<D> {
public:
    const char* type() const override { return "movingWall"; }
    Vec<D> velocity(const Vec<D>& wallVelocity, const Vec<D>&, const Vec<D>&) const override { return wallVelocity; }
    bool usesFluidVelocity() const override { return false; }
    bool allowsMotion() const override { return true; }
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
        return t;
    }();
    return table;
}

template const Selector<BoundaryCondition<2>>& wallConditionSelector<2>();
template const Selector<BoundaryCondition<3>>& wallConditionSelector<3>();

} // namespace conflux
