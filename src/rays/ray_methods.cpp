#include "rays/ray_methods.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>


namespace ff {

namespace {

int threadsUsed(int threads) { return threads > 0 ? threads : int(std::thread::hardware_concurrency()); }

}  // namespace

void MonteCarloMethod::prepareFor(const Scene& scene) {
    rays_.reset();
    rays_ = std::make_unique<RayScene>(scene, options_.threads);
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
    nlohmann::json report = estimator.report();
    report["rays_cast"] = mc.rays;
    report["rays_per_second"] = double(mc.rays) / std::max(seconds, 1e-9);
    report["rays_missed"] = mc.missed;
    report["rays_back_face"] = mc.backFaces;
    report["sigma"] = errorSummaryJson(m.errors);
    report["sigma_covers"] = "ray sampling only, receivers independent; not the receiver rule's own error";
    for (const auto& w : report["warnings"]) report_.warnings.push_back(w.get<std::string>());
    const MalleyOptions& o = options_.malley;
    report_.parameters = {{"rays", o.rays},
                          {"seed", o.seed},
                          {"sampling", options_.samplingName},
                          {"receivers", options_.receivers.describe()},
                          {"threads", threadsUsed(options_.threads)}};
    report_.fragment["receiver_count"] = receivers.size();
    report_.fragment["rays"] = report;
    report_.visibility = "ray-cast";
    report_.errorKind = "standard errors";
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  " (N=%d rays, seed %llu, %s, receivers %s, %zu receivers; %.3g rays at %.3g rays/s; sigma max %.3g)",
                  o.rays, static_cast<unsigned long long>(o.seed), options_.samplingName.c_str(),
                  options_.receivers.describe().c_str(), receivers.size(), report.value("rays_cast", 0.0),
                  report.value("rays_per_second", 0.0), report["sigma"].value("max", 0.0));
    report_.detail = buffer;
    return m;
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
