// Adaptive's obstructed entries (analytic/adaptive.h) against Malley's Monte Carlo (mc/malley.h), two
// independent routes to the same visible form factors: exact shadow clipping integrated adaptively,
// and cosine-distributed rays cast through Embree.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "analytic/adaptive.h"
#include "core/builtin_scenes.h"
#include "core/occlusion_culler.h"
#include "core/receivers.h"
#include "rays/malley.h"
#include "rays/ray_scene.h"

namespace ff {
namespace {

// The 3×3 cube room with a floating 0.3 box (builtin:cube?n=3&box=0.3, the View3D benchmark's room):
// the box shadows part of every wall from every other. Monte Carlo's patch entries are a gauss:8 rule
// over point estimates, so besides its stated σ they carry the rule's own error over the patch; that
// error is measured here with the exact point oracle (visiblePointFactor, the shadow-clipped point
// factor) at the same receivers and weights. Every obstructed entry of adaptive at T = 1e-4 lies within
// 4σ of Monte Carlo plus that rule error plus T; of the ~800 obstructed entries at most 0.5%
// are beyond 4σ plus the rule error alone (normal tails: 6e-5 each). An entry no ray hit has a
// stated σ of 0, which says only that F is below about one hit's worth: there σ is taken as one hit
// (1 / (rays × receivers of the patch)), else the count would demand that adaptive be under half the
// oracle's value on every entry a sliver of which is seen. The box's own rows and columns are left
// out (one patch per face: gauss:8 cannot integrate their shadows).
TEST(AdaptiveAgainstMonteCarlo, ObstructedEntriesWithinFourSigma) {
    const Scene s = makeBuiltinScene("builtin:cube?n=3&box=0.3");
    const size_t n = s.patches.size(), room = 54;
    ASSERT_EQ(n, room + 6);
    AdaptiveOptions ao;
    ao.tolerance = 1e-4;
    const AdaptiveResult ad = computeAdaptiveMatrix(s, ao);

    const RayScene rays(s, 0);
    MalleyOptions mo;
    mo.rays = 4096;
    mo.seed = 3;
    const MalleyRowEstimator estimator(rays, mo);
    const std::vector<Receiver> receivers = makeReceivers(s, parseReceiverRule("gauss:8"));
    const MonteCarloMatrix mc = assembleMonteCarlo(s, receivers, estimator, 0);

    // The oracle at the same receivers: F_rule(i, j) = Σ_r w_ir F_vis(r -> j) / A_i, each pair with
    // its culler's candidate blockers (the blockers adaptive clips).
    const OcclusionCuller culler(s);
    Matrix rule(n);
    std::vector<uint32_t> candidates;
    std::vector<const Patch*> blockers;
    std::vector<uint8_t> obstructed(n * n, 0);
    for (const Receiver& r : receivers) {
        for (const auto& [row, weight] : r.uses) {
            const size_t i = size_t(row);
            for (size_t j = 0; j < room; ++j) {
                if (j == i) continue;
                culler.candidateBlockers(i, j, candidates);
                if (candidates.empty()) continue;
                obstructed[i * n + j] = 1;
                blockers.clear();
                for (uint32_t k : candidates) blockers.push_back(&s.patches[k]);
                rule(i, j) += weight * visiblePointFactor(r.point, r.normal, s.patches[j], blockers, 1e-12) /
                              s.patches[i].area;
            }
        }
    }
    std::vector<double> receiversOf(n, 0.0);
    for (const Receiver& r : receivers)
        for (const auto& [row, weight] : r.uses) receiversOf[size_t(row)] += 1.0;
    size_t checked = 0, beyond = 0;
    double worst = 0.0, largestRuleError = 0.0, largestSigma = 0.0;
    for (size_t i = 0; i < room; ++i) {
        for (size_t j = 0; j < room; ++j) {
            if (!obstructed[i * n + j]) continue;
            ++checked;
            const double oneHit = 1.0 / (double(mo.rays) * receiversOf[i]);
            const double sigma = mc.f(i, j) > 0.0 ? mc.sigma(i, j) : oneHit;
            const double ruleError = std::abs(rule(i, j) - ad.f(i, j));
            const double diff = std::abs(ad.f(i, j) - mc.f(i, j));
            EXPECT_LE(diff, 4.0 * sigma + ruleError + ao.tolerance) << i << " -> " << j;
            beyond += diff > 4.0 * sigma + ruleError;
            worst = std::max(worst, (diff - ruleError) / sigma);
            largestRuleError = std::max(largestRuleError, ruleError);
            largestSigma = std::max(largestSigma, sigma);
        }
    }
    std::printf("%zu obstructed entries, %zu beyond 4 sigma + the receiver rule's error, worst %.2f sigma; largest "
                "rule error %.2g, largest sigma %.2g\n",
                checked, beyond, worst, largestRuleError, largestSigma);
    EXPECT_GT(checked, 500u);
    EXPECT_LE(double(beyond), 0.005 * double(checked));
}

}  // namespace
}  // namespace ff
