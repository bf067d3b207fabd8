// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers shared by the gfdm unit tests: generated clouds in the unit square/cube, quadratic test
// functions with exact derivatives, and the relative error measure of the stencil tests.
#pragma once

#include "cloud/PointGenerator.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

namespace conflux::test {

/// A Slak-Kosec cloud of the unit square/cube (spacing 0.37 h). With walls its boundary points are
/// wall points, otherwise free-surface points; both carry outward normals.
template <int D> Cloud<D> unitBoxCloud(double h, bool walls, std::uint64_t seed = 1) {
    PointCloudSpec<D> spec;
    spec.fluid = std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones());
    spec.spacing = SpacingField<D>(h);
    spec.seed = seed;
    if (walls) spec.walls.push_back({"box", std::make_shared<Box<D>>(Vec<D>::Zero(), Vec<D>::Ones()), true, {}});
    const bool quiet = Log::quiet();
    Log::setQuiet(true);
    Cloud<D> c = generatePointCloud(spec);
    Log::setQuiet(quiet);
    return c;
}

/// φ(x) = c0 + c·x + xᵀAx with A symmetric.
template <int D> struct Quadratic {
    double c0 = 0;
    Vec<D> c = Vec<D>::Zero();
    Eigen::Matrix<double, D, D> a = Eigen::Matrix<double, D, D>::Zero();

    double value(const Vec<D>& x) const { return c0 + c.dot(x) + x.dot(a * x); }
    Vec<D> gradient(const Vec<D>& x) const { return c + 2 * a * x; }
    double laplacian() const { return 2 * a.trace(); }

    std::vector<double> sample(const std::vector<Vec<D>>& x) const {
        std::vector<double> v;
        for (const auto& p : x)
            v.push_back(value(p));
        return v;
    }
};

/// The complete quadratic basis in global coordinates (1, x_a, x_a x_b), then `randomCount` random
/// combinations with O(1) coefficients.
template <int D> std::vector<Quadratic<D>> quadratics(int randomCount = 2, unsigned seed = 3) {
    std::vector<Quadratic<D>> q;
    Quadratic<D> one;
    one.c0 = 1;
    q.push_back(one);
    for (int k = 0; k < D; ++k) {
        Quadratic<D> p;
        p.c[k] = 1;
        q.push_back(p);
    }
    for (int k = 0; k < D; ++k)
        for (int l = k; l < D; ++l) {
            Quadratic<D> p;
            p.a(k, l) += 0.5;
            p.a(l, k) += 0.5;
            q.push_back(p);
        }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int r = 0; r < randomCount; ++r) {
        Quadratic<D> p;
        p.c0 = u(rng);
        for (int k = 0; k < D; ++k)
            p.c[k] = u(rng);
        for (int k = 0; k < D; ++k)
            for (int l = k; l < D; ++l)
                p.a(k, l) = p.a(l, k) = u(rng);
        q.push_back(p);
    }
    return q;
}

/// The error of Σ_k c_k φ(cols_k) (+ extra) against `exact`, relative to the scale round-off in the
/// coefficients acts on: Σ_k |c_k| · max_k |φ_k| + |extraScale| + |exact|. (Relative to Σ|c_k φ_k| would
/// be too strict where φ vanishes on the points with large coefficients.)
inline double relativeError(std::span<const double> c, std::span<const std::uint32_t> cols,
                            const std::vector<double>& phi, double exact, double extra = 0, double extraScale = 0) {
    double sum = extra, sumC = 0, maxPhi = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        sum += c[k] * phi[cols[k]];
        sumC += std::abs(c[k]);
        maxPhi = std::max(maxPhi, std::abs(phi[cols[k]]));
    }
    const double scale = sumC * maxPhi + std::abs(extraScale) + std::abs(exact);
    return std::abs(sum - exact) / (scale > 0 ? scale : 1);
}

/// Least-squares slope of log(error) against log(h): the observed order of convergence.
inline double observedOrder(const std::vector<double>& h, const std::vector<double>& error) {
    double mx = 0, my = 0;
    for (std::size_t k = 0; k < h.size(); ++k)
        mx += std::log(h[k]), my += std::log(error[k]);
    mx /= static_cast<double>(h.size());
    my /= static_cast<double>(h.size());
    double sxy = 0, sxx = 0;
    for (std::size_t k = 0; k < h.size(); ++k) {
        sxy += (std::log(h[k]) - mx) * (std::log(error[k]) - my);
        sxx += (std::log(h[k]) - mx) * (std::log(h[k]) - mx);
    }
    return sxy / sxx;
}

} // namespace conflux::test
