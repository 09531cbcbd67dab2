// The study's occluded reference (shadow clipping at Gauss points) against the closed form of the
// blocker oracle, and exact where nothing can occlude.
#include "study/occluded_reference.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"

namespace ff {
namespace {

// Patches: 0 target, 1 blocker, 2 floor (builtin:blocker). For these the shadow of the blocker from
// every floor point lies inside the target (f |1 - 2/z| + 2h/z <= 1), so the visible factor from a floor
// point is F(target) - F(blocker) pointwise, and for the floor patch too.
const char* const kOracles[] = {"builtin:blocker", "builtin:blocker?h=0.4&z=1.5", "builtin:blocker?h=0.25&z=1.5"};

TEST(OccludedReference, PointVisibilityIsTargetMinusBlocker) {
    for (const char* spec : kOracles) {
        const Scene s = makeBuiltinScene(spec);
        const auto& p = s.patches;
        const size_t blockers[] = {1};
        for (const Vec3 x : {Vec3(0.0, 0.0, 0.0), Vec3(0.3, -0.2, 0.0), Vec3(-0.5, 0.5, 0.0)}) {
            const Vec3 at = x - s.origin;
            const Vec3 up(0, 0, 1);
            const double target = pointToPolygonFormFactor(at, up, p[0].vertices, p[0].normal);
            const double blocker = pointToPolygonFormFactor(at, up, p[1].vertices, p[1].normal);
            // The visible and hidden pieces are exact polygons: only rounding separates them from the
            // closed form (measured ~1e-17).
            EXPECT_NEAR(visiblePointToPatchFormFactor(s, at, up, 0, blockers), target - blocker, 1e-14) << spec;
            EXPECT_NEAR(hiddenPointToPatchFormFactor(s, at, up, 0, blockers), blocker, 1e-14) << spec;
        }
    }
}

TEST(OccludedReference, MatchesTheBlockerOracle) {
    for (const char* spec : kOracles) {
        const Scene s = makeBuiltinScene(spec);
        const auto& p = s.patches;
        const OccludedReference r = computeOccludedReference(s, 1e-6);
        const double target = exactAreaFormFactor(p[2].vertices, p[2].normal, p[0].vertices, p[0].normal);
        const double blocker = exactAreaFormFactor(p[2].vertices, p[2].normal, p[1].vertices, p[1].normal);
        const double oracle = (target - blocker) / p[2].area;
        // Asked for 1e-6: the floor side (the hidden part's factor is F(x -> blocker), analytic)
        // meets the closed form far better than that; the stated error (the target side has kinks
        // where the shadow leaves the floor, so it is the two sides' disagreement or the kept side's
        // estimate) must cover the actual error and stay within the tolerance.
        const double actual = std::abs(r.f(2, 0) - oracle);
        EXPECT_LE(actual, r.error(2, 0) + 1e-15) << spec;
        EXPECT_LT(r.maxError, 1e-6) << spec;
        EXPECT_NEAR(r.f(0, 2) * p[0].area, r.f(2, 0) * p[2].area, 1e-15) << spec;
        EXPECT_EQ(r.visibilityPairs, 1u) << spec;  // floor-target only: the blocker sees both whole
    }
}

TEST(OccludedReference, ExactWhereNothingCanOcclude) {
    const Scene s = makeBuiltinScene("builtin:cube?n=2");
    const OccludedReference r = computeOccludedReference(s, 1e-6);
    PairOptions po;
    const Matrix exact = computePairMatrix(s, po);
    EXPECT_EQ(r.visibilityPairs, 0u);
    EXPECT_EQ(r.f.values, exact.values);
    EXPECT_EQ(r.maxError, 0.0);
}

}  // namespace
}  // namespace ff
