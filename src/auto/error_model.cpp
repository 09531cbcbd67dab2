// The error and cost model of `auto`: see error_model.h. This file costs the candidates and makes the
// plan from the scene's features (scene_features.cpp). The measured tables are in
// auto/error_model_fit.h, written by scripts/fit_error_model.py (which also says how to refit them).
#include "auto/error_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "auto/error_model_fit.h"

namespace ff {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kExactError = 1e-13;

// --- costs ----------------------------------------------------------------------------------------

// Table lookup for the point methods: the entry of the largest tabulated parameter ≤ p, or infinity.
template <size_t N>
double atOrBelow(const int (&params)[N], const double (&values)[N], int p) {
    double v = kInf;
    for (size_t k = 0; k < N; ++k)
        if (params[k] <= p) v = values[k];
    return v;
}

// exact on a grazing pair (PairFeature::grazing: re-evaluated in long double and binary128): measured
// 7-11 ms for one pair of unit squares at 179.9° and 179.94°, 0.3-0.4 ms up to 179.5° (hinge, one
// thread; the stiff suite's grazing hinges).
constexpr double kExactGrazingPairSeconds = 1e-2;

double exactPairSeconds(const PairFeature& p) {
    if (p.grazing) return kExactGrazingPairSeconds;
    return p.near ? fit::kExactNearPairSeconds : fit::kExactFarPairSeconds;
}

double contourPairSeconds(int q) {
    return 2.0 * double(q) * double(q) * fit::kContourPointSeconds;
}

std::string format(const char* f, double a) {
    char text[64];
    std::snprintf(text, sizeof text, f, a);
    return text;
}

// --- adaptive (fit::kAdaptive*, by run tolerance, coarsest first) --------------------------------

constexpr size_t kAdaptiveRows = std::size(fit::kAdaptiveTolerances);
// A run tolerance is predicted to meet T where its measured error times kAdaptiveSafety is within T:
// the suite's scenes are few, and a new scene's worst pair may sit closer to its bound than theirs.
constexpr double kAdaptiveSafety = 2.0;
// Run tolerances looked at: up to this many times T (the error measured there must still meet T).
constexpr double kAdaptiveMaxLoosening = 10.0;

// Its predicted max error run at t: what the study measured at t (max over the suite's scenes of the
// error plus the reference's stated error), not its stated bound t, which the suite's errors stay far
// under (kAdaptiveErrorOverBound). Between two measured tolerances the larger of their errors, since
// the error need not fall with t; coarser than the table, t times the coarsest row's ratio; finer, not
// modelled. `occluded`: the scene has flagged pairs, which the shadow clipping computes; else adaptive
// runs its unobstructed rules alone, measured apart (kAdaptiveOpenError).
double adaptiveError(double t, bool occluded) {
    const auto& ts = fit::kAdaptiveTolerances;
    double e[kAdaptiveRows];
    for (size_t k = 0; k < kAdaptiveRows; ++k)
        e[k] = occluded ? std::max(fit::kAdaptiveError[k], fit::kAdaptiveOpenError[k]) : fit::kAdaptiveOpenError[k];
    if (t > ts[0]) return t * e[0] / ts[0];
    for (size_t k = 0; k < kAdaptiveRows; ++k) {
        if (t == ts[k]) return e[k];
        if (k + 1 < kAdaptiveRows && t > ts[k + 1]) return std::max(e[k], e[k + 1]);
    }
    return kInf;
}

// Its predicted seconds at t: a + b·pairs + c·flagged pairs, each coefficient interpolated log-log in
// t between the measured tolerances (the end rows outside them).
double adaptiveSeconds(const SceneFeatures& f, double t) {
    const auto& ts = fit::kAdaptiveTolerances;
    size_t k = 0;
    double w = 0.0;
    if (t <= ts[kAdaptiveRows - 1]) {
        k = kAdaptiveRows - 1;
    } else if (t < ts[0]) {
        while (t < ts[k + 1]) ++k;
        w = std::log(t / ts[k]) / std::log(ts[k + 1] / ts[k]);
    }
    const auto at = [&](const double(&c)[kAdaptiveRows]) {
        if (w == 0.0) return c[k];
        if (!(c[k] > 0.0) || !(c[k + 1] > 0.0)) return (1.0 - w) * c[k] + w * c[k + 1];
        return std::exp((1.0 - w) * std::log(c[k]) + w * std::log(c[k + 1]));
    };
    return at(fit::kAdaptiveSetupSeconds) + double(f.exchangingPairs) * at(fit::kAdaptivePairSeconds) +
           double(f.flaggedPairs) * at(fit::kAdaptiveObstructedPairSeconds);
}

bool computesWholeMatrix(const std::string& method) {
    return method == "contour+visibility" || method == "adaptive";
}

// The best of a candidate's runs: the cheapest one predicted to meet the tolerance, else the most
// accurate (the cheaper of equals). offer() says whether the run became the best.
struct BestRun {
    double tolerance;
    bool meets = false;
    double error = kInf, seconds = kInf;
    bool offer(double e, double t) {
        const bool m = e <= tolerance;
        const bool better = m ? (!meets || t < seconds) : (!meets && (e < error || (e == error && t < seconds)));
        if (!better) return false;
        meets |= m;
        error = e;
        seconds = t;
        return true;
    }
    void into(AutoCandidate& c) const {
        c.predictedError = error;
        c.predictedSeconds = seconds;
        c.meetsTolerance = meets;
    }
};

}  // namespace

std::vector<AutoCandidate> occludedCandidates(const SceneFeatures& features, double tolerance, const AutoLayers& layers,
                                              const std::string& receiverRule) {
    std::vector<AutoCandidate> out;
    // Receiver orders the point methods may use: the model's, or the user's (only gauss:K modelled).
    std::vector<int> orders(std::begin(fit::kRuleOrders), std::end(fit::kRuleOrders));
    std::string ruleNote;
    if (!receiverRule.empty()) {
        orders.clear();
        if (receiverRule.rfind("gauss:", 0) == 0) {
            const int k = std::atoi(receiverRule.c_str() + 6);
            if (atOrBelow(fit::kRuleOrders, fit::kRuleOccludedError, k) < kInf) orders.push_back(k);
        }
        if (orders.empty()) ruleNote = "receivers " + receiverRule + " are not modelled (gauss:2, 4 and 8 are)";
    }
    const auto ruleError = [&](int k) { return atOrBelow(fit::kRuleOrders, fit::kRuleOccludedError, k); };

    // The point methods: the cheapest (N or rays, K) predicted to meet the tolerance, else the most
    // accurate.
    struct PointMethod {
        const char* name;
        bool available;
        std::vector<int> params;
        std::function<double(int)> excess;
        std::function<double(int)> perReceiver;
        double setup;
        const char* basis;
    };
    std::vector<int> resolutions(std::begin(fit::kResolutions), std::end(fit::kResolutions));
    resolutions.push_back(1024);
    std::vector<int> rays(std::begin(fit::kRays), std::end(fit::kRays));
    rays.push_back(1000000);
    const size_t lastN = std::size(fit::kResolutions) - 1, lastR = std::size(fit::kRays) - 1;
    std::vector<PointMethod> methods = {
        {"hemicube", layers.gl, resolutions,
         [&](int n) {
             // 1024 beyond the sweep: the 1/N law from 512
             return n > fit::kResolutions[lastN] ? fit::kHemicubeExcess[lastN] * fit::kResolutions[lastN] / n
                                                 : atOrBelow(fit::kResolutions, fit::kHemicubeExcess, n);
         },
         [&](int n) { return fit::kHemicubeReceiver[0] + fit::kHemicubeReceiver[1] * double(n) * double(n); },
         fit::kGlSetupSeconds, "gauss:K floor where patches may hide others + hemicube excess at N (study)"},
        {"plane", layers.gl, std::vector<int>(std::begin(fit::kResolutions), std::end(fit::kResolutions)),
         [&](int n) { return atOrBelow(fit::kResolutions, fit::kPlaneExcess, n); },
         [&](int n) { return fit::kPlaneReceiver[0] + fit::kPlaneReceiver[1] * double(n) * double(n); },
         fit::kGlSetupSeconds, "gauss:K floor + single-plane (a=10) excess at N (study)"},
        {"montecarlo", layers.rays, rays,
         [&](int r) {
             // 1e6 beyond the sweep: jittered N^-3/4 from 1e5
             return r > fit::kRays[lastR]
                        ? fit::kMonteCarloExcess[lastR] * std::pow(double(fit::kRays[lastR]) / r, 0.75)
                        : atOrBelow(fit::kRays, fit::kMonteCarloExcess, r);
         },
         [&](int r) { return fit::kMonteCarloReceiver[0] + fit::kMonteCarloReceiver[1] * double(r); },
         fit::kRaySetupSeconds, "gauss:K floor + jittered Monte Carlo excess at rays (study, RMS of 5 seeds)"},
    };
    for (const PointMethod& m : methods) {
        AutoCandidate best;
        best.method = m.name;
        best.available = m.available && !orders.empty();
        best.basis = m.basis;
        if (!m.available) {
            const std::string& why = std::string(m.name) == "montecarlo" ? layers.raysNote : layers.glNote;
            best.basis = why.empty() ? "layer not available" : why;
        }
        if (orders.empty()) best.basis = ruleNote;
        BestRun run{tolerance};
        for (int k : orders) {
            for (int param : m.params) {
                const double e = ruleError(k) + m.excess(param);
                const double t = m.setup + double(features.flaggedReceivers(k)) * m.perReceiver(param);
                if (!run.offer(e, t)) continue;
                best.receiverOrder = k;
                if (std::string(m.name) == "montecarlo") {
                    best.rays = param;
                    best.resolution = 0;
                } else {
                    best.resolution = param;
                    best.rays = 0;
                }
            }
        }
        run.into(best);
        if (best.receiverOrder > 0) {
            best.parameters =
                best.rays > 0 ? "rays=" + std::to_string(best.rays) : "N=" + std::to_string(best.resolution);
            best.parameters += ", receivers gauss:" + std::to_string(best.receiverOrder);
            if (std::string(m.name) == "plane") best.parameters += ", extent 10";
        }
        out.push_back(best);
    }

    // contour+visibility: exact on every pair (the cleared ones bit for bit) and K⁴ rays per flagged pair.
    {
        AutoCandidate c;
        c.method = "contour+visibility";
        c.available = layers.rays;
        c.basis = layers.rays ? "measured max error at K on the occluded scenes (study)"
                              : (layers.raysNote.empty() ? "layer not available" : layers.raysNote);
        double exactSeconds = 0.0;
        for (const PairFeature& p : features.pairs) exactSeconds += exactPairSeconds(p);
        BestRun run{tolerance};
        for (size_t k = 0; k < std::size(fit::kVisibilitySamples); ++k) {
            const double kk = fit::kVisibilitySamples[k];
            const double e = fit::kContourVisibilityError[k];
            const double t = fit::kRaySetupSeconds + exactSeconds +
                             double(features.flaggedPairs) * kk * kk * kk * kk * fit::kVisibilityRaySeconds;
            if (run.offer(e, t)) c.visibilitySamples = fit::kVisibilitySamples[k];
        }
        run.into(c);
        c.parameters = "K=" + std::to_string(c.visibilitySamples);
        out.push_back(c);
    }
    out.push_back(adaptiveCandidate(features, tolerance));
    std::stable_sort(out.begin(), out.end(), [](const AutoCandidate& a, const AutoCandidate& b) {
        if (a.available != b.available) return a.available;
        if (a.meetsTolerance != b.meetsTolerance) return a.meetsTolerance;
        if (a.meetsTolerance) return a.predictedSeconds < b.predictedSeconds;
        return a.predictedError < b.predictedError;
    });
    return out;
}

AutoCandidate adaptiveCandidate(const SceneFeatures& features, double tolerance) {
    AutoCandidate c;
    c.method = "adaptive";
    c.basis = std::string("the max error measured at the run tolerance (study: scenes ") +
              (features.flaggedPairs > 0 ? "where patches may hide others" : "nothing can occlude") +
              "), " + format("%g", kAdaptiveSafety) + "x of it within T; the run's own bound is stated for its " +
              "tolerance, which may be up to " + format("%g", kAdaptiveMaxLoosening) +
              "x T (the suite's max error reached " + format("%.3g", fit::kAdaptiveErrorOverBound) +
              "x its max bound)";
    // Run tolerances: T itself (within adaptive's range) and every measured one up to a decade above it
    // (its measured error, kAdaptiveSafety times, must still be within T).
    std::vector<double> runs{std::clamp(tolerance, 1e-13, 0.1)};
    for (double t : fit::kAdaptiveTolerances)
        if (t != runs.front() && t <= kAdaptiveMaxLoosening * tolerance) runs.push_back(t);
    BestRun run{tolerance / kAdaptiveSafety};
    for (double t : runs) {
        if (!run.offer(adaptiveError(t, features.flaggedPairs > 0), adaptiveSeconds(features, t))) continue;
        c.adaptiveTolerance = t;
    }
    run.into(c);
    c.parameters = format("tolerance %.3g", c.adaptiveTolerance);
    return c;
}

std::string AutoPlan::wholeMatrix() const {
    if (computesWholeMatrix(occluded.method)) return occluded.method;
    return unoccluded.method == "adaptive" ? "adaptive" : "";
}

const AutoCandidate* AutoPlan::adaptive() const {
    if (occluded.method == "adaptive") return &occluded;
    return unoccluded.method == "adaptive" ? &unoccluded : nullptr;
}

AutoPlan planAuto(const SceneFeatures& features, double tolerance, const AutoLayers& layers,
                  const std::string& receiverRule) {
    AutoPlan plan;
    plan.tolerance = tolerance;
    plan.pairOrder.assign(features.pairs.size(), 0);
    if (!features.contourClasses) {
        // Nothing can occlude and the per-pair classes were left out: adaptive on every pair, which
        // picks each pair's rule (centroid, Gauss, closed form) by its own bound, where it is predicted
        // to meet T; else the caller plans again with the classes.
        const AutoCandidate whole = adaptiveCandidate(features, tolerance);
        if (!whole.meetsTolerance) {
            plan.needsContourClasses = true;
            return plan;
        }
        plan.unoccluded = whole;
        plan.unoccluded.parameters = whole.parameters + ", " + std::to_string(features.exchangingPairs) + " pairs";
        plan.reason = "no patch can hide another (convex room): adaptive " + whole.parameters +
                      " on every pair, each pair's rule chosen by its own bound" +
                      format(" (predicted %.3g s", whole.predictedSeconds) +
                      format(", error %.2g)", whole.predictedError) +
                      "; exact and contour per pair not planned (their per-pair classes cost more than adaptive's "
                      "rules)";
        plan.predictedError = whole.predictedError;
        plan.predictedSeconds = whole.predictedSeconds;
        plan.meetsTolerance = true;
        return plan;
    }

    // The cleared pairs: per pair the cheapest of exact and contour(q) predicted to meet the tolerance.
    double analyticError = 0.0, analyticSeconds = 0.0, exactSecondsAll = 0.0;
    size_t cleared = 0, contourPairs = 0;
    std::array<size_t, kContourOrders.size()> perOrder{};
    for (size_t k = 0; k < features.pairs.size(); ++k) {
        const PairFeature& p = features.pairs[k];
        exactSecondsAll += exactPairSeconds(p);
        if (p.flagged) continue;
        ++cleared;
        double seconds = exactPairSeconds(p), error = kExactError;
        for (size_t q = 0; q < kContourOrders.size(); ++q) {
            const double t = contourPairSeconds(kContourOrders[q]);
            if (double(p.contourError[q]) <= tolerance && t < seconds) {
                seconds = t;
                error = double(p.contourError[q]);
                plan.pairOrder[k] = kContourOrders[q];
            }
        }
        if (plan.pairOrder[k] > 0) {
            ++contourPairs;
            for (size_t q = 0; q < kContourOrders.size(); ++q) perOrder[q] += kContourOrders[q] == plan.pairOrder[k];
        }
        analyticError = std::max(analyticError, error);
        analyticSeconds += seconds;
    }
    plan.unoccluded.method = contourPairs == 0 ? "exact" : contourPairs == cleared ? "contour" : "exact+contour";
    {
        std::string text = std::to_string(cleared - contourPairs) + " pairs exact";
        for (size_t q = 0; q < kContourOrders.size(); ++q) {
            if (perOrder[q] == 0) continue;
            text += ", " + std::to_string(perOrder[q]) + " contour order " + std::to_string(kContourOrders[q]);
        }
        plan.unoccluded.parameters = text;
    }
    plan.unoccluded.predictedError = cleared ? analyticError : 0.0;
    plan.unoccluded.predictedSeconds = analyticSeconds;
    plan.unoccluded.meetsTolerance = true;
    plan.unoccluded.basis = "exact 1e-13; contour per pair from the shared-edge angle or the gap (tables)";

    if (features.flaggedPairs == 0) {
        plan.reason = features.mayOcclude ? std::string("the culler cleared every pair")
                                          : std::string("no patch can hide another (convex room)");
        // The whole matrix by adaptive where it is predicted to meet T for less.
        const AutoCandidate whole = adaptiveCandidate(features, tolerance);
        if (whole.meetsTolerance && whole.predictedSeconds < plan.unoccluded.predictedSeconds) {
            plan.reason += ": adaptive " + whole.parameters + " on every pair" +
                           format(" (predicted %.3g s", whole.predictedSeconds) +
                           format(", error %.2g)", whole.predictedError) + ", cheaper than " +
                           plan.unoccluded.parameters + format(" (%.3g s)", plan.unoccluded.predictedSeconds);
            std::fill(plan.pairOrder.begin(), plan.pairOrder.end(), 0);
            plan.unoccluded = whole;
            plan.unoccluded.parameters = whole.parameters + ", " + std::to_string(cleared) + " pairs";
        } else {
            plan.reason += ": " + plan.unoccluded.parameters +
                           format(" (predicted %.3g s", plan.unoccluded.predictedSeconds) +
                           format(", error %.2g)", plan.unoccluded.predictedError);
        }
        plan.predictedError = plan.unoccluded.predictedError;
        plan.predictedSeconds = plan.unoccluded.predictedSeconds;
        plan.meetsTolerance = true;
        return plan;
    }

    plan.candidates = occludedCandidates(features, tolerance, layers, receiverRule);
    // Total cost of each: contour+visibility (exact) and adaptive (its own rules) compute every pair
    // themselves; the point methods add to the cleared pairs' analytic cost.
    for (AutoCandidate& c : plan.candidates) {
        const bool whole = computesWholeMatrix(c.method);
        if (!whole) c.predictedSeconds += analyticSeconds;
        if (c.method == "contour+visibility") c.predictedError = std::max(c.predictedError, kExactError);
        if (!whole) c.predictedError = std::max(c.predictedError, analyticError);
    }
    const AutoCandidate* chosen = nullptr;
    for (const AutoCandidate& c : plan.candidates) {
        if (!c.available) continue;
        if (!chosen) {
            chosen = &c;
            continue;
        }
        const bool better = c.meetsTolerance
                                ? (!chosen->meetsTolerance || c.predictedSeconds < chosen->predictedSeconds)
                                : (!chosen->meetsTolerance && c.predictedError < chosen->predictedError);
        if (better) chosen = &c;
    }
    if (!chosen) {
        // Nothing that sees visibility is built: the analytic part alone, unoccluded, said so.
        plan.predictedError = kInf;
        plan.predictedSeconds = analyticSeconds;
        plan.meetsTolerance = false;
        plan.reason = std::to_string(features.flaggedPairs) +
                      " pairs may be occluded but no visibility method is available (" + layers.note +
                      "): they are computed unoccluded";
        return plan;
    }
    plan.occluded = *chosen;
    if (chosen->method == "contour+visibility") {
        std::fill(plan.pairOrder.begin(), plan.pairOrder.end(), 0);
        plan.unoccluded.method = "exact";
        plan.unoccluded.parameters = std::to_string(cleared) + " pairs exact (contour+visibility computes them)";
        plan.unoccluded.predictedError = kExactError;
        plan.unoccluded.predictedSeconds = exactSecondsAll;
    } else if (chosen->method == "adaptive") {
        // One adaptive run gives every entry (its unobstructed ones bounded too), cheaper than adaptive
        // on the flagged pairs and the analytic plan on the others.
        std::fill(plan.pairOrder.begin(), plan.pairOrder.end(), 0);
        plan.unoccluded = *chosen;
        plan.unoccluded.parameters = std::to_string(cleared) + " pairs in the same adaptive run";
        plan.unoccluded.predictedSeconds = 0.0;  // in the occluded pairs' prediction
    }
    plan.predictedError = chosen->predictedError;
    plan.predictedSeconds = chosen->predictedSeconds;
    plan.meetsTolerance = chosen->meetsTolerance;
    plan.reason = std::to_string(features.flaggedPairs) + " of " + std::to_string(features.exchangingPairs) +
                  " pairs may be occluded (" + std::to_string(features.flaggedRows) + " rows): " + chosen->method +
                  " " + chosen->parameters;
    plan.reason += chosen->meetsTolerance ? ", the cheapest predicted to meet the tolerance"
                                          : ", the most accurate available: no candidate is predicted to meet the "
                                            "tolerance";
    plan.reason += format(" (predicted %.3g s", plan.predictedSeconds) + format(", error %.2g)", plan.predictedError);
    plan.reason += "; the other pairs: " + plan.unoccluded.parameters;
    return plan;
}

}  // namespace ff
