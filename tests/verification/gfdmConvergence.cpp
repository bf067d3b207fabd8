// SPDX-License-Identifier: GPL-3.0-or-later
// Verification of the GFDM operators and the Poisson solve on generated (Slak–Kosec) clouds:
//   (a) every operator reproduces quadratics to round-off, at interior and boundary points;
//   (b) max and RMS errors of the gradient and the Laplacian of a smooth non-polynomial function;
//   (c) Poisson solves with a manufactured solution: all-Dirichlet, mixed Dirichlet / embedded Neumann,
//       and mixed with row-replacement Neumann (kept to show why it is not the default);
//   (d) the observed order between successive resolutions; (e) wall time per resolution.
// Cases: 2D unit square, disk, square with a circular hole; 3D unit cube, sphere.
//
//     verifyGfdm                 # coarse resolutions, checks the acceptance bounds (run by ctest)
//     verifyGfdm -full           # the whole study (5 resolutions in 2D, 4 in 3D)
//     verifyGfdm -out DIR        # where the .dat tables go (default: .)
// Every resolution is run on several clouds (seeds; 2 coarse, 4 full) and the errors averaged.
// Each table <case>_<quantity>.dat has the columns N h maxError rmsError order rmsOrder seconds iterations
// (negative iterations: the solver stopped at maxIter without converging; only row replacement does).
// Exit code 1 when an acceptance bound fails (listed at the end).
#include "cloud/PointGenerator.hpp"
#include "core/Dictionary.hpp"
#include "core/Log.hpp"
#include "geometry/Primitives.hpp"
#include "gfdm/Stencils.hpp"
#include "linearSolvers/LinearSolver.hpp"
#include "linearSolvers/MpiSession.hpp"
#include "linearSolvers/StencilAssembly.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace conflux;

namespace {

double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::vector<std::string> failures;

void require(bool ok, const std::string& what) {
    std::printf("  [%s] %s\n", ok ? "ok" : "FAILED", what.c_str());
    if (!ok) failures.push_back(what);
}

// The manufactured solution u and its derivatives (METHOD.md / validation-data §H.2 in 2D).
template <int D> struct Manufactured;

template <> struct Manufactured<2> {
    static double u(const Vec<2>& x) { return std::sin(2 * x[0] + 1) * std::cos(3 * x[1]) + x[0] * x[1]; }
    static Vec<2> grad(const Vec<2>& x) {
        return {2 * std::cos(2 * x[0] + 1) * std::cos(3 * x[1]) + x[1],
                -3 * std::sin(2 * x[0] + 1) * std::sin(3 * x[1]) + x[0]};
    }
    static double lap(const Vec<2>& x) { return -13 * std::sin(2 * x[0] + 1) * std::cos(3 * x[1]); }
};

template <> struct Manufactured<3> {
    static double s(const Vec<3>& x) { return std::sin(2 * x[0] + 1) * std::cos(3 * x[1]) * std::cos(x[2]); }
    static double u(const Vec<3>& x) { return s(x) + x[0] * x[1] * x[2]; }
    static Vec<3> grad(const Vec<3>& x) {
        return {2 * std::cos(2 * x[0] + 1) * std::cos(3 * x[1]) * std::cos(x[2]) + x[1] * x[2],
                -3 * std::sin(2 * x[0] + 1) * std::sin(3 * x[1]) * std::cos(x[2]) + x[0] * x[2],
                -std::sin(2 * x[0] + 1) * std::cos(3 * x[1]) * std::sin(x[2]) + x[0] * x[1]};
    }
    static double lap(const Vec<3>& x) { return -14 * s(x); }
};

template <int D> struct VerificationCase {
    std::string name;
    std::shared_ptr<const Shape<D>> fluid;
    /// Where the mixed problems take Neumann data (the rest of the boundary is Dirichlet).
    std::function<bool(const Vec<D>&)> neumann;
    std::vector<double> h;
};

struct Row {
    std::size_t n;
    double h, maxError, rmsError, seconds;
    int iterations;
};

/// Observed order between rows k-1 and k of the max (or the RMS) error: h ∝ N^(-1/D).
template <int D>
double order(const std::vector<Row>& rows, std::size_t k, bool rms = false) {
    if (k == 0) return NAN;
    const double hRatio = std::pow(static_cast<double>(rows[k].n) / rows[k - 1].n, 1.0 / D);
    const double e0 = rms ? rows[k - 1].rmsError : rows[k - 1].maxError, e1 = rms ? rows[k].rmsError : rows[k].maxError;
    return std::log(e0 / e1) / std::log(hRatio);
}

template <int D>
void writeTable(const std::filesystem::path& dir, const std::string& name, const std::vector<Row>& rows) {
    const auto file = dir / (name + ".dat");
    std::FILE* f = std::fopen(file.c_str(), "w");
    if (!f) throw RuntimeError("cannot write " + file.string());
    std::fprintf(f, "# %s: N h maxError rmsError order rmsOrder seconds iterations\n", name.c_str());
    std::printf("  %-34s %9s %8s %10s %10s %6s %6s %8s %5s\n", name.c_str(), "N", "h", "max err", "rms err", "order",
                "rmsOrd", "seconds", "its");
    for (std::size_t k = 0; k < rows.size(); ++k) {
        const Row& r = rows[k];
        std::fprintf(f, "%zu %.6g %.6e %.6e %.4f %.4f %.6g %d\n", r.n, r.h, r.maxError, r.rmsError, order<D>(rows, k),
                     order<D>(rows, k, true), r.seconds, r.iterations);
        std::printf("  %-34s %9zu %8.4f %10.3e %10.3e %6.2f %6.2f %8.3f %5d\n", "", r.n, r.h, r.maxError, r.rmsError,
                    order<D>(rows, k), order<D>(rows, k, true), r.seconds, r.iterations);
    }
    std::fclose(f);
}

/// Largest relative error of every operator on a random quadratic, over interior and boundary points.
template <int D> std::pair<double, double> quadraticReproduction(const Cloud<D>& cloud, const Stencils<D>& st) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    const double a = u(rng);
    Vec<D> b;
    Eigen::Matrix<double, D, D> c;
    for (int k = 0; k < D; ++k)
        b[k] = u(rng);
    for (int k = 0; k < D; ++k)
        for (int l = 0; l < D; ++l)
            c(k, l) = u(rng);
    c = (0.5 * (c + c.transpose())).eval();
    const auto q = [&](const Vec<D>& x) { return a + b.dot(x) + x.dot(c * x); };
    const auto gradQ = [&](const Vec<D>& x) -> Vec<D> { return b + 2 * c * x; };
    const double lapQ = 2 * c.trace();
    std::vector<double> field(cloud.size());
    for (std::size_t i = 0; i < cloud.size(); ++i)
        field[i] = q(cloud.positions()[i]);
    // Relative to the size of the terms summed (Σ_k |c_k q_k|), the scale of round-off in a stencil sum:
    // second-derivative coefficients grow like 1/h², so an absolute bound would tighten with resolution.
    double interior = 0, boundary = 0;
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (st.status(i) == StencilStatus::linear || st.status(i) == StencilStatus::isolated) continue;
        const auto cols = st.columns(i);
        double e = 0;
        const auto compare = [&](Operator op, double exact, double extra = 0, double extraScale = 0) {
            const auto cf = st.coefficients(op, i);
            double sum = extra, magnitude = extraScale;
            for (std::size_t k = 0; k < cols.size(); ++k) {
                sum += cf[k] * field[cols[k]];
                magnitude += std::abs(cf[k] * field[cols[k]]);
            }
            e = std::max(e, std::abs(sum - exact) / std::max({magnitude, std::abs(exact), 1e-300}));
        };
        const Vec<D>& x = cloud.positions()[i];
        for (int k = 0; k < D; ++k)
            compare(derivative(k), gradQ(x)[k]);
        compare(Operator::laplacian, lapQ);
        if (st.hasBoundaryStencils(i)) {
            const double dn = gradQ(x).dot(st.normal(i));
            compare(Operator::normalDerivative, dn);
            const double cn = st.neumannCoefficient(i) * dn;
            compare(Operator::neumannLaplacian, lapQ, cn, std::abs(cn));
        }
        double& worst = isBoundary(cloud.kinds()[i]) ? boundary : interior;
        worst = std::max(worst, e);
    }
    return {interior, boundary};
}

enum class Problem { dirichlet, mixed, rowReplacement };

const char* problemName(Problem p) {
    return p == Problem::dirichlet ? "Dirichlet Poisson"
           : p == Problem::mixed   ? "mixed embedded-Neumann Poisson"
                                   : "mixed row-replacement Poisson";
}

struct Study {
    std::vector<Row> gradient, laplacian, dirichlet, mixed, rowReplacement;
    double worstQuadraticInterior = 0, worstQuadraticBoundary = 0;
};

template <int D>
Row solvePoisson(const Cloud<D>& cloud, const Stencils<D>& st, const VerificationCase<D>& vc, Problem problem, double h,
                 double stencilSeconds) {
    using M = Manufactured<D>;
    const std::size_t n = cloud.size();
    const double t0 = now();
    std::vector<Condition> conditions(n, Condition::pde());
    std::vector<double> minusF(n), rhs(n), x(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec<D>& p = cloud.positions()[i];
        minusF[i] = -M::lap(p);
        if (isBoundary(cloud.kinds()[i]) || !st.hasLaplacian(i)) {
            const bool neumann =
                problem != Problem::dirichlet && vc.neumann(p) && st.hasBoundaryStencils(i) && st.hasLaplacian(i);
            conditions[i] = neumann ? Condition::neumann(M::grad(p).dot(st.normal(i))) : Condition::dirichlet(M::u(p));
        }
    }
    // -Δu = -f: positive diagonals in PDE rows as in the Dirichlet rows, which BoomerAMG expects.
    CsrMatrix A(static_cast<GlobalIndex>(n));
    assembleScalarSystem(st, 0.0, -1.0, minusF, conditions, A, rhs);
    const double assembled = now();
    // Iterations are counted to 1e-8 (the acceptance); the error is measured after polishing to 1e-11,
    // so solver tolerance does not pollute the discretisation error.
    LinearSolver solver(
        Dictionary::readString("solver gmres; preconditioner boomerAMG; tolerance 1e-8; maxIter 500;", "verification"));
    solver.setMatrix(A);
    const SolveResult r = solver.trySolve(rhs, x);
    // Row replacement is in the study to show how it fails: its non-convergence is a result (the table
    // marks it with negative iterations), for the default methods it is an error.
    if (!r.converged && problem != Problem::rowReplacement)
        throw RuntimeError(vc.name + " " + problemName(problem) + " at h " + std::to_string(h) + ": " +
                           solver.description() + " did not converge: residual " +
                           std::to_string(r.finalRelativeResidual) + " after " + std::to_string(r.iterations) +
                           " iterations");
    const double solved = now();
    LinearSolver polish(Dictionary::readString("solver gmres; preconditioner boomerAMG; tolerance 1e-11; maxIter 500;",
                                               "verification"));
    polish.setMatrix(A);
    polish.trySolve(rhs, x);
    double maxError = 0, sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double e = std::abs(x[i] - M::u(cloud.positions()[i]));
        maxError = std::max(maxError, e);
        sum += e * e;
    }
    return {n,
            h,
            maxError,
            std::sqrt(sum / n),
            stencilSeconds + (assembled - t0) + (solved - assembled),
            r.converged ? r.iterations : -r.iterations};
}

/// The mean over clouds of one resolution; iterations: the most any cloud needed (negative if any
/// solve did not converge).
Row mean(const std::vector<Row>& rows) {
    Row m{0, rows.front().h, 0, 0, 0, 0};
    bool failed = false;
    for (const Row& r : rows) {
        m.n += r.n;
        m.maxError += r.maxError;
        m.rmsError += r.rmsError;
        m.seconds += r.seconds;
        failed = failed || r.iterations < 0;
        m.iterations = std::max(m.iterations, std::abs(r.iterations));
    }
    const double k = static_cast<double>(rows.size());
    m.n = static_cast<std::size_t>(std::lround(m.n / k));
    m.maxError /= k;
    m.rmsError /= k;
    m.seconds /= k;
    if (failed) m.iterations = -m.iterations;
    return m;
}

template <int D> Study runCase(const VerificationCase<D>& vc, const std::filesystem::path& out, int seeds) {
    using M = Manufactured<D>;
    std::printf("\n== %dD %s\n", D, vc.name.c_str());
    Study study;
    for (double h : vc.h) {
        // Point-wise maxima depend on the local configuration of one random cloud; several clouds per
        // resolution, averaged, make the observed order a property of the method, not of one cloud.
        Study atH;
        for (int seed = 1; seed <= seeds; ++seed) {
            PointCloudSpec<D> spec;
            spec.fluid = vc.fluid;
            spec.spacing = SpacingField<D>(h);
            spec.seed = static_cast<std::uint64_t>(seed);
            const Cloud<D> cloud = generatePointCloud(spec);
            const std::size_t n = cloud.size();

            double t0 = now();
            NeighbourSearch<D> search(cloud.positions());
            Stencils<D> st;
            st.compute(cloud, search);
            const double stencilSeconds = now() - t0;
            StencilSettings rowReplacement;
            rowReplacement.neumann = NeumannTreatment::rowReplacement;
            Stencils<D> stRow(rowReplacement);
            stRow.compute(cloud, search);

            const auto [qi, qb] = quadraticReproduction(cloud, st);
            study.worstQuadraticInterior = std::max(study.worstQuadraticInterior, qi);
            study.worstQuadraticBoundary = std::max(study.worstQuadraticBoundary, qb);

            // (b) gradient and Laplacian of u at every point (boundary points use their one-sided stencils).
            std::vector<double> field(n);
            for (std::size_t i = 0; i < n; ++i)
                field[i] = M::u(cloud.positions()[i]);
            t0 = now();
            const std::vector<Vec<D>> g = st.gradient(field);
            const std::vector<double> l = st.laplacian(field);
            const double sweepSeconds = now() - t0;
            double gMax = 0, gSum = 0, lMax = 0, lSum = 0;
            std::size_t lCount = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const Vec<D>& x = cloud.positions()[i];
                if (st.status(i) == StencilStatus::isolated) continue;
                const double ge = (g[i] - M::grad(x)).norm();
                gMax = std::max(gMax, ge);
                gSum += ge * ge;
                if (!st.hasLaplacian(i)) continue;
                const double le = std::abs(l[i] - M::lap(x));
                lMax = std::max(lMax, le);
                lSum += le * le;
                ++lCount;
            }
            atH.gradient.push_back({n, h, gMax, std::sqrt(gSum / n), stencilSeconds + sweepSeconds, 0});
            atH.laplacian.push_back(
                {n, h, lMax, std::sqrt(lSum / std::max<std::size_t>(lCount, 1)), stencilSeconds + sweepSeconds, 0});
            atH.dirichlet.push_back(solvePoisson(cloud, st, vc, Problem::dirichlet, h, stencilSeconds));
            atH.mixed.push_back(solvePoisson(cloud, st, vc, Problem::mixed, h, stencilSeconds));
            atH.rowReplacement.push_back(solvePoisson(cloud, stRow, vc, Problem::rowReplacement, h, stencilSeconds));
            std::printf("  h %.4f: N %zu, quadratic reproduction (relative) interior %.1e boundary %.1e, widened %zu "
                        "linear %zu isolated %zu\n",
                        h, n, qi, qb, st.report().widened, st.report().linear, st.report().isolated);
        }
        study.gradient.push_back(mean(atH.gradient));
        study.laplacian.push_back(mean(atH.laplacian));
        study.dirichlet.push_back(mean(atH.dirichlet));
        study.mixed.push_back(mean(atH.mixed));
        study.rowReplacement.push_back(mean(atH.rowReplacement));
    }
    const std::string prefix = std::to_string(D) + "D_" + vc.name + "_";
    writeTable<D>(out, prefix + "gradient", study.gradient);
    writeTable<D>(out, prefix + "laplacian", study.laplacian);
    writeTable<D>(out, prefix + "poissonDirichlet", study.dirichlet);
    writeTable<D>(out, prefix + "poissonMixedEmbedded", study.mixed);
    writeTable<D>(out, prefix + "poissonMixedRowReplacement", study.rowReplacement);
    return study;
}

/// The acceptance bounds of the issue; in the coarse (ctest) study the orders are taken over the
/// coarse resolutions, with bounds from the measured values and a margin (see the note of the issue).
/// The gradient's order is that of its RMS error: its point-wise maximum is the extreme of a growing
/// number of random boundary configurations and converges slightly slower on curved boundaries (1.75
/// on the disk's finest pair, 2.0 RMS); the Poisson orders are those of the maximum error.
/// Quadratics: the coarse study measured at most 6.8e-15 (interior) and 1.2e-14 (boundary) over every case, seed and
/// h (its "quadratic reproduction" lines); the bounds are 10x that. Round-off grows about twice per halving of h, so
/// the full study, two levels finer and not measured here, keeps 1e-12.
template <int D>
void check(const std::string& name, const Study& s, double minGradientOrder, double minPoissonOrder, double interiorBound,
           double boundaryBound) {
    std::printf("  checks for %dD %s\n", D, name.c_str());
    const std::size_t last = s.gradient.size() - 1;
    char text[160];
    std::snprintf(text, sizeof text, ": quadratics reproduced to %.1e at interior points (worst %.1e)", interiorBound,
                  s.worstQuadraticInterior);
    require(s.worstQuadraticInterior <= interiorBound, name + text);
    std::snprintf(text, sizeof text, ": quadratics reproduced to %.1e at boundary points (worst %.1e)", boundaryBound,
                  s.worstQuadraticBoundary);
    require(s.worstQuadraticBoundary <= boundaryBound, name + text);
    require(order<D>(s.gradient, last, true) >= minGradientOrder,
            name + ": gradient order (RMS) >= " + std::to_string(minGradientOrder));
    require(order<D>(s.dirichlet, last) >= minPoissonOrder,
            name + ": Dirichlet Poisson order >= " + std::to_string(minPoissonOrder));
    require(order<D>(s.mixed, last) >= minPoissonOrder,
            name + ": mixed embedded-Neumann Poisson order >= " + std::to_string(minPoissonOrder));
    for (const auto* rows : {&s.dirichlet, &s.mixed})
        require(rows->back().iterations <= 2 * std::max(rows->front().iterations, 1),
                name + ": GMRES+BoomerAMG iterations grow at most 2x from coarsest to finest");
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    bool full = false;
    std::filesystem::path out = ".";
    for (int k = 1; k < argc; ++k) {
        if (std::strcmp(argv[k], "-full") == 0)
            full = true;
        else if (std::strcmp(argv[k], "-out") == 0 && k + 1 < argc)
            out = argv[++k];
        else {
            std::fprintf(stderr, "usage: verifyGfdm [-full] [-out DIR]\n");
            return 2;
        }
    }
    std::filesystem::create_directories(out);
    Log::setQuiet(true);

    const std::vector<double> h2 =
        full ? std::vector<double>{0.1, 0.05, 0.025, 0.0125, 0.00625} : std::vector<double>{0.1, 0.05, 0.025};
    const std::vector<double> h3 =
        full ? std::vector<double>{0.3, 0.2, 0.13, 0.085} : std::vector<double>{0.3, 0.2, 0.15};
    const double gradientOrder = full ? 1.8 : 1.5, poissonOrder = full ? 1.8 : 1.5;
    const double interiorBound = full ? 1e-12 : 7e-14, boundaryBound = full ? 1e-12 : 1.2e-13;
    const int seeds = full ? 4 : 2;

    auto square = std::make_shared<Box<2>>(Vec<2>(0, 0), Vec<2>(1, 1));
    auto hole = std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.2);
    const std::vector<VerificationCase<2>> cases2 = {
        {"square", square, [](const Vec<2>& x) { return x.y() < 1 - 1e-9; }, h2},
        {"disk", std::make_shared<Sphere<2>>(Vec<2>(0.5, 0.5), 0.5), [](const Vec<2>& x) { return x.y() < 0.5; }, h2},
        {"squareWithHole", std::make_shared<Difference<2>>(std::vector<std::shared_ptr<const Shape<2>>>{square, hole}),
         [](const Vec<2>& x) { return (x - Vec<2>(0.5, 0.5)).norm() < 0.2 + 1e-9; }, h2},
    };
    const std::vector<VerificationCase<3>> cases3 = {
        {"cube", std::make_shared<Box<3>>(Vec<3>(0, 0, 0), Vec<3>(1, 1, 1)),
         [](const Vec<3>& x) { return x.z() < 1 - 1e-9; }, h3},
        {"sphere", std::make_shared<Sphere<3>>(Vec<3>(0.5, 0.5, 0.5), 0.5), [](const Vec<3>& x) { return x.z() < 0.5; },
         h3},
    };
    try {
        for (const auto& c : cases2)
            check<2>(c.name, runCase<2>(c, out, seeds), gradientOrder, poissonOrder, interiorBound, boundaryBound);
        for (const auto& c : cases3)
            check<3>(c.name, runCase<3>(c, out, seeds), gradientOrder, poissonOrder, interiorBound, boundaryBound);
    } catch (const std::exception& e) {
        std::printf("--> FATAL ERROR: %s\n", e.what());
        return 1;
    }

    std::printf("\n%zu passed, %zu failed\n", (cases2.size() * 7 + cases3.size() * 7) - failures.size(),
                failures.size());
    for (const auto& f : failures)
        std::printf("FAILED: %s\n", f.c_str());
    return failures.empty() ? 0 : 1;
}
