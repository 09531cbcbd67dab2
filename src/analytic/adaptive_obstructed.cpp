// The adaptive integrator's obstructed pairs (docs/adaptive.md): A_o F_oq as the integral over the
// viewpoint polygon o of the visible point factor (adaptive_shadow.cpp), o first cut along the planes
// of blockers standing on it and, where asked, along the shadows' critical planes, then refined
// (adaptive_refinement.cpp). The result is clamped to [0, unobstructed] (under the element test the
// unobstructed value is kUncapped). View3D (Walton 1986, NISTIR 6925) integrates o with fixed 7- and
// 13-point rules and projects the shadows onto q's plane.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <utility>
#include <vector>

#include "analytic/adaptive_internal.h"
#include "analytic/adaptive_pair_store.h"
#include "core/polygon.h"
#include "core/quadrature.h"

namespace ff::adaptive_detail {

namespace {

// Visible point factors an obstructed pair may take at order 1 without the event cuts before it starts
// again with them at order 2 (see obstructedPair).
constexpr uint64_t kOrderOneEvaluations = 4096;

// With the order chosen by the tolerance at 2 (1e-6 <= T < 1e-5), a pair whose event cuts leave fewer
// pieces of o than this takes order 3: between few cuts the pieces are large and smooth, where the
// higher rule needs far fewer elements; among many they are small, and order 2 suffices. Visible
// point factors at 1e-6, order 2 -> 3, pairs under 64 pieces: test4.vs3 11,361 -> 6,530, gunter1.vs3
// 100,456 -> 73,217, the building's 296,738 -> 190,806; pairs of 64 pieces and more: gunter1's 10,618
// -> 15,447, the building's 1.49 M -> 2.16 M. One core at 1e-6: test4 9.1 -> 5.7 ms, gunter1 59.8 -> 46.7,
// office 61.6 -> 58.5, the building 2.19 -> 2.07 s, two_zones and the classroom unchanged; max errors
// against the 1e-7 references unchanged to two digits.
constexpr size_t kFewRoots = 64;
// Blockers smaller than this share of the pair's smaller patch cut no critical planes: their shadows'
// kinks are weak and meet few elements, which the refinement takes. A table's four legs (16 faces of
// 0.035 m² against a 20 m² floor) made the floor-ceiling pair of two_zones.vs3 4,233 roots at 1e-6:
// the file 190 -> 80 ms, its max error against the 1e-7 reference 2.1e-6 -> 3.9e-6 (View3D's at 1e-6:
// 2.1e-4); the other real files unchanged to two digits.
constexpr double kEventBlockerShare = 0.005;

// Whether the critical plane through blocker or target point w and the edge ab can be a real event for
// viewpoints on o: whether the viewpoints where w and a point of the edge line up with q behind them
// (on o's plane: point c, normal n) come within o's bounding radius of c. Along a ray from o to q the
// height over q's plane (point qc, normal qn) falls, so the edge lies beyond w from the viewpoint
// where it is higher over q than w (the viewpoints are where the rays from w through the edge meet
// o's plane), and before it where it is lower (the rays from the edge through w). True, to be cut,
// where the edge straddles w's height or a ray runs parallel to o's plane or away from it (then the
// event reaches infinitely far).
bool eventMayMeet(const Vec3& w, const Vec3& a, const Vec3& b, const Vec3& qc, const Vec3& qn, const Vec3& c,
                  const Vec3& n, double radius) {
    const double hw = dot(qn, w - qc), ha = dot(qn, a - qc), hb = dot(qn, b - qc);
    // Where the ray from `from` through `through` meets o's plane.
    auto meet = [&](const Vec3& from, const Vec3& through, Vec3& at) {
        const double h = dot(n, c - from), d = dot(n, through - from);
        if (!(h * d > 0.0)) return false;
        at = from + (h / d) * (through - from);
        return true;
    };
    Vec3 pa, pb;
    if (ha >= hw && hb >= hw) {
        if (!meet(w, a, pa) || !meet(w, b, pb)) return true;
    } else if (ha <= hw && hb <= hw) {
        if (!meet(a, w, pa) || !meet(b, w, pb)) return true;
    } else {
        return true;
    }
    return pointSegmentDistance(c, pa, pb) <= radius;
}

// The visible part of A_o F_oq over o's part `viewpoints` in front of q: o cut along the blockers
// standing on it (and, with eventCuts, along the shadows' critical planes), then refined to `target`
// with rules of `order` (see refine for evaluationLimit).
// `tol`: the pair's planeTolerance.
double obstructedIntegral(const Patch& po, const std::vector<Vec3>& viewpoints, const ShadowPair& pair, double tol,
                          double target, bool eventCuts, int order, uint64_t evaluationLimit, const PairContext& ctx,
                          Scratch& scratch, Refinement& refinement, ObstructedTally& tally) {
    const double lengthTolerance = ctx.lengthTolerance;
    // Wholly hidden by one plate, or by coplanar plates together (the walls between two rooms): 0,
    // before any cut (the proofs hold for the convex hull of o's part, so for any shape of it).
    if (hiddenByOne(viewpoints, pair, pair.all) || hiddenByCoplanar(viewpoints, pair, pair.all)) return 0.0;
    // Blockers that touch or cross o's plane (a box standing on the floor o) make the integrand
    // jump where they meet o: under the box nothing is seen. No rule point need fall in a small
    // footprint, so o is first cut along the planes of those blockers, and every jump lies on the
    // elements' edges.
    PolygonPool cut, next;
    cut.v = viewpoints;
    cut.close();
    std::vector<Vec3> inside;
    auto cutAlong = [&](const Vec3& point, const Vec3& normal) {
        next.clear();
        for (size_t k = 0; k < cut.size(); ++k) {
            if (splitByPlane(cut.piece(k), point, normal, lengthTolerance, next, inside)) {
                next.v.insert(next.v.end(), inside.begin(), inside.end());
                next.close();
            }
        }
        std::swap(cut, next);
    };
    for (const Patch* b : pair.blockers) {
        const auto [lo, hi] = heightsOver(po, *b);
        if (lo > tol || hi < -tol || std::abs(dot(b->normal, po.normal)) > 1.0 - 1e-12) continue;
        cutAlong(b->centroid, b->normal);
    }
    if (eventCuts) {
        // At tight tolerances, also along the planes where a shadow's combinatorics change as the
        // viewpoint moves: through a blocker edge and a target vertex (a shadow edge passes the
        // vertex), through a blocker vertex and a target edge (a shadow vertex crosses the edge),
        // and a blocker's own plane (it turns edge-on): there F_vis has kinks, which refinement
        // meets only at O(h³) per element; between them it is smooth. Only planes whose event
        // segment on o's plane comes near o. (Events between two blockers' shadows from
        // kCrossEventTolerance up, and those of blockers under kEventBlockerShare, are left to the
        // refinement.)
        const Vec3 c = po.centroid, nrm = po.normal;
        const std::vector<Vec3>& t = pair.target;
        auto consider = [&](const Vec3& apex, const Vec3& a, const Vec3& b) {
            Vec3 normal = cross(a - apex, b - apex);
            const double len = length(normal);
            // apex on the line through a and b (a vertex on another's edge): no plane.
            if (!(len > 1e-9 * length(a - apex) * length(b - apex))) return;
            // A segment that stays outside o's bounding ball cannot meet o.
            if (!eventMayMeet(apex, a, b, pair.inner->centroid, pair.inner->normal, c, nrm, po.radius)) return;
            cutAlong(apex, normal / len);
        };
        // Each plane once: the blockers' planes (twin walls share one), their edges (a solid's faces
        // share theirs) and vertices, matched within the margin.
        const double margin = 1e3 * lengthTolerance;
        auto same = [&](const Vec3& a, const Vec3& b) { return length(a - b) <= margin; };
        std::vector<std::pair<Vec3, double>> planes;  // unit normal (up to sign), offset
        std::vector<Vec3> corners;
        struct Edge {
            Vec3 a, b;
            int face[2] = {-1, -1};  // the prepared blockers it bounds (two where a solid's faces meet)
        };
        std::vector<Edge> edges;
        const double small = kEventBlockerShare * std::min(po.area, pair.inner->area);
        for (size_t k = 0; k < pair.prepared.size(); ++k) {
            const ShadowPair::Prepared& prep = pair.prepared[k];
            if (prep.patch->area < small) continue;
            const Vec3& n = prep.patch->normal;
            const double offset = dot(n, prep.patch->centroid);
            bool known = false;
            for (const auto& [pn, po2] : planes)
                known = known || (std::abs(dot(pn, n)) > 1.0 - 1e-12 && std::abs(dot(pn, n) * offset - po2) <= margin);
            if (!known) {
                planes.emplace_back(n, offset);
                cutAlong(prep.patch->centroid, n);  // splits only the pieces it crosses
            }
            const std::vector<Vec3>& bv = prep.vertices;
            for (size_t e = 0; e < bv.size(); ++e) {
                const Vec3 &a = bv[e], &b = bv[(e + 1) % bv.size()];
                bool found = false;
                for (Edge& edge : edges)
                    if ((same(edge.a, a) && same(edge.b, b)) || (same(edge.a, b) && same(edge.b, a))) {
                        if (edge.face[1] < 0 && edge.face[0] != int(k)) edge.face[1] = int(k);
                        found = true;
                        break;
                    }
                if (!found) edges.push_back({a, b, {int(k), -1}});
                bool seen = false;
                for (const Vec3& w : corners) seen = seen || same(w, a);
                if (!seen) corners.push_back(a);
            }
        }
        // On the plane through a target vertex v and a blocker edge, the viewpoint and v lie on
        // opposite sides of the edge, so on opposite sides of each adjacent face's plane: a face that
        // faces away from v faces the viewpoint. An edge between two faces of one convex group that
        // both face away from v is a front crease from the viewpoint (the rays beside it meet one face or
        // the other), and for a closed group one whose faces both face v is a back edge (the rays beside
        // it pass through the solid): on the silhouette from neither, so F_vis has no kink there. (With
        // a hole, a ray could reach a back edge from inside.)
        auto interior = [&](const Edge& edge, const Vec3& v) {
            if (edge.face[1] < 0 || !pair.solids) return false;
            const Patch& f0 = *pair.prepared[size_t(edge.face[0])].patch;
            const Patch& f1 = *pair.prepared[size_t(edge.face[1])].patch;
            const int g = pair.solids->convexGroup(size_t(&f0 - pair.scenePatches));
            if (g < 0 || g != pair.solids->convexGroup(size_t(&f1 - pair.scenePatches))) return false;
            const double s0 = dot(f0.normal, v - f0.centroid), s1 = dot(f1.normal, v - f1.centroid);
            if (s0 < -margin && s1 < -margin) return true;
            return s0 > margin && s1 > margin && pair.solids->groupHoles(g).empty();
        };
        for (const Edge& edge : edges)
            for (const Vec3& v : t)
                if (!interior(edge, v)) consider(v, edge.a, edge.b);
        for (const Vec3& w : corners)
            for (size_t e = 0; e < t.size(); ++e) consider(w, t[e], t[(e + 1) % t.size()]);
        // Between two blockers' shadows: through a blocker vertex w and an edge of another face (a
        // cabinet's top edge sweeping over a table's corner, or over a table's foot on the floor q, a
        // fixed corner of what is seen, like q's own), where the plane crosses q (else the two shadows
        // do not meet on it).
        if (ctx.crossEvents)
            for (const Edge& edge : edges)
                for (const Vec3& w : corners) {
                    if (same(w, edge.a) || same(w, edge.b)) continue;
                    const Vec3 across = cross(edge.a - w, edge.b - w);
                    bool above = false, below = false;
                    for (const Vec3& v : t) {
                        const double h = dot(across, v - w);
                        above = above || h > 0.0;
                        below = below || h < 0.0;
                    }
                    if (above && below) consider(w, edge.a, edge.b);
                }
    }
    std::vector<std::vector<Vec3>> roots;
    for (size_t k = 0; k < cut.size(); ++k) {
        const std::span<const Vec3> piece = cut.piece(k);
        if (piece.size() <= 4 && (piece.size() == 3 || isConvexQuad(piece, po.normal)))
            roots.emplace_back(piece.begin(), piece.end());
        else
            for (const auto& t : triangulatePolygon(piece, po.normal))
                roots.push_back({piece[size_t(t[0])], piece[size_t(t[1])], piece[size_t(t[2])]});
    }
    if (ctx.fewRootsOrderThree && order == 2 && eventCuts && roots.size() < kFewRoots) order = 3;
    startRefinement(roots, order, ctx.maxDepth, pair, scratch, tally, refinement, ctx.elementTest ? target : 0.0,
                    eventCuts && order >= 2);
    return refine(refinement, target, order, ctx.maxDepth, pair, scratch, tally, evaluationLimit, ctx.elementTest);
}

// Whether one convex plate, or the convex plates of one plane together, hide all of q from all of o
// (hiddenByOne, hiddenByCoplanar): the walls between two rooms settle most pairs of a building, so
// this is tried on the candidates before they are prepared.
bool hiddenByCandidates(const PairContext& ctx, std::span<const Vec3> viewpoints, std::span<const Vec3> target,
                        const std::vector<uint32_t>& candidates) {
    const auto& p = ctx.scene.patches;
    const double margin = 1e3 * ctx.lengthTolerance;
    for (uint32_t k : candidates)
        if (ctx.convex[k] && plateHides(p[k], viewpoints, target, margin)) return true;
    thread_local std::vector<std::pair<int32_t, uint32_t>> byPlane;
    byPlane.clear();
    for (uint32_t k : candidates)
        if (ctx.plane[k] >= 0) byPlane.emplace_back(ctx.plane[k], k);
    std::sort(byPlane.begin(), byPlane.end());
    thread_local std::vector<const Patch*> plates;
    for (size_t a = 0; a < byPlane.size();) {
        size_t b = a;
        plates.clear();
        for (; b < byPlane.size() && byPlane[b].first == byPlane[a].first; ++b) plates.push_back(&p[byPlane[b].second]);
        if (platesHide(viewpoints, target, plates, margin)) return true;
        a = b;
    }
    return false;
}

}  // namespace

PairOutcome obstructedPair(const PairContext& ctx, size_t i, size_t j, const PairOutcome& un, double target,
                           const std::vector<uint32_t>& candidates, Scratch& scratch, AdaptiveStats& row,
                           Refinement& refinement, bool eventCuts, int obstructedOrder) {
    const auto& p = ctx.scene.patches;
    const size_t o = outerOf(ctx, i, j), q = o == i ? j : i;
    const Patch& po = p[o];
    const Patch& pq = p[q];
    const double lengthTolerance = ctx.lengthTolerance;
    PairOutcome out = un;
    ShadowPair pair;
    pair.outer = &po;
    pair.viewNormal = po.normal;
    pair.inner = &pq;
    pair.lengthTolerance = lengthTolerance;
    // Elements free of blockers take the closed form; its rounding allowance is a millionth of the
    // pair's target, so even thousands of them leave the target to the refinement.
    pair.exactAllowance = 1e-6 * target;
    pair.solids = ctx.solids.get();
    pair.scenePatches = p.data();
    const double tol = planeTolerance(po.vertices, po.radius, pq.vertices, pq.radius);
    pair.target = clipToHalfSpace(pq.vertices, po.centroid, po.normal, tol);
    const std::vector<Vec3> viewpoints = clipToHalfSpace(po.vertices, pq.centroid, pq.normal, tol);
    if (pair.target.size() >= 3 && viewpoints.size() >= 3 && hiddenByCandidates(ctx, viewpoints, pair.target, candidates)) {
        out.g = out.bound = 0.0;
        ++row.obstructedPairs;
        ++row.hiddenPairs;
        return out;
    }
    for (uint32_t k : candidates) pair.blockers.push_back(&p[k]);
    if (!ctx.plane.empty()) pair.planeOf = ctx.plane.data();
    prepareBlockers(pair);
    ObstructedTally tally;
    double g = 0.0;
    uint64_t evaluations = 0;
    if (pair.target.size() >= 3 && viewpoints.size() >= 3) {
        // Order 1 without the event cuts is the cheap way for most pairs (a shadow edge or two across
        // o), but where several shadows' edges cross o the kinks between them keep it refining to
        // maxDepth, which the cuts and order 2 avoid. Past kOrderOneEvaluations it gives up and the pair
        // starts again so.
        const bool cheapFirst = !eventCuts && obstructedOrder == 1;
        g = obstructedIntegral(po, viewpoints, pair, tol, target, eventCuts, obstructedOrder,
                               cheapFirst ? kOrderOneEvaluations : 0, ctx, scratch, refinement, tally);
        evaluations = tally.evaluations;
        if (cheapFirst && tally.unconverged) {
            tally = ObstructedTally{};
            g = obstructedIntegral(po, viewpoints, pair, tol, target, true, 2, 0, ctx, scratch, refinement, tally);
            evaluations += tally.evaluations;
            ++row.escalatedPairs;
        }
    }
    // Shadows only remove: the unobstructed value (and its bound) caps the result.
    out.g = std::clamp(g, 0.0, un.g);
    // Clamped, the result is within the larger of the two bounds; otherwise the cap played no part.
    out.bound = g > un.g ? std::max(tally.bound, un.bound) : tally.bound;
    ++row.obstructedPairs;
    if (out.g == 0.0) ++row.hiddenPairs;
    if (tally.unconverged) ++row.unconvergedPairs;
    row.shadowEvaluations += evaluations;
    return out;
}

ObstructedPairs::ObstructedPairs(std::vector<ObstructedPair> list, const PairStore& store)
    : pairs(std::move(list)),
      unobstructed(pairs.size()),
      share(pairs.size(), kObstructedShare),
      flags(pairs.size(), 0) {
    for (size_t k = 0; k < pairs.size(); ++k) {
        const auto [i, j, slot] = pairs[k];
        unobstructed[k] = {store.g(i, j, slot), store.bound(i, j, slot)};
    }
}

void solveObstructed(const PairContext& ctx, double tolerance, ObstructedPairs& obstructed, size_t k,
                     PairStore& store, AdaptiveStats& total, std::mutex& tallyMutex) {
    const auto& p = ctx.scene.patches;
    const auto [i, j, slot] = obstructed.pairs[k];
    AdaptiveStats row;
    // Reused from pair to pair on a thread: their buffers keep their capacity.
    thread_local Scratch scratch;
    thread_local std::vector<uint32_t> candidates;
    ctx.culler->candidateBlockers(i, j, candidates);
    const double target = obstructed.share[k] * tolerance * std::min(p[i].area, p[j].area);
    thread_local Refinement refinement;
    // A repaired pair (its share cut) is the hard kind: it gets the event cuts and rules from order
    // 2, whose convergence between the cuts pays for the cells (on the furnished room it leaves no
    // pair unconverged).
    const bool repair = obstructed.share[k] < kObstructedShare;
    const PairOutcome out =
        obstructedPair(ctx, i, j, obstructed.unobstructed[k], target, candidates, scratch, row, refinement,
                       ctx.eventCuts || repair, repair ? std::max(2, ctx.obstructedOrder) : ctx.obstructedOrder);
    store.set(i, j, slot, out.g, out.bound);
    obstructed.flags[k] =
        uint8_t((row.hiddenPairs ? 1 : 0) | (row.unconvergedPairs ? 2 : 0) | (row.escalatedPairs ? 4 : 0));
    std::lock_guard<std::mutex> lock(tallyMutex);
    total.shadowEvaluations += row.shadowEvaluations;
}

}  // namespace ff::adaptive_detail
