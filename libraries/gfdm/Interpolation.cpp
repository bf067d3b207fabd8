// SPDX-License-Identifier: GPL-3.0-or-later
#include "gfdm/Interpolation.hpp"

#include "core/Error.hpp"
#include "gfdm/LocalFit.hpp"

#include <sstream>

namespace conflux {

namespace {

/// The identity about the centre: b = e_0, in the basis of M monomials. Interpolation coefficients are
/// dimensionless, so no rescaling follows.
template <int D, int M>
bool interpolationStencil(const std::vector<Vec<D>>& positions, const std::vector<std::uint32_t>& columns,
                          const Vec<D>& x, double h, const StencilSettings& settings,
                          std::vector<double>& coefficients) {
    LocalFit<D, M> fit(settings.weightCoeff, settings.maxCondition);
    if (fit.factor(positions, columns, x, h) != FitStatus::ok) return false;
    coefficients.resize(columns.size());
    const Eigen::Matrix<double, M, 1> b = Eigen::Matrix<double, M, 1>::Unit(0);
    fit.template solve<1>(b, {coefficients.data()});
    return true;
}

} // namespace

template <int D>
Interpolation<D>::Interpolation(const NeighbourSearch<D>& search, StencilSettings settings)
    : search_(search), settings_(settings) {}

template <int D>
StencilStatus Interpolation<D>::stencil(const Vec<D>& x, double h, std::vector<std::uint32_t>& columns,
                                        std::vector<double>& coefficients) const {
    const auto& positions = search_.positions();
    search_.within(x, h, columns);
    if (interpolationStencil<D, quadraticSize<D>>(positions, columns, x, h, settings_, coefficients))
        return StencilStatus::quadratic;
    const double hw = settings_.widenFactor * h;
    search_.within(x, hw, columns);
    if (interpolationStencil<D, quadraticSize<D>>(positions, columns, x, hw, settings_, coefficients))
        return StencilStatus::widened;
    if (interpolationStencil<D, D + 1>(positions, columns, x, hw, settings_, coefficients))
        return StencilStatus::linear;
    columns.clear();
    coefficients.clear();
    return StencilStatus::isolated;
}

namespace {

template <int D> [[noreturn]] void isolatedLocation(const Vec<D>& x, double radius) {
    std::ostringstream s;
    s << "gfdm: cannot interpolate at (" << x.transpose() << "): no usable points within " << radius;
    throw RuntimeError(s.str());
}

} // namespace

template <int D> double Interpolation<D>::value(std::span<const double> field, const Vec<D>& x, double h) const {
    std::vector<std::uint32_t> columns;
    std::vector<double> coefficients;
    if (stencil(x, h, columns, coefficients) == StencilStatus::isolated)
        isolatedLocation<D>(x, settings_.widenFactor * h);
    double sum = 0;
    for (std::size_t k = 0; k < columns.size(); ++k)
        sum += coefficients[k] * field[columns[k]];
    return sum;
}

template <int D> Vec<D> Interpolation<D>::value(const std::vector<Vec<D>>& field, const Vec<D>& x, double h) const {
    std::vector<std::uint32_t> columns;
    std::vector<double> coefficients;
    if (stencil(x, h, columns, coefficients) == StencilStatus::isolated)
        isolatedLocation<D>(x, settings_.widenFactor * h);
    Vec<D> sum = Vec<D>::Zero();
    for (std::size_t k = 0; k < columns.size(); ++k)
        sum += coefficients[k] * field[columns[k]];
    return sum;
}

template class Interpolation<2>;
template class Interpolation<3>;

} // namespace conflux
