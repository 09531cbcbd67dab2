#include "rays/visibility.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "analytic/pair_matrix.h"
#include "core/error.h"
#include "core/quadrature.h"
#include "rays/ray_scene.h"

namespace ff {

VisibilityMatrix computeContourVisibility(const Scene& scene, const VisibilityOptions& options) {
    FF_CHECK(options.samples, >=, 1);
    VisibilityMatrix result;
    const size_t n = scene.patches.size();
    result.sceneMayOcclude = sceneMayOcclude(scene, &result.occlusionChecked);
    result.sigma = Matrix(n);
    PairOptions pair;
    pair.method = PairMethod::Exact;
    pair.threads = options.threads;
    pair.progress = options.progress;
    if (!result.sceneMayOcclude) {
        // A convex room: no patch can hide another, so no Embree scene, no culling, no rays.
        std::atomic<size_t> pairs{0};
        pair.adjustExact = [&](size_t, size_t, double g) {
            pairs.fetch_add(1, std::memory_order_relaxed);
            return g;
        };
        result.f = computePairMatrix(scene, pair);
        result.pairs = pairs.load();
        return result;
    }

    const OcclusionCuller culler(scene);
    const RayScene rays(scene, options.threads);
    result.triangles = rays.triangleCount();
    result.bvhBuildSeconds = rays.buildSeconds();
    const int k = options.samples;
    std::vector<std::vector<AreaSample>> points(n);
    for (size_t i = 0; i < n; ++i)
        polygonMidpointSamples(scene.patches[i].vertices, scene.patches[i].normal, k, points[i]);

    std::atomic<size_t> pairs{0}, visibilityPairs{0};
    std::atomic<uint64_t> raysCast{0}, nanoseconds{0};
    pair.adjustExact = [&](size_t i, size_t j, double g) {
        pairs.fetch_add(1, std::memory_order_relaxed);
        if (!culler.mayBeOccluded(i, j)) return g;
        visibilityPairs.fetch_add(1, std::memory_order_relaxed);
        const auto t0 = std::chrono::steady_clock::now();
        const Patch& pi = scene.patches[i];
        const Patch& pj = scene.patches[j];
        double total = 0.0, visible = 0.0;
        uint64_t cast = 0;
        for (const AreaSample& a : points[i]) {
            for (const AreaSample& b : points[j]) {
                const Vec3 d = b.point - a.point;
                const double ci = dot(pi.normal, d), cj = -dot(pj.normal, d);
                if (!(ci > 0.0 && cj > 0.0)) continue;  // not facing: no exchange between these points
                const double r2 = dot(d, d);
                const double w = a.weight * b.weight * (options.kernelWeighted ? ci * cj / (r2 * r2) : 1.0);
                total += w;
                ++cast;
                if (!rays.segmentBlocked(a.point, b.point, uint32_t(i), uint32_t(j))) visible += w;
            }
        }
        raysCast.fetch_add(cast, std::memory_order_relaxed);
        nanoseconds.fetch_add(
            uint64_t(
                std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count()),
            std::memory_order_relaxed);
        if (!(total > 0.0)) {
            // No sample pair faces the other patch (a sliver seen edge-on at this K): keep the exact
            // value and state all of it as the error.
            result.sigma(i, j) = g / pi.area;
            result.sigma(j, i) = g / pj.area;
            return g;
        }
        const double v = visible / total;
        const double s = std::sqrt(std::max(0.0, v * (1.0 - v))) / double(k);
        result.sigma(i, j) = g / pi.area * s;
        result.sigma(j, i) = g / pj.area * s;
        return g * v;  // v == 1 keeps g bit for bit
    };
    result.f = computePairMatrix(scene, pair);
    result.pairs = pairs.load();
    result.visibilityPairs = visibilityPairs.load();
    result.raysCast = raysCast.load();
    result.visibilitySeconds = 1e-9 * double(nanoseconds.load());
    return result;
}

}  // namespace ff
