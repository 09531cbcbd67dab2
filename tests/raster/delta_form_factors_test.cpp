// Delta form-factor tables: the corner formulas against direct quadrature of the kernel, the exact
// table's totals (telescoping to the closed forms), its symmetries, the centre-point table's known
// excess, and the cache.
#include "raster/delta_form_factors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "core/quadrature.h"
#include "support/test_support.h"

namespace ff {
namespace {

using test::relativeError;
constexpr double kPi = std::numbers::pi;

// The kernel cosθ_p cosθ_q / (π r²) from dA at the origin (normal +z) to the point q = forward +
// s·right + t·up of a face (the face plane is dot(q, forward) = 1, so cosθ_q = 1/|q|), integrated over
// [s0,s1] × [t0,t1] by a 20 × 20 Gauss–Legendre rule. This uses only the face frame, not the corner
// formulas. The kernel is analytic with its nearest complex singularity at distance >= 1 from a pixel
// of half-width <= 0.5, so the rule's error is below (0.5/(1+√1.25))^40 ~ 1e-27: rounding only.
double integrateKernel(const FaceRect& f, double s0, double s1, double t0, double t1) {
    const GaussRule& g = gaussLegendre(20);
    const double hs = 0.5 * (s1 - s0), ht = 0.5 * (t1 - t0);
    const double cs = 0.5 * (s1 + s0), ct = 0.5 * (t1 + t0);
    long double sum = 0.0L;
    for (size_t a = 0; a < g.nodes.size(); ++a) {
        for (size_t b = 0; b < g.nodes.size(); ++b) {
            const Vec3 q = f.forward + (cs + hs * g.nodes[a]) * f.right + (ct + ht * g.nodes[b]) * f.up;
            const double r2 = dot(q, q);
            sum += g.weights[a] * g.weights[b] * (q.z / (kPi * r2 * r2));
        }
    }
    return static_cast<double>(sum) * hs * ht;
}

double weightAt(const DeltaFormFactorTable& t, const FaceRect& f, int i, int j) {
    return t
        .weights[static_cast<size_t>(f.y0 + j) * static_cast<size_t>(t.layout.width) + static_cast<size_t>(f.x0 + i)];
}

double exactPlaneTotal(double a) {
    const double c = a / std::sqrt(1.0 + a * a);
    return 4.0 / kPi * c * std::atan(c);
}

TEST(CornerFormulas, MatchDirectQuadrature) {
    // Rectangles of moderate size and position (so the 20-point rule is converged, see above).
    // Measured agreement ~1e-16; 1e-13 leaves room for the rule's rounding on the larger ones.
    constexpr double kTolerance = 1e-13;
    const ItemBufferLayout cube = ItemBufferLayout::hemicube(2);
    const FaceRect& top = cube.faces[0];
    const FaceRect& side = cube.faces[1];
    struct Box {
        double s0, s1, t0, t1;
    };
    for (const Box& b :
         {Box{0, 0.5, 0, 0.5}, Box{0.3, 0.7, -0.2, 0.1}, Box{-0.9, -0.4, 0.6, 1.0}, Box{-1.0, -0.5, -1.0, -0.5}}) {
        EXPECT_LE(relativeError(parallelRectangleFactor(b.s0, b.s1, b.t0, b.t1),
                                integrateKernel(top, b.s0, b.s1, b.t0, b.t1)),
                  kTolerance);
    }
    for (const Box& b :
         {Box{0, 0.5, 0, 0.5}, Box{0.3, 0.7, 0.1, 0.4}, Box{-0.9, -0.4, 0.5, 1.0}, Box{-0.25, 0.25, 0.0, 0.02}}) {
        EXPECT_LE(relativeError(perpendicularRectangleFactor(b.s0, b.s1, b.t0, b.t1),
                                integrateKernel(side, b.s0, b.s1, b.t0, b.t1)),
                  kTolerance);
    }
}

TEST(CornerFormulas, KnownValuesAndLimits) {
    // Howell B-3, unit square with the normal through a corner at distance 1: (1/π)(1/√2)atan(1/√2).
    EXPECT_NEAR(parallelCornerFactor(1, 1), std::atan(std::sqrt(0.5)) / (kPi * std::sqrt(2.0)), 1e-16);
    EXPECT_NEAR(4 * parallelCornerFactor(1, 1), 0.5541264, 1e-7);  // reference.md 4.1, exact top share
    // Odd in each argument.
    EXPECT_EQ(parallelCornerFactor(-0.3, 0.7), -parallelCornerFactor(0.3, 0.7));
    EXPECT_EQ(perpendicularCornerFactor(-0.3, 0.7), -perpendicularCornerFactor(0.3, 0.7));
    // reference.md 1.7 pitfall: the 2 × 1 wall (in-plane edge b = 2, extent along the normal a = 1,
    // distance c = 1) gives 0.0687; a and b swapped gives 0.0951. Both to the 3-4 digits quoted.
    EXPECT_NEAR(perpendicularCornerFactor(2, 1), 0.0687, 5e-5);
    EXPECT_NEAR(perpendicularCornerFactor(1, 2), 0.0951, 5e-5);
    // Limits: a → ∞ gives atan(b/c)/(2π); a, b → ∞ gives 1/4 (a quarter of the half-space wall).
    EXPECT_NEAR(perpendicularCornerFactor(0.5, 1e9), std::atan(0.5) / (2 * kPi), 1e-12);
    EXPECT_NEAR(perpendicularCornerFactor(1e9, 1e9), 0.25, 1e-9);
    EXPECT_NEAR(parallelCornerFactor(1e9, 1e9), 0.25, 1e-9);
}

TEST(ExactTable, PixelsMatchQuadratureOfTheKernel) {
    // Every face of several resolutions: corner, centre, horizon-row and random pixels against the
    // frame-only quadrature above. The table differences long-double corner values (unit roundoff
    // 5.4e-20 on values <= 0.25), so its absolute error is ~1e-20 and the relative error of a weight w is
    // ~1e-20/w; the smallest weights tested (horizon row, N = 256: ~1e-8) stay below 1e-12.
    constexpr double kTolerance = 1e-12;
    std::mt19937_64 rng(7);
    double worst = 0.0;
    for (int n : {2, 8, 64, 256}) {
        for (const ItemBufferLayout& l : {ItemBufferLayout::hemicube(n), ItemBufferLayout::plane(n, 2.5)}) {
            const DeltaFormFactorTable table = DeltaFormFactorTable::build(l, DeltaRule::Exact);
            for (const FaceRect& f : l.faces) {
                std::vector<std::pair<int, int>> pixels = {{0, 0},
                                                           {f.width - 1, 0},
                                                           {0, f.height - 1},
                                                           {f.width - 1, f.height - 1},
                                                           {f.width / 2, f.height / 2},
                                                           {f.width / 2 - 1, 0}};
                std::uniform_int_distribution<int> col(0, f.width - 1), row(0, f.height - 1);
                for (int k = 0; k < 10; ++k) pixels.emplace_back(col(rng), row(rng));
                for (const auto& [i, j] : pixels) {
                    const double expected =
                        integrateKernel(f, faceS(f, i), faceS(f, i + 1), faceT(f, j), faceT(f, j + 1));
                    const double e = relativeError(weightAt(table, f, i, j), expected);
                    worst = std::max(worst, e);
                    EXPECT_LE(e, kTolerance) << l.describe() << " pixel " << i << "," << j;
                }
            }
        }
    }
    std::printf("exact table vs quadrature: worst relative error %.3g\n", worst);
}

TEST(ExactTable, HemicubeSumsToOne) {
    // Faces telescope to their corner values; the sum of N² + 2N² weights rounded to double then
    // deviates by at most ~3N² · 1.1e-16 · (1/N²) ~ 3e-16 relative. 1e-13 (the specification) leaves room.
    constexpr double kTolerance = 1e-13;
    const long double topExact =
        4.0L * std::atan(std::sqrt(0.5L)) / (std::numbers::pi_v<long double> * std::sqrt(2.0L));
    for (int n : {2, 16, 128, 1024}) {
        const DeltaFormFactorTable t = DeltaFormFactorTable::build(ItemBufferLayout::hemicube(n), DeltaRule::Exact);
        long double sum = 0.0L;
        std::vector<long double> faceSum;
        for (const FaceRect& f : t.layout.faces) {
            long double s = 0.0L;
            for (int j = 0; j < f.height; ++j)
                for (int i = 0; i < f.width; ++i) s += weightAt(t, f, i, j);
            faceSum.push_back(s);
            sum += s;
        }
        std::printf("N=%4d exact: total-1 = %.3g, top-exact = %.3g, side-exact = %.3g\n", n, t.total - 1.0,
                    static_cast<double>(faceSum[0] - topExact),
                    static_cast<double>(faceSum[1] - (1.0L - topExact) / 4));
        EXPECT_LE(std::abs(t.total - 1.0), kTolerance) << n;
        EXPECT_LE(std::abs(static_cast<double>(sum - 1.0L)), kTolerance) << n;
        EXPECT_LE(std::abs(static_cast<double>(faceSum[0] - topExact)), kTolerance) << n;
        for (size_t k = 1; k < 5; ++k)
            EXPECT_LE(std::abs(static_cast<double>(faceSum[k] - (1.0L - topExact) / 4)), kTolerance) << n;
    }
}

TEST(ExactTable, PlaneSumsToItsClosedForm) {
    constexpr double kTolerance = 1e-13;  // as for the hemicube: rounding of N² weights only
    // Values of reference.md 4.1 (4 digits): the single plane's captured fraction.
    const std::pair<double, double> cases[] = {{1.0, 0.5541}, {2.0, 0.8310}, {5.0, 0.9683}};
    for (const auto& [a, published] : cases) {
        EXPECT_NEAR(exactPlaneTotal(a), published, 5e-5);
        for (int n : {2, 64, 1024}) {
            const DeltaFormFactorTable t = DeltaFormFactorTable::build(ItemBufferLayout::plane(n, a), DeltaRule::Exact);
            std::printf("plane a=%g N=%4d exact: total - closed form = %.3g\n", a, n, t.total - exactPlaneTotal(a));
            EXPECT_LE(std::abs(t.total - exactPlaneTotal(a)), kTolerance) << "a=" << a << " N=" << n;
        }
    }
}

TEST(ExactTable, Symmetries) {
    // Corner values are mirrored, not recomputed, and the nodes are exactly antisymmetric, so mirrored
    // pixels must agree bit for bit; the four sides too. The top face is also symmetric under s <-> t
    // (the corner function is, and a + b == b + a exactly).
    for (int n : {8, 130}) {
        const DeltaFormFactorTable t = DeltaFormFactorTable::build(ItemBufferLayout::hemicube(n), DeltaRule::Exact);
        const std::vector<FaceRect>& faces = t.layout.faces;
        for (const FaceRect& f : faces)
            for (int j = 0; j < f.height; ++j)
                for (int i = 0; i < f.width; ++i) ASSERT_EQ(weightAt(t, f, i, j), weightAt(t, f, f.width - 1 - i, j));
        const FaceRect& top = faces[0];
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                ASSERT_EQ(weightAt(t, top, i, j), weightAt(t, top, i, n - 1 - j));
                ASSERT_EQ(weightAt(t, top, i, j), weightAt(t, top, j, i));
            }
        }
        for (size_t k = 2; k < 5; ++k)
            for (int j = 0; j < n / 2; ++j)
                for (int i = 0; i < n; ++i) ASSERT_EQ(weightAt(t, faces[k], i, j), weightAt(t, faces[1], i, j));
        // Each side weight against the corner formula evaluated for that pixel on its own.
        for (const FaceRect& f : faces) {
            for (int j = 0; j < f.height; j += 3) {
                for (int i = 0; i < f.width; i += 5) {
                    const double s0 = faceS(f, i), s1 = faceS(f, i + 1), t0 = faceT(f, j), t1 = faceT(f, j + 1);
                    const double direct = &f == &top ? parallelRectangleFactor(s0, s1, t0, t1)
                                                     : perpendicularRectangleFactor(s0, s1, t0, t1);
                    ASSERT_LE(relativeError(weightAt(t, f, i, j), direct), 1e-15);  // same arithmetic, rounding only
                }
            }
        }
    }
}

TEST(CentrePointTable, ExcessOverOneAsPublished) {
    // reference.md 4.1: Σ - 1 for the Cohen & Greenberg table, 3 digits; 1% covers that rounding (<=0.2%).
    const std::pair<int, double> cases[] = {{32, 5.30e-4}, {64, 1.32e-4}, {128, 3.31e-5}, {256, 8.27e-6}};
    for (const auto& [n, excess] : cases) {
        const DeltaFormFactorTable t =
            DeltaFormFactorTable::build(ItemBufferLayout::hemicube(n), DeltaRule::CentrePoint);
        std::printf("N=%4d centre-point: total-1 = %.4g (N² (total-1) = %.4f)\n", n, t.total - 1.0,
                    (t.total - 1.0) * n * n);
        EXPECT_LE(relativeError(t.total - 1.0, excess), 0.01) << n;
    }
    // The 9-digit top-face sum for N = 32 (same table).
    const DeltaFormFactorTable t = DeltaFormFactorTable::build(ItemBufferLayout::hemicube(32), DeltaRule::CentrePoint);
    double top = 0.0;
    for (int j = 0; j < 32; ++j)
        for (int i = 0; i < 32; ++i) top += weightAt(t, t.layout.faces[0], i, j);
    EXPECT_NEAR(top, 0.554268881, 1e-9);
    // The centre point of pixel (i, j) on the top face by hand.
    const double s = faceS(t.layout.faces[0], 3.5), tt = faceT(t.layout.faces[0], 20.5);
    EXPECT_EQ(weightAt(t, t.layout.faces[0], 3, 20), (1.0 / 256) / (kPi * std::pow(s * s + tt * tt + 1, 2)));
}

TEST(CachedTable, SameTableForSameParametersAcrossThreads) {
    const ItemBufferLayout l = ItemBufferLayout::hemicube(96);
    std::vector<const DeltaFormFactorTable*> seen(8, nullptr);
    std::vector<std::thread> threads;
    for (size_t k = 0; k < seen.size(); ++k) {
        threads.emplace_back([&, k] {
            seen[k] = &cachedTable(k % 2 ? l : ItemBufferLayout::hemicube(96), DeltaRule::Exact);
            cachedTable(ItemBufferLayout::plane(64, 1.0 + static_cast<double>(k % 3)), DeltaRule::CentrePoint);
        });
    }
    for (std::thread& t : threads) t.join();
    for (const DeltaFormFactorTable* p : seen) EXPECT_EQ(p, seen[0]);
    EXPECT_EQ(seen[0]->layout.resolution, 96);
    EXPECT_EQ(seen[0]->rule, DeltaRule::Exact);
    EXPECT_NE(&cachedTable(l, DeltaRule::CentrePoint), seen[0]);
    EXPECT_NE(&cachedTable(ItemBufferLayout::plane(64, 2.0), DeltaRule::CentrePoint),
              &cachedTable(ItemBufferLayout::plane(64, 1.0), DeltaRule::CentrePoint));
    EXPECT_EQ(cachedTable(ItemBufferLayout::plane(64, 2.0), DeltaRule::CentrePoint).layout.planeHalfWidth, 2.0);
}

TEST(ExactTable, BuildsLargeTablesQuickly) {
    // The specification asks for < 0.5 s at N = 1024 (Release). Measured ~0.1 s on the 2-core build
    // machine; the assertion allows 4× for a loaded machine, so it catches an accidental O(N^3) or a
    // per-pixel binary128 evaluation, not jitter.
    const auto start = std::chrono::steady_clock::now();
    const DeltaFormFactorTable t = DeltaFormFactorTable::build(ItemBufferLayout::hemicube(1024), DeltaRule::Exact);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("exact hemicube N=1024 built in %.3f s\n", seconds);
    EXPECT_EQ(t.weights.size(), 1024u * 3072u);
    if (!test::kSanitized) {
        EXPECT_LT(seconds, 2.0);
    }
}

}  // namespace
}  // namespace ff
