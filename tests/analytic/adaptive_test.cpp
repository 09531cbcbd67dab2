// The adaptive integrator (analytic/adaptive.h): its bound against the exact matrix on unobstructed
// rooms and the stiff pairs, the shadow-clipped point factor against closure and the analytic
// occluded oracle, obstructed pairs against independent references, invariants (reciprocity, rows,
// F <= unoccluded, thread independence).
#include "analytic/adaptive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "analytic/pair_matrix.h"
#include "analytic/point_polygon.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"
#include "core/matrix.h"
#include "core/occlusion_culler.h"
#include "core/polygon.h"
#include "core/quadrature.h"
#include "core/scene.h"
#include "support/boxes.h"

namespace ff {
namespace {

using test::addBox;
using test::BoxNormals;
using test::roomWithBlock;

[[maybe_unused]] Matrix exactMatrix(const Scene& s) {
    PairOptions o;
    o.method = PairMethod::Exact;
    return computePairMatrix(s, o);
}

[[maybe_unused]] double maxAbsDifference(const Matrix& a, const Matrix& b) {
    double m = 0.0;
    for (size_t k = 0; k < a.values.size(); ++k) m = std::max(m, std::abs(a.values[k] - b.values[k]));
    return m;
}

// In a closed room every direction of a point's hemisphere ends on exactly one patch, so the visible
// point factors to all patches, each with every other patch as a blocker, sum to 1. The shadow cones
// are exact polygon clipping: 1e-12 allows for the rounding of ~100 clipped pieces' contour sums.
TEST(VisiblePointFactor, SumsToOneInAClosedRoomWithABlock) {
    const Scene s = roomWithBlock(4, 0.3);
    std::vector<const Patch*> all;
    for (const Patch& p : s.patches) all.push_back(&p);
    std::vector<const Patch*> blockers;
    std::vector<AreaSample> points;
    for (size_t i = 0; i < s.patches.size(); ++i) {
        points.clear();
        polygonQuadrature(s.patches[i].vertices, s.patches[i].normal, 2, points);
        for (const AreaSample& x : points) {
            const Vec3 at = x.point;
            double sum = 0.0;
            for (size_t j = 0; j < s.patches.size(); ++j) {
                if (j == i) continue;
                blockers.clear();
                for (size_t k = 0; k < s.patches.size(); ++k)
                    if (k != i && k != j) blockers.push_back(all[k]);
                sum += visiblePointFactor(at, s.patches[i].normal, s.patches[j], blockers, 1e-12);
            }
            ASSERT_NEAR(sum, 1.0, 1e-12) << "patch " << i << " point " << at.x << "," << at.y << "," << at.z;
        }
    }
}

// The same with only the culler's candidate blockers of each pair (core/occlusion_culler.h): the shaft
// test must not drop a patch that hides anything.
TEST(VisiblePointFactor, CulledBlockersSumToOneToo) {
    const Scene s = roomWithBlock(4, 0.3);
    const OcclusionCuller culler(s);
    std::vector<uint32_t> candidates;
    std::vector<const Patch*> blockers;
    std::vector<AreaSample> points;
    for (size_t i = 0; i < s.patches.size(); ++i) {
        points.clear();
        polygonQuadrature(s.patches[i].vertices, s.patches[i].normal, 2, points);
        for (const AreaSample& x : points) {
            double sum = 0.0;
            for (size_t j = 0; j < s.patches.size(); ++j) {
                if (j == i) continue;
                culler.candidateBlockers(i, j, candidates);
                blockers.clear();
                for (uint32_t k : candidates) blockers.push_back(&s.patches[k]);
                sum += visiblePointFactor(x.point, s.patches[i].normal, s.patches[j], blockers, 1e-12);
            }
            ASSERT_NEAR(sum, 1.0, 1e-12) << "patch " << i;
        }
    }
}

// The occluded oracle: a point under a blocker parallel to a larger target twice as high sees the
// target minus the blocker's shadow, which is the blocker scaled by 2 about the point: the same solid
// angle, so F_visible = F(target) - F(blocker) exactly (both by Lambert's formula). 1e-13: the two
// contour sums' rounding.
TEST(VisiblePointFactor, PointUnderABlockerMatchesTheOracle) {
    SceneBuilder b("test:oracle");
    const int s = b.surface("s");
    auto square = [&](double h, double half, double cx, bool down) {
        std::vector<int> ids;
        const double xs[4] = {-half, half, half, -half}, ys[4] = {-half, -half, half, half};
        for (int m = 0; m < 4; ++m) {
            const int k = down ? 3 - m : m;
            ids.push_back(b.addVertex(Vec3(cx + xs[k], ys[k], h)));
        }
        b.addPatch(ids, s);
    };
    square(2.0, 1.0, 0.0, true);   // target, facing down
    square(1.0, 0.2, 0.1, true);   // blocker, its shadow (half 0.4 about x = 0.2) inside the target
    const Scene scene = b.build();
    const Vec3 at(0.0, 0.0, 0.0), up(0.0, 0.0, 1.0);
    const Vec3 point = at - scene.origin;
    const Patch* blockers[] = {&scene.patches[1]};
    const double visible = visiblePointFactor(point, up, scene.patches[0], blockers, 1e-12);
    const double target = pointToPolygonFormFactor(point, up, scene.patches[0].vertices, scene.patches[0].normal);
    const double blocker = pointToPolygonFormFactor(point, up, scene.patches[1].vertices, scene.patches[1].normal);
    EXPECT_NEAR(visible, target - blocker, 1e-13);
    EXPECT_GT(blocker, 0.01);  // the case is not trivial
}

AdaptiveResult adaptive(const Scene& s, double tolerance, int threads = 0) {
    AdaptiveOptions o;
    o.tolerance = tolerance;
    o.threads = threads;
    o.keepBounds = true;
    return computeAdaptiveMatrix(s, o);
}

// Unobstructed closed rooms: every entry within the tolerance of the exact matrix (~1e-14), and within
// its own stated bound (plus 1e-15 for the exact one's rounding); rows to 1 within the tolerance;
// reciprocity exact to the division (each pair is computed once).
TEST(Adaptive, UnobstructedCubeMeetsTheToleranceAndItsBounds) {
    const Scene s = makeBuiltinScene("builtin:cube?n=6");
    const Matrix exact = exactMatrix(s);
    for (double t : {1e-3, 1e-4, 1e-6, 1e-8}) {
        const AdaptiveResult r = adaptive(s, t);
        EXPECT_LE(maxAbsDifference(r.f, exact), t) << "T=" << t;
        size_t over = 0;
        double worstRatio = 0.0;
        for (size_t k = 0; k < exact.values.size(); ++k) {
            const double e = std::abs(r.f.values[k] - exact.values[k]);
            over += e > r.bound.values[k] + 1e-15;
            if (e > 1e-15) worstRatio = std::max(worstRatio, e / r.bound.values[k]);
        }
        std::printf("T=%g worst error/bound %.3g\n", t, worstRatio);
        EXPECT_EQ(over, 0u) << "T=" << t << ": entries beyond their stated bound";
        for (size_t i = 0; i < s.patches.size(); ++i) {
            double sum = 0.0;
            for (size_t j = 0; j < s.patches.size(); ++j) {
                sum += r.f(i, j);
                const double ratio = r.f(i, j) * s.patches[i].area - r.f(j, i) * s.patches[j].area;
                ASSERT_LE(std::abs(ratio), 1e-16 * std::max(1.0, r.f(i, j)));
            }
            EXPECT_NEAR(sum, 1.0, t) << "row " << i << " T=" << t;
        }
        EXPECT_LE(r.stats.maxBound, t);
        EXPECT_GT(r.stats.rulePairs + r.stats.doubleRulePairs, 0u);  // the cheap rules, not the closed form everywhere
        EXPECT_GT(r.stats.doubleRulePairs, 0u) << "T=" << t;         // the kernel's double rule among them
    }
}

// The centroid rules' a-priori bounds (second-order Taylor with a third- or fourth-order remainder)
// hold on far pairs of every shape they apply to: parallelograms (fourth order), a triangle and a
// trapezoid (third order), tilted against each other, with the closed form as the truth (~1e-14).
TEST(Adaptive, CentroidRulesMeetTheirAprioriBounds) {
    SceneBuilder b("test:centroid-pairs");
    const int s = b.surface("s");
    auto add = [&](std::vector<Vec3> v) {
        std::vector<int> ids;
        for (const Vec3& x : v) ids.push_back(b.addVertex(x));
        b.addPatch(ids, s);
    };
    add({{0, 0, 0}, {1, 0, 0}, {1.3, 1, 0}, {0.3, 1, 0}});                  // parallelogram, up
    add({{0.5, 1.1, 6.5}, {0.9, 0.4, 6}, {0.2, 0.1, 6}});                    // triangle, tilted down
    add({{4.2, 0.2, 4}, {4.2, 1.0, 4}, {4, 1.5, 3}, {4, 0, 3}});            // trapezoid, facing -x
    add({{-3, 0.7, 2}, {-3, 0.7, 3}, {-3, 0, 3}, {-3, 0, 2}});               // rectangle, facing +x
    const Scene scene = b.build();
    const Matrix exact = exactMatrix(scene);
    for (double t : {1e-2, 1e-3, 1e-4}) {
        const AdaptiveResult r = adaptive(scene, t);
        EXPECT_GT(r.stats.centroidPairs, 0u) << "T=" << t << " pairs " << r.stats.pairs << " rule " << r.stats.rulePairs << " exact " << r.stats.exactPairs << " point " << r.stats.centroidPointPairs;
        for (size_t k = 0; k < exact.values.size(); ++k) {
            EXPECT_LE(std::abs(r.f.values[k] - exact.values[k]), r.bound.values[k] + 1e-15) << "T=" << t << " k=" << k;
            EXPECT_LE(r.bound.values[k], t);
        }
    }
}

// The stiff pairs: touching along an edge, 1e-6 gaps, aspect 1e3, grazing: against the closed form.
TEST(Adaptive, StiffPairsMeetTheTolerance) {
    for (const char* spec : {"builtin:perpendicular-squares", "builtin:perpendicular-squares?gap=1e-6",
                             "builtin:parallel-squares?d=1e-6", "builtin:parallel-squares?a=1000&b=1&d=1",
                             "builtin:perpendicular-squares?l=1000", "builtin:hinge?angle=179.999",
                             "builtin:hinge?angle=30", "builtin:parallel-squares?d=1000"}) {
        Scene s;
        try {
            s = makeBuiltinScene(spec);
        } catch (const std::exception& e) {
            ADD_FAILURE() << spec << ": " << e.what();
            continue;
        }
        const Matrix exact = exactMatrix(s);
        for (double t : {1e-4, 1e-8}) {
            const AdaptiveResult r = adaptive(s, t);
            EXPECT_LE(maxAbsDifference(r.f, exact), t) << spec << " T=" << t;
        }
    }
}

// Grazing creases: the contour sum cancels in double, and the exact method goes on to binary128; the
// tolerant variant adaptive uses keeps the double value where its rounding estimate is within the
// allowance, and that estimate must cover its actual difference from the binary128 value.
TEST(ExactWithin, GrazingCreaseKeepsDoubleWithinItsRoundingEstimate) {
    for (const char* spec : {"builtin:hinge?angle=179.9", "builtin:hinge?angle=179.9999",
                             "builtin:hinge?angle=179.9999999", "builtin:hinge?angle=120"}) {
        const Scene s = makeBuiltinScene(spec);
        const Patch& a = s.patches[0];
        const Patch& b = s.patches[1];
        const double exact = exactAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal);
        for (double allowance : {1e-6, 1e-12}) {
            double rounding = -1.0;
            const double g = exactAreaFormFactorWithin(a.vertices, a.normal, b.vertices, b.normal, allowance, rounding);
            EXPECT_GE(rounding, 0.0) << spec;
            EXPECT_LE(rounding, allowance) << spec;
            // The exact value is good to 1e-13 relative; the tolerant one to its stated rounding.
            EXPECT_LE(std::abs(g - exact), rounding + 1e-13 * exact) << spec << " allowance " << allowance;
            if (rounding == 0.0) {
                EXPECT_EQ(g, exact) << spec;  // no allowance used: the same evaluation
            }
            // Within 1e-4 degrees of flat, double cannot reach 1e-13 relative: the allowance decides.
            if (std::string(spec).find("179.9999") != std::string::npos && allowance == 1e-6) {
                EXPECT_GT(rounding, 0.0) << spec;
            }
        }
    }
}

// The rigorous Bernstein-ellipse bound (a test oracle, not the driver): above the actual error of the
// order-m rule of the point factor on separated parallel squares, for every ellipse tried.
TEST(GaussRuleBound, BoundsTheRuleError) {
    for (double d : {2.0, 4.0, 10.0}) {
        const Scene s = makeBuiltinScene("builtin:parallel-squares?d=" + std::to_string(d));
        const Patch& a = s.patches[0];
        const Patch& b = s.patches[1];
        const double exact = exactAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal);
        const double centres = length(a.centroid - b.centroid);
        const double gap = centres - a.radius - b.radius, span = centres + a.radius + b.radius;
        ASSERT_GT(gap, 0.0);
        for (int m = 1; m <= 4; ++m) {
            const double rule = contourAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal, m);
            for (double c : {2.3, 3.0, 4.0, 10.0}) {
                const double bound = gaussRuleBound(1.0, true, a.area, b.area, gap, span, m, c);
                EXPECT_LE(std::abs(rule - exact), bound) << "d=" << d << " m=" << m << " c=" << c;
            }
        }
    }
}

// Parallelogram pairs facing each other: o in z = 0 facing up (a rectangle, skewed, stretched 4:1), q
// above it facing down at each height, turned by each tilt (a rotation about x then y, small-angle style
// through the normalised frame); visit(pair) for those wholly in front of each other, with the closed
// form (good to 1e-13 relative) as the truth.
struct FacingPair {
    std::vector<Vec3> o, q;
    Vec3 no{0, 0, 1}, nq{0.0};
    double areaO = 0.0, areaQ = 0.0, distance = 0.0, exact = 0.0;
    double halfO[2] = {0.0, 0.0}, halfQ[2] = {0.0, 0.0};
    std::string label;
};

template <class Visit>
void forFacingParallelograms(std::initializer_list<double> heights, std::initializer_list<Vec3> tilts, Visit&& visit) {
    auto parallelogram = [](const Vec3& c, const Vec3& e1, const Vec3& e2) {
        return std::vector<Vec3>{c - e1 - e2, c + e1 - e2, c + e1 + e2, c - e1 + e2};
    };
    for (const Vec3& skew : {Vec3{0, 0.5, 0}, Vec3{0.3, 0.5, 0}, Vec3{0, 2.0, 0}}) {
        for (double h : heights) {
            for (const Vec3& tilt : tilts) {
                FacingPair p;
                p.o = parallelogram(Vec3{0.0}, Vec3{0.5, 0, 0}, skew);
                p.nq = normalize(Vec3{tilt.x, tilt.y, -1.0});
                const Vec3 u = normalize(cross(p.nq, Vec3{0, 1, 0}));
                const Vec3 v = cross(p.nq, u);
                const Vec3 qc{0.2 * h, -0.1 * h, h};
                p.q = parallelogram(qc, 0.4 * u, 0.3 * v + 0.1 * u);
                if (dot(cross(p.q[1] - p.q[0], p.q[2] - p.q[0]), p.nq) < 0.0) std::reverse(p.q.begin(), p.q.end());
                bool front = true;
                for (const Vec3& w : p.q) front = front && dot(p.no, w) > 0.0;
                for (const Vec3& w : p.o) front = front && dot(p.nq, w - qc) > 0.0;
                if (!front) continue;
                p.areaO = length(cross(p.o[1] - p.o[0], p.o[3] - p.o[0]));
                p.areaQ = length(cross(p.q[1] - p.q[0], p.q[3] - p.q[0]));
                p.distance = polygonDistance(p.o, p.no, p.q, p.nq);
                p.exact = exactAreaFormFactor(p.o, p.no, p.q, p.nq);
                p.halfO[0] = 0.5 * length(p.o[1] - p.o[0]);
                p.halfO[1] = 0.5 * length(p.o[3] - p.o[0]);
                p.halfQ[0] = 0.5 * length(p.q[1] - p.q[0]);
                p.halfQ[1] = 0.5 * length(p.q[3] - p.q[0]);
                p.label = "h=" + std::to_string(h) + " skew " + std::to_string(skew.y) + " tilt " +
                          std::to_string(tilt.x) + "," + std::to_string(tilt.y);
                visit(p);
            }
        }
    }
}

// The a-priori bound that picks the unobstructed pairs' single Gauss rule: above the actual error of
// the order-m rule at distances from a third of o's size to ten times it, tilted up to ~60 degrees
// (1e-3 of the bound is added as slack, far above the closed form's error).
TEST(GaussDerivativeBound, BoundsTheRuleError) {
    int compared = 0;
    forFacingParallelograms({0.35, 0.7, 1.5, 4.0, 10.0},
                            {Vec3{0, 0, 0}, Vec3{0.4, 0, 0}, Vec3{0.3, -0.6, 0}, Vec3{-1.2, 0.5, 0}},
                            [&](const FacingPair& p) {
                                for (int m = 1; m <= kMaxAdaptiveOrder; ++m) {
                                    const double rule = contourAreaFormFactor(p.o, p.no, p.q, p.nq, m);
                                    const double bound = gaussDerivativeBound(m, p.areaO, p.areaQ, p.halfO, p.distance);
                                    EXPECT_LE(std::abs(rule - p.exact), bound * (1.0 + 1e-3)) << p.label << " m=" << m;
                                    ++compared;
                                }
                            });
    EXPECT_GT(compared, 200);
    const double half[2] = {0.5, 0.5};
    EXPECT_EQ(gaussDerivativeBound(2, 1.0, 1.0, half, 0.0), std::numeric_limits<double>::infinity());
}

// The double Gauss rule of the point-to-point kernel (orders mo over o, mq over q) errs at most the sum
// of the two single rules' a-priori bounds: gaussDerivativeBound over o with q's area, and over q with
// o's (the inner rule's error at each of o's points, from the kernel's own derivative bound, times
// A_o). On the configurations above, every pair of orders up to 4.
TEST(GaussDerivativeBound, BoundsTheDoubleRuleError) {
    int compared = 0;
    double tightest = std::numeric_limits<double>::infinity();  // smallest bound / error at orders (1, 1)
    forFacingParallelograms(
        {0.7, 1.5, 4.0, 10.0}, {Vec3{0, 0, 0}, Vec3{0.4, 0, 0}, Vec3{0.3, -0.6, 0}}, [&](const FacingPair& p) {
            for (int mo = 1; mo <= 4; ++mo) {
                for (int mq = 1; mq <= 4; ++mq) {
                    const double rule = quadratureAreaFormFactor(p.o, p.no, mo, p.q, p.nq, mq);
                    const double bound = gaussDerivativeBound(mo, p.areaO, p.areaQ, p.halfO, p.distance) +
                                         gaussDerivativeBound(mq, p.areaQ, p.areaO, p.halfQ, p.distance);
                    EXPECT_LE(std::abs(rule - p.exact), bound * (1.0 + 1e-3))
                        << p.label << " mo=" << mo << " mq=" << mq;
                    if (mo == 1 && mq == 1) tightest = std::min(tightest, bound / std::abs(rule - p.exact));
                    ++compared;
                }
            }
        });
    EXPECT_GT(compared, 300);
    // Not vacuous: at one point each way the bound comes within a small factor of the error somewhere.
    EXPECT_LT(tightest, 4.0);
}

// The separating-axis distance the a-priori rules take for d never exceeds the polygons' distance
// (it must be a lower bound), and is exact for facing parallel squares and across a room's corner.
TEST(GaussDerivativeBound, SeparationIsALowerBoundOnTheDistance) {
    std::mt19937_64 random(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto polygonAt = [&](const Vec3& c) {
        const Vec3 e1{u(random), u(random), u(random)},
            e2 = cross(glm::normalize(e1), Vec3{u(random), u(random), u(random)});
        return std::vector<Vec3>{c - e1 - e2, c + e1 - e2, c + e1 + e2, c - e1 + e2};
    };
    auto normalOf = [](const std::vector<Vec3>& p) { return glm::normalize(cross(p[1] - p[0], p[2] - p[0])); };
    auto centreOf = [](const std::vector<Vec3>& p) { return 0.25 * (p[0] + p[1] + p[2] + p[3]); };
    int positive = 0;
    for (int k = 0; k < 300; ++k) {
        const std::vector<Vec3> a = polygonAt(Vec3{0.0}), b = polygonAt(Vec3{3.0 * u(random), 3.0 * u(random), 3.0});
        const double lower = adaptive_detail::separation(a, normalOf(a), centreOf(a), b, normalOf(b), centreOf(b));
        EXPECT_LE(lower, polygonDistance(a, normalOf(a), b, normalOf(b)) * (1.0 + 1e-12) + 1e-15) << k;
        positive += lower > 0.0;
    }
    EXPECT_GT(positive, 100);
    // Facing unit squares 2 apart; a floor square and a wall square across the corner, 0.25 apart.
    const std::vector<Vec3> floor = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<Vec3> ceiling = {{0, 0, 2}, {0, 1, 2}, {1, 1, 2}, {1, 0, 2}};
    EXPECT_DOUBLE_EQ(adaptive_detail::separation(floor, {0, 0, 1}, {0.5, 0.5, 0}, ceiling, {0, 0, -1}, {0.5, 0.5, 2}),
                     2.0);
    const std::vector<Vec3> wall = {{0, 0, 0.25}, {0, 1, 0.25}, {0, 1, 1.25}, {0, 0, 1.25}};
    EXPECT_NEAR(adaptive_detail::separation(floor, {0, 0, 1}, {0.5, 0.5, 0}, wall, {1, 0, 0}, {0, 0.5, 0.75}),
                polygonDistance(floor, {0, 0, 1}, wall, {1, 0, 0}), 1e-15);
}

TEST(Adaptive, ThreadCountDoesNotChangeABit) {
    const Scene s = roomWithBlock(3, 0.3);
    const AdaptiveResult one = adaptive(s, 1e-4, 1), two = adaptive(s, 1e-4, 2);
    EXPECT_EQ(one.f.values, two.f.values);
}

// F of every pair of `s` with the culler's candidate blockers, by a k×k midpoint rule of the exact
// visible point factor over patch i (pairs without candidates: the closed form).
Matrix shadowOracle(const Scene& s, int k) {
    const size_t n = s.patches.size();
    const OcclusionCuller culler(s);
    const Matrix unoccluded = exactMatrix(s);
    Matrix ref(n);
    std::vector<uint32_t> candidates;
    std::vector<const Patch*> blockers;
    std::vector<AreaSample> pts;
    for (size_t i = 0; i < n; ++i) {
        pts.clear();
        polygonMidpointSamples(s.patches[i].vertices, s.patches[i].normal, k, pts);
        for (size_t j = 0; j < n; ++j) {
            if (j == i) continue;
            culler.candidateBlockers(i, j, candidates);
            if (candidates.empty()) {
                ref(i, j) = unoccluded(i, j);
                continue;
            }
            blockers.clear();
            for (uint32_t c : candidates) blockers.push_back(&s.patches[c]);
            double g = 0;
            for (const AreaSample& a : pts)
                g += a.weight * visiblePointFactor(a.point, s.patches[i].normal, s.patches[j], blockers, 1e-12);
            ref(i, j) = g / s.patches[i].area;
        }
    }
    return ref;
}

// Obstructed: a room with a block against the exact visible point factor integrated by a 48×48
// midpoint rule over each row's patch (its own error ≤ ~3e-6 on this room, measured by its row sums),
// and the closed form where nothing can block. Entries within T, never above their unoccluded value,
// never negative.
TEST(Adaptive, RoomWithABlockAgainstTheShadowOracle) {
    const Scene s = roomWithBlock(3, 0.3);
    const size_t n = s.patches.size();
    const Matrix unoccluded = exactMatrix(s);
    const Matrix ref = shadowOracle(s, 48);
    for (double t : {1e-3, 1e-4}) {
        const AdaptiveResult r = adaptive(s, t);
        EXPECT_LE(maxAbsDifference(r.f, ref), t) << "T=" << t;
        EXPECT_GT(r.stats.obstructedPairs, 0u);
        for (size_t k = 0; k < r.f.values.size(); ++k) {
            ASSERT_GE(r.f.values[k], 0.0);
            // Capped by the pair's unoccluded value as computed, itself within T of the closed form.
            ASSERT_LE(r.f.values[k], unoccluded.values[k] + t);
        }
        // The room is closed: every row sums to 1 within T (the row repair recomputes the obstructed
        // pairs of rows off by more than T/2).
        for (size_t i = 0; i < n; ++i) {
            double sum = 0.0;
            for (size_t j = 0; j < n; ++j) sum += r.f(i, j);
            EXPECT_NEAR(sum, 1.0, t) << "row " << i << " T=" << t;
        }
    }
}

// View3D's test (ObstructedTest::Element): an obstructed pair stops once each element's estimate, not
// their sum, is within the target. On the room with a block (the oracle as above, its error ≤ ~3e-6)
// it takes fewer visible point factors than the sum, and every entry stays within its stated bound
// (the estimates' sum, which may now exceed T) plus the oracle's error. Measured: 12,006 visible point
// factors against 93,039 at T = 1e-3 (no row repair with the element test), 66,441 against 223,086 at
// 1e-4 (none beyond its bound), 149,665
// against 240,673 at 1e-6 (6.6e-7 beyond a bound of 6.4e-6, within the oracle's error).
TEST(Adaptive, ElementTestStopsSoonerWithinItsStatedBounds) {
    const Scene s = roomWithBlock(3, 0.3);
    const Matrix ref = shadowOracle(s, 48);
    // 1e-6: the event cuts, rules from order 2 (elements whose orders 1 and 2 agree keep those).
    for (double t : {1e-3, 1e-4, 1e-6}) {
        const AdaptiveResult sum = adaptive(s, t);
        AdaptiveOptions o;
        o.tolerance = t;
        o.keepBounds = true;
        o.obstructedTest = ObstructedTest::Element;
        const AdaptiveResult element = computeAdaptiveMatrix(s, o);
        EXPECT_LT(element.stats.shadowEvaluations, sum.stats.shadowEvaluations) << "T=" << t;
        double beyond = -1.0;
        for (size_t k = 0; k < ref.values.size(); ++k) {
            beyond = std::max(beyond, std::abs(element.f.values[k] - ref.values[k]) - element.bound.values[k]);
        }
        EXPECT_LE(beyond, 3e-6) << "T=" << t;
    }
}

// Blocks standing on the viewpoint patch (the Cornell box's, without bottoms): under them nothing is
// seen, and the footprint's edge is a jump that no rule point need find (a corner of the tall block
// reaches 0.017 into floor patch 3: F to the ceiling above was 1.8e-4 high). Two blocks together hide
// the right wall from the floor beyond them (no one convex shell proves it). Against a 64×64
// midpoint rule of the exact point oracle (its error ~1e-6 here: 64 against 256 differ by 1e-6).
TEST(Adaptive, BlocksStandingOnTheViewpointPatch) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=2&blocks=1");
    const double t = 1e-3;
    const AdaptiveResult r = adaptive(s, t);
    std::vector<const Patch*> blockers;
    for (size_t k = 20; k < s.patches.size(); ++k) blockers.push_back(&s.patches[k]);  // the blocks' faces
    ASSERT_EQ(blockers.size(), 10u);
    std::vector<AreaSample> pts;
    for (const auto& [i, j] : std::vector<std::pair<size_t, size_t>>{{3, 7}, {3, 18}, {1, 4}, {2, 16}, {2, 6}}) {
        pts.clear();
        polygonMidpointSamples(s.patches[i].vertices, s.patches[i].normal, 64, pts);
        double g = 0.0;
        for (const AreaSample& a : pts)
            g += a.weight * visiblePointFactor(a.point, s.patches[i].normal, s.patches[j], blockers, 1e-12);
        EXPECT_NEAR(r.f(i, j), g / s.patches[i].area, t) << i << " -> " << j;
    }
}

// Sparse output: three separate rooms (one with a block) see only themselves, so the nonzeros are the
// rooms' own pairs: at most 3·(6k² + 6)² of the (18k² + 6)² entries. The compressed rows hold exactly
// the dense result's nonzeros, bit for bit, columns increasing; the stats agree.
TEST(Adaptive, SparseOutputIsTheDenseResultsNonzeros) {
    SceneBuilder b("test:three-rooms");
    const int k = 3;
    for (int room = 0; room < 3; ++room) {
        const Vec3 at(3.0 * room, 0.0, 0.0);
        addBox(b, at, at + Vec3(1.0), k, BoxNormals::Inward, "room");
        if (room == 1) addBox(b, at + Vec3(0.35), at + Vec3(0.65), 1, BoxNormals::Outward, "block");
    }
    const Scene s = b.build();
    AdaptiveOptions o;
    o.tolerance = 1e-3;
    const AdaptiveResult dense = computeAdaptiveMatrix(s, o);
    o.sparse = true;
    const AdaptiveResult sparse = computeAdaptiveMatrix(s, o);
    EXPECT_EQ(sparse.f.n, 0u);
    ASSERT_EQ(sparse.sparse.n, s.patches.size());
    const size_t roomPatches = 6 * k * k;
    EXPECT_LE(sparse.sparse.nonzeros(), 2 * roomPatches * roomPatches + (roomPatches + 6) * (roomPatches + 6));
    size_t nonzeros = 0;
    for (double v : dense.f.values) nonzeros += v != 0.0;
    EXPECT_EQ(sparse.sparse.nonzeros(), nonzeros);
    for (size_t i = 0; i < s.patches.size(); ++i)
        for (size_t q = sparse.sparse.rowStart[i] + 1; q < sparse.sparse.rowStart[i + 1]; ++q)
            EXPECT_LT(sparse.sparse.column[q - 1], sparse.sparse.column[q]);
    const Matrix back = toDense(sparse.sparse);
    EXPECT_EQ(back.values, dense.f.values);
    std::vector<double> areas;
    for (const Patch& q : s.patches) areas.push_back(q.area);
    const MatrixStats a = matrixStats(dense.f, areas), c = matrixStats(sparse.sparse, areas);
    EXPECT_EQ(a.minRowSum, c.minRowSum);
    EXPECT_EQ(a.maxRowSum, c.maxRowSum);
    EXPECT_EQ(a.nonzeros, c.nonzeros);
    EXPECT_EQ(a.minEntry, c.minEntry);
    EXPECT_EQ(a.reciprocityError, c.reciprocityError);
    EXPECT_EQ(sparse.stats.maxBound, dense.stats.maxBound);
}

// The shelf of builtin:furnished-room?n=8 hanging on wall_x1, with the wall patch below it (67) and a
// ceiling patch (338): the shelf's side face y0 meets the wall patch along part of its edge (no shared
// vertex: the point factor is log-singular on the contact, where Gauss rules agreed to 4e-6 and were
// 3.2e-4 off), and seen from the wall patch the shelf hides the ceiling patch within 0.06 m of its
// side (F_vis falls from 2.4e-3 to 0 there: the two rules agreed to 1e-6 and were 2.4e-4 off). Both
// within T at 1e-3 and 1e-4: the touching pair against the closed form, the shadowed one against a
// 256×256 midpoint oracle (at 128×128 it moves by 2e-8).
TEST(Adaptive, ShelfOnAWall) {
    const Scene room = makeBuiltinScene("builtin:furnished-room?n=8");
    Scene s = room;
    s.patches.clear();
    for (size_t k : {67, 338, 401, 402, 403, 404, 405}) s.patches.push_back(room.patches[k]);
    ASSERT_EQ(s.patches[3].normal.y, -1.0);  // the shelf's side face y0, on the wall patch's edge
    const double touching = exactAreaFormFactor(s.patches[0].vertices, s.patches[0].normal, s.patches[3].vertices,
                                                s.patches[3].normal) / s.patches[0].area;
    std::vector<const Patch*> shelf;
    for (size_t k = 2; k < s.patches.size(); ++k) shelf.push_back(&s.patches[k]);
    std::vector<AreaSample> pts;
    polygonMidpointSamples(s.patches[0].vertices, s.patches[0].normal, 256, pts);
    double g = 0.0;
    for (const AreaSample& a : pts) g += a.weight * visiblePointFactor(a.point, s.patches[0].normal, s.patches[1], shelf, 1e-12);
    const double shadowed = g / s.patches[0].area;
    for (double t : {1e-3, 1e-4}) {
        const AdaptiveResult r = adaptive(s, t);
        EXPECT_NEAR(r.f(0, 3), touching, t) << "T=" << t;
        EXPECT_NEAR(r.f(0, 1), shadowed, t) << "T=" << t;
    }
}

// Wall patch 25 of builtin:furnished-room?n=8 and floor patch 276 beside the table's foot, with all the
// furniture as blockers: F_vis over the wall patch kinks where a blocker's vertex lines up with
// another's edge (a table's corner on the floor behind the cabinet's edge), on no critical plane of
// one blocker and q. Without cuts along those planes the element test's rules agreed to 1e-10 there
// and the entry was 2.5e-6 off at T = 1e-8 (the room's wall row 3.5e-6 above 1). Within 2T of the sum
// test at 1e-11 (2T: the element test bounds each element, not their sum), which in turn agrees with
// a 256×256 midpoint oracle within 1e-7 (they differ by 3e-9: the oracle's h² error on the kinks).
TEST(Adaptive, ShadowsOfTwoBlockersCrossing) {
    const Scene room = makeBuiltinScene("builtin:furnished-room?n=8");
    Scene s = room;
    s.patches.clear();
    for (size_t k : {25, 276}) s.patches.push_back(room.patches[k]);
    ASSERT_EQ(s.patches[0].normal.x, 1.0);  // wall_x0
    ASSERT_EQ(s.patches[1].normal.z, 1.0);  // floor
    for (size_t k = 384; k < room.patches.size(); ++k) {
        s.patches.push_back(room.patches[k]);
        s.patches.back().obstruction = true;
    }
    AdaptiveOptions element;
    element.tolerance = 1e-8;
    element.obstructedTest = ObstructedTest::Element;
    const double f = computeAdaptiveMatrix(s, element).f(0, 1);
    AdaptiveOptions sum;
    sum.tolerance = 1e-11;
    sum.obstructedTest = ObstructedTest::Sum;
    const double reference = computeAdaptiveMatrix(s, sum).f(0, 1);
    EXPECT_NEAR(f, reference, 2e-8);
    std::vector<const Patch*> blockers;
    for (size_t k = 2; k < s.patches.size(); ++k) blockers.push_back(&s.patches[k]);
    std::vector<AreaSample> pts;
    polygonMidpointSamples(s.patches[0].vertices, s.patches[0].normal, 256, pts);
    double g = 0.0;
    for (const AreaSample& a : pts)
        g += a.weight * visiblePointFactor(a.point, s.patches[0].normal, s.patches[1], blockers, 1e-12);
    EXPECT_NEAR(reference, g / s.patches[0].area, 1e-7);
}

}  // namespace
}  // namespace ff
