// contour+visibility: exact where nothing can occlude (bit for bit, no rays), the occluded oracle,
// conservative culling, agreement with Monte Carlo on a room with blocks, thread independence.
#include "rays/visibility.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "analytic/pair_matrix.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"
#include "core/polygon.h"
#include "core/quadrature.h"
#include "core/receivers.h"
#include "rays/malley.h"
#include "rays/mc_scenes.h"
#include "raster/test_scenes.h"

namespace ff {
namespace {

VisibilityMatrix contourVisibility(const Scene& s, int k, int threads = 2, bool weighted = true) {
    VisibilityOptions o;
    o.samples = k;
    o.threads = threads;
    o.kernelWeighted = weighted;
    return computeContourVisibility(s, o);
}

// The visibility points: inside the polygon (concave too), positive weights summing to the area, and
// the centroid to the midpoint rule's O(1/K²) (measured 1/(12K²) on the triangle, 1/(6K²) on the L).
TEST(MidpointSamples, InsideWithPositiveWeightsThatSumToTheArea) {
    const std::vector<std::vector<Vec3>> polygons = {
        {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}},  // L, area 3, concave
        {{0, 0, 0}, {3, 0, 0}, {2, 1, 0}, {1, 1, 0}},                        // trapezoid, area 2
        {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},                                   // triangle, area 1/2
    };
    const double areas[] = {3.0, 2.0, 0.5};
    for (size_t p = 0; p < polygons.size(); ++p) {
        for (int k : {1, 3, 8}) {
            std::vector<AreaSample> out;
            polygonMidpointSamples(polygons[p], {0, 0, 1}, k, out);
            EXPECT_EQ(out.size(), size_t(k * k) * (polygons[p].size() == 6 ? 4 : 1));
            double sum = 0;
            Vec3 moment{0.0};
            for (const AreaSample& a : out) {
                EXPECT_GT(a.weight, 0.0);
                const Vec3& x = a.point;
                EXPECT_TRUE(x.x > 0 && x.y > 0 && x.x < 3 && x.y < 2 && !(p == 0 && x.x > 1 && x.y > 1))
                    << x.x << "," << x.y;
                sum += a.weight;
                moment += a.weight * x;
            }
            EXPECT_NEAR(sum, areas[p], 1e-14);
            const Vec3 c = polygonCentroid(polygons[p]);
            EXPECT_NEAR(moment.x / sum, c.x, 0.2 / (k * k));
            EXPECT_NEAR(moment.y / sum, c.y, 0.2 / (k * k));
        }
    }
}

// A scene with no possible occluder casts no ray, builds no Embree scene, and is `exact` bit for bit.
TEST(ContourVisibility, ConvexScenesAreExactBitForBitWithoutRays) {
    for (const char* spec : {"builtin:cube?n=3", "builtin:prism?n=7", "builtin:tetrahedron", "builtin:cornell?n=2",
                             "builtin:parallel-squares", "builtin:hinge?angle=60"}) {
        const Scene s = makeBuiltinScene(spec);
        const VisibilityMatrix v = contourVisibility(s, 4);
        EXPECT_FALSE(v.sceneMayOcclude) << spec;
        EXPECT_EQ(v.raysCast, 0u) << spec;
        EXPECT_EQ(v.visibilityPairs, 0u) << spec;
        EXPECT_EQ(v.triangles, 0u) << spec;
        EXPECT_GT(v.pairs, 0u) << spec;
        EXPECT_EQ(v.f.values, computePairMatrix(s, {}).values) << spec;
    }
}

// Not convex, but nothing is in the way: the culling clears every pair (a patch far off to the side) or
// the rays find every segment clear (a triangle the culling cannot rule out). Both keep the exact values
// bit for bit.
TEST(ContourVisibility, UnoccludedScenesAreExactBitForBit) {
    {
        test::TestScene t("test:far-side-patch");
        t.add(test::quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
        t.add(test::quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0}));
        t.add(test::quad({5, 0, 0}, {0, 1, 0}, {0, 0, 1}));  // faces +x, away from both
        const Scene s = t.build();
        const VisibilityMatrix v = contourVisibility(s, 4);
        EXPECT_TRUE(v.sceneMayOcclude);
        EXPECT_EQ(v.visibilityPairs, 0u);
        EXPECT_EQ(v.raysCast, 0u);
        EXPECT_EQ(v.f.values, computePairMatrix(s, {}).values);
    }
    {
        // Two opposed unit squares (their hull is the unit cube) and a triangle at z = 0.5 cutting past the
        // cube's vertical edge x = y = 1 without entering it (x + y >= 2.3 on the triangle): it is in the
        // pair's box, in front of both planes and on the inner side of every hull plane, so the culling
        // must ask, but every segment is clear.
        test::TestScene t("test:clear-past-the-hull");
        t.add(test::quad({0, 0, 0}, {1, 0, 0}, {0, 1, 0}));
        t.add(test::quad({0, 0, 1}, {0, 1, 0}, {1, 0, 0}));
        t.add({{1.5, 0.8, 0.5}, {1.5, 1.5, 0.5}, {0.8, 1.5, 0.5}});
        const Scene s = t.build();
        const VisibilityMatrix v = contourVisibility(s, 6);
        EXPECT_TRUE(v.sceneMayOcclude);
        EXPECT_EQ(v.visibilityPairs, 1u);
        EXPECT_GT(v.raysCast, 0u);
        EXPECT_EQ(v.f.values, computePairMatrix(s, {}).values);
        EXPECT_EQ(v.sigma(0, 1), 0.0);
    }
}

// The occluded oracle for areas: a floor patch [-0.5,0.5]² under a blocker and the target, where every
// floor point's shadow lies inside the target, so F_visible(floor -> target) = F(floor -> target) -
// F(floor -> blocker) exactly; three blockers. The kernel-weighted fraction converges to it (measured
// errors at K = 4, 8, 16, 32: 2.0e-3, 4.9e-4, 1.2e-4, 3.0e-5 for the first); the plain fraction of point
// pairs converges to something else wherever the blocked share of the target varies with the point
// (measured 4.5e-3 and 9.1e-3 off at K = 32 for the blockers at z = 1.5; for the one at z = 1 the share
// is 1/4 from every floor point and the plain fraction happens to be exact).
TEST(ContourVisibility, OccludedOracleForAreas) {
    struct Blocker {
        double halfWidth, height;
    };
    for (const Blocker& bl : {Blocker{0.25, 1.0}, Blocker{0.25, 1.5}, Blocker{0.4, 1.5}}) {
        const Scene s = test::blockerScene(0.5, bl.halfWidth, bl.height);
        const auto& p = s.patches;
        const double target = exactAreaFormFactor(p[2].vertices, p[2].normal, p[0].vertices, p[0].normal) / p[2].area;
        const double blocker = exactAreaFormFactor(p[2].vertices, p[2].normal, p[1].vertices, p[1].normal) / p[2].area;
        const double oracle = target - blocker;
        double first = 0.0;
        for (int k : {4, 8, 16}) {
            const VisibilityMatrix v = contourVisibility(s, k);
            const double err = std::abs(v.f(2, 0) - oracle);
            std::printf("blocker %.2f at z=%.1f  K=%2d  F %.6f (oracle %.6f)  err %.2e  stated %.2e  rays %llu\n",
                        bl.halfWidth, bl.height, k, v.f(2, 0), oracle, err, v.sigma(2, 0),
                        static_cast<unsigned long long>(v.raysCast));
            EXPECT_LE(err, 4.0 * v.sigma(2, 0)) << "K=" << k;
            if (k == 4) first = err;
            if (k == 16) {
                EXPECT_LT(err, first);
                EXPECT_LT(err, 0.01 * oracle);
            }
            // The blocker is seen whole (nothing in between): only floor-target needs visibility.
            EXPECT_EQ(v.f(2, 1), computePairMatrix(s, {})(2, 1));
            EXPECT_EQ(v.visibilityPairs, 1u);
        }
        if (bl.height != 1.0) {
            const VisibilityMatrix plain = contourVisibility(s, 16, 2, false);
            EXPECT_GT(std::abs(plain.f(2, 0) - oracle), 3e-3) << "the plain fraction's bias";
        }
    }
}

// Monte Carlo patch rows (gauss:4 receivers on the floor: the visible factor is smooth there, so the
// receiver rule adds nothing measurable) against the same oracle and against contour+visibility.
TEST(ContourVisibility, AgreesWithMonteCarloOnTheOracle) {
    const Scene s = test::blockerScene(0.5, 0.4, 1.5);
    const auto& p = s.patches;
    const double oracle = (exactAreaFormFactor(p[2].vertices, p[2].normal, p[0].vertices, p[0].normal) -
                           exactAreaFormFactor(p[2].vertices, p[2].normal, p[1].vertices, p[1].normal)) /
                          p[2].area;
    const RayScene rays(s, 1);
    MalleyOptions o;
    o.rays = 16384;
    o.seed = 9;
    const MalleyRowEstimator e(rays, o);
    const MonteCarloMatrix mc = assembleMonteCarlo(s, makeReceivers(s, parseReceiverRule("gauss:4")), e, 2);
    const VisibilityMatrix v = contourVisibility(s, 16);
    EXPECT_LE(std::abs(mc.f(2, 0) - oracle), 4.0 * mc.sigma(2, 0));
    EXPECT_LE(std::abs(mc.f(2, 0) - v.f(2, 0)), 4.0 * std::hypot(mc.sigma(2, 0), v.sigma(2, 0)));
    std::printf("oracle %.6f  MC %.6f (sigma %.1e)  contour+visibility K=16 %.6f (stated %.1e)\n", oracle, mc.f(2, 0),
                mc.sigma(2, 0), v.f(2, 0), v.sigma(2, 0));
}

// The culling is conservative: every pair it clears is found clear by brute force (all facing segments
// between 3×3 points per patch), on a room with blocks; and it clears a good share of the pairs.
TEST(ContourVisibility, CullingIsConservative) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=2&blocks=1");
    const OcclusionCuller culler(s);
    const RayScene rays(s, 1);
    std::vector<std::vector<AreaSample>> pts(s.patches.size());
    for (size_t i = 0; i < s.patches.size(); ++i)
        polygonMidpointSamples(s.patches[i].vertices, s.patches[i].normal, 3, pts[i]);
    size_t pairs = 0, flagged = 0, blockedFound = 0;
    for (size_t i = 0; i < s.patches.size(); ++i) {
        for (size_t j = i + 1; j < s.patches.size(); ++j) {
            ++pairs;
            const bool may = culler.mayBeOccluded(i, j);
            flagged += may;
            bool blocked = false;
            for (const AreaSample& sa : pts[i]) {
                for (const AreaSample& sb : pts[j]) {
                    const Vec3 a = sa.point, b = sb.point;
                    if (dot(s.patches[i].normal, b - a) > 0 && dot(s.patches[j].normal, a - b) > 0 &&
                        rays.segmentBlocked(a, b, uint32_t(i), uint32_t(j)))
                        blocked = true;
                }
            }
            blockedFound += blocked;
            if (!may) {
                EXPECT_FALSE(blocked) << "pair " << i << "," << j << " was cleared but is blocked";
            }
        }
    }
    std::printf("cornell n=2 blocks: %zu pairs, %zu flagged, %zu found blocked\n", pairs, flagged, blockedFound);
    // Measured: 435 pairs, 200 flagged (46%; 248 without the hull planes), 131 of them found blocked.
    EXPECT_GT(blockedFound, 0u);
    EXPECT_LT(flagged, pairs / 2);
}

// A room with blocks: the occluded entries settle as K grows (K = 8 against 16: measured 7.0e-3 at most,
// the O(1/K) of shadow boundaries crossing the point grid), and the ones the culling clears are the
// exact values.
TEST(ContourVisibility, RoomWithBlocksConvergesInK) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=1&blocks=1");
    const VisibilityMatrix v8 = contourVisibility(s, 8), v16 = contourVisibility(s, 16);
    const Matrix exact = computePairMatrix(s, {});
    const OcclusionCuller culler(s);
    size_t occluded = 0;
    double worst = 0.0;
    for (size_t i = 0; i < s.patches.size(); ++i) {
        for (size_t j = 0; j < s.patches.size(); ++j) {
            worst = std::max(worst, std::abs(v8.f(i, j) - v16.f(i, j)));
            occluded += v16.f(i, j) < exact(i, j);
            if (i != j && !culler.mayBeOccluded(i, j)) {
                EXPECT_EQ(v16.f(i, j), exact(i, j)) << i << "," << j;
            }
        }
    }
    std::printf("cornell n=1 blocks: %zu of %zu pairs ray-cast, %zu occluded entries, max |K8 - K16| %.1e\n",
                v16.visibilityPairs, v16.pairs, occluded, worst);
    EXPECT_LE(worst, 1e-2);
    EXPECT_GT(occluded, 10u);
}

TEST(ContourVisibility, ThreadCountDoesNotChangeTheMatrix) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=2&blocks=1");
    const VisibilityMatrix one = contourVisibility(s, 3, 1), two = contourVisibility(s, 3, 2);
    EXPECT_EQ(one.f.values, two.f.values);
    EXPECT_EQ(one.sigma.values, two.sigma.values);
    EXPECT_EQ(one.raysCast, two.raysCast);
    EXPECT_EQ(one.visibilityPairs, two.visibilityPairs);
}

}  // namespace
}  // namespace ff
