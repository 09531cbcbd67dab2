// `--method auto`: see auto_method.h.
#include "auto/auto_method.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "analytic/pair_methods.h"
#include "analytic/polygon_polygon.h"
#include "core/error.h"
#include "core/receivers.h"
#include "core/row_estimator.h"
#ifdef FF_WITH_GL
#include "raster/gl/hemicube_estimator.h"
#endif
#ifdef FF_WITH_EMBREE
#include "rays/malley.h"
#include "rays/ray_methods.h"
#endif

namespace ff {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

nlohmann::json candidateJson(const AutoCandidate& c) {
    nlohmann::json j = {{"method", c.method},
                        {"parameters", c.parameters},
                        {"predicted_seconds", c.predictedSeconds},
                        {"meets_tolerance", c.meetsTolerance},
                        {"available", c.available},
                        {"basis", c.basis}};
    // Not modelled (no table covers it): null with the reason in the basis line.
    if (std::isfinite(c.predictedError))
        j["predicted_error"] = c.predictedError;
    else
        j["predicted_error"] = nullptr;
    return j;
}

AutoLayers builtLayers() {
    AutoLayers l;
#ifdef FF_WITH_GL
    l.gl = true;
#else
    l.glNote = "built without GL: hemicube and plane not considered";
#endif
#ifdef FF_WITH_EMBREE
    l.rays = true;
#else
    l.raysNote = "built without Embree: montecarlo and contour+visibility not considered";
#endif
    l.note = l.glNote.empty() ? l.raysNote : l.raysNote.empty() ? l.glNote : l.glNote + "; " + l.raysNote;
    return l;
}

// The analytic part: each pair of `features` exact or contour(order) per plan.pairOrder, on `threads`
// threads over blocks of pairs (each pair writes its own two entries).
void analyticPairs(const Scene& scene, const SceneFeatures& features, const AutoPlan& plan, bool flaggedToo,
                   int threads, Matrix& f) {
    const auto& p = scene.patches;
    std::atomic<size_t> next{0};
    constexpr size_t kBlock = 64;
    auto work = [&] {
        for (;;) {
            const size_t first = next.fetch_add(kBlock);
            if (first >= features.pairs.size()) return;
            const size_t last = std::min(features.pairs.size(), first + kBlock);
            for (size_t k = first; k < last; ++k) {
                const PairFeature& pf = features.pairs[k];
                if (pf.flagged && !flaggedToo) continue;
                const Patch& a = p[pf.i];
                const Patch& b = p[pf.j];
                const int q = plan.pairOrder[k];
                if (q == 0) {
                    const double g = exactAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal);
                    f(pf.i, pf.j) = g / a.area;
                    f(pf.j, pf.i) = g / b.area;
                } else {
                    f(pf.i, pf.j) = contourAreaFormFactor(a.vertices, a.normal, b.vertices, b.normal, q) / a.area;
                    f(pf.j, pf.i) = contourAreaFormFactor(b.vertices, b.normal, a.vertices, a.normal, q) / b.area;
                }
            }
        }
    };
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    const size_t workers =
        std::min<size_t>(threads > 0 ? size_t(threads) : hw, std::max<size_t>(1, features.pairs.size() / kBlock + 1));
    std::vector<std::thread> pool;
    for (size_t t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
}

// The receivers of the rows that hold flagged pairs.
[[maybe_unused]] std::vector<Receiver> flaggedReceivers(const Scene& scene, const SceneFeatures& features,
                                                        int gaussOrder) {
    ReceiverRule rule;
    rule.kind = ReceiverRule::Gauss;
    rule.order = gaussOrder;
    std::vector<Receiver> all = makeReceivers(scene, rule), out;
    for (Receiver& r : all) {
        const bool wanted = std::any_of(r.uses.begin(), r.uses.end(),
                                        [&](const auto& use) { return features.rowFlagged[size_t(use.first)] != 0; });
        if (wanted) out.push_back(std::move(r));
    }
    return out;
}

// Copies the flagged pairs' entries of `from` into `to`.
[[maybe_unused]] void takeFlagged(const SceneFeatures& features, const Matrix& from, Matrix& to) {
    for (const PairFeature& pf : features.pairs) {
        if (!pf.flagged) continue;
        to(pf.i, pf.j) = from(pf.i, pf.j);
        to(pf.j, pf.i) = from(pf.j, pf.i);
    }
}

}  // namespace

AutoResult computeAuto(const Scene& scene, const AutoOptions& options) {
    if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
        throw InputError::ofParameter("tolerance", "expected a positive number, the max error asked of each entry");
    if (!options.receivers.empty()) parseReceiverRule(options.receivers);  // names --receivers when bad
    const auto t0 = Clock::now();
    // Where nothing can occlude, first without the per-pair contour classes (adaptive's plan needs
    // only the pair count); with them where that plan cannot meet T.
    SceneFeatures features = sceneFeatures(scene, false);
    AutoLayers layers = builtLayers();
    if (scene.coincidence.subsurfaces > 0) {
        // Subsurface separation needs one count of the bases' columns for the whole matrix (whole
        // polygons, core/coincidence.h): the pair methods give that, the point methods the net parts.
        layers.gl = layers.rays = false;
        layers.glNote = "subsurfaces on bases: auto plans over the pair methods only";
        layers.raysNote.clear();
        layers.note = layers.glNote;
    }
    AutoResult result;
    result.plan = planAuto(features, options.tolerance, layers, options.receivers);
    if (result.plan.needsContourClasses) {
        features = sceneFeatures(scene);
        result.plan = planAuto(features, options.tolerance, layers, options.receivers);
    }
    const double featureSeconds = secondsSince(t0);
    const size_t n = scene.patches.size();

#ifdef FF_WITH_GL
    // A GL context can still be missing at run time: then plan again without the item buffers.
    std::unique_ptr<ProjectionRowEstimator> projection;
    const auto makeProjection = [&](const AutoCandidate& c) {
        ProjectionOptions po;
        po.method = c.method == "plane" ? ProjectionMethod::Plane : ProjectionMethod::Hemicube;
        po.resolution = c.resolution;
        po.planeHalfWidth = 10.0;
        po.backend = parseGlBackend(options.backend);
        projection = std::make_unique<ProjectionRowEstimator>(scene, po);
    };
    if (result.plan.occluded.method == "hemicube" || result.plan.occluded.method == "plane") {
        try {
            makeProjection(result.plan.occluded);
        } catch (const InputError& e) {
            layers.gl = false;
            layers.glNote = std::string("no GL context (") + e.what() + "): hemicube and plane not considered";
            layers.note = layers.raysNote.empty() ? layers.glNote : layers.glNote + "; " + layers.raysNote;
            result.plan = planAuto(features, options.tolerance, layers, options.receivers);
        }
    }
#endif

    const auto t1 = Clock::now();
    const AutoPlan& plan = result.plan;
    // Threads as the methods' own runs take them (each splits its work by its size): one thread forced
    // on small plans costs more than it saves where a second core is free. Results do not depend on it.
    const int threads = options.threads;
    const std::string& method = plan.occluded.method;
    Matrix f(n);
    nlohmann::json ran = nlohmann::json::object();
    if (const AutoCandidate* a = plan.adaptive()) {
        AdaptiveOptions ao;
        ao.threads = threads;
        // The features asked sceneMayOcclude already (O(patches × vertices)); where it said no, adaptive
        // need not ask again: the same matrix.
        ao.visibility = features.mayOcclude;
        ao.progress = options.progress;
        ao.tolerance = a->adaptiveTolerance;
        AdaptiveMethod adaptive(ao);
        f = std::move(adaptive.computeRaw(scene).f);
        const nlohmann::json& s = adaptive.report().fragment.at("adaptive");
        const double maxBound = s.at("achieved_bound").get<double>();
        const size_t unconverged = s.at("unconverged_pairs").get<size_t>();
        ran = {{"adaptive_runs", nlohmann::json::array({{{"tolerance", ao.tolerance},
                                                         {"stated_bound", maxBound},
                                                         {"obstructed_pairs", s.at("obstructed_pairs")},
                                                         {"unconverged_pairs", unconverged},
                                                         {"escalated_pairs", s.at("escalated_pairs")},
                                                         {"seconds", s.at("compute_s")}}})}};
        // The run's own bound (adaptive_runs' stated_bound) is stated for its tolerance; where that is
        // above T (the measured error asked for no more), the report says so. A run with unconverged
        // pairs is a warning.
        if (maxBound > options.tolerance) {
            char text[200];
            std::snprintf(text, sizeof text,
                          "adaptive ran at tolerance %.3g (predicted error %.3g from the study); its own bound %.3g "
                          "is above T",
                          ao.tolerance, a->predictedError, maxBound);
            ran["note"] = text;
        }
        if (unconverged > 0)
            result.warnings.push_back(std::to_string(unconverged) +
                                      " pairs did not converge within adaptive's bound: their errors may exceed it");
    } else if (method == "contour+visibility") {
#ifdef FF_WITH_EMBREE
        VisibilityOptions vo;
        vo.samples = plan.occluded.visibilitySamples;
        vo.threads = threads;
        vo.progress = options.progress;
        ContourVisibilityMethod visibility(vo);
        f = std::move(visibility.computeRaw(scene).f);
        const nlohmann::json& rays = visibility.report().fragment.at("rays");
        ran = {{"rays_cast", rays.at("rays_cast")}, {"visibility_pairs", rays.at("visibility_pairs")}};
#endif
    } else {
        // No visibility method at all: every pair analytic (unoccluded), as the plan's reason says.
        analyticPairs(scene, features, plan, method.empty(), threads, f);
        if (method == "hemicube" || method == "plane") {
#ifdef FF_WITH_GL
            if (!projection) makeProjection(plan.occluded);
            const std::vector<Receiver> receivers = flaggedReceivers(scene, features, plan.occluded.receiverOrder);
            const Matrix rows = assembleFromReceivers(scene, receivers, *projection, options.progress);
            takeFlagged(features, rows, f);
            ran = {{"receivers", receivers.size()}, {"raster", projection->report()}};
#endif
        } else if (method == "montecarlo") {
#ifdef FF_WITH_EMBREE
            const std::vector<Receiver> receivers = flaggedReceivers(scene, features, plan.occluded.receiverOrder);
            const RayScene rays(scene, threads);
            MalleyOptions mo;
            mo.rays = plan.occluded.rays;
            mo.seed = options.seed;
            const MalleyRowEstimator estimator(rays, mo);
            const MonteCarloMatrix mc = assembleMonteCarlo(scene, receivers, estimator, threads, options.progress);
            takeFlagged(features, mc.f, f);
            ran = {{"receivers", receivers.size()}, {"rays_cast", mc.rays}};
#endif
        }
    }
    result.f = std::move(f);
    result.layers = layers;
    result.exchangingPairs = features.exchangingPairs;
    result.nearPairs = features.nearPairs;
    result.flaggedPairs = features.flaggedPairs;
    result.flaggedRows = features.flaggedRows;
    result.ran = std::move(ran);
    result.planSeconds = featureSeconds;
    result.computeSeconds = secondsSince(t1);
    return result;
}

nlohmann::json autoReport(const AutoResult& result) {
    const AutoPlan& plan = result.plan;
    const std::string& method = plan.occluded.method;
    nlohmann::json candidates = nlohmann::json::array();
    for (const AutoCandidate& c : plan.candidates) candidates.push_back(candidateJson(c));
    nlohmann::json chosen = {{"unoccluded_pairs", candidateJson(plan.unoccluded)}};
    chosen["occluded_pairs"] = method.empty() ? nlohmann::json(nullptr) : candidateJson(plan.occluded);
    chosen["whole_matrix"] = plan.wholeMatrix().empty() ? nlohmann::json(nullptr) : nlohmann::json(plan.wholeMatrix());
    const AutoLayers& layers = result.layers;
    return {{"tolerance", plan.tolerance},
            {"why", plan.reason},
            {"meets_tolerance", plan.meetsTolerance},
            {"predicted_error",
             std::isfinite(plan.predictedError) ? nlohmann::json(plan.predictedError) : nlohmann::json(nullptr)},
            {"predicted_seconds", plan.predictedSeconds},
            {"chosen", chosen},
            {"candidates_for_occluded_pairs", candidates},
            {"pairs",
             {{"exchanging", result.exchangingPairs},
              {"near", result.nearPairs},
              {"may_be_occluded", result.flaggedPairs},
              {"rows_with_such_pairs", result.flaggedRows}}},
            {"layers", {{"gl", layers.gl}, {"rays", layers.rays}, {"note", layers.note}}},
            {"ran", result.ran},
            {"warnings", result.warnings},
            {"seconds", {{"plan", result.planSeconds}, {"compute", result.computeSeconds}}},
            {"model",
             "auto/error_model.h; tables in auto/error_model_fit.h, fitted from `formfactor study --suite "
             "default` by scripts/fit_error_model.py"}};
}

MethodMatrix AutoMatrixMethod::compute(const Scene& scene) {
    AutoResult r = computeAuto(scene, options_);
    MethodMatrix m;
    m.f = std::move(r.f);
    const nlohmann::json report = autoReport(r);
    if (!r.plan.meetsTolerance) report_.warnings.push_back("auto: " + r.plan.reason);
    for (const std::string& w : r.warnings) report_.warnings.push_back("auto: " + w);
    if (!report["layers"].value("note", std::string()).empty())
        report_.warnings.push_back("auto: " + report["layers"].value("note", std::string()));
    report_.parameters = {{"tolerance", options_.tolerance}, {"threads", threadsUsed(options_.threads)}};
    report_.fragment["auto"] = report;
    report_.visibility = report["chosen"]["occluded_pairs"].is_null() ? "none" : "by auto's choice";
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, " (tolerance %g): ", options_.tolerance);
    report_.detail = buffer + report.value("why", std::string());
    return m;
}

}  // namespace ff
