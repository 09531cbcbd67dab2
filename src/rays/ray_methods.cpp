#include "rays/ray_methods.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace ff {

void MonteCarloMethod::prepareFor(const Scene& scene) {
    rays_.reset();
    rays_ = std::make_unique<RayScene>(scene, options_.threads);
}

void MonteCarloMethod::fillReport(const MalleyRowEstimator& estimator, size_t receiverCount,
                                  const MonteCarloCounts& counts, double seconds, const nlohmann::json& sigma) {
    nlohmann::json report = estimator.report();
    report["rays_cast"] = counts.rays;
    report["rays_per_second"] = double(counts.rays) / std::max(seconds, 1e-9);
    report["rays_missed"] = counts.missed;
    report["rays_back_face"] = counts.backFaces;
    report["sigma"] = sigma;
    report["sigma_covers"] = "ray sampling only, receivers independent; not the receiver rule's own error";
    for (const auto& w : report["warnings"]) report_.warnings.push_back(w.get<std::string>());
    const MalleyOptions& o = options_.malley;
    report_.parameters = {{"rays", o.rays},
                          {"seed", o.seed},
                          {"sampling", options_.samplingName},
                          {"receivers", options_.receivers.describe()},
                          {"threads", threadsUsed(options_.threads)}};
    report_.fragment["receiver_count"] = receiverCount;
    report_.fragment["rays"] = report;
    report_.visibility = "ray-cast";
    report_.errorKind = "standard errors";
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  " (N=%d rays, seed %llu, %s, receivers %s, %zu receivers; %.3g rays at %.3g rays/s; sigma max %.3g)",
                  o.rays, static_cast<unsigned long long>(o.seed), options_.samplingName.c_str(),
                  options_.receivers.describe().c_str(), receiverCount, report.value("rays_cast", 0.0),
                  report.value("rays_per_second", 0.0), report["sigma"].value("max", 0.0));
    report_.detail = buffer;
}

MethodMatrix MonteCarloMethod::compute(const Scene& scene) {
    const std::vector<Receiver> receivers = makeReceivers(scene, options_.receivers);
    const MalleyRowEstimator estimator(*rays_, options_.malley);
    const auto t0 = std::chrono::steady_clock::now();
    MonteCarloMatrix mc = assembleMonteCarlo(scene, receivers, estimator, options_.threads, options_.progress);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    MethodMatrix m;
    m.f = std::move(mc.f);
    m.errors = std::move(mc.sigma);
    fillReport(estimator, receivers.size(), MonteCarloCounts{mc.rays, mc.missed, mc.backFaces}, seconds,
               errorSummaryJson(m.errors));
    return m;
}

void MonteCarloMethod::beginBlocks(const Scene& scene, size_t first, size_t last, size_t rowsPerBlock) {
    blocks_.begin(scene, options_.receivers, first, last, rowsPerBlock);
    estimator_ = std::make_unique<MalleyRowEstimator>(*rays_, options_.malley);
    counts_ = MonteCarloCounts{};
    seconds_ = sigmaMax_ = sigmaSum_ = 0.0;
    sigmaCount_ = 0;
}

void MonteCarloMethod::computeBlock(const Scene& scene, RowBlock& block) {
    const auto t0 = std::chrono::steady_clock::now();
    assembleMonteCarloBlock(scene, blocks_.receivers(), blocks_.serving(block.first), *estimator_, options_.threads,
                            block.first, block.rows, block.values, block.errors, counts_,
                            blocks_.progress(options_.progress));
    seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    blocks_.blockDone(block.first);
    // σ from σ², and its summary in the order errorSummaryJson takes the whole matrix (row-major).
    for (double& v : block.errors) {
        v = std::sqrt(v);
        sigmaMax_ = std::max(sigmaMax_, v);
        sigmaSum_ += v;
    }
    sigmaCount_ += block.errors.size();
}

void MonteCarloMethod::endBlocks(const Scene& scene) {
    static_cast<void>(scene);
    const nlohmann::json sigma = {{"max", sigmaMax_}, {"mean", sigmaCount_ ? sigmaSum_ / double(sigmaCount_) : 0.0}};
    fillReport(*estimator_, blocks_.receivers().size(), counts_, seconds_, sigma);
    blocks_.clear();
}

MethodMatrix ContourVisibilityMethod::compute(const Scene& scene) {
    VisibilityMatrix v = computeContourVisibility(scene, options_);
    MethodMatrix m;
    m.f = std::move(v.f);
    m.errors = std::move(v.sigma);
    const nlohmann::json sigma = errorSummaryJson(m.errors);
    report_.fragment["rays"] = {
        {"embree", RayScene::embreeVersion()},
        {"scene_may_occlude", v.sceneMayOcclude},
        {"pairs", v.pairs},
        {"visibility_pairs", v.visibilityPairs},
        {"rays_cast", v.raysCast},
        {"rays_per_thread_second", double(v.raysCast) / std::max(v.visibilitySeconds, 1e-9)},
        {"visibility_thread_seconds", v.visibilitySeconds},
        {"triangles", v.triangles},
        {"bvh_build_s", v.bvhBuildSeconds},
        {"points", "K×K midpoint rule per patch, kernel-weighted visible fraction of facing pairs"},
        {"culling", "another patch's box overlaps the pair's joint box (BVH), it has a vertex in front "
                    "of both planes, and no supporting plane of the pair's convex hull excludes it"},
        {"sigma", sigma},
        {"sigma_estimate", "F sqrt(V(1-V))/K"}};
    report_.parameters = {{"visibility_samples", options_.samples}, {"threads", threadsUsed(options_.threads)}};
    report_.visibility = "ray-cast";
    report_.errorKind = "stated errors";
    char buffer[256];
    std::snprintf(buffer, sizeof buffer, " (K=%d; %zu of %zu pairs needed visibility, %.3g rays; sigma max %.3g)",
                  options_.samples, v.visibilityPairs, v.pairs, double(v.raysCast), sigma.value("max", 0.0));
    report_.detail = buffer;
    return m;
}

}  // namespace ff
