// Malley's method against closed forms on fixed seeds: entries within 4 stated standard errors, the
// error law over a sweep of N, the occluded oracle, closure, and independence of the thread count.
#include "rays/malley.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "core/builtin_scenes.h"
#include "core/receivers.h"
#include "core/sampling.h"
#include "rays/mc_scenes.h"

namespace ff {
namespace {

std::vector<double> exactRow(const Scene& s, const Vec3& p, const Vec3& n) {
    std::vector<double> row;
    for (const Patch& q : s.patches) row.push_back(pointToPolygonFormFactor(p, n, q.vertices, q.normal));
    return row;
}

struct PointRow {
    std::vector<double> f, sigma;
};

PointRow malleyRow(const RayScene& rays, const Vec3& p, const Vec3& n, const MalleyOptions& o, uint64_t stream = 0) {
    const MalleyRowEstimator e(rays, o);
    MalleyRowEstimator::Scratch scratch;
    MalleyRow row;
    e.estimate(p, n, stream, scratch, row);
    PointRow out{std::vector<double>(rays.scene().patches.size(), 0.0),
                 std::vector<double>(rays.scene().patches.size(), 0.0)};
    for (size_t k = 0; k < row.patches.size(); ++k) {
        out.f[row.patches[k]] = double(row.hits[k]) / double(row.rays);
        out.sigma[row.patches[k]] = std::sqrt(row.variance[k]);
    }
    return out;
}

struct PointCase {
    std::string name, scene;
    Vec3 at, normal;
};
void PrintTo(const PointCase& c, std::ostream* os) {
    *os << c.name;
}

std::vector<PointCase> pointCases() {
    return {
        {"cube_floor_off_centre", "builtin:cube", {0.3, 0.6, 0}, {0, 0, 1}},
        {"cube_n3_floor_centre", "builtin:cube?n=3", {0.5, 0.5, 0}, {0, 0, 1}},
        {"cube_interior_tilted", "builtin:cube", {0.5, 0.5, 0.5}, glm::normalize(Vec3{1, 2, 3})},
        {"perpendicular_floor_point", "builtin:perpendicular-squares", {0.5, 0.3, 0}, {0, 0, 1}},
        {"parallel_squares_d05", "builtin:parallel-squares?d=0.5", {0.2, 0.7, 0}, {0, 0, 1}},
        {"hinge_120", "builtin:hinge?angle=120", {0.5, 0.4, 0}, {0, 0, 1}},
        {"coaxial_disks", "builtin:coaxial-disks?r2=0.5&n=32", {0.3, 0.1, 0}, {0, 0, 1}},
        {"prism_bottom_cap", "builtin:prism?n=7&h=2", {0.2, -0.3, 0}, {0, 0, 1}},
        {"cube_far_translated", "builtin:cube?n=2&tx=1e6&ty=-2e6", {1e6 + 0.7, -2e6 + 0.2, 0}, {0, 0, 1}},
    };
}

class MalleyPoint : public ::testing::TestWithParam<PointCase> {};

// Counts of the checks of one configuration: entries checked, beyond 4 and beyond 5 stated σ, beyond 4
// true binomial σ (sqrt(F(1 - F)/N) with the exact F), and the largest |error| / stated σ.
struct SigmaTally {
    size_t checked = 0, beyond4 = 0, beyond5 = 0, beyond4True = 0;
    double worst = 0.0;
};

SigmaTally checkPointCase(const PointCase& c, Stratification strat) {
    const Scene s = makeBuiltinScene(c.scene);
    const RayScene rays(s, 1);
    const Vec3 p = c.at - s.origin;
    const std::vector<double> exact = exactRow(s, p, c.normal);
    SigmaTally t;
    for (int n : {1000, 4096, 65536}) {
        for (uint64_t seed : {1u, 2u}) {
            MalleyOptions o;
            o.rays = n;
            o.seed = seed;
            o.stratification = strat;
            const PointRow row = malleyRow(rays, p, c.normal, o);
            for (size_t j = 0; j < exact.size(); ++j) {
                if (exact[j] == 0.0) {
                    EXPECT_EQ(row.f[j], 0.0) << c.name << " patch " << j;  // unreachable patches get nothing
                    continue;
                }
                const double err = std::abs(row.f[j] - exact[j]);
                ++t.checked;
                t.beyond4 += err > 4.0 * row.sigma[j];
                t.beyond5 += err > 5.0 * row.sigma[j];
                t.beyond4True += err > 4.0 * std::sqrt(exact[j] * (1.0 - exact[j]) / n);
                t.worst = std::max(t.worst, err / row.sigma[j]);
                if (err > 4.0 * row.sigma[j])
                    std::printf("%s %s N=%d seed=%llu patch %zu: %.6f vs %.6f, %.2f sigma\n", c.name.c_str(),
                                stratificationName(strat), n, static_cast<unsigned long long>(seed), j, row.f[j],
                                exact[j], err / row.sigma[j]);
            }
        }
    }
    return t;
}

// Jittered rays (the default): every entry of the row within 4 stated standard errors of Lambert's exact
// factor, for N = 1000 (31² + 39 leftovers), 4096, 65536 and two fixed seeds. The collapsed-strata σ is
// conservative, so none comes close (the largest is printed).
TEST_P(MalleyPoint, JitteredWithinFourSigmaOfExact) {
    const SigmaTally t = checkPointCase(GetParam(), Stratification::Jittered);
    EXPECT_EQ(t.beyond4, 0u) << "of " << t.checked;
    std::printf("%s: %zu entries, worst %.2f sigma\n", GetParam().name.c_str(), t.checked, t.worst);
}

INSTANTIATE_TEST_SUITE_P(Unoccluded, MalleyPoint, ::testing::ValuesIn(pointCases()),
                         [](const ::testing::TestParamInfo<PointCase>& i) { return i.param.name; });

// Independent rays, the same checks over all configurations together. Every entry within 4 binomial σ
// of the exact F (the estimator's own law), and within 5 stated σ. The stated σ is binomial with the
// estimated p̂, which understates the error when p̂ falls below p: measured, 1 of the 522 nonzero entries
// beyond 4 stated σ (4.4σ̂, 3.7 true σ: the prism at N = 1000, 73 hits where 110 were expected).
TEST(MalleyPointIndependent, WithinFourSigmaOfExactOverAllConfigurations) {
    SigmaTally all;
    for (const PointCase& c : pointCases()) {
        const SigmaTally t = checkPointCase(c, Stratification::Independent);
        all.checked += t.checked;
        all.beyond4 += t.beyond4;
        all.beyond5 += t.beyond5;
        all.beyond4True += t.beyond4True;
        all.worst = std::max(all.worst, t.worst);
    }
    std::printf(
        "independent: %zu entries, %zu beyond 4 stated sigma, %zu beyond 4 true sigma, worst %.2f stated sigma\n",
        all.checked, all.beyond4, all.beyond4True, all.worst);
    EXPECT_EQ(all.beyond4True, 0u);
    EXPECT_EQ(all.beyond5, 0u);
}

struct PatchCase {
    std::string name, scene;
};
void PrintTo(const PatchCase& c, std::ostream* os) {
    *os << c.name;
}

class MalleyPatch : public ::testing::TestWithParam<PatchCase> {};

// Patch rows from gauss:4 receivers against the exact matrix. The stated σ covers the rays only; the
// receiver rule's own error (the Gauss rule of the exact point factor: measured as contour order 4 against
// exact, 3.8e-7 on cube n=2 up to 5.9e-4 on the 60° hinge) is part of the difference checked. Measured
// worst |error| / σ: 2.6 (cube), 1.0, 0.2, 1.0 (hinge), 1.0, 2.2 (prism).
TEST_P(MalleyPatch, WithinFourSigmaOfExact) {
    const Scene s = makeBuiltinScene(GetParam().scene);
    const RayScene rays(s, 1);
    const Matrix exact = computePairMatrix(s, {});
    const std::vector<Receiver> receivers = makeReceivers(s, parseReceiverRule("gauss:4"));
    MalleyOptions o;
    o.rays = 2048;
    o.seed = 11;
    const MalleyRowEstimator e(rays, o);
    const MonteCarloMatrix mc = assembleMonteCarlo(s, receivers, e, 2);
    double worst = 0.0;
    for (size_t i = 0; i < s.patches.size(); ++i) {
        for (size_t j = 0; j < s.patches.size(); ++j) {
            const double err = std::abs(mc.f(i, j) - exact(i, j));
            EXPECT_LE(err, 4.0 * mc.sigma(i, j))
                << "F(" << i << "," << j << ") = " << mc.f(i, j) << " vs " << exact(i, j);
            if (mc.sigma(i, j) > 0) worst = std::max(worst, err / mc.sigma(i, j));
        }
    }
    RecordProperty("worst_error_in_sigmas", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Unoccluded, MalleyPatch,
                         ::testing::Values(PatchCase{"cube_n2", "builtin:cube?n=2"},
                                           PatchCase{"parallel_squares", "builtin:parallel-squares"},
                                           PatchCase{"perpendicular_gap", "builtin:perpendicular-squares?gap=0.5"},
                                           PatchCase{"hinge_60", "builtin:hinge?angle=60"},
                                           PatchCase{"tetrahedron", "builtin:tetrahedron"},
                                           PatchCase{"prism_5", "builtin:prism?n=5"}),
                         [](const ::testing::TestParamInfo<PatchCase>& i) { return i.param.name; });

// Least-squares slope of log y against log x.
double logLogSlope(const std::vector<double>& x, const std::vector<double>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(x.size());
    for (size_t k = 0; k < x.size(); ++k) {
        const double lx = std::log(x[k]), ly = std::log(y[k]);
        sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct Sweep {
    std::vector<double> n, rmsError, rmsSigma;
};

// RMS over seeds and over the six patches of the unit cube, from a floor point.
Sweep sweep(Stratification strat) {
    const Scene s = makeBuiltinScene("builtin:cube");
    const RayScene rays(s, 1);
    const Vec3 p = Vec3{0.3, 0.6, 0.0} - s.origin, nrm{0, 0, 1};
    const std::vector<double> exact = exactRow(s, p, nrm);
    Sweep out;
    for (int n = 256; n <= 65536; n *= 4) {
        double e2 = 0, s2 = 0;
        int count = 0;
        for (uint64_t seed = 1; seed <= 16; ++seed) {
            MalleyOptions o;
            o.rays = n;
            o.seed = seed;
            o.stratification = strat;
            const PointRow row = malleyRow(rays, p, nrm, o);
            for (size_t j = 0; j < exact.size(); ++j) {
                e2 += (row.f[j] - exact[j]) * (row.f[j] - exact[j]);
                s2 += row.sigma[j] * row.sigma[j];
                ++count;
            }
        }
        out.n.push_back(n);
        out.rmsError.push_back(std::sqrt(e2 / count));
        out.rmsSigma.push_back(std::sqrt(s2 / count));
    }
    return out;
}

// Independent rays: the error falls as N^-1/2 (measured slope -0.52). Jittered rays: as N^-3/4 for
// patches with straight outlines (measured -0.76; Davies 1992 finds N^-3/4 for regular grids), and the
// collapsed-strata σ follows the same law (-0.76), larger than the RMS error by a factor of about 1.5.
TEST(MalleyErrorLaw, SlopeOverASweepOfN) {
    const Sweep iid = sweep(Stratification::Independent);
    const Sweep jit = sweep(Stratification::Jittered);
    const double iidSlope = logLogSlope(iid.n, iid.rmsError);
    const double jitSlope = logLogSlope(jit.n, jit.rmsError);
    const double jitSigmaSlope = logLogSlope(jit.n, jit.rmsSigma);
    RecordProperty("slope_independent", std::to_string(iidSlope));
    RecordProperty("slope_jittered", std::to_string(jitSlope));
    RecordProperty("slope_jittered_sigma", std::to_string(jitSigmaSlope));
    EXPECT_NEAR(iidSlope, -0.5, 0.1);
    EXPECT_NEAR(jitSlope, -0.75, 0.1);
    EXPECT_NEAR(jitSigmaSlope, -0.75, 0.1);
    for (size_t k = 0; k < jit.n.size(); ++k) {
        // The stated σ is conservative but not wildly so, and the binomial one matches iid's error.
        EXPECT_GE(jit.rmsSigma[k], jit.rmsError[k]) << "N=" << jit.n[k];
        EXPECT_LE(jit.rmsSigma[k], 3.0 * jit.rmsError[k]) << "N=" << jit.n[k];
        EXPECT_NEAR(iid.rmsSigma[k] / iid.rmsError[k], 1.0, 0.3) << "N=" << iid.n[k];
        std::printf("N=%6.0f  rms error iid %.3e (sigma %.3e)  jittered %.3e (sigma %.3e)\n", jit.n[k], iid.rmsError[k],
                    iid.rmsSigma[k], jit.rmsError[k], jit.rmsSigma[k]);
    }
    std::printf("slopes: independent %.3f, jittered %.3f, jittered sigma %.3f\n", iidSlope, jitSlope, jitSigmaSlope);
}

// The hemicube's occluded oracle: F(target) - F(blocker) visible through the blocker's hole in the view,
// and the blocker's own factor; several seeds and N.
TEST(MalleyOccluded, PointQueryMatchesExactOracleWithinFourSigma) {
    const Scene s = test::blockerScene();
    const RayScene rays(s, 1);
    const Vec3 p{0.1, -0.05, 0}, n{0, 0, 1};
    const double target = pointToPolygonFormFactor(p, n, s.patches[0].vertices, s.patches[0].normal);
    const double blocker = pointToPolygonFormFactor(p, n, s.patches[1].vertices, s.patches[1].normal);
    for (int nRays : {1024, 4096, 16384, 262144}) {
        for (uint64_t seed : {1u, 2u, 3u}) {
            MalleyOptions o;
            o.rays = nRays;
            o.seed = seed;
            const PointRow row = malleyRow(rays, p, n, o);
            EXPECT_LE(std::abs(row.f[0] - (target - blocker)), 4.0 * row.sigma[0]) << "N=" << nRays;
            EXPECT_LE(std::abs(row.f[1] - blocker), 4.0 * row.sigma[1]) << "N=" << nRays;
            EXPECT_EQ(row.f[2], 0.0);  // its own floor
        }
    }
}

// Closed rooms: every ray ends on a front face (watertight edges), so each row's hits add up to N and
// the patch rows sum to 1 up to the rounding of the sum.
TEST(MalleyClosure, ClosedRoomsLoseNoRays) {
    for (const char* spec : {"builtin:cube?n=4", "builtin:prism?n=9&h=0.5", "builtin:tetrahedron"}) {
        const Scene s = makeBuiltinScene(spec);
        const RayScene rays(s, 1);
        MalleyOptions o;
        o.rays = 1000;  // not a square: 31² jittered + 39 leftovers
        const MalleyRowEstimator e(rays, o);
        const MonteCarloMatrix mc = assembleMonteCarlo(s, makeReceivers(s, parseReceiverRule("vertices")), e, 1);
        EXPECT_EQ(mc.missed, 0u) << spec;
        EXPECT_EQ(mc.backFaces, 0u) << spec;
        for (size_t i = 0; i < s.patches.size(); ++i) {
            double sum = 0.0;
            for (size_t j = 0; j < s.patches.size(); ++j) sum += mc.f(i, j);
            EXPECT_NEAR(sum, 1.0, 1e-13) << spec << " row " << i;
        }
    }
}

// A patch seen from behind occludes and counts for nobody: a floor point under a square facing up.
TEST(MalleyBackFaces, OccludeAndCountForNoPatch) {
    SceneBuilder b("test:backface");
    b.fixOrigin(Vec3{0.0});
    std::vector<int> up = {b.addVertex({-1, -1, 1}), b.addVertex({1, -1, 1}), b.addVertex({1, 1, 1}),
                           b.addVertex({-1, 1, 1})};
    b.addPatch(up, b.surface("lid"));  // faces +z: the floor point sees its back
    std::vector<int> over = {b.addVertex({-5, -5, 2}), b.addVertex({-5, 5, 2}), b.addVertex({5, 5, 2}),
                             b.addVertex({5, -5, 2})};
    b.addPatch(over, b.surface("top"));  // faces -z, above the lid
    const Scene s = b.build();
    const RayScene rays(s, 1);
    const Vec3 p{0, 0, 0}, n{0, 0, 1};
    MalleyOptions o;
    o.rays = 16384;
    const MalleyRowEstimator e(rays, o);
    MalleyRowEstimator::Scratch scratch;
    MalleyRow row;
    e.estimate(p, n, 0, scratch, row);
    const std::vector<Vec3> lidSeenFromBelow(s.patches[0].vertices.rbegin(), s.patches[0].vertices.rend());
    const double lid = pointToPolygonFormFactor(p, n, lidSeenFromBelow, -s.patches[0].normal);
    const double top = pointToPolygonFormFactor(p, n, s.patches[1].vertices, s.patches[1].normal);
    ASSERT_EQ(row.patches.size(), 1u);
    EXPECT_EQ(row.patches[0], 1u);  // only the top
    EXPECT_NEAR(double(row.backFaces) / o.rays, lid, 4.0 * std::sqrt(lid * (1 - lid) / o.rays));
    EXPECT_NEAR(double(row.hits[0]) / o.rays, top - lid, 4.0 * std::sqrt(row.variance[0]) + 1e-12);
    EXPECT_EQ(row.missed + row.backFaces + row.hits[0], row.rays);
}

// Results are identical for the same seed and any thread count, and assembleFromReceivers (one row at a
// time through the RowEstimator interface) gives the same matrix bit for bit.
TEST(MalleyDeterminism, ThreadCountDoesNotChangeTheMatrix) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=3&blocks=1");
    const RayScene rays(s, 0);
    const std::vector<Receiver> receivers = makeReceivers(s, parseReceiverRule("gauss:2"));
    MalleyOptions o;
    o.rays = 300;
    o.seed = 5;
    const MalleyRowEstimator e(rays, o);
    const MonteCarloMatrix one = assembleMonteCarlo(s, receivers, e, 1);
    for (int threads : {2, 3, 8}) {
        const MonteCarloMatrix many = assembleMonteCarlo(s, receivers, e, threads);
        EXPECT_EQ(one.f.values, many.f.values) << threads << " threads";
        EXPECT_EQ(one.sigma.values, many.sigma.values) << threads << " threads";
    }
    MalleyRowEstimator sequential(rays, o);
    const Matrix viaInterface = assembleFromReceivers(s, receivers, sequential);
    EXPECT_EQ(one.f.values, viaInterface.values);
    o.seed = 6;
    const MalleyRowEstimator other(rays, o);
    EXPECT_NE(one.f.values, assembleMonteCarlo(s, receivers, other, 2).f.values);
}

// The variance hook of addRow: the entries' variances, zero where nothing was hit.
TEST(MalleyRowEstimatorInterface, AddRowAddsAndReportsVariance) {
    const Scene s = makeBuiltinScene("builtin:cube");
    const RayScene rays(s, 1);
    MalleyOptions o;
    o.rays = 4096;
    MalleyRowEstimator e(rays, o);
    std::vector<double> row(6, 0.0);
    e.addRow(Vec3{0.5, 0.5, 0.0} - s.origin, {0, 0, 1}, row);
    double sum = 0;
    for (double x : row) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-15);
    ASSERT_EQ(e.lastVariance().size(), 6u);
    EXPECT_EQ(e.lastVariance()[4], 0.0);  // the floor itself
    EXPECT_GT(e.lastVariance()[5], 0.0);
    EXPECT_EQ(e.raysCast(), 4096u);
    const auto r = e.report();
    EXPECT_EQ(r["rays_per_receiver"], 4096);
    EXPECT_EQ(r["stratification"], "jittered 64x64 grid, serpentine order, 0 independent leftovers");
}

}  // namespace
}  // namespace ff
