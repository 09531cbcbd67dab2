#include "analytic/pair_methods.h"

#include <algorithm>
#include <cstdio>

namespace ff {

namespace {

std::string formatShort(double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
    return buffer;
}

}  // namespace

void PairMatrixMethod::warn(const Scene& scene) {
    bool checked = false;
    if (sceneMayOcclude(scene, &checked)) {
        report_.warnings.push_back(checked ? "some patches may block others; " + name() +
                                                 " ignores visibility (unoccluded factors)"
                                           : "scene too large for the occlusion check; " + name() +
                                                 " ignores visibility");
    }
}

// After the rows: the rules' warnings (pairMethodWarnings), parameters and the console line.
void PairMatrixMethod::finishReport(const Scene& scene) {
    for (const std::string& w : pairMethodWarnings(scene, options_)) report_.warnings.push_back(w);
    report_.parameters = {{"threads", threadsUsed(options_.threads)}};
    if (options_.method != PairMethod::Exact) {
        report_.parameters["order"] = options_.order;
        report_.detail = " (order " + std::to_string(options_.order) + ")";
    }
    report_.visibility = "none";
}

MethodMatrix PairMatrixMethod::compute(const Scene& scene) {
    warn(scene);
    MethodMatrix m;
    m.f = computePairMatrix(scene, options_);
    finishReport(scene);
    return m;
}

void PairMatrixMethod::beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) {
    static_cast<void>(rowsPerBlock);
    warn(scene);
    done_ = 0;
    total_ = last - first;
}

void PairMatrixMethod::computeBlock(const Scene& scene, RowBlock& block) {
    PairOptions o = options_;
    o.progress = [&](size_t done, size_t) {
        if (options_.progress) options_.progress(done_ + done, total_);
    };
    computePairRows(scene, o, block.first, block.rows, block.values);
    done_ += block.rows;
}

void PairMatrixMethod::endBlocks(const Scene& scene) { finishReport(scene); }

MethodMatrix AdaptiveMethod::compute(const Scene& scene) {
    AdaptiveResult r = computeAdaptiveMatrix(scene, options_);
    MethodMatrix m;
    m.f = std::move(r.f);
    if (options_.sparse) m.sparse = std::move(r.sparse);
    m.errors = std::move(r.bound);
    report_.fragment["adaptive"] = adaptiveJson(r.stats, options_);
    report_.parameters = {{"threads", threadsUsed(options_.threads)}, {"tolerance", options_.tolerance}};
    report_.visibility = "shadow-clipped";
    report_.errorKind = "stated errors";
    if (r.stats.unconvergedPairs > 0)
        report_.warnings.push_back(std::to_string(r.stats.unconvergedPairs) +
                                   " obstructed pairs reached the refinement limit above their share of the tolerance; "
                                   "their stated bounds are the last level's rule difference");
    return m;
}

void AdaptiveMethod::finish(const Scene& scene, const MethodMatrix& m) {
    size_t overfull = 0;
    double worst = 0.0;
    for (size_t i = 0; i < scene.patches.size(); ++i) {
        double sum = 0.0;
        if (m.sparse)
            for (size_t k = m.sparse->rowStart[i]; k < m.sparse->rowStart[i + 1]; ++k) sum += m.sparse->value[k];
        else
            for (size_t j = 0; j < m.f.n; ++j) sum += m.f(i, j);
        if (sum > 1.0 + options_.tolerance) ++overfull;
        worst = std::max(worst, sum - 1.0);
    }
    if (overfull > 0)
        report_.warnings.push_back(
            std::to_string(overfull) + " rows sum above 1 + tolerance (worst 1 + " + formatShort(worst) +
            (options_.obstructedTest == ObstructedTest::Element
                 ? "): the element test holds each element of an obstructed pair to the tolerance, not each entry"
                 : "): the entries meet it but obstructed entries' errors add up with one sign"));
}

nlohmann::json adaptiveJson(const AdaptiveStats& s, const AdaptiveOptions& o) {
    nlohmann::json orders = nlohmann::json::object();
    for (int m = 1; m <= kMaxAdaptiveOrder; ++m)
        if (s.orderCounts[m] > 0) orders[std::to_string(m)] = s.orderCounts[m];
    return {{"tolerance", o.tolerance},
            {"obstructed_test", o.obstructedTest == ObstructedTest::Element ? "element" : "sum"},
            {"achieved_bound", s.maxBound},
            {"achieved_row_bound", s.maxRowBound},
            {"bound_meaning",
             "max over entries of the stated |F_ij error| bound: the centroid rules' a-priori Taylor "
             "bound, the Gauss rules' difference or the closed form's 1e-12 relative (unobstructed), "
             "the refinement's difference (obstructed)"},
            {"pairs", s.pairs},
            {"centroid_pairs", s.centroidPairs},
            {"centroid_point_pairs", s.centroidPointPairs},
            {"double_rule_pairs", s.doubleRulePairs},
            {"rule_pairs", s.rulePairs},
            {"rule_orders", orders},
            {"exact_pairs", s.exactPairs},
            {"obstructed_pairs", s.obstructedPairs},
            {"hidden_pairs", s.hiddenPairs},
            {"unconverged_pairs", s.unconvergedPairs},
            {"repaired_pairs", s.repairedPairs},
            {"escalated_pairs", s.escalatedPairs},
            {"congruent_pairs", s.congruentPairs},
            {"congruent_closed_forms", s.congruentClosedForms},
            {"point_evaluations", s.pointEvaluations},
            {"shadow_evaluations", s.shadowEvaluations},
            {"max_depth", o.maxDepth},
            {"compute_s", s.seconds}};
}

}  // namespace ff
