// The adaptive full-matrix integrator's driver (docs/adaptive.md, analytic/adaptive_internal.h): every
// pair's unoccluded value by rows over threads, then the pairs that may be obstructed by shadow
// clipping, then the row repair, then both directions into F.
#include "analytic/adaptive.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "analytic/adaptive_pair_store.h"
#include "analytic/pair_matrix.h"
#include "core/closed_solids.h"
#include "core/error.h"
#include "core/occlusion_culler.h"
#include "core/parallel_rows.h"
#include "core/polygon.h"

namespace ff {

using namespace adaptive_detail;

namespace {

// Tolerances below which obstructed pairs' viewpoint patches are cut along the shadows' critical
// planes: there the rules are of order 2 and up, whose convergence between the cuts pays for the cells
// (uncut, such pairs refine to maxDepth); with order 1 the cells cost more than they save.
constexpr double kEventCutTolerance = 1e-5;
// Below this tolerance the event cuts include those between two blockers' shadows (a blocker vertex
// and another's edge: obstructedIntegral). Their kinks hold errors of ~1e-6 where the rules agree to
// 1e-10 (the furnished room at 1e-8: a wall patch's row 3.5e-6 above 1, one entry 2.5e-6 off; with
// them the rows stay within 8.4e-8 of their exact sums, in 4.6 s instead of 4.1 s), but at 1e-6 the
// cells they add cost more than the error they remove (gunter1.vs3, the office zone, two_zones.vs3 and
// the classroom model 1.4-3.3x slower, max errors within 0.3-1.7x of those without).
constexpr double kCrossEventTolerance = 1e-7;
// From this tolerance up obstructed pairs take order 1 (contextOf) and pairs cost least: the thread
// thresholds below are set apart for it.
constexpr double kCheapPairsTolerance = 1e-5;
// Where nothing can occlude, fewer pairs than this are computed on one thread (see unobstructedPass):
// from kCheapPairsTolerance up, and below it (where a pair's rules cost several times more).
constexpr size_t kPairsForThreads = 150000, kTightPairsForThreads = 20000;
// From kCheapPairsTolerance up (an obstructed pair takes ~0.1 ms), a scene of at most kCountedPairs
// pairs whose culler finds fewer pairs that may be occluded than kFewObstructedPairs runs both passes on
// one thread; so does any obstructed pass of fewer pairs. (At 1e-6 test4.vs3's 14 obstructed pairs take
// 3.5 ms, and two threads win.)
constexpr size_t kCountedPairs = 2000, kFewObstructedPairs = 16;

// Whether the scene is small and its culler finds fewer than kFewObstructedPairs facing pairs that may
// be occluded, at T >= kCheapPairsTolerance (then neither pass has the work a second thread pays for).
bool fewObstructed(const PairContext& ctx, double tolerance) {
    const size_t n = ctx.scene.patches.size();
    if (!ctx.culler || tolerance < kCheapPairsTolerance || n * (n - 1) / 2 > kCountedPairs) return false;
    const auto& p = ctx.scene.patches;
    size_t count = 0;
    for (size_t i = 0; i < n; ++i) {
        if (p[i].obstruction) continue;
        for (size_t j = i + 1; j < n; ++j)
            if (!p[j].obstruction && facingOf(ctx, i, j) != Facing::None && ctx.culler->mayBeOccluded(i, j) &&
                ++count >= kFewObstructedPairs)
                return false;
    }
    return true;
}

// The patches' shapes, the culler and closed solids (where the scene may occlude), the obstructed
// pairs' rules and cuts, the length tolerance.
PairContext contextOf(const Scene& scene, const AdaptiveOptions& options) {
    const double tolerance = options.tolerance;
    const size_t n = scene.patches.size();
    const auto& p = scene.patches;
    PairContext ctx{scene, std::vector<PatchShape>(n), nullptr, nullptr};
    double sceneSize = 0.0;
    for (size_t i = 0; i < n; ++i) {
        ctx.shapes[i] = shapeOf(p[i]);
        ctx.shapes[i].maxCoordinate = largestCoordinate(p[i].vertices);
        sceneSize = std::max(sceneSize, length(p[i].centroid) + p[i].radius);
    }
    if (options.visibility && sceneMayOcclude(scene)) {
        ctx.culler = std::make_unique<OcclusionCuller>(scene);
        ctx.solids = std::make_unique<ClosedSolids>(scene);
        ctx.convex.resize(n);
        for (size_t i = 0; i < n; ++i) {
            const Patch& b = p[i];
            ctx.convex[i] = isConvexPolygon(b.vertices, b.normal, 1e-12 * b.radius * b.radius) ? 1 : 0;
        }
    }
    // Obstructed pairs: rules m, m+1 (View3D's 7 and 13 points are degree 5 and 7 triangles).
    // Between the event cuts the integrand is smooth, so tighter targets take higher rules, which need
    // fewer elements: orders 3 and 4 below 1e-6.
    ctx.obstructedOrder = options.obstructedOrder > 0         ? options.obstructedOrder
                          : tolerance >= kCheapPairsTolerance ? 1
                          : tolerance >= 1e-6                 ? 2
                                                              : 3;
    ctx.fewRootsOrderThree = options.obstructedOrder <= 0 && ctx.obstructedOrder == 2;
    ctx.maxDepth = options.maxDepth;
    ctx.eventCuts = options.eventCuts > 0 || (options.eventCuts < 0 && tolerance < kEventCutTolerance);
    ctx.crossEvents = ctx.eventCuts && tolerance < kCrossEventTolerance;
    ctx.elementTest = options.obstructedTest == ObstructedTest::Element;
    ctx.lengthTolerance = 1e-12 * std::max(sceneSize, 1e-300);
    if (!ctx.convex.empty()) {
        std::vector<const Patch*> patches;
        for (const Patch& b : scene.patches) patches.push_back(&b);
        ctx.plane = coplanarGroups(patches, ctx.convex, 1e3 * ctx.lengthTolerance);
    }
    return ctx;
}

// Every pair that exchanges, unoccluded, into `store`, by rows over threads; the rows' tallies into
// `total`. Returns the pairs the culler says may be obstructed, in row order.
std::vector<ObstructedPair> unobstructedPass(const PairContext& ctx, const AdaptiveOptions& options, PairStore& store,
                                             AdaptiveStats& total, std::mutex& tallyMutex) {
    const double tolerance = options.tolerance;
    const size_t n = ctx.scene.patches.size();
    const auto& p = ctx.scene.patches;
    auto merge = [&](const AdaptiveStats& row) {
        std::lock_guard<std::mutex> lock(tallyMutex);
        total.pairs += row.pairs;
        total.centroidPairs += row.centroidPairs;
        total.centroidPointPairs += row.centroidPointPairs;
        total.doubleRulePairs += row.doubleRulePairs;
        total.rulePairs += row.rulePairs;
        total.exactPairs += row.exactPairs;
        total.obstructedPairs += row.obstructedPairs;
        total.hiddenPairs += row.hiddenPairs;
        total.unconvergedPairs += row.unconvergedPairs;
        total.pointEvaluations += row.pointEvaluations;
        total.shadowEvaluations += row.shadowEvaluations;
        for (int m = 0; m <= kMaxAdaptiveOrder; ++m) total.orderCounts[m] += row.orderCounts[m];
    };

    // Targets per entry, as View3D's eps · min area (|ΔF| <= T in both directions), not row-safe
    // shares (targets whose bounds add up to T over a row, far costlier, above all for obstructed
    // pairs): unobstructed rows stay within 1e-5 at T = 1e-4 without them (tests), obstructed rows are
    // the row repair's.
    std::vector<std::vector<ObstructedPair>> rowObstructed(n);
    std::vector<std::vector<ObstructedPair>> rowClosedForm(n);  // pairs whose closed form waits for its class
    // A second thread costs its start and join and the second core's wake-up, and on the 2-core VM
    // its rows stall whenever the host takes that core away (k=8 cube at 1e-4, in process: 8.3 ms on
    // one thread, 5.4 to 14.9 ms on two). Start to exit, medians, one thread against two at 1e-4:
    // cubes of 4,560 to 117,855 pairs (k = 4 to 9) 0.1-0.5 ms faster on one, 179,700 pairs (k = 10)
    // 25.3 against 21.1 ms; at 1e-8 the k = 4 cube (4,560 pairs) 9.0 against 9.3 ms, k = 8 (73,536)
    // 52.4 against 36.9 ms. Where pairs may be obstructed the threads start here all the same: the
    // obstructed pass that follows then finds the second core awake (the office zone model: 7.5 ms
    // start to exit so, 8.6 ms with this pass on one thread), except in a small scene with a few such
    // pairs: there the helper costs more than it saves (after 50 ms of idle, start to exit: test4.vs3,
    // 14 obstructed pairs, 5.4 ms with two threads, 4.7 with one; wdwdoor.vs3, none, 3.8 and 3.1 ms).
    const size_t forThreads = tolerance >= kCheapPairsTolerance ? kPairsForThreads : kTightPairsForThreads;
    const int rowThreads =
        (!ctx.culler && n * (n - 1) / 2 < forThreads) || fewObstructed(ctx, tolerance) ? 1 : options.threads;
    forEachRowParallel(n, rowThreads, options.progress, [&](size_t i) {
        if (p[i].obstruction) return;
        AdaptiveStats row;
        const Patch& pi = p[i];
        for (size_t j = i + 1; j < n; ++j) {
            const Patch& pj = p[j];
            if (pj.obstruction) continue;
            const Facing facing = facingOf(ctx, i, j);
            if (facing == Facing::None) continue;
            ++row.pairs;
            const bool front = facing == Facing::Front;
            // Under the element test a pair that may be occluded is only the obstructed pass's: its
            // unoccluded value would only cap the result, a closed form of ~9 us on the skew walls of an
            // irregular room (gunter1.vs3: 147 of its 214 pairs). The sum test keeps the cap, which the
            // row repair's recomputations need.
            if (ctx.elementTest && ctx.culler && ctx.culler->mayBeOccluded(i, j)) {
                rowObstructed[i].push_back({uint32_t(i), uint32_t(j), store.add(i, j, kUncapped, 0.0)});
                continue;
            }
            bool closedForm = false;
            const PairOutcome un = unobstructedPair(ctx, i, j, front, tolerance * std::min(pi.area, pj.area), row,
                                                    options.congruentPairs ? &closedForm : nullptr);
            const uint32_t slot = store.add(i, j, un.g, un.bound);
            if (closedForm)
                rowClosedForm[i].push_back({uint32_t(i), uint32_t(j), slot});
            else if (ctx.culler && un.g > 0.0 && ctx.culler->mayBeOccluded(i, j))
                rowObstructed[i].push_back({uint32_t(i), uint32_t(j), slot});
        }
        merge(row);
    });
    // The closed forms (~1-10 us a pair), once per class of congruent pairs: a meshed room's near pairs
    // repeat along its walls and across its symmetries. Then the ones that may be obstructed join
    // their rows' lists, in column order.
    std::vector<ObstructedPair> closed;
    for (const auto& r : rowClosedForm) closed.insert(closed.end(), r.begin(), r.end());
    if (!closed.empty()) {
        const CongruentPairs classes = congruentPairs(ctx, closed, false, rowThreads, true);
        forEachRowParallel(classes.computed.size(), rowThreads, {}, [&](size_t r) {
            const ObstructedPair& c = closed[classes.computed[r]];
            AdaptiveStats row;
            const PairOutcome un = closedFormPair(ctx, c.i, c.j, tolerance * std::min(p[c.i].area, p[c.j].area), row);
            store.set(c.i, c.j, c.slot, un.g, un.bound);
            merge(row);
        });
        total.congruentClosedForms += copyFromRepresentatives(classes, closed, store);
        for (const ObstructedPair& c : closed) {
            if (ctx.culler && store.g(c.i, c.j, c.slot) > 0.0 && ctx.culler->mayBeOccluded(c.i, c.j)) {
                auto& list = rowObstructed[c.i];
                list.insert(std::upper_bound(list.begin(), list.end(), c.j,
                                             [](uint32_t j, const ObstructedPair& e) { return j < e.j; }),
                            c);
            }
        }
    }
    std::vector<ObstructedPair> obstructed;
    for (const auto& r : rowObstructed) obstructed.insert(obstructed.end(), r.begin(), r.end());
    return obstructed;
}

}  // namespace

AdaptiveResult computeAdaptiveMatrix(const Scene& scene, const AdaptiveOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    const double tolerance = options.tolerance;
    if (!(tolerance >= 1e-13 && tolerance <= 0.1))
        throw InputError::ofParameter("tolerance", "must lie in [1e-13, 0.1] (an absolute bound on each F_ij)");
    const size_t n = scene.patches.size();
    const auto& p = scene.patches;
    AdaptiveResult result;
    PairStore store(n, options.sparse);
    const PairContext ctx = contextOf(scene, options);

    std::mutex tallyMutex;
    AdaptiveStats& total = result.stats;
    ObstructedPairs obstructed(unobstructedPass(ctx, options, store, total, tallyMutex), store);
    const int obstructedThreads =
        tolerance >= kCheapPairsTolerance && obstructed.pairs.size() < kFewObstructedPairs ? 1 : options.threads;
    // Each class of congruent pairs once; the others take its value, bound and flags.
    const CongruentPairs congruent =
        congruentPairs(ctx, obstructed.pairs, true, obstructedThreads, options.congruentPairs);
    forEachRowParallel(congruent.computed.size(), obstructedThreads, options.progress, [&](size_t r) {
        solveObstructed(ctx, tolerance, obstructed, congruent.computed[r], store, total, tallyMutex);
    });
    total.congruentPairs += copyFromRepresentatives(congruent, obstructed.pairs, store);
    for (size_t k = 0; k < obstructed.pairs.size(); ++k)
        obstructed.flags[k] = obstructed.flags[congruent.representative[k]];
    // The row repair keeps rows within the sum test's promise (every entry within T). The element test
    // (View3D's) makes none for rows, and the repair would spend most of a tight run on them: a 3462-
    // patch room with a box at 1e-8, 36.5 s instead of 11.9 s, recomputing 8.2 M pairs, rows up to
    // 1.9e-8 above 1 instead of 9.6e-9. View3D leaves its rows as computed too; with encl=1 both
    // normalise them.
    if (!ctx.elementTest) repairRows(ctx, options, obstructed, store, total, tallyMutex);
    total.obstructedPairs = obstructed.pairs.size();
    for (uint8_t f : obstructed.flags) {
        total.hiddenPairs += f & 1;
        total.unconvergedPairs += (f >> 1) & 1;
        total.escalatedPairs += (f >> 2) & 1;
    }

    // Both directions, and the rows' bounds.
    std::vector<double> rowBound(n, 0.0);
    const bool keepBounds = options.keepBounds && !options.sparse;
    if (keepBounds) result.bound = Matrix(n);
    store.finish(p, result, [&](size_t i, size_t j, double b) {
        const double bi = b / p[i].area, bj = b / p[j].area;
        rowBound[i] += bi;
        rowBound[j] += bj;
        total.maxBound = std::max({total.maxBound, bi, bj});
        if (keepBounds) {
            result.bound(i, j) = bi;
            result.bound(j, i) = bj;
        }
    });
    for (double b : rowBound) total.maxRowBound = std::max(total.maxRowBound, b);
    total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
}

}  // namespace ff
