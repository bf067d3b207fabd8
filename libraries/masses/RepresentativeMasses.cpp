// SPDX-License-Identifier: GPL-3.0-or-later
#include "masses/RepresentativeMasses.hpp"

#include <algorithm>
#include <cmath>

namespace conflux {

const Keys& representativeMassKeys() {
    static const Keys keys = [] {
        Keys k("representativeMass", "Representative masses (the paper's §5; METHOD §10.1-10.2)");
        k.boolean("enabled", "carry a representative mass per point, conserved as points are added and deleted")
            .defaultValue("no");
        k.scalar("alphaK", "alpha_K of the transfer weight K_ij = exp(-alpha_K r_ij^2) (Eq. 18)")
            .defaultValue("2")
            .positive();
        k.boolean("smoothing", "after additions and deletions, adapt every point's mass towards rho V (§5.4)")
            .defaultValue("yes");
        return k;
    }();
    return keys;
}

MassSettings readMassSettings(const Dictionary& d) {
    MassSettings s;
    s.enabled = d.get<bool>("enabled");
    s.alphaK = d.get<double>("alphaK");
    s.smoothing = d.get<bool>("smoothing");
    return s;
}

namespace {

// Eq. 16-17 with K_ij = 0 between two added or two flagged points (§5.2-5.3); frozen points never exchange.
bool exchange(MassRole a, MassRole b) {
    if (a == MassRole::frozen || b == MassRole::frozen) return false;
    return a == MassRole::regular || a != b;
}

} // namespace

template <int D>
MassExchange<D>::MassExchange(const std::vector<Vec<D>>& x, const std::vector<double>& h, const NeighbourLists& pairs,
                              double alphaK)
    : x_(x), h_(h), pairs_(pairs), alphaK_(alphaK) {}

template <int D> double MassExchange<D>::weight(std::size_t i, std::size_t j) const {
    const double r2 = (x_[j] - x_[i]).squaredNorm() / (0.5 * (h_[i] * h_[i] + h_[j] * h_[j]));
    return std::exp(-alphaK_ * r2);
}

template <int D>
MassAdaptation MassExchange<D>::adapt(const std::vector<MassRole>& role, const std::vector<double>& target,
                                      std::vector<double>& mass, bool regularAdapt) const {
    const std::size_t n = x_.size();
    MassAdaptation report;
    // ζ_i from the old masses (Eq. 20-22).
    std::vector<double> zeta(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const MassRole r = role[i];
        if (r == MassRole::frozen || (r == MassRole::regular && !regularAdapt)) continue;
        const double want = target[i] - mass[i];
        if (want == 0) continue;
        double s = 0;
        for (std::uint32_t j : pairs_[i])
            if (exchange(r, role[j])) s += weight(i, j) * mass[j];
        if (s > 0)
            zeta[i] = want / s;
        else
            ++report.unmatched;
    }
    // Net transfer of every pair (to the lower index), each pair once (j > i).
    std::vector<double> flow(pairs_.entries(), 0.0);
    std::vector<double> outflow(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const auto neighbours = pairs_[i];
        for (std::size_t k = 0; k < neighbours.size(); ++k) {
            const std::uint32_t j = neighbours[k];
            if (j <= i || !exchange(role[i], role[j]) || (zeta[i] == 0 && zeta[j] == 0)) continue;
            const double w = weight(i, j);
            const double t = zeta[i] * w * mass[j] - zeta[j] * w * mass[i]; // j -> i when positive
            flow[pairs_.offsets[i] + k] = t;
            if (t > 0)
                outflow[j] += t;
            else
                outflow[i] -= t;
        }
    }
    // No point may give more than it has: scale its outflows (both ends of a pair see the same amount).
    std::vector<double> scale(n, 1.0);
    for (std::size_t i = 0; i < n; ++i)
        if (outflow[i] > mass[i]) {
            scale[i] = mass[i] > 0 ? mass[i] / outflow[i] : 0.0;
            ++report.capped;
        }
    std::vector<double> change(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const auto neighbours = pairs_[i];
        for (std::size_t k = 0; k < neighbours.size(); ++k) {
            double t = flow[pairs_.offsets[i] + k];
            if (t == 0) continue;
            const std::uint32_t j = neighbours[k];
            t *= t > 0 ? scale[j] : scale[i];
            change[i] += t;
            change[j] -= t;
        }
    }
    for (std::size_t i = 0; i < n; ++i) mass[i] = std::max(0.0, mass[i] + change[i]);
    return report;
}

template <int D>
void MassExchange<D>::representativeDensity(const std::vector<double>& mass, const std::vector<double>& volume,
                                            const std::vector<char>& inside, std::vector<double>& rhoHat) const {
    const std::size_t n = x_.size();
    rhoHat.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (!inside[i]) continue;
        double m = mass[i], v = volume[i];
        for (std::uint32_t j : pairs_[i])
            if (inside[j]) m += mass[j], v += volume[j];
        rhoHat[i] = v > 0 ? m / v : 0.0;
    }
}

template class MassExchange<2>;
template class MassExchange<3>;

} // namespace conflux
