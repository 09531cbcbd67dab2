// auto's error model and plan (auto/error_model.h) and what computeAuto delivers: the promises the
// model makes are checked against exact matrices on scenes its tables were not fitted on.
#include "auto/error_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "analytic/pair_matrix.h"
#include "analytic/polygon_polygon.h"
#include "core/builtin_scenes.h"
#include "core/error.h"
#include "core/occlusion_culler.h"
#include "auto/auto_method.h"

namespace ff {
namespace {

double maxDifference(const Matrix& a, const Matrix& b) {
    double d = 0.0;
    for (size_t k = 0; k < a.values.size(); ++k) d = std::max(d, std::abs(a.values[k] - b.values[k]));
    return d;
}

// Scenes the contour tables were not measured on (the calibration used unit squares alone, two at a
// time): a finer cube, a finer room, hinges at angles between the tabulated ones, 2:1 rectangles
// (which the shape guard must leave to exact: the tables underestimate them 2.5 to 5 times).
const char* const kUnseen[] = {"builtin:cube?n=3", "builtin:cornell?n=2", "builtin:hinge?angle=100",
                               "builtin:hinge?angle=45", "builtin:parallel-squares?d=0.3&b=0.5"};

TEST(ErrorModel, ContourPredictionsCoverTheActualErrors) {
    for (const char* spec : kUnseen) {
        const Scene s = makeBuiltinScene(spec);
        const SceneFeatures f = sceneFeatures(s);
        const Matrix exact = computePairMatrix(s, PairOptions{});
        for (size_t q = 0; q < kContourOrders.size(); ++q) {
            const auto& p = s.patches;
            for (const PairFeature& pf : f.pairs) {
                const double predicted = pf.contourError[q];
                if (!std::isfinite(predicted)) continue;
                const double ij = contourAreaFormFactor(p[pf.i].vertices, p[pf.i].normal, p[pf.j].vertices,
                                                        p[pf.j].normal, kContourOrders[q]) /
                                  p[pf.i].area;
                const double ji = contourAreaFormFactor(p[pf.j].vertices, p[pf.j].normal, p[pf.i].vertices,
                                                        p[pf.i].normal, kContourOrders[q]) /
                                  p[pf.j].area;
                // The prediction is an upper bound by construction (max over a measured envelope); a
                // rounding margin of 1e-15 for the pairs predicted at the level of rounding.
                EXPECT_LE(std::abs(ij - exact(pf.i, pf.j)), predicted + 1e-15)
                    << spec << " pair " << pf.i << "," << pf.j << " order " << kContourOrders[q];
                EXPECT_LE(std::abs(ji - exact(pf.j, pf.i)), predicted + 1e-15)
                    << spec << " pair " << pf.j << "," << pf.i << " order " << kContourOrders[q];
            }
        }
    }
}

// Right-angled pairs offset sideways (not the aligned configuration of the calibration): every pair of
// cube?n=8 at orders 1 and 2, where such pairs once exceeded their prediction (1.07e-4 against 5.5e-5).
TEST(ErrorModel, ContourPredictionsCoverSidewaysPairs) {
    const Scene s = makeBuiltinScene("builtin:cube?n=8");
    const SceneFeatures f = sceneFeatures(s);
    const Matrix exact = computePairMatrix(s, PairOptions{});
    const auto& p = s.patches;
    for (size_t q = 0; q < 2; ++q) {
        double worst = 0.0;
        for (const PairFeature& pf : f.pairs) {
            const double predicted = pf.contourError[q];
            if (!std::isfinite(predicted)) continue;
            const double ij = contourAreaFormFactor(p[pf.i].vertices, p[pf.i].normal, p[pf.j].vertices,
                                                    p[pf.j].normal, kContourOrders[q]) / p[pf.i].area;
            worst = std::max(worst, std::abs(ij - exact(pf.i, pf.j)) / predicted);
        }
        EXPECT_LE(worst, 1.0) << "order " << kContourOrders[q] << ": worst error / prediction";
    }
}

TEST(ErrorModel, NonSquarePatchesAreLeftToExact) {
    const SceneFeatures f = sceneFeatures(makeBuiltinScene("builtin:parallel-squares?d=0.3&b=0.5"));
    ASSERT_EQ(f.pairs.size(), 1u);
    for (float e : f.pairs[0].contourError) EXPECT_TRUE(std::isinf(e));
}

TEST(ErrorModel, AutoMeetsTheToleranceWhereNothingCanOcclude) {
    for (const char* spec : kUnseen) {
        const Scene s = makeBuiltinScene(spec);
        const Matrix exact = computePairMatrix(s, PairOptions{});
        for (double t : {1e-2, 1e-3, 1e-4}) {
            AutoOptions o;
            o.tolerance = t;
            const AutoResult r = computeAuto(s, o);
            EXPECT_TRUE(r.plan.meetsTolerance) << spec;
            EXPECT_TRUE(r.plan.occluded.method.empty()) << spec;
            EXPECT_LE(maxDifference(r.f, exact), t) << spec << " T=" << t << ": " << r.plan.reason;
            EXPECT_LE(r.plan.predictedError, t) << spec;
        }
    }
}

TEST(ErrorModel, FeaturesFlagWhatTheCullerFlags) {
    const Scene s = makeBuiltinScene("builtin:cornell?n=2&blocks=1");
    const SceneFeatures f = sceneFeatures(s);
    const OcclusionCuller culler(s);
    size_t flagged = 0;
    for (const PairFeature& p : f.pairs) {
        EXPECT_EQ(p.flagged, culler.mayBeOccluded(p.i, p.j)) << p.i << "," << p.j;
        flagged += p.flagged;
    }
    EXPECT_EQ(flagged, f.flaggedPairs);
    EXPECT_GT(f.flaggedPairs, 0u);
    EXPECT_TRUE(f.mayOcclude);
    // gauss:2 receivers of the flagged rows: 4 per quad (every patch of the room is a quad).
    EXPECT_EQ(f.flaggedReceivers(2), 4 * f.flaggedRows);
    const SceneFeatures convex = sceneFeatures(makeBuiltinScene("builtin:cube?n=2"));
    EXPECT_EQ(convex.flaggedPairs, 0u);
    EXPECT_FALSE(convex.mayOcclude);
}

// Where nothing can occlude, the features without contour classes count the same pairs as the full
// ones and plan adaptive from the count alone; a tolerance adaptive cannot be predicted to meet (below
// its measured range) sends the plan back for the classes, and the full plan then has per-pair orders.
TEST(ErrorModel, CountedFeaturesPlanAdaptiveOrAskForTheClasses) {
    const Scene s = makeBuiltinScene("builtin:cube?n=3");
    const SceneFeatures full = sceneFeatures(s);
    const SceneFeatures counted = sceneFeatures(s, false);
    EXPECT_TRUE(full.contourClasses);
    EXPECT_FALSE(counted.contourClasses);
    EXPECT_TRUE(counted.pairs.empty());
    EXPECT_EQ(counted.exchangingPairs, full.pairs.size());
    EXPECT_EQ(counted.exchangingPairs, full.exchangingPairs);
    EXPECT_EQ(counted.nearPairs, full.nearPairs);
    // 6 faces of 9 patches: only patches of different faces exchange (same-face pairs are coplanar).
    EXPECT_EQ(counted.exchangingPairs, size_t(54 * 45 / 2));
    const AutoLayers none;
    const AutoPlan quick = planAuto(counted, 1e-3, none);
    EXPECT_FALSE(quick.needsContourClasses);
    EXPECT_EQ(quick.unoccluded.method, "adaptive");
    EXPECT_TRUE(quick.meetsTolerance);
    EXPECT_LE(quick.predictedError, 1e-3);
    const AutoPlan tight = planAuto(counted, 1e-13, none);
    EXPECT_TRUE(tight.needsContourClasses);
    const AutoPlan planned = planAuto(full, 1e-13, none);
    EXPECT_FALSE(planned.needsContourClasses);
    EXPECT_EQ(planned.pairOrder.size(), full.pairs.size());
    EXPECT_NE(planned.unoccluded.method, "adaptive");
    // A scene where something can occlude always gets the classes.
    const SceneFeatures blocks = sceneFeatures(makeBuiltinScene("builtin:cornell?n=2&blocks=1"), false);
    EXPECT_TRUE(blocks.contourClasses);
    EXPECT_EQ(blocks.exchangingPairs, blocks.pairs.size());
}

// The chosen candidate is the cheapest of those that are available and predicted to meet the
// tolerance; the layers a build lacks leave their candidates unavailable, with the layer's note, and
// adaptive (no layer) is always there, so the flagged pairs always get a visibility method.
void expectCheapestAvailable(const AutoPlan& plan, const char* what) {
    ASSERT_FALSE(plan.occluded.method.empty()) << what;
    for (const AutoCandidate& c : plan.candidates) {
        EXPECT_GT(c.predictedSeconds, 0.0) << what << " " << c.method;
        if (c.method == plan.occluded.method) {
            EXPECT_TRUE(c.available) << what << " " << c.method;
        }
        if (c.available && c.meetsTolerance && plan.occluded.meetsTolerance) {
            EXPECT_LE(plan.occluded.predictedSeconds, c.predictedSeconds) << what << " " << c.method;
        }
    }
}

TEST(ErrorModel, CandidatesFollowTheLayers) {
    const SceneFeatures f = sceneFeatures(makeBuiltinScene("builtin:cornell?n=2&blocks=1"));
    AutoLayers none;
    none.glNote = "test: no GL";
    none.raysNote = "test: no rays";
    none.note = "test: no layers";
    const AutoPlan blind = planAuto(f, 1e-2, none);
    EXPECT_EQ(blind.occluded.method, "adaptive") << blind.reason;
    EXPECT_TRUE(blind.meetsTolerance) << blind.reason;
    for (const AutoCandidate& c : blind.candidates) {
        if (c.method == "adaptive") continue;
        EXPECT_FALSE(c.available) << c.method;
        const bool rayCast = c.method == "montecarlo" || c.method == "contour+visibility";
        EXPECT_EQ(c.basis, rayCast ? "test: no rays" : "test: no GL") << c.method;
    }
    expectCheapestAvailable(blind, "none");

    AutoLayers rays;
    rays.rays = true;
    const AutoPlan r = planAuto(f, 1e-2, rays);
    EXPECT_NE(r.occluded.method, "hemicube");
    EXPECT_NE(r.occluded.method, "plane");
    expectCheapestAvailable(r, "rays");
    AutoLayers gl;
    gl.gl = true;
    const AutoPlan g = planAuto(f, 1e-2, gl);
    EXPECT_NE(g.occluded.method, "montecarlo");
    EXPECT_NE(g.occluded.method, "contour+visibility");
    expectCheapestAvailable(g, "gl");

    AutoLayers all;
    all.gl = all.rays = true;
    const AutoPlan a = planAuto(f, 1e-2, all);
    ASSERT_EQ(a.candidates.size(), 5u);
    expectCheapestAvailable(a, "all");
    EXPECT_TRUE(a.meetsTolerance) << a.reason;
}

TEST(ErrorModel, OnlyGaussReceiversAreModelled) {
    const SceneFeatures f = sceneFeatures(makeBuiltinScene("builtin:cornell?n=2&blocks=1"));
    AutoLayers gl;
    gl.gl = true;
    const std::vector<AutoCandidate> c = occludedCandidates(f, 1e-2, gl, "centroid");
    for (const AutoCandidate& x : c) {
        if (x.method == "adaptive") continue;  // no receivers
        EXPECT_FALSE(x.available) << x.method;
        if (x.method == "hemicube") {
            EXPECT_NE(x.basis.find("not modelled"), std::string::npos) << x.basis;
        }
    }
}

// A blocker configuration the study does not run (h = 0.25), against its closed form (the floor sees
// the target less the blocker: tests/study/occluded_reference_test) and exact on the pairs nothing
// blocks. At 1e-4 no visibility table but adaptive's reaches T (the point methods' gauss:8 floor and
// contour+visibility at K = 32 stop near 1e-3), so adaptive must be the choice, and at 1e-3 it must be
// wherever it is the only candidate predicted to; either way the matrix meets T, and adaptive runs
// once, at the plan's tolerance.
TEST(ErrorModel, AutoTakesAdaptiveWhereOnlyItMeetsTheTolerance) {
    const Scene s = makeBuiltinScene("builtin:blocker?h=0.25&z=1.5");
    const auto& p = s.patches;
    Matrix oracle = computePairMatrix(s, PairOptions{});
    const double visible = exactAreaFormFactor(p[2].vertices, p[2].normal, p[0].vertices, p[0].normal) -
                           exactAreaFormFactor(p[2].vertices, p[2].normal, p[1].vertices, p[1].normal);
    oracle(2, 0) = visible / p[2].area;
    oracle(0, 2) = visible / p[0].area;
    for (double t : {1e-3, 1e-4}) {
        AutoOptions o;
        o.tolerance = t;
        const AutoResult r = computeAuto(s, o);
        size_t othersMeeting = 0;
        for (const AutoCandidate& c : r.plan.candidates)
            othersMeeting += c.method != "adaptive" && c.available && c.meetsTolerance;
        if (t == 1e-4) {
            EXPECT_EQ(othersMeeting, 0u) << r.plan.reason;
        }
        if (othersMeeting == 0) {
            EXPECT_EQ(r.plan.occluded.method, "adaptive") << r.plan.reason;
        }
        EXPECT_TRUE(r.plan.meetsTolerance) << r.plan.reason;
        EXPECT_LE(maxDifference(r.f, oracle), t) << "T=" << t << ": " << r.plan.reason;
        if (r.plan.occluded.method == "adaptive") {
            const auto& runs = r.ran["adaptive_runs"];
            ASSERT_FALSE(runs.empty()) << r.ran.dump();
            // One run, at the plan's tolerance: at most a decade above T (where the study's measured
            // error at that tolerance, twice over, is within T: error_model.cpp's kAdaptiveMaxLoosening,
            // kAdaptiveSafety).
            const AutoCandidate& a = r.plan.occluded;
            EXPECT_LE(a.adaptiveTolerance, 10.0 * t);
            ASSERT_EQ(runs.size(), 1u) << r.ran.dump();
            EXPECT_EQ(runs[0]["tolerance"].get<double>(), a.adaptiveTolerance);
        }
    }
}

TEST(ErrorModel, BadToleranceIsAnInputError) {
    const Scene s = makeBuiltinScene("builtin:cube");
    for (double t : {0.0, -1e-3, double(INFINITY), double(NAN)}) {
        AutoOptions o;
        o.tolerance = t;
        try {
            computeAuto(s, o);
            FAIL() << t << " accepted";
        } catch (const InputError& e) {
            // Named by its meaning; the CLI adds the flag (tests/cli).
            EXPECT_EQ(e.parameter(), "tolerance") << e.what();
            EXPECT_NE(e.message().find("expected a positive number"), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace ff
